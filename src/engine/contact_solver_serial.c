/* The serial NLGS variant, the reference the others are compared with: one
 * thread, the contacts in row order (bottom wall, disk pairs, top wall),
 * plain sweeps until the relative change of impulses is below the
 * tolerance. */
#include "engine/contact_solver_serial.h"

#include "engine/contact_kernel.h"

void rcdContacts_SolveSerial(rcdWorld *w, rcdStepStats *stats) {
    const double tol2 = w->def.tolerance * w->def.tolerance;
    int sweep = 0;
    double change = 0.0;
    bool converged = w->contact_count == 0;
    while (!converged && sweep < w->def.max_sweeps) {
        double sum_change, sum_impulse;
        sweep_rows(w, 1.0, &sum_change, &sum_impulse);
        sweep++;
        converged = sum_change <= tol2 * sum_impulse;
        change = sweep_relative_change(sum_change, sum_impulse);
    }
    record_solve(w, stats, sweep, converged, change);
}

