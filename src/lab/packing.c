/* A settled packing: sizes, geometric deposition, then the top wall is put on
 * and the sample relaxes under the confining pressure with zero gravity. */
#include <math.h>
#include <stdlib.h>

#include "rollcd/lab.h"

rcdPackingDef rcdDefaultPackingDef(void) {
    rcdPackingDef def = {
        .disk_count = 1000,
        .seed = 1,
        .d_min = 0.6,
        .d_max = 2.4,
        .box_width = 0.0,
        .pressure = 1.0,
        .top_wall_mass_per_width = 1.0,
        .settle_quench_interval = 300,
        .settle_speed_cap = 0.03,
        .settle_displacement = 1e-4,
        .settle_max_steps = 30000,
        .settle_tolerance = 1e-5,
        .settle_variant = -1,
    };
    return def;
}

static rcdStatus validate(const rcdPackingDef *d) {
    if (d->disk_count < 1) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->d_min > 0.0 && d->d_max >= d->d_min && isfinite(d->d_max))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->box_width >= 0.0 && isfinite(d->box_width))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->pressure > 0.0 && isfinite(d->pressure))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->top_wall_mass_per_width > 0.0 && isfinite(d->top_wall_mass_per_width))) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->settle_speed_cap > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->settle_tolerance >= 0.0 && isfinite(d->settle_tolerance))) return RCD_ERR_INVALID_ARGUMENT;
    if (d->settle_max_sweeps < 0) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->settle_time_step >= 0.0 && isfinite(d->settle_time_step))) return RCD_ERR_INVALID_ARGUMENT;
    if (d->settle_variant < -1 || d->settle_variant >= RCD_SOLVER_VARIANT_COUNT) return RCD_ERR_INVALID_ARGUMENT;
    if (d->settle_quench_interval < 1 || !(d->settle_displacement > 0.0) || d->settle_max_steps < 0)
        return RCD_ERR_INVALID_ARGUMENT;
    return RCD_OK;
}

/* Puts the top wall on disks already placed (centres x, y and radii in a
 * box of width L, periodic in x, above the bottom wall at y = 0) and steps
 * until they are at rest under the pressure. *rep has disk_count,
 * mean_diameter and box_width; the rest is filled in here. */
static rcdStatus settle(const rcdPackingDef *def, rcdWorldDef wdef, int n, const double *radii, const double *x,
                        const double *y, double L, rcdPackingReport *rep, rcdWorld **out) {
    rcdStatus status = RCD_OK;
    rcdWorld *world = NULL;
    double area = 0.0;
    for (int k = 0; k < n; k++) area += M_PI * radii[k] * radii[k];
    double height = 0.0;
    for (int k = 0; k < n; k++) height = fmax(height, y[k] + radii[k]);
    rep->deposited_height = height;
    rep->initial_solid_fraction = area / (L * height);

    wdef.box_width = L;
    wdef.bottom_wall_y = 0.0;
    wdef.top_wall_enabled = true;
    wdef.top_wall_y = height;
    wdef.top_wall_mass = def->top_wall_mass_per_width * L;
    wdef.top_wall_velocity_x = 0.0;
    wdef.top_wall_force_y = -def->pressure * L;
    /* The world is born with settling's step and variant, so that settling
     * is the very one a world with them would do; the run's own come after. */
    const double run_time_step = wdef.time_step;
    if (def->settle_time_step > 0.0) wdef.time_step = def->settle_time_step;
    const rcdSolverVariant run_variant = wdef.solver_variant;
    if (def->settle_variant >= 0) wdef.solver_variant = (rcdSolverVariant)def->settle_variant;
    status = rcdWorld_Create(&wdef, &world);
    if (status != RCD_OK) goto fail;
    for (int k = 0; k < n; k++) {
        rcdDiskDef d = rcdDefaultDiskDef();
        d.x = x[k];
        d.y = y[k];
        d.radius = radii[k];
        status = rcdWorld_AddDisk(world, &d, NULL);
        if (status != RCD_OK) goto fail;
    }
    if (def->settle_tolerance > 0.0 || def->settle_max_sweeps > 0) {
        const double tolerance = def->settle_tolerance > 0.0 ? def->settle_tolerance : wdef.tolerance;
        const int max_sweeps = def->settle_max_sweeps > 0 ? def->settle_max_sweeps : wdef.max_sweeps;
        status = rcdWorld_SetSolverSettings(world, tolerance, max_sweeps, wdef.warm_start);
        if (status != RCD_OK) goto fail;
    }
    int step = 0;
    double wall_at_quench = height;
    while (step < def->settle_max_steps) {
        status = rcdWorld_Step(world, NULL);
        if (status != RCD_OK) goto fail;
        step++;
        const double speed_cap = def->settle_speed_cap * sqrt(def->pressure);
        const double speed = rcdWorld_GetMaxDiskSpeed(world);
        if (speed > speed_cap) {
            status = rcdWorld_ScaleVelocities(world, speed_cap / speed);
            if (status != RCD_OK) goto fail;
        }
        if (step % def->settle_quench_interval == 0) {
            const double wall = rcdWorld_GetWallState(world).top_y;
            status = rcdWorld_ScaleVelocities(world, 0.0);
            if (status != RCD_OK) goto fail;
            if (def->settle_progress) {
                const rcdSettleProgress progress = {step, def->settle_max_steps, fabs(wall - wall_at_quench),
                                                    def->settle_displacement};
                def->settle_progress(&progress, def->settle_progress_user);
            }
            if (fabs(wall - wall_at_quench) < def->settle_displacement) {
                rep->settled = true;
                break;
            }
            wall_at_quench = wall;
        }
    }
    status = rcdWorld_SetSolverSettings(world, wdef.tolerance, wdef.max_sweeps, wdef.warm_start);
    if (status != RCD_OK) goto fail;
    if (run_time_step != wdef.time_step) {
        status = rcdWorld_SetTimeStep(world, run_time_step);
        if (status != RCD_OK) goto fail;
    }
    if (run_variant != wdef.solver_variant) {
        status = rcdWorld_SetSolverVariant(world, run_variant, wdef.solver_threads);
        if (status != RCD_OK) goto fail;
    }
    /* Whatever stopped it, the sample leaves at rest. */
    status = rcdWorld_ScaleVelocities(world, 0.0);
    if (status != RCD_OK) goto fail;
    rep->settle_steps = step;
    rep->settle_nonconverged_steps = rcdWorld_GetCounters(world).nonconverged_steps;
    const rcdWallState walls = rcdWorld_GetWallState(world);
    rep->solid_fraction = area / (L * (walls.top_y - walls.bottom_y));

    *out = world;
    return RCD_OK;
fail:
    rcdWorld_Destroy(world);
    return status;
}

