/* Proposed NLGS variant: Gauss-Seidel sweeps from the bottom of the packing
 * to the top, accelerated across sweeps by Nesterov momentum on the impulse
 * vector with adaptive restart (bench/convergence/README.md).
 *
 * Same contract as rcdContacts_Solve (src/engine/contact_solver.c): on entry
 * the rows hold the warm start and the body velocities include it; on exit
 * the rows hold the final impulses, the velocities match them, the sliding
 * and rolling flags are those of the last local solves, and stats->sweeps,
 * converged, change and contact_count are filled; the world's sweep and
 * contact-update counters advance as the engine's do. The stopping rule is
 * the engine's (relative change of impulses over a sweep, quadratic mean,
 * torques divided by the lever, below def.tolerance), confirmed by the
 * natural-map residual (below proposed_residual_factor * def.tolerance, with
 * the correction for opening wall contacts described below) when
 * the change test passes; it is tested right after a sweep, so the final
 * state is always a Gauss-Seidel sweep's output.
 *
 * One iteration:
 *   1. a full sweep over the contacts sorted by the height of their contact
 *      point (bottom wall first, top wall last), exactly the engine's local
 *      update, giving r_k;
 *   2. unless restarting, the extrapolation y = r_k + beta_k (r_k - r_{k-1}),
 *      beta_k = (t_k - 1) / t_{k+1}, t_{k+1} = (1 + sqrt(1 + 4 t_k^2)) / 2,
 *      projected onto each contact's admissible set (r_n >= 0,
 *      |r_t| <= mu_s r_n, |m| <= mu_r l r_n), and applied to the bodies
 *      (one pass over the contacts, no local solve);
 *   3. restart (t = 1, no extrapolation) whenever the change of the sweep is
 *      larger than that of the previous sweep (the "gradient" restart of
 *      O'Donoghue & Candes, with the fixed-point residual as the monitor).
 * The extrapolation moves the top wall's vertical velocity through its
 * contacts like any other body velocity.
 *
 * Moving this into src/engine: apply_impulse, local_velocity and clamp_bound
 * below are the engine's own static helpers (contact_solver.c);
 * natural_map_residual is rcdContacts_Residual with the fix for opening
 * rough-wall contacts (which rcdContacts_Residual itself should get); the
 * scratch arrays would live in the world (like the coloured sweep's working
 * set) instead of one allocation per step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/local_solver.h"
#include "engine/world_internal.h"

void proposed_solve(rcdWorld *w, rcdStepStats *stats);

/* When > 0, a sweep that passes the change test stops the solve only if the
 * natural-map residual (natural_map_residual below, one extra pass, computed only
 * then) is also below this factor times the tolerance; otherwise the sweeps
 * go on. 0 disables the check (stopping rule exactly the engine's). */
double proposed_residual_factor = 1.0;

static inline void apply_impulse(rcdVelocity *restrict v, const rcdContactRow *row, double dn, double dt,
                                 double dm) {
    const double tx = -row->ny, ty = row->nx;
    rcdVelocity *vi = &v[row->i], *vj = &v[row->j];
    vj->vx += row->inv_mass_n_j * dn * row->nx + row->inv_mass_t_j * dt * tx;
    vj->vy += row->inv_mass_n_j * dn * row->ny + row->inv_mass_t_j * dt * ty;
    vj->w += row->inv_inertia_j * (-row->radius_j * dt - dm);
    vi->vx -= row->inv_mass_n_i * dn * row->nx + row->inv_mass_t_i * dt * tx;
    vi->vy -= row->inv_mass_n_i * dn * row->ny + row->inv_mass_t_i * dt * ty;
    vi->w += row->inv_inertia_i * (-row->radius_i * dt + dm);
}

