#include "engine/local_solver.h"

#include <math.h>

static inline double clamp_symmetric(double value, double bound) {
    if (value > bound) return bound;
    if (value < -bound) return -bound;
    return value;
}

rcdBoxSolution rcdLocal_SolveBox(const rcdBoxBlock *block) {
    const double a = block->w_tt, c = block->w_tm, d = block->w_mm;
    const double bt = block->free_t, bm = block->free_m;
    const double Bt = block->bound_t, Bm = block->bound_m;
    rcdBoxSolution sol = {0.0, 0.0, false, false};

    /* Both components free: the sticking, non-rolling contact, by far the
     * most common state in a quasi-static packing. */
    const double det = a * d - c * c;
    const double xt_free = (c * bm - d * bt) / det;
    const double xm_free = (c * bt - a * bm) / det;
    if (fabs(xt_free) <= Bt && fabs(xm_free) <= Bm) {
        sol.impulse_t = xt_free;
        sol.impulse_m = xm_free;
        goto done;
    }

    /* Otherwise at least one bound is active at the solution. With one
     * component held at a bound, the other is the 1D minimiser clamped to its
     * box; the candidate is the solution iff the held component's velocity
     * does not push it back inside (x = +B needs y <= 0, x = -B needs y >= 0).
     * Exactly one of these four candidates satisfies that in exact
     * arithmetic; in floating point we keep the one with the smallest
     * violation so that ties at a corner cannot leave us without an answer. */
    double best_violation = INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        for (int sign = 1; sign >= -1; sign -= 2) {
            double xt, xm, violation;
            if (pass == 0) {
                if (!isfinite(Bt)) continue;
                xt = sign * Bt;
                xm = clamp_symmetric(-(bm + c * xt) / d, Bm);
                const double yt = a * xt + c * xm + bt;
                violation = fmax(0.0, sign * yt) / a;
            } else {
                if (!isfinite(Bm)) continue;
                xm = sign * Bm;
                xt = clamp_symmetric(-(bt + c * xm) / a, Bt);
                const double ym = c * xt + d * xm + bm;
                violation = fmax(0.0, sign * ym) / d;
            }
            if (violation < best_violation) {
                best_violation = violation;
                sol.impulse_t = xt;
                sol.impulse_m = xm;
                if (violation == 0.0) goto done;
            }
        }
    }
done:
    sol.at_bound_t = isfinite(Bt) && fabs(sol.impulse_t) >= Bt;
    sol.at_bound_m = isfinite(Bm) && fabs(sol.impulse_m) >= Bm;
    return sol;
}

rcdLocalSolution rcdLocal_Solve(const rcdLocalProblem *p) {
    rcdLocalSolution sol = {0.0, 0.0, 0.0, false, false};
    const double rn = -p->free_n / p->w_nn;
    if (!(rn > 0.0)) {
        /* Opening contact: no impulse at all, and no sliding or rolling
         * status either (it carries no force to be at a threshold). */
        return sol;
    }
    sol.impulse_n = rn;
    rcdBoxBlock block = {
        .w_tt = p->w_tt, .w_tm = p->w_tm, .w_mm = p->w_mm,
        .free_t = p->free_t, .free_m = p->free_m,
        .bound_t = isinf(p->mu_s) ? INFINITY : p->mu_s * rn,
        .bound_m = isinf(p->mu_r) ? INFINITY : p->mu_r * p->lever * rn,
    };
    const rcdBoxSolution box = rcdLocal_SolveBox(&block);
    sol.impulse_t = box.impulse_t;
    sol.impulse_m = box.impulse_m;
    sol.sliding = box.at_bound_t;
    sol.rolling = box.at_bound_m;
    return sol;
}
