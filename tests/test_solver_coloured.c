/* The coloured, accelerated and coloured-accelerated NLGS variants against
 * the serial reference, on a settled packing and on the same packing under
 * shear:
 *   - from the same state, one step of each at a tight tolerance solves the
 *     contact laws (natural-map residual) and gives the same wall forces;
 *   - the colouring is a valid greedy colouring: no two contacts of a colour
 *     share a disk, the top wall's contacts are left to the serial phase;
 *   - runs repeated with 1 and with 2 threads end in the same bits, and so
 *     do runs with 1 and 2 threads, as the coloured variants promise;
 *     repeated accelerated runs end in the same bits too, other than
 *     serial's.
 * Worlds are copied through their state image, so every comparison starts
 * from the same bits. */
#include <string.h>

#include "check.h"
#include "engine/contact_solver_coloured.h"
#include "engine/world_internal.h"
#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

static rcdWorld *copy_world(const rcdWorld *world) {
    uint8_t *image = NULL;
    size_t size = 0;
    rcdWorld *copy = NULL;
    CHECK_OK(rcdWorld_SaveState(world, &image, &size));
    if (image) CHECK_OK(rcdWorld_CreateFromState(image, size, &copy));
    free(image);
    return copy;
}

static void fnv_bytes(uint64_t *hash, const void *data, size_t size) {
    const unsigned char *p = data;
    for (size_t k = 0; k < size; k++) *hash = (*hash ^ p[k]) * UINT64_C(0x100000001b3);
}

/* Positions, velocities and the walls, bit for bit. */
static uint64_t state_hash(const rcdWorld *world) {
    const int n = rcdWorld_GetDiskCount(world);
    rcdDiskState *disks = malloc((size_t)n * sizeof *disks);
    uint64_t hash = UINT64_C(0xcbf29ce484222325);
    if (!disks) return 0;
    rcdWorld_GetDisks(world, 0, n, disks);
    fnv_bytes(&hash, disks, (size_t)n * sizeof *disks);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    fnv_bytes(&hash, &walls, sizeof walls);
    free(disks);
    return hash;
}

/* One step of each variant from the same state at a tight tolerance. The
 * serial and coloured sweeps visit the contacts in different orders, so
 * they stop at different iterates, each within the tolerance of a
 * solution. The vertical wall forces follow from the velocities (the top
 * wall's momentum, and everything's momentum for the bottom), which the
 * laws determine, so they agree to about the tolerance; the wall shear
 * forces can differ by a self-equilibrated part that the laws leave free
 * in a hyperstatic packing with rough walls, hence the looser bound. The
 * coloured solve runs on one thread: its bits are those of any thread count
 * (determinism() checks that), and a tight solve is thousands of sweeps,
 * each with a barrier per colour that a loaded test machine makes slow. */
static void compare_one_step(const rcdWorld *start, const char *label) {
    const double tolerance = 1e-10;
    enum { VARIANTS = 4 };
    const rcdSolverVariant variants[VARIANTS] = {RCD_SOLVER_SERIAL, RCD_SOLVER_COLOURED, RCD_SOLVER_ACCELERATED,
                                                 RCD_SOLVER_COLOURED_ACCELERATED};
    rcdWallState walls[VARIANTS];
    rcdStepStats stats[VARIANTS];
    for (int v = 0; v < VARIANTS; v++) {
        rcdWorld *world = copy_world(start);
        if (!world) return;
        CHECK_OK(rcdWorld_SetSolverVariant(world, variants[v], 1));
        CHECK_OK(rcdWorld_SetSolverSettings(world, tolerance, 200000, true));
        CHECK_OK(rcdWorld_Step(world, &stats[v]));
        CHECK(stats[v].converged);
        CHECK(stats[v].residual < 10.0 * tolerance);
        walls[v] = rcdWorld_GetWallState(world);
        rcdWorld_Destroy(world);
    }
    const double load = fabs(rcdWorld_GetDef(start)->top_wall_force_y);
    for (int v = 1; v < VARIANTS; v++) {
        CHECK(stats[0].contact_count == stats[v].contact_count);
        CHECK_REL(walls[v].top_force_y, walls[0].top_force_y, 1e-6, load);
        CHECK_REL(walls[v].bottom_force_y, walls[0].bottom_force_y, 1e-6, load);
        CHECK_REL(walls[v].top_velocity_y, walls[0].top_velocity_y, 1e-6, 1e-3);
        CHECK_REL(walls[v].top_force_x, walls[0].top_force_x, 1e-3, load);
        CHECK_REL(walls[v].bottom_force_x, walls[0].bottom_force_x, 1e-3, load);
    }
    printf("%s: %d contacts; sweeps, residual and top force (x, y) of each variant:\n", label,
           stats[0].contact_count);
    for (int v = 0; v < VARIANTS; v++)
        printf("  %-20s %6d %9.2g (%.9g, %.9g)\n", rcdSolverVariant_String(variants[v]), stats[v].sweeps,
               stats[v].residual, walls[v].top_force_x, walls[v].top_force_y);
}