static inline void local_velocity(const rcdVelocity *v, const rcdContactRow *row, double *un, double *ut,
                                  double *wr) {
    const rcdVelocity vi = v[row->i], vj = v[row->j];
    const double dvx = vj.vx - vi.vx, dvy = vj.vy - vi.vy;
    *un = dvx * row->nx + dvy * row->ny;
    *ut = -dvx * row->ny + dvy * row->nx - vi.w * row->radius_i - vj.w * row->radius_j;
    *wr = vi.w - vj.w;
}

static inline double clamp_bound(double value, double bound) {
    if (value > bound) return bound;
    if (value < -bound) return -bound;
    return value;
}

typedef struct HeightKey {
    double height;
    int row;
} HeightKey;

static int compare_height(const void *a, const void *b) {
    const HeightKey *x = a, *y = b;
    if (x->height < y->height) return -1;
    if (x->height > y->height) return 1;
    return (x->row > y->row) - (x->row < y->row);
}

/* The natural-map residual of rcdContacts_Residual, except that an opening
 * contact (r_n = 0) has zero bounds also where mu is infinite (rough walls):
 * the engine's function takes inf * 0 as an infinite bound, so an opening
 * wall contact that slides counts as an error no solver can remove
 * (bench/convergence/README.md). */
static double natural_map_residual(const rcdWorld *w) {
    double sum_error = 0.0, sum_impulse = 0.0;
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        double un, ut, wr;
        local_velocity(w->velocity, row, &un, &ut, &wr);
        const rcdImpulse r = row->impulse;
        const double en = r.normal - fmax(0.0, r.normal - un / row->w_nn);
        const double rn = fmax(r.normal, 0.0);
        const double bound_t = rn > 0.0 ? (isinf(row->mu_s) ? INFINITY : row->mu_s * rn) : 0.0;
        const double bound_m = rn > 0.0 ? (isinf(row->mu_r) ? INFINITY : row->mu_r * row->lever * rn) : 0.0;
        const double et = r.tangential - clamp_bound(r.tangential - ut / row->w_tt, bound_t);
        const double em = (r.rolling - clamp_bound(r.rolling - wr / row->w_mm, bound_m)) / row->lever;
        sum_error += en * en + et * et + em * em;
        const double rm = r.rolling / row->lever;
        sum_impulse += r.normal * r.normal + r.tangential * r.tangential + rm * rm;
    }
    if (sum_impulse > 0.0) return sqrt(sum_error / sum_impulse);
    return sqrt(sum_error);
}

/* The engine's plain sweep order, used only if the scratch allocation fails. */
static void solve_plain(rcdWorld *w, rcdStepStats *stats) { rcdContacts_Solve(w, stats); }

