#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/world_internal.h"

const char *rcdStatus_String(rcdStatus status) {
    switch (status) {
    case RCD_OK: return "ok";
    case RCD_ERR_INVALID_ARGUMENT: return "invalid argument";
    case RCD_ERR_OUT_OF_MEMORY: return "out of memory";
    case RCD_ERR_NUMERICAL: return "numerical failure";
    case RCD_ERR_STATE: return "invalid state";
    case RCD_ERR_IO: return "input/output error";
    }
    return "unknown status";
}

const char *rcdContactRule_String(rcdContactRule rule) {
    switch (rule) {
    case RCD_CONTACT_RULE_SPECULATIVE: return "speculative";
    case RCD_CONTACT_RULE_PLAIN: return "plain";
    }
    return NULL;
}

const char *rcdRollingLever_String(rcdRollingLever lever) {
    switch (lever) {
    case RCD_LEVER_SUM: return "sum";
    case RCD_LEVER_MEAN: return "mean";
    case RCD_LEVER_HARMONIC_MEAN: return "harmonic_mean";
    }
    return NULL;
}

rcdWorldDef rcdDefaultWorldDef(void) {
    rcdWorldDef def = {
        .box_width = 10.0,
        .bottom_wall_y = 0.0,
        .top_wall_y = 10.0,
        .top_wall_enabled = true,
        .top_wall_mass = 1.0,
        .top_wall_velocity_x = 0.0,
        .top_wall_force_y = 0.0,
        .gravity_x = 0.0,
        .gravity_y = 0.0,
        .time_step = 0.01,
        .theta = 0.5,
        .mu_s = 0.0,
        .mu_r = 0.0,
        .wall_mu_s = INFINITY,
        .wall_mu_r = INFINITY,
        .alert_distance = 0.1,
        .tolerance = 1e-4,
        .max_sweeps = 1000,
        .warm_start = true,
        .contact_rule = RCD_CONTACT_RULE_SPECULATIVE,
        .solver_variant = RCD_SOLVER_COLOURED_ACCELERATED,
        .solver_threads = 1,
        .closing_rounds = 8,
        .overlap_relaxation = 1e-3,
        .overlap_slop = 2e-4,
    };
    return def;
}

bool rcdSolverSettings_Valid(rcdSolverVariant variant, int threads) {
    /* Through int: an enum without negative values may be unsigned. */
    const int v = (int)variant;
    return v >= 0 && v < (int)RCD_SOLVER_VARIANT_COUNT && threads >= 0 && threads <= RCD_SOLVER_MAX_THREADS;
}

rcdDiskDef rcdDefaultDiskDef(void) {
    rcdDiskDef def = {.radius = 0.5, .density = 1.0};
    return def;
}

static bool is_coefficient(double mu) { return mu >= 0.0 && !isnan(mu); }

