/* Contacts: detection of the enforced set, the local frames and Delassus
 * blocks, and the non-linear Gauss-Seidel sweeps.
 *
 * With the plain rule a contact is enforced in a step when its
 * anticipated gap g' = g + (1 - theta) dt u_n is not positive (u_n from the
 * velocities at the start of the step), with u_n >= 0. A contact that is
 * still open at g' > 0 then closes during the step at its full speed and
 * overlaps by up to dt |u_n|, an overlap nothing repairs afterwards.
 *
 * Speculative contacts (the default) enforce, in addition, the open contacts
 * that the step may close, g' + dt min(u_n, 0) <= 2 dt v_max
 * (speculative_margin), with the law u_n + g'/dt >= 0 instead of u_n >= 0: they may go on approaching, but only
 * so fast that the next step's anticipated gap is exactly 0 (a contact with
 * g' <= 0 keeps u_n >= 0). The closing stays inelastic and nothing is pushed
 * apart, so no energy is injected; what is lost is only the overlap.
 *
 * Each sweep visits the contacts in order, computes a contact's local
 * velocity from the current body velocities, removes its own current
 * impulse to get the free local velocity, solves the local problem exactly
 * and applies the change of impulse to both bodies at once. The sweeps
 * themselves are the solver variants' (solver_variants.c lists them), all
 * built on the per-contact update of contact_kernel.h. */
#include <stdlib.h>
#include <string.h>

#include "engine/contact_kernel.h"

/* A contact that has just been solved to u_n = 0 often ends with u_n of
 * round-off size and either sign; with a strict threshold a resting contact
 * would then be dropped for a step and fall into an overlap. Anticipated gaps
 * below this fraction of the lever R_i + R_j count as closed: far above
 * round-off of coordinates, far below any physical gap. */
#define ACTIVATION_TOLERANCE 1e-9

static double anticipated_gap(const rcdWorld *w, double gap, double normal_velocity) {
    return gap + (1.0 - w->def.theta) * w->def.time_step * normal_velocity;
}

/* margin: how far beyond the prediction a speculative contact is enforced
 * (speculative_margin); ignored under the plain rule. */
/* u_n of the pair (i, j) with centre offset (dx, dy) at that distance. */
static double pair_normal_velocity(const rcdVelocity *v, int i, int j, double dx, double dy, double distance) {
    return ((v[j].vx - v[i].vx) * dx + (v[j].vy - v[i].vy) * dy) / distance;
}

static bool is_enforced(const rcdWorld *w, double gap, double normal_velocity, double lever, double margin) {
    double anticipated = anticipated_gap(w, gap, normal_velocity);
    if (w->def.contact_rule == RCD_CONTACT_RULE_SPECULATIVE) {
        /* Only approach brings a contact closer: the speculative set
         * contains the plain one. */
        anticipated += w->def.time_step * fmin(normal_velocity, 0.0) - margin;
    }
    return anticipated <= ACTIVATION_TOLERANCE * lever;
}

/* The prediction g' + dt u_n uses the velocities at the start of the step,
 * but a step can set a pair at rest moving (a force chain that buckles):
 * such a pair closes at its new speed, which the prediction missed. No
 * pair of disks closes faster than twice the largest disk speed, so pairs
 * within 2 dt v_max are enforced as well (a disk and a wall: dt times the
 * sum of their speeds); their bias g'/dt lets them approach at any speed
 * they could reach, and stops them at contact if they do. The broad phase
 * widens its reach by as much (needs_rebuild). */
static double speculative_margin(const rcdWorld *w) {
    if (w->def.contact_rule != RCD_CONTACT_RULE_SPECULATIVE) return 0.0;
    return 2.0 * w->def.time_step * rcdWorld_GetMaxDiskSpeed(w);
}

/* The closing speed a contact may keep: g'/dt for an open speculative
 * contact, 0 otherwise (closed within the activation tolerance, as for the
 * enforcement itself). normal_velocity is u_n at the start of the step.
 * An overlap beyond the slop must open instead, at overlap_relaxation times
 * its excess a step: the law itself removes no overlap, and a solve
 * stopped at its tolerance lets long-lived contacts creep shut (docs/MODEL.md,
 * "Overlap creep"). A small fraction only balances that creep; a whole
 * one (the gap rule, "Tried and not kept") throws disks apart. */
