/* One Moreau-Jean time step:
 *   v+ = v- + M^-1 (dt F_ext + H r),   x+ = x- + dt ((1 - theta) v- + theta v+),
 * with the impulses r solved by non-linear Gauss-Seidel on the contacts
 * enforced from the configuration at the start of the step. Detection for the
 * next step runs at the end, so the overlap a step reports is that of the
 * configuration it leaves behind. */
#include <string.h>
#include <time.h>

#include "engine/world_internal.h"

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void apply_external_impulses(rcdWorld *w) {
    const double dt = w->def.time_step;
    const double gx = w->def.gravity_x * dt, gy = w->def.gravity_y * dt;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        w->velocity[b].vx += gx;
        w->velocity[b].vy += gy;
    }
    if (w->def.top_wall_enabled) {
        w->velocity[BODY_TOP_WALL].vx = w->def.top_wall_velocity_x;
        w->velocity[BODY_TOP_WALL].vy += dt * w->def.top_wall_force_y * w->top_inv_mass;
    }
}

static bool integrate_positions(rcdWorld *w) {
    const double dt = w->def.time_step, theta = w->def.theta, L = w->def.box_width;
    const double a = dt * (1.0 - theta), b = dt * theta;
    bool finite = true;
    for (int k = BODY_FIRST_DISK; k < w->body_count; k++) {
        const rcdVelocity v0 = w->velocity_start[k], v1 = w->velocity[k];
        const double x = w->x[k] + a * v0.vx + b * v1.vx;
        w->x[k] = rcd_wrap_periodic(x, L);
        w->y[k] += a * v0.vy + b * v1.vy;
        w->angle[k] += a * v0.w + b * v1.w;
        finite = finite && isfinite(x) && isfinite(w->y[k]) && isfinite(w->angle[k]);
    }
    if (w->def.top_wall_enabled) {
        const rcdVelocity v0 = w->velocity_start[BODY_TOP_WALL], v1 = w->velocity[BODY_TOP_WALL];
        w->y[BODY_TOP_WALL] += a * v0.vy + b * v1.vy;
        w->top_x_displacement += a * v0.vx + b * v1.vx;
        finite = finite && isfinite(w->y[BODY_TOP_WALL]);
    }
    return finite;
}

rcdStatus rcdWorld_Step(rcdWorld *w, rcdStepStats *stats_out) {
    if (!w) return RCD_ERR_INVALID_ARGUMENT;
    rcdStepStats stats;
    memset(&stats, 0, sizeof stats);
    rcdStatus status;

    const double t0 = now_seconds();
    if (!w->detection_valid) {
        status = rcdContacts_Detect(w, &stats.broad_phase_rebuilt);
        if (status != RCD_OK) return status;
    }
    const double t_detected = now_seconds();
    status = rcdContacts_Build(w);
    if (status != RCD_OK) return status;
    const double t1 = now_seconds();

    memcpy(w->velocity_start, w->velocity, (size_t)w->body_count * sizeof(rcdVelocity));
    apply_external_impulses(w);
    rcdContacts_WarmStart(w);
    w->solve_residual_valid = false;
    rcdContacts_Solve(w, &stats);
    const double t_solved = now_seconds();
    /* Pairs the solved step would close without enforcing them: enforce them
     * too and solve the step again from its start, warm-started from the
     * impulses just found (rcdContacts_EnforceClosing says why). A round
     * only adds contacts; the cap (solver.closing_rounds) keeps a step
     * finite where new closings keep appearing. */
    int sweeps = stats.sweeps;
    for (int round = 0; round < w->def.closing_rounds && rcdContacts_EnforceClosing(w) > 0; round++) {
        rcdContacts_StoreImpulses(w);
        memcpy(w->velocity, w->velocity_start, (size_t)w->body_count * sizeof(rcdVelocity));
        status = rcdContacts_Build(w);
        if (status != RCD_OK) return status;
        apply_external_impulses(w);
        rcdContacts_WarmStart(w);
        w->solve_residual_valid = false;
        rcdContacts_Solve(w, &stats);
        sweeps += stats.sweeps;
        stats.contact_rounds++;
    }
    const double t_closed = now_seconds();
    stats.sweeps = sweeps;
    /* A solve that stopped on the residual has just computed it for this
     * very state (no closing round came after): the same value. */
    stats.residual = w->solve_residual_valid ? w->solve_residual : rcdContacts_Residual(w);
    rcdContacts_StoreImpulses(w);
    const double t2 = now_seconds();

    const bool finite = integrate_positions(w);
    w->detection_valid = false;
    w->time += w->def.time_step;
    w->counters.steps++;
    if (!stats.converged) w->counters.nonconverged_steps++;
    if (!finite || !isfinite(stats.residual)) {
        if (stats_out) *stats_out = stats;
        return RCD_ERR_NUMERICAL;
    }
    const double t_integrated = now_seconds();

    bool rebuilt = false;
    status = rcdContacts_Detect(w, &rebuilt);
    if (status != RCD_OK) return status;
    stats.broad_phase_rebuilt = stats.broad_phase_rebuilt || rebuilt;
    const double t3 = now_seconds();

    stats.candidate_count = w->broad.pair_count;
    stats.max_overlap = w->max_overlap;
    stats.broad_phase_seconds = (t1 - t0) + (t3 - t2);
    stats.solver_seconds = t2 - t1;
    stats.detect_seconds = (t_detected - t0) + (t3 - t_integrated);
    stats.build_seconds = t1 - t_detected;
    stats.solve_seconds = t_solved - t1;
    stats.closing_seconds = t_closed - t_solved;
    stats.residual_seconds = t2 - t_closed;
    stats.integrate_seconds = t_integrated - t2;
    if (stats_out) *stats_out = stats;
    return RCD_OK;
}
