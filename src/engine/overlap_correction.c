/* Overlap correction: positions only, velocities untouched.
 *
 * At the NLGS tolerance an enforced resting contact ends each step with a
 * u_n of about minus the tolerance times the velocity an impulse makes, so
 * the overlap of a contact that lives 10^5 steps (quasi-static shear) creeps
 * step by step past 10^-3 <d> (docs/MODEL.md, "Overlap creep"). The contact
 * law removes no overlap, and making it do so through the velocities (the
 * gap Signorini law of e4c2c75) puts kinetic energy in. This pass moves the
 * bodies instead: after the positions are integrated, each enforced contact
 * whose overlap exceeds the allowed one (solver.overlap_correction times its
 * size R_i + R_j, a disk's R at a wall) has its two bodies pushed apart
 * along the normal, in proportion to their inverse masses, until the overlap
 * is the allowed one. One pass in row order, a contact at a time (projected
 * Gauss-Seidel on positions): what a push leaves at a neighbour is taken up
 * by the next step's pass. Only translations change: the normal of a disk
 * contact passes through both centres, so no push turns a disk. */
#include "engine/world_internal.h"

/* The gap of a row's two bodies now, and the unit normal from i to j.
 * Walls are bodies of radius 0 at height y, normal (0, 1). */
static double row_gap(const rcdWorld *w, const rcdContactRow *row, double *nx, double *ny) {
    const int i = row->i, j = row->j;
    if (i >= BODY_FIRST_DISK && j >= BODY_FIRST_DISK) {
        const double dx = rcd_minimum_image(w->x[j] - w->x[i], w->def.box_width);
        const double dy = w->y[j] - w->y[i];
        const double distance = sqrt(dx * dx + dy * dy);
        if (!(distance > 0.0)) return 0.0; /* coincident centres: no direction to push along */
        *nx = dx / distance;
        *ny = dy / distance;
        return distance - row->radius_i - row->radius_j;
    }
    *nx = 0.0;
    *ny = 1.0;
    return w->y[j] - w->y[i] - row->radius_i - row->radius_j;
}

double rcdContacts_CorrectOverlaps(rcdWorld *w) {
    const double allowed_per_size = w->def.overlap_correction;
    if (!(allowed_per_size > 0.0)) return 0.0;
    const double L = w->def.box_width;
    double moved = 0.0;
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        double nx = 0.0, ny = 1.0;
        const double gap = row_gap(w, row, &nx, &ny);
        const double excess = -gap - allowed_per_size * (row->radius_i + row->radius_j);
        if (!(excess > 0.0)) continue;
        const double inv_i = row->inv_mass_n_i, inv_j = row->inv_mass_n_j;
        const double push = excess / (inv_i + inv_j);
        const int i = row->i, j = row->j;
        if (i >= BODY_FIRST_DISK) {
            w->x[i] = rcd_wrap_periodic(w->x[i] - push * inv_i * nx, L);
            w->y[i] -= push * inv_i * ny;
        } else {
            w->y[i] -= push * inv_i; /* the bottom wall's is 0 */
        }
        if (j >= BODY_FIRST_DISK) {
            w->x[j] = rcd_wrap_periodic(w->x[j] + push * inv_j * nx, L);
            w->y[j] += push * inv_j * ny;
        } else {
            w->y[j] += push * inv_j;
        }
        if (excess > moved) moved = excess;
    }
    return moved;
}