static double normal_bias(const rcdWorld *w, double gap, double normal_velocity, double size) {
    if (w->def.contact_rule != RCD_CONTACT_RULE_SPECULATIVE) return 0.0;
    const double anticipated = anticipated_gap(w, gap, normal_velocity);
    if (anticipated > ACTIVATION_TOLERANCE * size) return anticipated / w->def.time_step;
    const double excess = anticipated + w->def.overlap_slop * size;
    if (w->def.overlap_relaxation > 0.0 && excess < 0.0) return w->def.overlap_relaxation * excess / w->def.time_step;
    return 0.0;
}

rcdStatus rcdContacts_Detect(rcdWorld *w, bool *rebuilt) {
    rcdStatus status = rcdBroadPhase_Update(w, rebuilt);
    if (status != RCD_OK) return status;
    const double L = w->def.box_width;
    double max_overlap = 0.0;
    const double margin = speculative_margin(w);
    const double wall_margin = 0.5 * margin + w->def.time_step * fabs(w->velocity[BODY_TOP_WALL].vy);
    rcdBroadPhase *broad = &w->broad;
    for (int p = 0; p < broad->pair_count; p++) {
        rcdPair *pair = &broad->pairs[p];
        const int i = pair->i, j = pair->j;
        const double dx = rcd_minimum_image(w->x[j] - w->x[i], L);
        const double dy = w->y[j] - w->y[i];
        const double distance = sqrt(dx * dx + dy * dy);
        const double gap = distance - w->radius[i] - w->radius[j];
        pair->gap = gap;
        if (-gap > max_overlap) max_overlap = -gap;
        const double un = pair_normal_velocity(w->velocity, i, j, dx, dy, distance);
        pair->active = is_enforced(w, gap, un, w->radius[i] + w->radius[j], margin);
    }
    const double y_bottom = w->y[BODY_BOTTOM_WALL], y_top = w->y[BODY_TOP_WALL];
    const double top_vy = w->velocity[BODY_TOP_WALL].vy;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        const double gb = w->y[b] - w->radius[b] - y_bottom;
        w->bottom_gap[b] = gb;
        w->bottom_active[b] = is_enforced(w, gb, w->velocity[b].vy, w->radius[b], wall_margin);
        if (-gb > max_overlap) max_overlap = -gb;
        if (w->def.top_wall_enabled) {
            const double gt = y_top - w->y[b] - w->radius[b];
            w->top_gap[b] = gt;
            w->top_active[b] = is_enforced(w, gt, top_vy - w->velocity[b].vy, w->radius[b], wall_margin);
            if (-gt > max_overlap) max_overlap = -gt;
        } else {
            w->top_gap[b] = INFINITY;
            w->top_active[b] = 0;
        }
    }
    w->max_overlap = max_overlap;
    w->detection_valid = true;
    return RCD_OK;
}

static rcdStatus ensure_contacts(rcdWorld *w, int needed) {
    if (needed <= w->contact_capacity) return RCD_OK;
    int capacity = w->contact_capacity ? w->contact_capacity : 1024;
    while (capacity < needed) capacity *= 2;
    rcdContactRow *rows = realloc(w->rows, (size_t)capacity * sizeof *rows);
    if (!rows) return RCD_ERR_OUT_OF_MEMORY;
    w->rows = rows;
    rcdContactInfo *infos = realloc(w->infos, (size_t)capacity * sizeof *infos);
    if (!infos) return RCD_ERR_OUT_OF_MEMORY;
    w->infos = infos;
    w->contact_capacity = capacity;
    return RCD_OK;
}

/* Inverse masses of a body along a contact's normal and tangent. Disks are
 * isotropic; the bottom wall is fixed; the top wall moves along y (its
 * normal) only, its x velocity being imposed. */
static void body_inverse_masses(const rcdWorld *w, int b, double *along_n, double *along_t, double *inertia) {
    if (b == BODY_BOTTOM_WALL) {
        *along_n = *along_t = *inertia = 0.0;
    } else if (b == BODY_TOP_WALL) {
        *along_n = w->top_inv_mass;
        *along_t = 0.0;
        *inertia = 0.0;
    } else {
        *along_n = *along_t = w->inv_mass[b];
        *inertia = w->inv_inertia[b];
    }
}

