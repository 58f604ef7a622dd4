/* The simple-shear protocol: drive the top wall, follow the strain, and
 * average the wall stress ratio over the steady-state window. The
 * micromechanical measurements are the analysis layer's, fed through the
 * observer. */
#include <math.h>

#include "rollcd/lab.h"

rcdShearDef rcdDefaultShearDef(void) {
    rcdShearDef def = {
        .inertial_number = 1e-3,
        .strain = 2.0,
        .pressure = 1.0,
        .mean_diameter = 0.0,
        .steady_fraction = 0.6,
        .observe_interval = 100,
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
    return RCD_OK;
}

rcdStatus rcdShear_Run(rcdWorld *world, const rcdShearDef *def, rcdShearObserver observer, void *user,
                       rcdShearSummary *summary_out) {
    if (!world || !def) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = validate(def);
    if (status != RCD_OK) return status;
    const rcdWorldDef *wdef = rcdWorld_GetDef(world);
    if (!wdef->top_wall_enabled) return RCD_ERR_INVALID_ARGUMENT;
    const double L = wdef->box_width, dt = wdef->time_step;
    const rcdWallState start = rcdWorld_GetWallState(world);
    const double h0 = start.top_y - start.bottom_y;
    const double sqrt_pressure = sqrt(def->pressure);
    const double velocity = def->inertial_number * sqrt_pressure * h0 / def->mean_diameter;
    status = rcdWorld_SetTopWallDrive(world, velocity, -def->pressure * L);
    if (status != RCD_OK) return status;

    const rcdCounters counters0 = rcdWorld_GetCounters(world);
    const double steady_start = (1.0 - def->steady_fraction) * def->strain;
    rcdShearSummary sum = {0};
    double ratio_sum = 0.0, rate_sum = 0.0, height_sum = 0.0;
    int64_t steady_steps = 0;
    double strain = 0.0;
    rcdShearProgress progress = {0};
    while (strain < def->strain) {
        rcdStepStats stats;
        status = rcdWorld_Step(world, &stats);
        if (status != RCD_OK) return status;
        const rcdWallState walls = rcdWorld_GetWallState(world);
        const double height = walls.top_y - walls.bottom_y;
        const double rate = velocity / height;
        strain += rate * dt;
        /* The disks push the wall back against its motion: the force on the
         * wall is along -x when the sample resists the shear. */
        const double ratio = walls.top_force_y != 0.0 ? -walls.top_force_x / walls.top_force_y : 0.0;
        sum.steps++;
        sum.max_overlap = fmax(sum.max_overlap, stats.max_overlap);
        sum.max_residual = fmax(sum.max_residual, stats.residual);
        if (strain > steady_start) {
            ratio_sum += ratio;
            rate_sum += rate;
            height_sum += height;
            steady_steps++;
        }
        progress = (rcdShearProgress){sum.steps, strain, rate, ratio, height, stats};
        const bool last = strain >= def->strain;
        if (observer && (last || sum.steps % def->observe_interval == 0)) {
            if (observer(world, &progress, user) != 0) return RCD_ERR_STATE;
        }
    }
    const rcdCounters counters1 = rcdWorld_GetCounters(world);
    sum.strain = strain;
    sum.initial_height = h0;
    if (steady_steps > 0) {
        sum.wall_ratio_mean = ratio_sum / steady_steps;
        sum.inertial_number_mean = rate_sum / steady_steps * def->mean_diameter / sqrt_pressure;
        sum.height_mean = height_sum / steady_steps;
    }
    sum.sweeps_mean = (double)(counters1.sweeps - counters0.sweeps) / (double)sum.steps;
    sum.nonconverged_steps = counters1.nonconverged_steps - counters0.nonconverged_steps;
    if (summary_out) *summary_out = sum;
    return RCD_OK;
}