rcdStatus rcdPacking_Create(const rcdPackingDef *def, rcdWorldDef wdef, rcdWorld **out,
                            rcdPackingReport *report) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!def) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = validate(def);
    if (status != RCD_OK) return status;

    const int n = def->disk_count;
    double *diameters = malloc((size_t)n * sizeof *diameters);
    double *radii = malloc((size_t)n * sizeof *radii);
    double *x = malloc((size_t)n * sizeof *x);
    double *y = malloc((size_t)n * sizeof *y);
    rcdWorld *world = NULL;
    rcdPackingReport rep = {.disk_count = n};
    if (!diameters || !radii || !x || !y) {
        status = RCD_ERR_OUT_OF_MEMORY;
        goto fail;
    }
    status = rcdSample_Diameters(def->seed, n, def->d_min, def->d_max, diameters);
    if (status != RCD_OK) goto fail;
    double sum_d = 0.0;
    for (int k = 0; k < n; k++) {
        radii[k] = 0.5 * diameters[k];
        sum_d += diameters[k];
    }
    rep.mean_diameter = sum_d / n;
    /* The engine needs L >= 2 (2 R_max + alert) (no pair in reach through
     * two periodic images). */
    double d_largest = 0.0;
    for (int k = 0; k < n; k++) d_largest = fmax(d_largest, diameters[k]);
    const double narrowest = 2.0 * (d_largest + wdef.alert_distance);
    double L = def->box_width;
    if (L == 0.0)
        L = fmax(fmax(100.0 * rep.mean_diameter * sqrt(n / 7500.0), RCD_SAMPLE_MIN_WIDTH_IN_D_MAX * def->d_max),
                 narrowest);
    if (L < narrowest) {
        status = RCD_ERR_INVALID_ARGUMENT;
        goto fail;
    }
    rep.box_width = L;
    status = rcdDeposit_Disks(L, n, radii, x, y);
    if (status != RCD_OK) goto fail;
    status = settle(def, wdef, n, radii, x, y, L, &rep, &world);
    if (status != RCD_OK) goto fail;
    free(diameters); free(radii); free(x); free(y);
    if (report) *report = rep;
    *out = world;
    return RCD_OK;
fail:
    rcdWorld_Destroy(world);
    free(diameters); free(radii); free(x); free(y);
    return status;
}

/* The first pair of disks that overlap by more than tolerance, in cells of
 * the largest diameter (periodic in x); false when there is none. */