static rcdStatus validate_def(const rcdWorldDef *d) {
    if (!(isfinite(d->box_width) && d->box_width > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!isfinite(d->bottom_wall_y)) return RCD_ERR_INVALID_ARGUMENT;
    if (d->top_wall_enabled) {
        if (!(isfinite(d->top_wall_y) && d->top_wall_y > d->bottom_wall_y)) return RCD_ERR_INVALID_ARGUMENT;
        if (!(isfinite(d->top_wall_mass) && d->top_wall_mass > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
        if (!isfinite(d->top_wall_velocity_x) || !isfinite(d->top_wall_force_y)) return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!isfinite(d->gravity_x) || !isfinite(d->gravity_y)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(isfinite(d->time_step) && d->time_step > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->theta > 0.0 && d->theta <= 1.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!is_coefficient(d->mu_s) || !is_coefficient(d->mu_r)) return RCD_ERR_INVALID_ARGUMENT;
    if (!is_coefficient(d->wall_mu_s) || !is_coefficient(d->wall_mu_r)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(isfinite(d->alert_distance) && d->alert_distance > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(isfinite(d->tolerance) && d->tolerance > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (d->max_sweeps < 1 || d->closing_rounds < 0) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->overlap_relaxation >= 0.0 && d->overlap_relaxation <= 1.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(d->overlap_slop >= 0.0 && d->overlap_slop < 1.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!rcdContactRule_String(d->contact_rule)) return RCD_ERR_INVALID_ARGUMENT;
    if (!rcdRollingLever_String(d->rolling_lever)) return RCD_ERR_INVALID_ARGUMENT;
    if (!rcdSolverSettings_Valid(d->solver_variant, d->solver_threads)) return RCD_ERR_INVALID_ARGUMENT;
    return RCD_OK;
}

rcdStatus rcdBodies_Grow(rcdWorld *w, int capacity) {
    void *p;
#define GROW(field, type)                                                        \
    p = realloc(w->field, (size_t)capacity * sizeof(type));                     \
    if (!p) return RCD_ERR_OUT_OF_MEMORY;                                        \
    w->field = p;
    GROW(x, double) GROW(y, double) GROW(angle, double)
    GROW(radius, double) GROW(mass, double) GROW(inv_mass, double) GROW(inv_inertia, double)
    GROW(velocity, rcdVelocity) GROW(velocity_start, rcdVelocity)
    GROW(bottom_impulse, rcdImpulse) GROW(top_impulse, rcdImpulse)
    GROW(bottom_gap, double) GROW(top_gap, double)
    GROW(bottom_active, uint8_t) GROW(top_active, uint8_t)
    GROW(broad.x_built, double) GROW(broad.y_built, double)
#undef GROW
    w->body_capacity = capacity;
    return RCD_OK;
}

rcdStatus rcdWorld_Create(const rcdWorldDef *def, rcdWorld **out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!def) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = validate_def(def);
    if (status != RCD_OK) return status;
    rcdWorld *w = calloc(1, sizeof *w);
    if (!w) return RCD_ERR_OUT_OF_MEMORY;
    w->def = *def;
    status = rcdBodies_Grow(w, 64);
    if (status != RCD_OK) {
        rcdWorld_Destroy(w);
        return status;
    }
    /* The walls: bodies of radius 0 that never rotate. */
    w->body_count = BODY_FIRST_DISK;
    for (int b = 0; b < BODY_FIRST_DISK; b++) {
        w->x[b] = 0.0;
        w->angle[b] = 0.0;
        w->radius[b] = 0.0;
        w->mass[b] = INFINITY;
        w->inv_mass[b] = 0.0;
        w->inv_inertia[b] = 0.0;
        w->velocity[b] = (rcdVelocity){0.0, 0.0, 0.0, 0.0};
    }
    w->y[BODY_BOTTOM_WALL] = def->bottom_wall_y;
    w->y[BODY_TOP_WALL] = def->top_wall_enabled ? def->top_wall_y : INFINITY;
    if (def->top_wall_enabled) {
        w->mass[BODY_TOP_WALL] = def->top_wall_mass;
        w->top_inv_mass = 1.0 / def->top_wall_mass;
        w->velocity[BODY_TOP_WALL].vx = def->top_wall_velocity_x;
    }
    *out = w;
    return RCD_OK;
}

void rcdWorld_Destroy(rcdWorld *w) {
    if (!w) return;
    free(w->x); free(w->y); free(w->angle);
    free(w->radius); free(w->mass); free(w->inv_mass); free(w->inv_inertia);
    free(w->velocity); free(w->velocity_start);
    free(w->bottom_impulse); free(w->top_impulse);
    free(w->bottom_gap); free(w->top_gap);
    free(w->bottom_active); free(w->top_active);
    rcdBroadPhase_Free(&w->broad);
    free(w->rows); free(w->infos);
    rcdSolverWorkspace_Free(w);
    free(w);
}

rcdStatus rcdWorld_AddDisk(rcdWorld *w, const rcdDiskDef *d, int *index) {
    if (!w || !d) return RCD_ERR_INVALID_ARGUMENT;
    const double L = w->def.box_width;
    /* Two disks may touch through one periodic image only: a pair within
     * reach of both images of each other would need two contacts, which the
     * minimum image cannot represent. */
    const double reach = 2.0 * fmax(d->radius, w->max_radius) + w->def.alert_distance;
    if (!(isfinite(d->radius) && d->radius > 0.0 && 2.0 * reach <= L)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(isfinite(d->density) && d->density > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!isfinite(d->x) || !isfinite(d->y) || !isfinite(d->angle)) return RCD_ERR_INVALID_ARGUMENT;
    if (!isfinite(d->velocity_x) || !isfinite(d->velocity_y) || !isfinite(d->angular_velocity))
        return RCD_ERR_INVALID_ARGUMENT;
    if (d->y - d->radius < w->y[BODY_BOTTOM_WALL] - 1e-9 * d->radius) return RCD_ERR_INVALID_ARGUMENT;
    if (d->y + d->radius > w->y[BODY_TOP_WALL] + 1e-9 * d->radius) return RCD_ERR_INVALID_ARGUMENT;
    if (w->body_count == w->body_capacity) {
        rcdStatus status = rcdBodies_Grow(w, 2 * w->body_capacity);
        if (status != RCD_OK) return status;
    }
    const int b = w->body_count++;
    const double mass = d->density * M_PI * d->radius * d->radius;
    const double inertia = 0.5 * mass * d->radius * d->radius;
    w->x[b] = rcd_wrap_periodic(d->x, L);
    w->y[b] = d->y;
    w->angle[b] = d->angle;
    w->radius[b] = d->radius;
    w->mass[b] = mass;
    w->inv_mass[b] = 1.0 / mass;
    w->inv_inertia[b] = 1.0 / inertia;
    w->velocity[b] = (rcdVelocity){d->velocity_x, d->velocity_y, d->angular_velocity, 0.0};
    w->bottom_impulse[b] = (rcdImpulse){0};
    w->top_impulse[b] = (rcdImpulse){0};
    w->bottom_active[b] = w->top_active[b] = 0;
    if (d->radius > w->max_radius) w->max_radius = d->radius;
    w->broad.valid = false;
    w->detection_valid = false;
    if (index) *index = b - BODY_FIRST_DISK;
    return RCD_OK;
}

rcdCounters rcdWorld_GetCounters(const rcdWorld *w) { return w->counters; }
int rcdWorld_GetDiskCount(const rcdWorld *w) { return w->body_count - BODY_FIRST_DISK; }
const rcdWorldDef *rcdWorld_GetDef(const rcdWorld *w) { return &w->def; }
double rcdWorld_GetTime(const rcdWorld *w) { return w->time; }

int rcdWorld_GetDisks(const rcdWorld *w, int first, int capacity, rcdDiskState *out) {
    const int n = rcdWorld_GetDiskCount(w);
    if (first < 0 || first >= n || capacity <= 0 || !out) return 0;
    int count = n - first < capacity ? n - first : capacity;
    for (int k = 0; k < count; k++) {
        const int b = first + k + BODY_FIRST_DISK;
        out[k] = (rcdDiskState){
            .x = w->x[b], .y = w->y[b], .angle = w->angle[b],
            .velocity_x = w->velocity[b].vx, .velocity_y = w->velocity[b].vy,
            .angular_velocity = w->velocity[b].w,
            .radius = w->radius[b], .mass = w->mass[b], .inertia = 1.0 / w->inv_inertia[b],
        };
    }
    return count;
}

rcdStatus rcdWorld_SetDiskVelocity(rcdWorld *w, int index, double vx, double vy, double omega) {
    if (!w || index < 0 || index >= rcdWorld_GetDiskCount(w)) return RCD_ERR_INVALID_ARGUMENT;
    if (!isfinite(vx) || !isfinite(vy) || !isfinite(omega)) return RCD_ERR_INVALID_ARGUMENT;
    w->velocity[index + BODY_FIRST_DISK] = (rcdVelocity){vx, vy, omega, 0.0};
    w->detection_valid = false;
    return RCD_OK;
}

rcdStatus rcdWorld_SetSolverSettings(rcdWorld *w, double tolerance, int max_sweeps, bool warm_start) {
    if (!w || !(isfinite(tolerance) && tolerance > 0.0) || max_sweeps < 1) return RCD_ERR_INVALID_ARGUMENT;
    w->def.tolerance = tolerance;
    w->def.max_sweeps = max_sweeps;
    w->def.warm_start = warm_start;
    return RCD_OK;
}

static void scale_impulse(rcdImpulse *impulse, double factor) {
    impulse->normal *= factor;
    impulse->tangential *= factor;
    impulse->rolling *= factor;
}

rcdStatus rcdWorld_SetTimeStep(rcdWorld *w, double time_step) {
    if (!w || !(isfinite(time_step) && time_step > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    const double factor = time_step / w->def.time_step;
    for (int p = 0; p < w->broad.pair_count; p++) scale_impulse(&w->broad.pairs[p].impulse, factor);
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        scale_impulse(&w->bottom_impulse[b], factor);
        scale_impulse(&w->top_impulse[b], factor);
    }
    w->def.time_step = time_step;
    /* The broad phase's reach and the speculative margins scale with dt. */
    w->detection_valid = false;
    return RCD_OK;
}

rcdStatus rcdWorld_SetSolverVariant(rcdWorld *w, rcdSolverVariant variant, int threads) {
    if (!w || !rcdSolverSettings_Valid(variant, threads)) return RCD_ERR_INVALID_ARGUMENT;
    /* Each variant has a working set of its own (or none). */
    if (variant != w->def.solver_variant) rcdSolverWorkspace_Free(w);
    w->def.solver_variant = variant;
    w->def.solver_threads = threads;
    return RCD_OK;
}

rcdStatus rcdWorld_ScaleVelocities(rcdWorld *w, double factor) {
    if (!w || !(factor >= 0.0 && factor <= 1.0)) return RCD_ERR_INVALID_ARGUMENT;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        w->velocity[b].vx *= factor;
        w->velocity[b].vy *= factor;
        w->velocity[b].w *= factor;
    }
    w->velocity[BODY_TOP_WALL].vy *= factor;
    w->detection_valid = false;
    return RCD_OK;
}

double rcdWorld_GetMaxDiskSpeed(const rcdWorld *w) {
    double max2 = 0.0;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        const rcdVelocity v = w->velocity[b];
        max2 = fmax(max2, v.vx * v.vx + v.vy * v.vy);
    }
    return sqrt(max2);
}

rcdWallState rcdWorld_GetWallState(const rcdWorld *w) {
    rcdWallState s = w->walls;
    s.bottom_y = w->y[BODY_BOTTOM_WALL];
    s.top_y = w->y[BODY_TOP_WALL];
    s.top_velocity_y = w->velocity[BODY_TOP_WALL].vy;
    s.top_velocity_x = w->velocity[BODY_TOP_WALL].vx;
    s.top_x_displacement = w->top_x_displacement;
    return s;
}

rcdStatus rcdWorld_SetTopWallDrive(rcdWorld *w, double velocity_x, double force_y) {
    if (!w || !w->def.top_wall_enabled || !isfinite(velocity_x) || !isfinite(force_y))
        return RCD_ERR_INVALID_ARGUMENT;
    w->def.top_wall_velocity_x = velocity_x;
    w->def.top_wall_force_y = force_y;
    w->velocity[BODY_TOP_WALL].vx = velocity_x;
    w->detection_valid = false;
    return RCD_OK;
}

int rcdWorld_GetContactCount(const rcdWorld *w) { return w->contact_count; }

static int public_body_id(int body) {
    if (body == BODY_BOTTOM_WALL) return RCD_BOTTOM_WALL;
    if (body == BODY_TOP_WALL) return RCD_TOP_WALL;
    return body - BODY_FIRST_DISK;
}

int rcdWorld_GetContacts(const rcdWorld *w, int first, int capacity, rcdContactData *out) {
    if (first < 0 || first >= w->contact_count || capacity <= 0 || !out) return 0;
    const int count = w->contact_count - first < capacity ? w->contact_count - first : capacity;
    const double inv_dt = 1.0 / w->def.time_step;
    for (int k = 0; k < count; k++) {
        const rcdContactRow *row = &w->rows[first + k];
        const rcdContactInfo *info = &w->infos[first + k];
        double px, py;
        if (info->kind == CONTACT_BOTTOM_WALL) {
            px = w->x[row->j];
            py = w->y[BODY_BOTTOM_WALL];
        } else if (info->kind == CONTACT_TOP_WALL) {
            px = w->x[row->i];
            py = w->y[BODY_TOP_WALL];
        } else {
            const double reach = row->radius_i + 0.5 * info->gap;
            px = w->x[row->i] + reach * row->nx;
            py = w->y[row->i] + reach * row->ny;
        }
        out[k] = (rcdContactData){
            .body_i = public_body_id(row->i),
            .body_j = public_body_id(row->j),
            .normal_x = row->nx, .normal_y = row->ny,
            .point_x = px, .point_y = py,
            .gap = info->gap,
            .normal_force = row->impulse.normal * inv_dt,
            .tangential_force = row->impulse.tangential * inv_dt,
            .rolling_torque = row->impulse.rolling * inv_dt,
            .sliding = info->sliding,
            .rolling = info->rolling,
        };
    }
    return count;
}

size_t rcdWorld_GetMemoryBytes(const rcdWorld *w) {
    size_t per_body = 7 * sizeof(double) + 2 * sizeof(rcdVelocity) + 2 * sizeof(rcdImpulse) +
                      4 * sizeof(double) + 2 * sizeof(uint8_t);
    size_t bytes = sizeof *w + (size_t)w->body_capacity * per_body;
    bytes += (size_t)w->broad.pair_capacity * sizeof(rcdPair);
    bytes += (size_t)w->broad.scratch_capacity * sizeof(rcdPair);
    bytes += (size_t)(w->broad.cell_capacity + 1) * sizeof(int) + (size_t)w->broad.item_capacity * sizeof(int);
    bytes += (size_t)w->contact_capacity * (sizeof(rcdContactRow) + sizeof(rcdContactInfo));
    bytes += rcdSolverWorkspace_MemoryBytes(w);
    return bytes;
}
