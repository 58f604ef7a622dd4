#include <math.h>

#include "engine/contact_kernel.h"

/* The natural-map residual of the contact laws at the final velocities and
 * impulses (rcdLaw_ResidualTerms), relative to the impulse norm. */
double rcdContacts_Residual(const rcdWorld *w) {
    double sum_error = 0.0, sum_impulse = 0.0;
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        double un, ut, wr;
        local_velocity(w->velocity, row, &un, &ut, &wr);
        const rcdImpulse r = row->impulse;
        const rcdLawResidualTerms terms = rcdLaw_ResidualTerms(
            (const double[3]){r.normal, r.tangential, r.rolling}, (const double[3]){un + row->normal_bias, ut, wr},
            (const double[3]){row->w_nn, row->w_tt, row->w_mm}, row->mu_s, row->mu_r, row->lever, row->lever);
        sum_error += terms.error2;
        sum_impulse += terms.impulse2;
    }
    if (sum_impulse > 0.0) return sqrt(sum_error / sum_impulse);
    return sqrt(sum_error);
}