static void fill_row(const rcdWorld *w, rcdContactRow *row, int i, int j, double nx, double ny,
                     double mu_s, double mu_r, double gap, rcdImpulse warm) {
    row->i = i;
    row->j = j;
    row->nx = nx;
    row->ny = ny;
    row->radius_i = w->radius[i];
    row->radius_j = w->radius[j];
    body_inverse_masses(w, i, &row->inv_mass_n_i, &row->inv_mass_t_i, &row->inv_inertia_i);
    body_inverse_masses(w, j, &row->inv_mass_n_j, &row->inv_mass_t_j, &row->inv_inertia_j);
    const double ri = row->radius_i, rj = row->radius_j;
    const double Ii = row->inv_inertia_i, Ij = row->inv_inertia_j;
    row->w_nn = row->inv_mass_n_i + row->inv_mass_n_j;
    row->w_tt = row->inv_mass_t_i + row->inv_mass_t_j + ri * ri * Ii + rj * rj * Ij;
    row->w_tm = rj * Ij - ri * Ii;
    row->w_mm = Ii + Ij;
    row->mu_s = mu_s;
    row->mu_r = mu_r;
    row->lever = rcdLaw_lever(w->def.rolling_lever, ri, rj);
    /* Build runs before the external impulses: the velocities are those at
     * the start of the step, as in the detection that enforced the row. */
    const rcdVelocity vi = w->velocity[i], vj = w->velocity[j];
    /* The activation tolerance scales with the contact's size, not with
     * the rolling lever. */
    row->normal_bias = normal_bias(w, gap, (vj.vx - vi.vx) * nx + (vj.vy - vi.vy) * ny, ri + rj);
    row->impulse = warm;
}

/* The gap a step leaves, g + dt ((1 - theta) u_n(v-) + theta u_n(v+)), to
 * first order in the displacement; u_start and u_end are u_n at the start
 * and at the end of the step. */
static double end_gap(const rcdWorld *w, double gap, double u_start, double u_end) {
    const double dt = w->def.time_step, theta = w->def.theta;
    return gap + dt * ((1.0 - theta) * u_start + theta * u_end);
}


/* The prediction behind the speculative set uses the velocities at the
 * start of the step, and its margin the largest speed then. A step can set
 * pairs at rest moving faster than that: after the velocities are zeroed
 * (the quenches of settling, the start of a shear test) the margin is 0,
 * and a pair left open by a gap of 1e-6 closes and overlaps by dt theta
 * u_n+ within the step: 1e-3 <d> in one step of a 1,000-disk packing.
 * So, after a solve, every candidate not enforced whose end-of-step gap
 * would be below dt v_max (v_max the largest disk speed the solve reached)
 * is enforced, as a speculative contact from the start-of-step state, and
 * the step is solved again. With a threshold of 0 instead, each round's
 * new contacts push their neighbours into the next closings and a quench
 * step took up to 8 rounds on that packing; with dt v_max almost always
 * one. Returns how many were added. The plain rule (docs/MODEL.md, "Time
 * stepping") is left as it is. */
int rcdContacts_EnforceClosing(rcdWorld *w) {
    if (w->def.contact_rule != RCD_CONTACT_RULE_SPECULATIVE) return 0;
    const rcdVelocity *v0 = w->velocity_start, *v1 = w->velocity;
    const double L = w->def.box_width;
    const double margin = w->def.time_step * rcdWorld_GetMaxDiskSpeed(w); /* speeds at the end: v1 */
    int added = 0;
    rcdBroadPhase *broad = &w->broad;
    for (int p = 0; p < broad->pair_count; p++) {
        rcdPair *pair = &broad->pairs[p];
        if (pair->active) continue;
        const int i = pair->i, j = pair->j;
        const double dx = rcd_minimum_image(w->x[j] - w->x[i], L);
        const double dy = w->y[j] - w->y[i];
        const double distance = sqrt(dx * dx + dy * dy);
        const double g = end_gap(w, pair->gap, pair_normal_velocity(v0, i, j, dx, dy, distance),
                                 pair_normal_velocity(v1, i, j, dx, dy, distance));
        if (g - margin < -ACTIVATION_TOLERANCE * (w->radius[i] + w->radius[j])) {
            pair->active = 1;
            added++;
        }
    }
    const double top_v0 = v0[BODY_TOP_WALL].vy, top_v1 = v1[BODY_TOP_WALL].vy;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        const double tolerance = ACTIVATION_TOLERANCE * w->radius[b];
        if (!w->bottom_active[b] && end_gap(w, w->bottom_gap[b], v0[b].vy, v1[b].vy) - margin < -tolerance) {
            w->bottom_active[b] = 1;
            added++;
        }
        if (w->def.top_wall_enabled && !w->top_active[b] &&
            end_gap(w, w->top_gap[b], top_v0 - v0[b].vy, top_v1 - v1[b].vy) - margin < -tolerance) {
            w->top_active[b] = 1;
            added++;
        }
    }
    return added;
}

