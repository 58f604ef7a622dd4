/* The simple-shear protocol: drive the top wall, follow the strain, and
 * average the wall stress ratio over the steady-state window. The
 * micromechanical measurements are the analysis layer's, fed through the
 * observer. */
#include <math.h>
#include <stdio.h>

#include "rollcd/lab.h"

rcdShearDef rcdDefaultShearDef(void) {
    rcdShearDef def = {
        .inertial_number = 1e-3,
        .strain = 2.0,
        .pressure = 1.0,
        .mean_diameter = 0.0,
        .steady_fraction = 0.6,
        .observe_interval = 100,
        .max_speed = 10.0,
        .max_nonconverged_streak = 10000,
        .max_detached_steps = 1000,
    };
    return def;
}

static rcdStatus validate(const rcdShearDef *d) {
    if (!(d->inertial_number > 0.0 && isfinite(d->inertial_number))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->strain > 0.0 && isfinite(d->strain))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->pressure > 0.0 && isfinite(d->pressure))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->mean_diameter > 0.0 && isfinite(d->mean_diameter))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->steady_fraction > 0.0 && d->steady_fraction <= 1.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (d->observe_interval < 1) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->max_speed >= 0.0 && isfinite(d->max_speed))) return RCD_ERR_INVALID_ARGUMENT;
    if (d->max_nonconverged_streak < 0 || d->max_detached_steps < 0) return RCD_ERR_INVALID_ARGUMENT;
    return RCD_OK;
}

const char *rcdShearFault_String(rcdShearFault fault) {
    switch (fault) {
    case RCD_SHEAR_FAULT_NONE: return "no fault";
    case RCD_SHEAR_FAULT_NOT_FINITE: return "non-finite state (NaN or infinity)";
    case RCD_SHEAR_FAULT_RUNAWAY: return "runaway velocity";
    case RCD_SHEAR_FAULT_NOT_CONVERGING: return "solver not converging";
    case RCD_SHEAR_FAULT_DETACHED: return "sample detached from the top wall";
    }
    return "unknown fault";
}

double rcdStrainSchedule_Next(double strain, double step) {
    if (!(step > 0.0)) return INFINITY;
    double next = step * (floor(strain / step) + 1.0);
    /* The quotient's rounding can land a whole number off either way. */
    while (next <= strain) next += step;
    while (next - step > strain) next -= step;
    return next;
}

void rcdShearState_DescribeFault(const rcdShearState *state, char *message, size_t capacity) {
    if (state->fault == RCD_SHEAR_FAULT_NONE || state->fault == RCD_SHEAR_FAULT_NOT_FINITE)
        snprintf(message, capacity, "stopped at step %lld (strain %.4f): %s", (long long)state->steps, state->strain,
                 rcdShearFault_String(state->fault));
    else
        snprintf(message, capacity, "stopped at step %lld (strain %.4f): %s: %s %.6g (limit %.6g)",
                 (long long)state->steps, state->strain, rcdShearFault_String(state->fault),
                 state->fault == RCD_SHEAR_FAULT_RUNAWAY ? "largest disk speed" : "steps in a row", state->fault_value,
                 state->fault_limit);
}

static rcdStatus fault(rcdShearState *state, rcdShearFault kind, double value, double limit) {
    state->fault = kind;
    state->fault_value = value;
    state->fault_limit = limit;
    return RCD_ERR_NUMERICAL;
}

/* The checks after each step; a fault leaves the state at that step. */
static rcdStatus check_faults(const rcdWorld *world, const rcdShearDef *def, rcdShearState *state,
                              const rcdStepStats *stats, const rcdWallState *walls) {
    state->nonconverged_streak = stats->converged ? 0 : state->nonconverged_streak + 1;
    state->detached_streak = walls->top_force_y != 0.0 ? 0 : state->detached_streak + 1;
    const double speed = rcdWorld_GetMaxDiskSpeed(world);
    state->max_disk_speed = fmax(state->max_disk_speed, speed);
    if (def->max_speed > 0.0) {
        /* rho = 1 in rollcd's units, so sqrt(sigma/rho) = sqrt(sigma). */
        const double limit = fabs(state->wall_velocity) + def->max_speed * sqrt(def->pressure);
        if (!(speed <= limit)) return fault(state, RCD_SHEAR_FAULT_RUNAWAY, speed, limit);
    }
    if (def->max_nonconverged_streak > 0 && state->nonconverged_streak >= def->max_nonconverged_streak)
        return fault(state, RCD_SHEAR_FAULT_NOT_CONVERGING, (double)state->nonconverged_streak,
                     def->max_nonconverged_streak);
    if (def->max_detached_steps > 0 && state->detached_streak >= def->max_detached_steps)
        return fault(state, RCD_SHEAR_FAULT_DETACHED, (double)state->detached_streak, def->max_detached_steps);
    return RCD_OK;
}