void proposed_solve(rcdWorld *w, rcdStepStats *stats) {
    const int count = w->contact_count;
    HeightKey *keys = count ? malloc((size_t)count * sizeof *keys) : NULL;
    int *order = count ? malloc((size_t)count * sizeof *order) : NULL;
    rcdImpulse *previous = count ? malloc((size_t)count * sizeof *previous) : NULL;
    if (count && (!keys || !order || !previous)) {
        free(keys); free(order); free(previous);
        solve_plain(w, stats);
        return;
    }
    /* Sweep order: contact height, bottom to top (walls at the ends). */
    for (int c = 0; c < count; c++) {
        const rcdContactRow *row = &w->rows[c];
        double h;
        if (row->i == BODY_BOTTOM_WALL) h = w->y[BODY_BOTTOM_WALL];
        else if (row->j == BODY_TOP_WALL) h = w->y[BODY_TOP_WALL];
        else h = 0.5 * (w->y[row->i] + w->y[row->j]);
        keys[c] = (HeightKey){h, c};
    }
    if (count > 1) qsort(keys, (size_t)count, sizeof *keys, compare_height);
    for (int c = 0; c < count; c++) order[c] = keys[c].row;
    free(keys);

    rcdVelocity *v = w->velocity;
    const double tol2 = w->def.tolerance * w->def.tolerance;
    int sweep = 0;
    double change = 0.0, change_previous = INFINITY, t = 1.0;
    bool converged = count == 0, have_previous = false;
    while (!converged && sweep < w->def.max_sweeps) {
        double sum_change = 0.0, sum_impulse = 0.0;
        for (int k = 0; k < count; k++) {
            const int c = order[k];
            rcdContactRow *row = &w->rows[c];
            double un, ut, wr;
            local_velocity(v, row, &un, &ut, &wr);
            const rcdImpulse old = row->impulse;
            const rcdLocalProblem problem = {
                .w_nn = row->w_nn, .w_tt = row->w_tt, .w_tm = row->w_tm, .w_mm = row->w_mm,
                .free_n = un - row->w_nn * old.normal,
                .free_t = ut - row->w_tt * old.tangential - row->w_tm * old.rolling,
                .free_m = wr - row->w_tm * old.tangential - row->w_mm * old.rolling,
                .mu_s = row->mu_s, .mu_r = row->mu_r, .lever = row->lever,
            };
            const rcdLocalSolution s = rcdLocal_Solve(&problem);
            const double dn = s.impulse_n - old.normal;
            const double dt = s.impulse_t - old.tangential;
            const double dm = s.impulse_m - old.rolling;
            apply_impulse(v, row, dn, dt, dm);
            row->impulse = (rcdImpulse){s.impulse_n, s.impulse_t, s.impulse_m};
            w->infos[c].sliding = s.sliding;
            w->infos[c].rolling = s.rolling;
            const double inv_lever = 1.0 / row->lever;
            sum_change += dn * dn + dt * dt + dm * dm * inv_lever * inv_lever;
            sum_impulse += s.impulse_n * s.impulse_n + s.impulse_t * s.impulse_t +
                           s.impulse_m * s.impulse_m * inv_lever * inv_lever;
        }
        sweep++;
        converged = sum_change <= tol2 * sum_impulse;
        change = sum_impulse > 0.0 ? sqrt(sum_change / sum_impulse) : (sum_change > 0.0 ? INFINITY : 0.0);
        if (converged && proposed_residual_factor > 0.0 &&
            natural_map_residual(w) > proposed_residual_factor * w->def.tolerance)
            converged = false;
        if (converged || sweep >= w->def.max_sweeps) break;

        if (!have_previous || change > change_previous) {
            /* Restart: no extrapolation after this sweep. */
            t = 1.0;
            for (int c = 0; c < count; c++) previous[c] = w->rows[c].impulse;
            have_previous = true;
            change_previous = change;
            continue;
        }
        const double t_next = 0.5 * (1.0 + sqrt(1.0 + 4.0 * t * t));
        const double beta = (t - 1.0) / t_next;
        t = t_next;
        change_previous = change;
        for (int c = 0; c < count; c++) {
            rcdContactRow *row = &w->rows[c];
            const rcdImpulse r = row->impulse, p = previous[c];
            previous[c] = r;
            double rn = r.normal + beta * (r.normal - p.normal);
            double rt = r.tangential + beta * (r.tangential - p.tangential);
            double rm = r.rolling + beta * (r.rolling - p.rolling);
            if (!(rn > 0.0)) rn = 0.0;
            if (!isinf(row->mu_s)) rt = clamp_bound(rt, row->mu_s * rn);
            if (!isinf(row->mu_r)) rm = clamp_bound(rm, row->mu_r * row->lever * rn);
            apply_impulse(v, row, rn - r.normal, rt - r.tangential, rm - r.rolling);
            row->impulse = (rcdImpulse){rn, rt, rm};
        }
    }
    free(order);
    free(previous);
    w->counters.sweeps += sweep;
    w->counters.contact_updates += (int64_t)sweep * count;
    stats->sweeps = sweep;
    stats->converged = converged;
    stats->change = change;
    stats->contact_count = count;
}
