/* The per-contact work of a Gauss-Seidel sweep, shared by the serial sweep
 * (contact_solver.c), the coloured ones (contact_solver_coloured.c) and the
 * accelerated one, so that the variants solve the very same local problem
 * with the very same arithmetic and differ only in the order of the
 * contacts (and, for the accelerated ones, the momentum step below). */
#ifndef ROLLCD_ENGINE_CONTACT_KERNEL_H
#define ROLLCD_ENGINE_CONTACT_KERNEL_H

#include <stdint.h>
#include <string.h>

#include "engine/contact_law.h"
#include "engine/world_internal.h"

/* The coloured sweeps' colours go through contact_kernel_wide.c instead,
 * four contacts at a time; they call the update below only for their
 * serial phase. */

/* The halves of an impulse change (dn, dt, dm) on body j (+r) and body i
 * (-r, +m). */
static inline void apply_impulse_to_j(rcdVelocity *restrict vj, const rcdContactRow *row, double dn, double dt,
                                      double dm) {
    const double tx = -row->ny, ty = row->nx;
    vj->vx += row->inv_mass_n_j * dn * row->nx + row->inv_mass_t_j * dt * tx;
    vj->vy += row->inv_mass_n_j * dn * row->ny + row->inv_mass_t_j * dt * ty;
    vj->w += row->inv_inertia_j * (-row->radius_j * dt - dm);
}

static inline void apply_impulse_to_i(rcdVelocity *restrict vi, const rcdContactRow *row, double dn, double dt,
                                      double dm) {
    const double tx = -row->ny, ty = row->nx;
    vi->vx -= row->inv_mass_n_i * dn * row->nx + row->inv_mass_t_i * dt * tx;
    vi->vy -= row->inv_mass_n_i * dn * row->ny + row->inv_mass_t_i * dt * ty;
    vi->w += row->inv_inertia_i * (-row->radius_i * dt + dm);
}

/* Applies an impulse change (dn, dt, dm) of a contact to its two bodies. */
static inline void apply_impulse(rcdVelocity *restrict v, const rcdContactRow *row, double dn, double dt,
                                 double dm) {
    apply_impulse_to_j(&v[row->j], row, dn, dt, dm);
    apply_impulse_to_i(&v[row->i], row, dn, dt, dm);
}

/* Applies an impulse change to a contact's bodies, body i left alone where
 * it is fixed (see update_contact_relaxed). */
static inline RCD_ALWAYS_INLINE void apply_impulse_unless_fixed(rcdVelocity *restrict v, const rcdContactRow *row,
                                                                bool body_i_fixed, double dn, double dt,
                                                                double dm) {
    if (body_i_fixed) apply_impulse_to_j(&v[row->j], row, dn, dt, dm);
    else apply_impulse(v, row, dn, dt, dm);
}

/* Local velocities (u_n, u_t, omega_r) of a contact from body velocities. */
static inline void local_velocity(const rcdVelocity *v, const rcdContactRow *row, double *un, double *ut,
                                  double *wr) {
    const rcdVelocity vi = v[row->i], vj = v[row->j];
    const double dvx = vj.vx - vi.vx, dvy = vj.vy - vi.vy;
    *un = dvx * row->nx + dvy * row->ny;
    *ut = -dvx * row->ny + dvy * row->nx - vi.w * row->radius_i - vj.w * row->radius_j;
    *wr = vi.w - vj.w;
}

/* One contact's share of a sweep's convergence measure, and its final
 * statuses. */
typedef struct rcdContactUpdate {
    double change;  /* |r_new - r_old|^2 */
    double impulse; /* |r_new|^2 */
    bool sliding, rolling;
} rcdContactUpdate;

/* The momentum step's impulse for one contact: y = r + beta (r - previous),
 * and y projected onto the admissible set (r_n >= 0, |r_t| <= mu_s r_n,
 * |m| <= mu_r l r_n). */
typedef struct rcdExtrapolatedImpulse {
    rcdImpulse extrapolated, projected;
} rcdExtrapolatedImpulse;

static inline RCD_ALWAYS_INLINE rcdExtrapolatedImpulse extrapolate_impulse(const rcdContactRow *row,
                                                                          rcdImpulse previous, double beta) {
    const rcdImpulse r = row->impulse;
    const rcdImpulse y = {r.normal + beta * (r.normal - previous.normal),
                          r.tangential + beta * (r.tangential - previous.tangential),
                          r.rolling + beta * (r.rolling - previous.rolling)};
    rcdImpulse z = y;
    rcdLaw_project(row->mu_s, row->mu_r, row->lever, &z.normal, &z.tangential, &z.rolling);
    return (rcdExtrapolatedImpulse){y, z};
}

