/* The world as a byte image, for checkpoints.
 *
 * Everything a step reads is saved, down to the broad-phase list (its order
 * is the Gauss-Seidel order), its build positions (they decide the next
 * rebuild) and the detection verdicts of the last step: a restored world
 * then takes exactly the branches the original would have taken. The
 * contact rows are not saved, since every step rebuilds them. Loading checks
 * every value, so a corrupted image is refused rather than stepped. */
#include <stdlib.h>
#include <string.h>

#include "engine/world_internal.h"
#include "util/byte_image.h"

static const char STATE_MAGIC[8] = {'R', 'C', 'D', 'W', 'O', 'R', 'L', 'D'};
/* RCD_WORLD_STATE_VERSION: 2 put the contact rule, the solver variant and
 * the thread count in the definition (version 1 images, which lack them,
 * are refused rather than read with guessed settings); 3 put
 * solver.closing_rounds there; 4 the rolling lever (a version 3 image is
 * read with R_i + R_j, the only lever then); 5 the overlap relaxation and
 * its slop (earlier images are read with it off, as they ran). */
enum { STATE_VERSION = RCD_WORLD_STATE_VERSION };

static void put_def(rcdByteWriter *w, const rcdWorldDef *d) {
    const double values[] = {d->box_width,         d->bottom_wall_y,     d->top_wall_y,  d->top_wall_mass,
                             d->top_wall_velocity_x, d->top_wall_force_y, d->gravity_x,   d->gravity_y,
                             d->time_step,         d->theta,             d->mu_s,        d->mu_r,
                             d->wall_mu_s,         d->wall_mu_r,         d->alert_distance, d->tolerance};
    rcdBytes_PutDoubles(w, values, sizeof values / sizeof *values);
    rcdBytes_PutInt(w, d->top_wall_enabled);
    rcdBytes_PutInt(w, d->max_sweeps);
    rcdBytes_PutInt(w, d->warm_start);
    rcdBytes_PutInt(w, d->contact_rule);
    /* The thread count does not change the coloured variant's bits; it is
     * kept so that a resumed run runs as it was set up. */
    rcdBytes_PutInt(w, d->solver_variant);
    rcdBytes_PutInt(w, d->solver_threads);
    rcdBytes_PutInt(w, d->closing_rounds);
    rcdBytes_PutInt(w, d->rolling_lever);
    rcdBytes_PutDouble(w, d->overlap_relaxation);
    rcdBytes_PutDouble(w, d->overlap_slop);
}

static rcdWorldDef get_def(rcdByteReader *r, int64_t version) {
    double v[16];
    rcdBytes_GetDoubles(r, v, 16);
    rcdWorldDef d = {
        .box_width = v[0], .bottom_wall_y = v[1], .top_wall_y = v[2], .top_wall_mass = v[3],
        .top_wall_velocity_x = v[4], .top_wall_force_y = v[5], .gravity_x = v[6], .gravity_y = v[7],
        .time_step = v[8], .theta = v[9], .mu_s = v[10], .mu_r = v[11],
        .wall_mu_s = v[12], .wall_mu_r = v[13], .alert_distance = v[14], .tolerance = v[15],
    };
    const int64_t enabled = rcdBytes_GetInt(r), sweeps = rcdBytes_GetInt(r), warm = rcdBytes_GetInt(r);
    const int64_t rule = rcdBytes_GetInt(r), variant = rcdBytes_GetInt(r), threads = rcdBytes_GetInt(r);
    d.top_wall_enabled = enabled != 0;
    d.max_sweeps = sweeps >= 1 && sweeps <= INT32_MAX ? (int)sweeps : 0;
    d.warm_start = warm != 0;
    d.contact_rule = rule == RCD_CONTACT_RULE_PLAIN ? RCD_CONTACT_RULE_PLAIN : RCD_CONTACT_RULE_SPECULATIVE;
    if ((enabled != 0 && enabled != 1) || (warm != 0 && warm != 1) ||
        (rule != RCD_CONTACT_RULE_SPECULATIVE && rule != RCD_CONTACT_RULE_PLAIN))
        r->failed = true;
    /* In range before the casts; rcdWorld_Create checks the rest. */
    if (variant < 0 || variant >= RCD_SOLVER_VARIANT_COUNT || threads < 0 || threads > RCD_SOLVER_MAX_THREADS) {
        r->failed = true;
    } else {
        d.solver_variant = (rcdSolverVariant)variant;
        d.solver_threads = (int)threads;
    }
    const int64_t rounds = rcdBytes_GetInt(r);
    if (rounds < 0 || rounds > INT32_MAX) r->failed = true;
    else d.closing_rounds = (int)rounds;
    d.rolling_lever = RCD_LEVER_SUM;
    if (version >= 4) {
        const int64_t lever = rcdBytes_GetInt(r);
        if (lever < 0 || lever > RCD_LEVER_HARMONIC_MEAN) r->failed = true;
        else d.rolling_lever = (rcdRollingLever)lever;
    }
    const rcdWorldDef defaults = rcdDefaultWorldDef();
    d.overlap_relaxation = version >= 5 ? rcdBytes_GetDouble(r) : 0.0;
    d.overlap_slop = version >= 5 ? rcdBytes_GetDouble(r) : defaults.overlap_slop;
    return d;
}