/* As the colouring tells them: +0 in every component, bit for bit. */
static bool row_unloaded(const rcdContactRow *row) {
    static const rcdImpulse none = {0.0, 0.0, 0.0};
    return memcmp(&row->impulse, &none, sizeof none) == 0;
}

/* Whether a block of the colouring starts at group g. */
static bool block_starts_at(const rcdColouredSweep *cs, int g) {
    for (int b = 0; b <= cs->block_count; b++)
        if (cs->block_first[b] == g) return true;
    return false;
}

/* The lowest row of the block that starts at slot first_slot. */
static int block_lowest_row(const rcdColouredSweep *cs, const rcdWorld *w, int first_slot) {
    int lowest = w->contact_count;
    for (int slot = first_slot; slot < 4 * cs->group_count; slot++) {
        if (slot > first_slot && slot % 4 == 0 && block_starts_at(cs, slot / 4)) break;
        if (cs->source_row[slot] >= 0 && cs->source_row[slot] < lowest) lowest = cs->source_row[slot];
    }
    return lowest;
}

/* Checks the coloured working set against the rows it was built from. */
static void check_colouring(rcdWorld *w) {
    rcdContacts_Colour(w);
    const rcdColouredSweep *cs = w->solver_workspace;
    const int count = w->contact_count;
    CHECK(count > 0);
    int coloured = 0;
    for (int g = 0; g < cs->group_count; g++) coloured += cs->groups[g].lanes;
    CHECK(coloured + cs->serial_count == count);
    CHECK(cs->colour_count >= 2 && cs->colour_count <= RCD_COLOUR_LIMIT);
    int *seen = calloc((size_t)count, sizeof *seen);
    uint64_t *colours_at = calloc((size_t)w->body_count, sizeof *colours_at);
    if (!seen || !colours_at) {
        CHECK(false);
        return;
    }
    int top_wall_rows = 0;
    for (int c = 0; c < count; c++) top_wall_rows += w->rows[c].j == BODY_TOP_WALL;
    CHECK(top_wall_rows > 0);
    /* Two disks hold at most about 30 colours between them: nothing left
     * over for the serial phase but the top wall. */
    CHECK(cs->serial_count == top_wall_rows);
    for (int s = 0; s < cs->serial_count; s++) {
        const int c = cs->serial_rows[s];
        CHECK(c >= 0 && c < count && w->rows[c].j == BODY_TOP_WALL);
        if (s > 0) CHECK(c > cs->serial_rows[s - 1]);
        if (c >= 0 && c < count) seen[c]++;
    }
    /* Slots are lanes of groups (group = slot / 4); a colour's groups are
     * full but for its last, whose other lanes are pads. */
    int previous_block_end = 0, unloaded_rows = 0, colours_with_both = 0, blocks_with_both = 0;
    for (int k = 0; k < cs->colour_count; k++) {
        const int first = cs->block_first[cs->colour_first_block[k]];
        const int end = cs->block_first[cs->colour_first_block[k + 1]];
        CHECK(first == previous_block_end && end > first);
        previous_block_end = end;
        for (int g = first; g < end; g++) {
            CHECK(cs->groups[g].lanes == 4 || (g == end - 1 && cs->groups[g].lanes >= 1));
            for (int lane = cs->groups[g].lanes; lane < 4; lane++) CHECK(cs->source_row[4 * g + lane] == -1);
        }
        const uint64_t bit = UINT64_C(1) << k;
        const int slot_end = 4 * (end - 1) + cs->groups[end - 1].lanes;
        int colour_unloaded = 0, highest_row_so_far = -1;
        for (int r = 4 * first; r < slot_end; r++) {
            const int c = cs->source_row[r];
            CHECK(c >= 0 && c < count);
            if (c < 0 || c >= count) continue;
            seen[c]++;
            const rcdRowGroup *copy = &cs->groups[r / 4];
            const rcdContactRow *row = &w->rows[c];
            const int lane = r % 4;
            CHECK(copy->i[lane] == row->i && copy->j[lane] == row->j && copy->nx[lane] == row->nx &&
                  copy->ny[lane] == row->ny && copy->w_tm[lane] == row->w_tm &&
                  copy->impulse_m[lane] == row->impulse.rolling);
            CHECK(row->j != BODY_TOP_WALL && row->i != BODY_TOP_WALL);
            /* Within a block the rows without an impulse first, then the
             * others, each part in row order; the blocks of a colour in row
             * order; no disk twice. */
            const bool unloaded = row_unloaded(row);
            unloaded_rows += unloaded;
            colour_unloaded += unloaded;
            const bool block_start = r % 4 == 0 && block_starts_at(cs, r / 4);
            if (block_start) {
                CHECK(block_lowest_row(cs, w, r) > highest_row_so_far);
            } else {
                const int before = cs->source_row[r - 1];
                const bool before_unloaded = row_unloaded(&w->rows[before]);
                CHECK((before_unloaded && !unloaded) || (before_unloaded == unloaded && c > before));
                blocks_with_both += before_unloaded && !unloaded;
            }
            if (c > highest_row_so_far) highest_row_so_far = c;
            CHECK(!(colours_at[row->j] & bit));
            colours_at[row->j] |= bit;
            if (row->i != BODY_BOTTOM_WALL) {
                CHECK(!(colours_at[row->i] & bit));
                colours_at[row->i] |= bit;
            }
        }
        colours_with_both += colour_unloaded > 0 && colour_unloaded < slot_end - 4 * first;
    }
    CHECK(previous_block_end == cs->group_count);
    /* Colours and blocks with both parts, so that the order above was put
     * to the test. */
    CHECK(colours_with_both > 0 && blocks_with_both > 0);
    for (int c = 0; c < count; c++) CHECK(seen[c] == 1);
    /* Greedy: a contact of colour k found colours 0..k-1 taken at its disks. */
    for (int k = 1; k < cs->colour_count; k++) {
        const int first = cs->block_first[cs->colour_first_block[k]];
        const int end = cs->block_first[cs->colour_first_block[k + 1]];
        const uint64_t below = (UINT64_C(1) << k) - 1;
        for (int r = 4 * first; r < 4 * (end - 1) + cs->groups[end - 1].lanes; r++) {
            const rcdContactRow *row = &w->rows[cs->source_row[r]];
            const uint64_t around = colours_at[row->j] | (row->i != BODY_BOTTOM_WALL ? colours_at[row->i] : 0);
            CHECK((around & below) == below);
        }
    }
    /* Blocks: none empty. */
    for (int b = 0; b < cs->block_count; b++) CHECK(cs->block_first[b + 1] > cs->block_first[b]);
    printf("colouring: %d contacts, %d colours, %d blocks, %d in the serial phase (top wall), %d coloured without "
           "an impulse, %d colours and %d blocks with rows of both kinds\n",
           count, cs->colour_count, cs->block_count, cs->serial_count, unloaded_rows, colours_with_both,
           blocks_with_both);
    free(seen);
    free(colours_at);
}