rcdStatus rcdContacts_Build(rcdWorld *w) {
    const rcdBroadPhase *broad = &w->broad;
    int needed = 0;
    for (int p = 0; p < broad->pair_count; p++) needed += broad->pairs[p].active;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) needed += w->bottom_active[b] + w->top_active[b];
    rcdStatus status = ensure_contacts(w, needed);
    if (status == RCD_OK) status = rcdSolverWorkspace_Reserve(w, needed);
    if (status != RCD_OK) return status;

    const double L = w->def.box_width;
    int c = 0;
    /* Bottom wall contacts first, then disk pairs in list order, then the top
     * wall: sweeps run from the fixed support towards the loaded wall. */
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        if (!w->bottom_active[b]) continue;
        fill_row(w, &w->rows[c], BODY_BOTTOM_WALL, b, 0.0, 1.0, w->def.wall_mu_s, w->def.wall_mu_r,
                 w->bottom_gap[b], w->bottom_impulse[b]);
        w->infos[c] = (rcdContactInfo){CONTACT_BOTTOM_WALL, b, w->bottom_gap[b], false, false};
        c++;
    }
    for (int p = 0; p < broad->pair_count; p++) {
        const rcdPair *pair = &broad->pairs[p];
        if (!pair->active) continue;
        const double dx = rcd_minimum_image(w->x[pair->j] - w->x[pair->i], L);
        const double dy = w->y[pair->j] - w->y[pair->i];
        const double inv_distance = 1.0 / sqrt(dx * dx + dy * dy);
        fill_row(w, &w->rows[c], pair->i, pair->j, dx * inv_distance, dy * inv_distance, w->def.mu_s,
                 w->def.mu_r, pair->gap, pair->impulse);
        w->infos[c] = (rcdContactInfo){CONTACT_DISK_DISK, p, pair->gap, false, false};
        c++;
    }
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        if (!w->top_active[b]) continue;
        fill_row(w, &w->rows[c], b, BODY_TOP_WALL, 0.0, 1.0, w->def.wall_mu_s, w->def.wall_mu_r,
                 w->top_gap[b], w->top_impulse[b]);
        w->infos[c] = (rcdContactInfo){CONTACT_TOP_WALL, b, w->top_gap[b], false, false};
        c++;
    }
    w->contact_count = c;
    return RCD_OK;
}

void rcdContacts_WarmStart(rcdWorld *w) {
    if (!w->def.warm_start) {
        for (int c = 0; c < w->contact_count; c++) w->rows[c].impulse = (rcdImpulse){0};
        return;
    }
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        apply_impulse(w->velocity, row, row->impulse.normal, row->impulse.tangential, row->impulse.rolling);
    }
}

void rcdContacts_StoreImpulses(rcdWorld *w) {
    rcdBroadPhase *broad = &w->broad;
    for (int p = 0; p < broad->pair_count; p++) broad->pairs[p].impulse = (rcdImpulse){0};
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        w->bottom_impulse[b] = (rcdImpulse){0};
        w->top_impulse[b] = (rcdImpulse){0};
    }
    double bottom_fx = 0.0, bottom_fy = 0.0, top_fx = 0.0, top_fy = 0.0;
    const double inv_dt = 1.0 / w->def.time_step;
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        const rcdContactInfo *info = &w->infos[c];
        /* Wall frames: n = (0, 1), t = (-1, 0). */
        switch (info->kind) {
        case CONTACT_DISK_DISK: broad->pairs[info->source].impulse = row->impulse; break;
        case CONTACT_BOTTOM_WALL:
            w->bottom_impulse[info->source] = row->impulse;
            /* The wall is body i and receives -r. */
            bottom_fx += row->impulse.tangential * inv_dt;
            bottom_fy -= row->impulse.normal * inv_dt;
            break;
        case CONTACT_TOP_WALL:
            w->top_impulse[info->source] = row->impulse;
            /* The wall is body j and receives +r. */
            top_fx -= row->impulse.tangential * inv_dt;
            top_fy += row->impulse.normal * inv_dt;
            break;
        }
    }
    w->walls.bottom_force_x = bottom_fx;
    w->walls.bottom_force_y = bottom_fy;
    w->walls.top_force_x = top_fx;
    w->walls.top_force_y = top_fy;
}