rcdStatus rcdShear_Start(rcdWorld *world, const rcdShearDef *def, rcdShearState *state) {
    if (!world || !def || !state) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = validate(def);
    if (status != RCD_OK) return status;
    const rcdWorldDef *wdef = rcdWorld_GetDef(world);
    if (!wdef->top_wall_enabled) return RCD_ERR_INVALID_ARGUMENT;
    const rcdWallState start = rcdWorld_GetWallState(world);
    const double h0 = start.top_y - start.bottom_y;
    const double velocity = def->inertial_number * sqrt(def->pressure) * h0 / def->mean_diameter;
    status = rcdWorld_SetTopWallDrive(world, velocity, -def->pressure * wdef->box_width);
    if (status != RCD_OK) return status;
    const rcdCounters counters = rcdWorld_GetCounters(world);
    *state = (rcdShearState){
        .wall_velocity = velocity,
        .initial_height = h0,
        .sweeps_at_start = counters.sweeps,
        .nonconverged_at_start = counters.nonconverged_steps,
    };
    return RCD_OK;
}

rcdStatus rcdShear_Continue(rcdWorld *world, const rcdShearDef *def, rcdShearState *state,
                            rcdShearObserver observer, void *user, rcdShearSummary *summary_out) {
    if (!world || !def || !state) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = validate(def);
    if (status != RCD_OK) return status;
    const double dt = rcdWorld_GetDef(world)->time_step;
    const double steady_start = (1.0 - def->steady_fraction) * def->strain;
    while (state->strain < def->strain) {
        rcdStepStats stats;
        status = rcdWorld_Step(world, &stats);
        if (status == RCD_ERR_NUMERICAL) {
            state->steps++;
            return fault(state, RCD_SHEAR_FAULT_NOT_FINITE, NAN, 0.0);
        }
        if (status != RCD_OK) return status;
        const rcdWallState walls = rcdWorld_GetWallState(world);
        const double height = walls.top_y - walls.bottom_y;
        const double rate = state->wall_velocity / height;
        state->strain += rate * dt;
        /* The disks push the wall back against its motion: the force on the
         * wall is along -x when the sample resists the shear. */
        const double ratio = walls.top_force_y != 0.0 ? -walls.top_force_x / walls.top_force_y : 0.0;
        state->steps++;
        state->closing_rounds += stats.contact_rounds;
        status = check_faults(world, def, state, &stats, &walls);
        if (status != RCD_OK) return status;
        state->max_overlap = fmax(state->max_overlap, stats.max_overlap);
        state->max_residual = fmax(state->max_residual, stats.residual);
        if (state->strain > steady_start) {
            state->ratio_sum += ratio;
            state->rate_sum += rate;
            state->height_sum += height;
            state->steady_steps++;
        }
        const bool last = state->strain >= def->strain;
        const rcdShearProgress progress = {state->steps, state->strain, rate, ratio, height, stats, last};
        if (observer && (def->observe_every_step || last || state->steps % def->observe_interval == 0)) {
            if (observer(world, &progress, user) != 0) return RCD_ERR_STATE;
        }
    }
    const rcdCounters counters = rcdWorld_GetCounters(world);
    rcdShearSummary sum = {0};
    sum.steps = state->steps;
    sum.strain = state->strain;
    sum.initial_height = state->initial_height;
    sum.max_overlap = state->max_overlap;
    sum.max_residual = state->max_residual;
    sum.max_disk_speed = state->max_disk_speed;
    if (state->steady_steps > 0) {
        sum.wall_ratio_mean = state->ratio_sum / state->steady_steps;
        sum.inertial_number_mean = state->rate_sum / state->steady_steps * def->mean_diameter / sqrt(def->pressure);
        sum.height_mean = state->height_sum / state->steady_steps;
    }
    if (state->steps > 0) {
        sum.sweeps_mean = (double)(counters.sweeps - state->sweeps_at_start) / (double)state->steps;
        sum.closing_rounds_mean = (double)state->closing_rounds / (double)state->steps;
    }
    sum.nonconverged_steps = counters.nonconverged_steps - state->nonconverged_at_start;
    if (summary_out) *summary_out = sum;
    return RCD_OK;
}

rcdStatus rcdShear_Run(rcdWorld *world, const rcdShearDef *def, rcdShearObserver observer, void *user,
                       rcdShearSummary *summary_out) {
    rcdShearState state;
    const rcdStatus status = rcdShear_Start(world, def, &state);
    if (status != RCD_OK) return status;
    return rcdShear_Continue(world, def, &state, observer, user, summary_out);
}