/* steps steps with the given solver from start; returns the state's hash and
 * the sweeps done. */
static uint64_t run(const rcdWorld *start, rcdSolverVariant variant, int threads, int steps, int64_t *sweeps) {
    rcdWorld *world = copy_world(start);
    if (!world) return 0;
    CHECK_OK(rcdWorld_SetSolverVariant(world, variant, threads));
    for (int s = 0; s < steps; s++) CHECK_OK(rcdWorld_Step(world, NULL));
    if ((variant == RCD_SOLVER_COLOURED || variant == RCD_SOLVER_COLOURED_ACCELERATED) && threads == 1)
        check_colouring(world);
    const uint64_t hash = state_hash(world);
    *sweeps = rcdWorld_GetCounters(world).sweeps - rcdWorld_GetCounters(start).sweeps;
    rcdWorld_Destroy(world);
    return hash;
}

#ifdef _OPENMP
#include <omp.h>
#endif

/* Two worlds stepped at once, one a thread of the caller's own parallel
 * region, each solving on one thread: each must end as when stepped alone.
 * Outside a parallel region one solver thread runs its worksharing
 * orphaned; inside the caller's, orphaned constructs would bind to the
 * caller's team and share one world's blocks and serial phase between the
 * two worlds. Without OpenMP there is nothing to test. */