/* One Gauss-Seidel update: the contact's local velocity from the current body
 * velocities, its own impulse removed to get the free local velocity, the
 * local problem solved exactly and the change of impulse applied to both
 * bodies. With body_i_fixed (body i is the bottom wall, inverse masses 0)
 * body i's velocity is not written at all: the increments would be zeros,
 * but every thread of a coloured sweep would be writing the same entry.
 * relaxation in (0, 1]: the impulse moves that fraction of the way to the
 * local solution (a convex combination of two admissible impulses, so still
 * admissible); the change reported is the full way, so that a stop test on
 * it does not pass just because the steps are short. With 1 the impulse is
 * the local solution itself, not old + (solution - old), which may differ
 * in the last bit.
 *
 * With fused (update_contact_extrapolated) the bodies carry the impulse
 * `carried` rather than the row's, and the update starts from `base`
 * instead: carried is removed to get the free velocity, the relaxation and
 * the change start from base, and the bodies receive the way from carried
 * to the new impulse. Without it carried and base are not read, and the
 * arithmetic is the plain update's, operation for operation. */
static inline RCD_ALWAYS_INLINE rcdContactUpdate update_contact_core(rcdVelocity *restrict v,
                                                                     rcdContactRow *restrict row,
                                                                     bool body_i_fixed, double relaxation,
                                                                     bool fused, rcdImpulse carried,
                                                                     rcdImpulse base) {
    double un, ut, wr;
    local_velocity(v, row, &un, &ut, &wr);
    const rcdImpulse old = fused ? base : row->impulse, held = fused ? carried : old;
    const rcdLocalProblem problem = {
        .w_nn = row->w_nn, .w_tt = row->w_tt, .w_tm = row->w_tm, .w_mm = row->w_mm,
        .free_n = un + row->normal_bias - row->w_nn * held.normal,
        .free_t = ut - row->w_tt * held.tangential - row->w_tm * held.rolling,
        .free_m = wr - row->w_tm * held.tangential - row->w_mm * held.rolling,
        .mu_s = row->mu_s, .mu_r = row->mu_r, .lever = row->lever,
    };
    const rcdLocalSolution s = rcdLocal_Solve(&problem);
    const double dn = s.impulse_n - old.normal;
    const double dt = s.impulse_t - old.tangential;
    const double dm = s.impulse_m - old.rolling;
    const double rdn = relaxation * dn, rdt = relaxation * dt, rdm = relaxation * dm;
    if (fused)
        apply_impulse_unless_fixed(v, row, body_i_fixed, (old.normal - held.normal) + rdn,
                                   (old.tangential - held.tangential) + rdt, (old.rolling - held.rolling) + rdm);
    else apply_impulse_unless_fixed(v, row, body_i_fixed, rdn, rdt, rdm);
    row->impulse = relaxation == 1.0 ? (rcdImpulse){s.impulse_n, s.impulse_t, s.impulse_m}
                                     : (rcdImpulse){old.normal + rdn, old.tangential + rdt, old.rolling + rdm};
    const double inv_lever = 1.0 / row->lever;
    return (rcdContactUpdate){
        .change = rcdLaw_impulse_norm2(dn, dt, dm, inv_lever),
        .impulse = rcdLaw_impulse_norm2(s.impulse_n, s.impulse_t, s.impulse_m, inv_lever),
        .sliding = s.sliding,
        .rolling = s.rolling,
    };
}

static inline RCD_ALWAYS_INLINE rcdContactUpdate update_contact_inlined(rcdVelocity *restrict v,
                                                                        rcdContactRow *restrict row,
                                                                        bool body_i_fixed, double relaxation) {
    const rcdImpulse unused = {0.0, 0.0, 0.0};
    return update_contact_core(v, row, body_i_fixed, relaxation, false, unused, unused);
}

static inline rcdContactUpdate update_contact_relaxed(rcdVelocity *restrict v, rcdContactRow *restrict row,
                                                      bool body_i_fixed, double relaxation) {
    return update_contact_inlined(v, row, body_i_fixed, relaxation);
}

/* All three components +0, bit for bit (a -0 is not: the update turns it
 * into +0). */
static inline RCD_ALWAYS_INLINE bool impulse_is_plus_zero(rcdImpulse r) {
    uint64_t bits[3];
    memcpy(bits, &r, sizeof bits);
    return (bits[0] | bits[1] | bits[2]) == 0;
}

/* Whether an update would leave a row and its bodies as they are: no
 * impulse (+0 in every component, since the update turns a -0 into +0)
 * and opening, Signorini's free normal velocity (update_contact_core's
 * free_n, the same operations) not negative. The update would then give
 * the impulse +0, add changes of 0 to the bodies, 0 to the sums and no
 * status (a velocity component of exactly -0 may become +0: the same
 * zero, though not the same bits); this test reads the normal velocity
 * only. */