static void put_impulse(rcdByteWriter *w, rcdImpulse p) {
    const double v[3] = {p.normal, p.tangential, p.rolling};
    rcdBytes_PutDoubles(w, v, 3);
}

static rcdImpulse get_impulse(rcdByteReader *r, bool *finite) {
    double v[3];
    rcdBytes_GetDoubles(r, v, 3);
    *finite = *finite && isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
    return (rcdImpulse){v[0], v[1], v[2]};
}

rcdStatus rcdWorld_SaveState(const rcdWorld *world, uint8_t **image, size_t *size) {
    if (!world || !image || !size) return RCD_ERR_INVALID_ARGUMENT;
    *image = NULL;
    *size = 0;
    rcdByteWriter w = {0};
    rcdBytes_Put(&w, STATE_MAGIC, sizeof STATE_MAGIC);
    rcdBytes_PutInt(&w, STATE_VERSION);
    put_def(&w, &world->def);
    rcdBytes_PutDouble(&w, world->time);
    const rcdCounters c = world->counters;
    const int64_t counters[] = {c.steps, c.nonconverged_steps, c.sweeps, c.broad_phase_rebuilds, c.contact_updates};
    for (int k = 0; k < 5; k++) rcdBytes_PutInt(&w, counters[k]);
    const rcdWallState s = world->walls;
    const double walls[] = {world->y[BODY_BOTTOM_WALL], world->y[BODY_TOP_WALL],
                            world->velocity[BODY_TOP_WALL].vx, world->velocity[BODY_TOP_WALL].vy,
                            world->top_x_displacement, s.bottom_force_x, s.bottom_force_y, s.top_force_x,
                            s.top_force_y, world->max_overlap};
    rcdBytes_PutDoubles(&w, walls, sizeof walls / sizeof *walls);
    rcdBytes_PutInt(&w, world->detection_valid);
    rcdBytes_PutInt(&w, world->broad.valid);

    const int disks = world->body_count - BODY_FIRST_DISK;
    rcdBytes_PutInt(&w, disks);
    for (int b = BODY_FIRST_DISK; b < world->body_count; b++) {
        const rcdVelocity v = world->velocity[b];
        const double body[] = {world->x[b],     world->y[b],           world->angle[b],  world->radius[b],
                               world->mass[b],  world->inv_mass[b],    world->inv_inertia[b],
                               v.vx,            v.vy,                  v.w,
                               world->bottom_gap[b], world->top_gap[b],
                               world->broad.x_built[b], world->broad.y_built[b]};
        rcdBytes_PutDoubles(&w, body, sizeof body / sizeof *body);
        put_impulse(&w, world->bottom_impulse[b]);
        put_impulse(&w, world->top_impulse[b]);
        rcdBytes_PutInt(&w, world->bottom_active[b] | (world->top_active[b] << 1));
    }
    const rcdBroadPhase *broad = &world->broad;
    rcdBytes_PutInt(&w, broad->pair_count);
    for (int p = 0; p < broad->pair_count; p++) {
        const rcdPair *pair = &broad->pairs[p];
        rcdBytes_PutInt(&w, pair->i);
        rcdBytes_PutInt(&w, pair->j);
        put_impulse(&w, pair->impulse);
        rcdBytes_PutDouble(&w, pair->gap);
        rcdBytes_PutInt(&w, pair->active);
    }
    rcdBytes_Seal(&w);
    if (w.failed) {
        rcdBytes_Free(&w);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    *image = w.data;
    *size = w.size;
    return RCD_OK;
}

/* Gaps are +inf for a top wall that is off; anything else must be finite. */
static bool is_gap(double gap) { return !isnan(gap) && gap != -INFINITY; }

static rcdStatus load_bodies(rcdWorld *world, rcdByteReader *r) {
    const int64_t disks = rcdBytes_GetInt(r);
    /* Each disk takes well over 100 bytes: a count the image cannot hold is
     * refused before anything is allocated for it. */
    if (disks < 0 || disks > (int64_t)(rcdBytes_Remaining(r) / 100) || disks > INT32_MAX - BODY_FIRST_DISK)
        return RCD_ERR_INVALID_ARGUMENT;
    const int body_count = (int)disks + BODY_FIRST_DISK;
    if (body_count > world->body_capacity && rcdBodies_Grow(world, body_count) != RCD_OK)
        return RCD_ERR_OUT_OF_MEMORY;
    const double L = world->def.box_width;
    bool ok = true;
    for (int b = BODY_FIRST_DISK; b < body_count && ok; b++) {
        double v[14];
        rcdBytes_GetDoubles(r, v, 14);
        for (int k = 0; k < 14; k++) ok = ok && (k == 10 || k == 11 ? is_gap(v[k]) : isfinite(v[k]));
        world->x[b] = v[0];
        world->y[b] = v[1];
        world->angle[b] = v[2];
        world->radius[b] = v[3];
        world->mass[b] = v[4];
        world->inv_mass[b] = v[5];
        world->inv_inertia[b] = v[6];
        world->velocity[b] = (rcdVelocity){v[7], v[8], v[9], 0.0};
        world->bottom_gap[b] = v[10];
        world->top_gap[b] = v[11];
        world->broad.x_built[b] = v[12];
        world->broad.y_built[b] = v[13];
        world->bottom_impulse[b] = get_impulse(r, &ok);
        world->top_impulse[b] = get_impulse(r, &ok);
        const int64_t active = rcdBytes_GetInt(r);
        ok = ok && active >= 0 && active <= 3;
        world->bottom_active[b] = (uint8_t)(active & 1);
        world->top_active[b] = (uint8_t)((active >> 1) & 1);
        ok = ok && v[0] >= 0.0 && v[0] < L && v[3] > 0.0 && v[4] > 0.0 && v[5] > 0.0 && v[6] > 0.0;
        /* The same limit rcdWorld_AddDisk enforces (a pair's reach is two
         * radii and the alert distance): one periodic image only. */
        ok = ok && 2.0 * (2.0 * v[3] + world->def.alert_distance) <= L;
        world->body_count = b + 1;
        if (v[3] > world->max_radius) world->max_radius = v[3];
    }
    return ok && !r->failed ? RCD_OK : RCD_ERR_INVALID_ARGUMENT;
}

static rcdStatus load_pairs(rcdWorld *world, rcdByteReader *r) {
    rcdBroadPhase *broad = &world->broad;
    const int64_t count = rcdBytes_GetInt(r);
    if (count < 0 || count > (int64_t)(rcdBytes_Remaining(r) / 56) || count > INT32_MAX)
        return RCD_ERR_INVALID_ARGUMENT;
    if (count > 0) {
        broad->pairs = malloc((size_t)count * sizeof *broad->pairs);
        if (!broad->pairs) return RCD_ERR_OUT_OF_MEMORY;
        broad->pair_capacity = (int)count;
    }
    bool ok = true;
    int64_t previous_key = -1;
    for (int64_t p = 0; p < count && ok; p++) {
        rcdPair *pair = &broad->pairs[p];
        const int64_t i = rcdBytes_GetInt(r), j = rcdBytes_GetInt(r);
        pair->impulse = get_impulse(r, &ok);
        pair->gap = rcdBytes_GetDouble(r);
        const int64_t active = rcdBytes_GetInt(r);
        /* The list is sorted by (i, j) with i < j, both disks. */
        ok = ok && i >= BODY_FIRST_DISK && i < j && j < world->body_count && is_gap(pair->gap) &&
             (active == 0 || active == 1);
        const int64_t key = i * (int64_t)world->body_count + j;
        ok = ok && key > previous_key;
        previous_key = key;
        pair->i = (int)i;
        pair->j = (int)j;
        pair->active = (int)active;
        broad->pair_count = (int)p + 1;
    }
    return ok && !r->failed ? RCD_OK : RCD_ERR_INVALID_ARGUMENT;
}

static rcdStatus load(rcdWorld **out, rcdByteReader *r) {
    char magic[sizeof STATE_MAGIC];
    rcdBytes_Get(r, magic, sizeof magic);
    if (r->failed || memcmp(magic, STATE_MAGIC, sizeof magic) != 0) return RCD_ERR_INVALID_ARGUMENT;
    const int64_t version = rcdBytes_GetInt(r);
    if (version < RCD_WORLD_STATE_OLDEST_VERSION || version > STATE_VERSION) return RCD_ERR_INVALID_ARGUMENT;
    const rcdWorldDef def = get_def(r, version);
    if (r->failed) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdWorld_Create(&def, out);
    if (status != RCD_OK) return status;
    rcdWorld *world = *out;
    world->time = rcdBytes_GetDouble(r);
    int64_t counters[5];
    bool ok = isfinite(world->time);
    for (int k = 0; k < 5; k++) {
        counters[k] = rcdBytes_GetInt(r);
        ok = ok && counters[k] >= 0;
    }
    world->counters = (rcdCounters){counters[0], counters[1], counters[2], counters[3], counters[4]};
    double walls[10];
    rcdBytes_GetDoubles(r, walls, 10);
    for (int k = 0; k < 10; k++) ok = ok && (k == 1 && !def.top_wall_enabled ? walls[k] == INFINITY : isfinite(walls[k]));
    ok = ok && walls[9] >= 0.0 && (!def.top_wall_enabled || walls[1] > walls[0]);
    world->y[BODY_BOTTOM_WALL] = walls[0];
    world->y[BODY_TOP_WALL] = walls[1];
    world->velocity[BODY_TOP_WALL].vx = walls[2];
    world->velocity[BODY_TOP_WALL].vy = walls[3];
    world->top_x_displacement = walls[4];
    world->walls.bottom_force_x = walls[5];
    world->walls.bottom_force_y = walls[6];
    world->walls.top_force_x = walls[7];
    world->walls.top_force_y = walls[8];
    world->max_overlap = walls[9];
    const int64_t detection_valid = rcdBytes_GetInt(r), broad_valid = rcdBytes_GetInt(r);
    ok = ok && (detection_valid == 0 || detection_valid == 1) && (broad_valid == 0 || broad_valid == 1);
    world->detection_valid = detection_valid == 1;
    world->broad.valid = broad_valid == 1;
    if (!ok || r->failed) return RCD_ERR_INVALID_ARGUMENT;
    status = load_bodies(world, r);
    if (status == RCD_OK) status = load_pairs(world, r);
    if (status == RCD_OK && !rcdBytes_Done(r)) status = RCD_ERR_INVALID_ARGUMENT;
    return status;
}

int rcdWorld_GetStateVersion(const uint8_t *image, size_t size) {
    const int64_t version = rcdBytes_PeekVersion(image, size, STATE_MAGIC);
    return version >= 0 && version <= INT32_MAX ? (int)version : -1;
}

rcdStatus rcdWorld_CreateFromState(const uint8_t *image, size_t size, rcdWorld **out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    *out = NULL;
    rcdByteReader r;
    if (!rcdBytes_Open(&r, image, size)) return RCD_ERR_INVALID_ARGUMENT;
    rcdWorld *world = NULL;
    const rcdStatus status = load(&world, &r);
    if (status != RCD_OK) {
        rcdWorld_Destroy(world);
        return status;
    }
    *out = world;
    return RCD_OK;
}