static void inside_a_parallel_region(const rcdWorld *start, uint64_t alone, int steps) {
#ifdef _OPENMP
    rcdWorld *worlds[2] = {copy_world(start), copy_world(start)};
    uint64_t hashes[2] = {0, 0};
    int failures = 0, team = 0;
    for (int k = 0; k < 2; k++)
        if (worlds[k]) CHECK_OK(rcdWorld_SetSolverVariant(worlds[k], RCD_SOLVER_COLOURED_ACCELERATED, 1));
    _Pragma("omp parallel num_threads(2) reduction(+ : failures)")
    {
        const int k = omp_get_thread_num();
        _Pragma("omp single") team = omp_get_num_threads();
        if (worlds[k]) {
            for (int s = 0; s < steps; s++) failures += rcdWorld_Step(worlds[k], NULL) != RCD_OK;
            hashes[k] = state_hash(worlds[k]);
        }
    }
    CHECK(team == 2);
    CHECK(failures == 0);
    CHECK(hashes[0] == alone && hashes[1] == alone);
    for (int k = 0; k < 2; k++) rcdWorld_Destroy(worlds[k]);
#else
    (void)start;
    (void)alone;
    (void)steps;
#endif
}

static void determinism(const rcdWorld *start) {
    /* Few steps: with 2 threads every sweep has a barrier per colour, which
     * a test machine whose cores are busy with other tests makes slow. */
    const int steps = 4;
    int64_t sweeps[11];
    const uint64_t one_a = run(start, RCD_SOLVER_COLOURED, 1, steps, &sweeps[0]);
    const uint64_t one_b = run(start, RCD_SOLVER_COLOURED, 1, steps, &sweeps[1]);
    const uint64_t two_a = run(start, RCD_SOLVER_COLOURED, 2, steps, &sweeps[2]);
    const uint64_t two_b = run(start, RCD_SOLVER_COLOURED, 2, steps, &sweeps[3]);
    const uint64_t serial = run(start, RCD_SOLVER_SERIAL, 0, steps, &sweeps[4]);
    const uint64_t accelerated_a = run(start, RCD_SOLVER_ACCELERATED, 0, steps, &sweeps[5]);
    const uint64_t accelerated_b = run(start, RCD_SOLVER_ACCELERATED, 0, steps, &sweeps[6]);
    /* The coloured-accelerated variant too: the same bits for 1 and 2
     * threads, and other bits than the coloured sweeps without momentum
     * and than the accelerated variant's height order. */
    const uint64_t momentum_one_a = run(start, RCD_SOLVER_COLOURED_ACCELERATED, 1, steps, &sweeps[7]);
    const uint64_t momentum_one_b = run(start, RCD_SOLVER_COLOURED_ACCELERATED, 1, steps, &sweeps[8]);
    const uint64_t momentum_two_a = run(start, RCD_SOLVER_COLOURED_ACCELERATED, 2, steps, &sweeps[9]);
    const uint64_t momentum_two_b = run(start, RCD_SOLVER_COLOURED_ACCELERATED, 2, steps, &sweeps[10]);
    inside_a_parallel_region(start, momentum_one_a, steps);
    CHECK(momentum_one_a == momentum_one_b && sweeps[7] == sweeps[8]);
    CHECK(momentum_two_a == momentum_two_b && sweeps[9] == sweeps[10]);
    CHECK(momentum_one_a == momentum_two_a && sweeps[7] == sweeps[9]);
    CHECK(momentum_one_a != one_a && momentum_one_a != accelerated_a);
    CHECK(accelerated_a == accelerated_b && sweeps[5] == sweeps[6]);
    CHECK(accelerated_a != serial);
    CHECK(one_a == one_b && sweeps[0] == sweeps[1]);
    CHECK(two_a == two_b && sweeps[2] == sweeps[3]);
    CHECK(one_a == two_a && sweeps[0] == sweeps[2]);
    /* Another Gauss-Seidel order: other iterates. Equal bits would mean the
     * variant was never used. */
    CHECK(serial != one_a);
    printf("determinism over %d sheared steps: coloured %lld sweeps (1 and 2 threads, twice each), serial %lld, "
           "accelerated %lld (twice), coloured-accelerated %lld (1 and 2 threads, twice each)\n",
           steps, (long long)sweeps[0], (long long)sweeps[4], (long long)sweeps[5], (long long)sweeps[7]);
}