static inline RCD_ALWAYS_INLINE bool row_stays_open(const rcdVelocity *restrict v, const rcdContactRow *row) {
    if (!impulse_is_plus_zero(row->impulse)) return false;
    const rcdVelocity vi = v[row->i], vj = v[row->j];
    const double un = (vj.vx - vi.vx) * row->nx + (vj.vy - vi.vy) * row->ny;
    return un + row->normal_bias >= 0.0;
}

/* One sweep over the rows in storage order, recording each contact's
 * statuses; the sums are those of sweep_relative_change. */
static inline void sweep_rows(rcdWorld *w, double relaxation, double *sum_change, double *sum_impulse) {
    double change = 0.0, impulse = 0.0;
    for (int c = 0; c < w->contact_count; c++) {
        if (row_stays_open(w->velocity, &w->rows[c])) {
            w->infos[c].sliding = w->infos[c].rolling = false;
            continue;
        }
        const rcdContactUpdate u = update_contact_inlined(w->velocity, &w->rows[c], false, relaxation);
        w->infos[c].sliding = u.sliding;
        w->infos[c].rolling = u.rolling;
        change += u.change;
        impulse += u.impulse;
    }
    *sum_change = change;
    *sum_impulse = impulse;
}

/* The momentum step of the accelerated variants: the projected impulse of
 * extrapolate_impulse applied to the contact's bodies (body i not written
 * with body_i_fixed, as in update_contact_relaxed); previous becomes r. */
static inline void extrapolate_row(rcdVelocity *restrict v, rcdContactRow *restrict row,
                                   rcdImpulse *restrict previous, double beta, bool body_i_fixed) {
    const rcdImpulse r = row->impulse, z = extrapolate_impulse(row, *previous, beta).projected;
    *previous = r;
    apply_impulse_unless_fixed(v, row, body_i_fixed, z.normal - r.normal, z.tangential - r.tangential,
                               z.rolling - r.rolling);
    row->impulse = z;
}

/* The same momentum step split in two and fused into the next sweep, for
 * the coloured-accelerated variant. First every body moves by
 * beta (v - v_before), v_before being its velocity after the sweep before:
 * the velocities are linear in the impulses, so that is where the bodies
 * would be if every contact's impulse were y = r + beta (r - previous).
 * v_before becomes v. */
static inline void extrapolate_body(rcdVelocity *restrict v, rcdVelocity *restrict before, double beta) {
    const rcdVelocity now = *v, was = *before;
    *before = now;
    *v = (rcdVelocity){now.vx + beta * (now.vx - was.vx), now.vy + beta * (now.vy - was.vy),
                       now.w + beta * (now.w - was.w), 0.0};
}

/* Then, in the next sweep, each contact at its turn: y and its projection z
 * onto the cone as in extrapolate_row (previous becomes r), and the update
 * of update_contact_relaxed from z with the bodies carrying y. Projecting
 * first, applying z - y to the bodies and then updating from z would give
 * the same free velocity (to rounding) and the same net change of the
 * bodies; fused, the projection costs no pass of its own over the contacts
 * and no scatter of its corrections. What differs from the one-pass step is
 * only what the contacts updated before this one in the sweep see of it: y,
 * not z (commit b757ce4). */
static inline RCD_ALWAYS_INLINE rcdContactUpdate update_contact_extrapolated(rcdVelocity *restrict v,
                                                                             rcdContactRow *restrict row,
                                                                             rcdImpulse *restrict previous,
                                                                             double beta, bool body_i_fixed,
                                                                             double relaxation) {
    const rcdExtrapolatedImpulse e = extrapolate_impulse(row, *previous, beta);
    *previous = row->impulse;
    return update_contact_core(v, row, body_i_fixed, relaxation, true, e.extrapolated, e.projected);
}

/* The stopping rule's relative change from a sweep's sums. */
static inline double sweep_relative_change(double sum_change, double sum_impulse) {
    return sum_impulse > 0.0 ? sqrt(sum_change / sum_impulse) : (sum_change > 0.0 ? INFINITY : 0.0);
}

/* What a solve reports, whichever variant ran it. */
static inline void record_solve(rcdWorld *w, rcdStepStats *stats, int sweeps, bool converged, double change) {
    w->counters.sweeps += sweeps;
    w->counters.contact_updates += (int64_t)sweeps * w->contact_count;
    stats->sweeps = sweeps;
    stats->converged = converged;
    stats->change = change;
    stats->contact_count = w->contact_count;
}

#endif