static bool find_overlap(const rcdPackingDisks *d, double tolerance, int *first, int *second) {
    const int n = d->count;
    double r_max = 0.0, y_max = 0.0;
    for (int k = 0; k < n; k++) {
        r_max = fmax(r_max, d->radius[k]);
        y_max = fmax(y_max, d->y[k]);
    }
    const double cell = 2.0 * r_max;
    const int columns = (int)fmax(1.0, floor(d->box_width / cell));
    const int rows = (int)fmin(1e6, floor(y_max / cell)) + 1;
    const double cell_width = d->box_width / columns;
    int *head = malloc((size_t)columns * (size_t)rows * sizeof *head);
    int *next = malloc((size_t)n * sizeof *next);
    bool found = false;
    if (!head || !next) {
        /* Without memory for cells, every pair: slow, but still an answer. */
        for (int i = 0; i < n && !found; i++)
            for (int j = i + 1; j < n && !found; j++) {
                double dx = d->x[j] - d->x[i];
                dx -= d->box_width * nearbyint(dx / d->box_width);
                const double dy = d->y[j] - d->y[i];
                if (hypot(dx, dy) < d->radius[i] + d->radius[j] - tolerance) *first = i, *second = j, found = true;
            }
        free(head);
        free(next);
        return found;
    }
    for (int c = 0; c < columns * rows; c++) head[c] = -1;
    for (int k = 0; k < n; k++) {
        const int column = (int)fmin(columns - 1, floor(d->x[k] / cell_width));
        const int row = (int)fmin(rows - 1, floor(d->y[k] / cell));
        next[k] = head[row * columns + column];
        head[row * columns + column] = k;
    }
    for (int i = 0; i < n && !found; i++) {
        const int column = (int)fmin(columns - 1, floor(d->x[i] / cell_width));
        const int row = (int)fmin(rows - 1, floor(d->y[i] / cell));
        for (int dr = -1; dr <= 1 && !found; dr++) {
            if (row + dr < 0 || row + dr >= rows) continue;
            for (int dc = -1; dc <= 1 && !found; dc++) {
                /* A narrow box has fewer than three columns: visit each once. */
                if (columns < 3 && dc != -1 && (columns == 1 || dc == 1)) continue;
                const int c = ((column + dc) % columns + columns) % columns;
                for (int j = head[(row + dr) * columns + c]; j >= 0 && !found; j = next[j]) {
                    if (j <= i) continue;
                    double dx = d->x[j] - d->x[i];
                    dx -= d->box_width * nearbyint(dx / d->box_width);
                    const double dy = d->y[j] - d->y[i];
                    if (hypot(dx, dy) < d->radius[i] + d->radius[j] - tolerance)
                        *first = i, *second = j, found = true;
                }
            }
        }
    }
    free(head);
    free(next);
    return found;
}

rcdPackingProblem rcdPackingDisks_Check(const rcdPackingDisks *disks, double alert_distance) {
    rcdPackingProblem found = {.kind = RCD_PACKING_OK, .first = -1, .second = -1};
    const double L = disks->box_width;
    double d_largest = 0.0;
    for (int k = 0; k < disks->count && found.kind == RCD_PACKING_OK; k++) {
        const double r = disks->radius[k];
        if (!(r > 0.0 && isfinite(r)) || !isfinite(disks->x[k]) || !isfinite(disks->y[k]))
            found = (rcdPackingProblem){RCD_PACKING_BAD_DISK, k, -1};
        else if (!(disks->x[k] >= 0.0 && disks->x[k] < L) || disks->y[k] - r < -RCD_PACKING_OVERLAP_TOLERANCE)
            found = (rcdPackingProblem){RCD_PACKING_OUTSIDE, k, -1};
        d_largest = fmax(d_largest, 2.0 * r);
    }
    if (found.kind == RCD_PACKING_OK && !(L >= 2.0 * (d_largest + alert_distance) && isfinite(L)))
        found = (rcdPackingProblem){RCD_PACKING_NARROW, -1, -1};
    int first = -1, second = -1;
    if (found.kind == RCD_PACKING_OK && find_overlap(disks, RCD_PACKING_OVERLAP_TOLERANCE, &first, &second))
        found = (rcdPackingProblem){RCD_PACKING_OVERLAP, first, second};
    return found;
}

rcdStatus rcdPacking_CreateFromDisks(const rcdPackingDef *def, rcdWorldDef wdef, const rcdPackingDisks *disks,
                                     rcdWorld **out, rcdPackingReport *report, rcdPackingProblem *problem) {
    if (problem) *problem = (rcdPackingProblem){.kind = RCD_PACKING_OK, .first = -1, .second = -1};
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!def || !disks || !disks->x || !disks->y || !disks->radius || disks->count < 1) return RCD_ERR_INVALID_ARGUMENT;
    rcdPackingDef checked = *def;
    checked.disk_count = disks->count;
    rcdStatus status = validate(&checked);
    if (status != RCD_OK) return status;
    const rcdPackingProblem found = rcdPackingDisks_Check(disks, wdef.alert_distance);
    if (problem) *problem = found;
    if (found.kind != RCD_PACKING_OK) return RCD_ERR_INVALID_ARGUMENT;
    const int n = disks->count;
    double *y = malloc((size_t)n * sizeof *y);
    if (!y) return RCD_ERR_OUT_OF_MEMORY;
    double sum_d = 0.0;
    /* A disk a round-off below the wall rests on it. */
    for (int k = 0; k < n; k++) {
        y[k] = fmax(disks->y[k], disks->radius[k]);
        sum_d += 2.0 * disks->radius[k];
    }
    rcdPackingReport rep = {.disk_count = n, .mean_diameter = sum_d / n, .box_width = disks->box_width};
    rcdWorld *world = NULL;
    status = settle(def, wdef, n, disks->radius, disks->x, y, disks->box_width, &rep, &world);
    free(y);
    if (status != RCD_OK) return status;
    if (report) *report = rep;
    *out = world;
    return RCD_OK;
}