static void test_settings(void) {
    rcdWorldDef def = rcdDefaultWorldDef();
    CHECK(def.solver_variant == RCD_SOLVER_COLOURED_ACCELERATED && def.solver_threads == 1);
    CHECK(def.contact_rule == RCD_CONTACT_RULE_SPECULATIVE);
    CHECK(strcmp(rcdSolverVariant_String(RCD_SOLVER_ACCELERATED), "accelerated") == 0);
    CHECK(strcmp(rcdContactRule_String(RCD_CONTACT_RULE_PLAIN), "plain") == 0);
    CHECK(rcdContactRule_String((rcdContactRule)2) == NULL);
    CHECK(strcmp(rcdSolverVariant_String(RCD_SOLVER_COLOURED), "coloured") == 0);
    CHECK(strcmp(rcdSolverVariant_String(RCD_SOLVER_COLOURED_ACCELERATED), "coloured-accelerated") == 0);
    CHECK(rcdSolverVariant_String(RCD_SOLVER_VARIANT_COUNT) == NULL);
    /* Every name back to its variant; an unknown one leaves the output alone. */
    for (int v = 0; v < (int)RCD_SOLVER_VARIANT_COUNT; v++) {
        rcdSolverVariant parsed = RCD_SOLVER_VARIANT_COUNT;
        CHECK(rcdSolverVariant_FromString(rcdSolverVariant_String((rcdSolverVariant)v), &parsed) &&
              (int)parsed == v);
    }
    rcdSolverVariant untouched = RCD_SOLVER_ACCELERATED;
    CHECK(!rcdSolverVariant_FromString("colored", &untouched) && untouched == RCD_SOLVER_ACCELERATED);
    CHECK(!rcdSolverVariant_FromString("", &untouched) && untouched == RCD_SOLVER_ACCELERATED);
    rcdWorld *world = NULL;
    def.solver_threads = -1;
    CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT && !world);
    def.solver_threads = RCD_SOLVER_MAX_THREADS + 1;
    CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT && !world);
    def.solver_threads = 0;
    def.solver_variant = RCD_SOLVER_VARIANT_COUNT;
    CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT && !world);
    def.solver_variant = RCD_SOLVER_COLOURED;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    CHECK(rcdWorld_SetSolverVariant(world, RCD_SOLVER_SERIAL, -1) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdWorld_GetDef(world)->solver_variant == RCD_SOLVER_COLOURED);
    CHECK_OK(rcdWorld_SetSolverVariant(world, RCD_SOLVER_COLOURED, 3));
    /* The settings travel with the state image. */
    rcdWorld *copy = copy_world(world);
    CHECK(copy && rcdWorld_GetDef(copy)->solver_variant == RCD_SOLVER_COLOURED &&
          rcdWorld_GetDef(copy)->solver_threads == 3);
    rcdWorld_Destroy(copy);
    rcdWorld_Destroy(world);
}

int main(void) {
    test_settings();
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 200;
    pdef.seed = 11;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    wdef.mu_r = 0.1;
    /* The states compared are prepared by the reference sweep, so that they
     * stay the same when a variant under test changes. */
    wdef.solver_variant = RCD_SOLVER_SERIAL;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    if (!world) return check_report("test_solver_coloured");
    CHECK(rep.settled);
    compare_one_step(world, "settled");

    rcdShearDef sdef = rcdDefaultShearDef();
    sdef.inertial_number = 1e-2;
    sdef.mean_diameter = rep.mean_diameter;
    rcdShearState state;
    CHECK_OK(rcdShear_Start(world, &sdef, &state));
    for (int s = 0; s < 100; s++) CHECK_OK(rcdWorld_Step(world, NULL));
    /* Sheared indeed: the wall drags the sample. */
    CHECK(fabs(rcdWorld_GetWallState(world).top_force_x) > 0.05 * pdef.pressure * rep.box_width);
    compare_one_step(world, "sheared");
    determinism(world);
    rcdWorld_Destroy(world);
    return check_report("test_solver_coloured");
}
