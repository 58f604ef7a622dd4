/* Checkpoint state: a sheared world saved mid-run and restored from its
 * byte image, with the shear protocol's state, ends bit for bit where the
 * uninterrupted run ends; truncated, corrupted and tampered images are
 * refused. */
#include <string.h>

#include "check.h"
#include "rollcd/lab.h"
#include "util/byte_image.h"

typedef struct Saver {
    int calls, save_at;
    const rcdShearState *state;
    rcdShearState saved_state;
    uint8_t *image;
    size_t size;
} Saver;

static int observe(const rcdWorld *world, const rcdShearProgress *p, void *user) {
    (void)p;
    Saver *s = user;
    if (++s->calls == s->save_at) {
        CHECK_OK(rcdWorld_SaveState(world, &s->image, &s->size));
        s->saved_state = *s->state;
    }
    return 0;
}

static bool same_disks(const rcdWorld *a, const rcdWorld *b) {
    const int n = rcdWorld_GetDiskCount(a);
    if (n != rcdWorld_GetDiskCount(b)) return false;
    rcdDiskState *da = malloc((size_t)n * sizeof *da), *db = malloc((size_t)n * sizeof *db);
    bool same = da && db;
    if (same) {
        rcdWorld_GetDisks(a, 0, n, da);
        rcdWorld_GetDisks(b, 0, n, db);
        same = memcmp(da, db, (size_t)n * sizeof *da) == 0;
    }
    free(da);
    free(db);
    return same;
}

static bool same_summary(const rcdShearSummary *a, const rcdShearSummary *b) {
    return a->steps == b->steps && a->strain == b->strain && a->wall_ratio_mean == b->wall_ratio_mean &&
           a->inertial_number_mean == b->inertial_number_mean && a->height_mean == b->height_mean &&
           a->sweeps_mean == b->sweeps_mean && a->nonconverged_steps == b->nonconverged_steps &&
           a->max_overlap == b->max_overlap && a->max_residual == b->max_residual;
}

/* A world (if any) saves as exactly that image. */
static void check_saves_as(const rcdWorld *world, const uint8_t *expected, size_t expected_size) {
    if (!world) return;
    uint8_t *image = NULL;
    size_t size = 0;
    CHECK_OK(rcdWorld_SaveState(world, &image, &size));
    CHECK(size == expected_size && image && memcmp(image, expected, size) == 0);
    free(image);
}

static void test_resume_is_exact(void) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 80;
    pdef.seed = 3;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    wdef.mu_r = 0.1;
    wdef.overlap_relaxation = 0.01; /* saved and restored with the rest of the definition */
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    if (!world) return;
    rcdShearDef sdef = rcdDefaultShearDef();
    sdef.inertial_number = 1e-2;
    sdef.strain = 0.1;
    sdef.mean_diameter = rep.mean_diameter;
    sdef.observe_interval = 50;
    rcdShearState state;
    CHECK_OK(rcdShear_Start(world, &sdef, &state));
    /* Saved inside the steady-state window, so its sums are carried too. */
    Saver saver = {.save_at = 9, .state = &state};
    rcdShearSummary full;
    CHECK_OK(rcdShear_Continue(world, &sdef, &state, observe, &saver, &full));
    CHECK(saver.image != NULL);
    CHECK(saver.saved_state.strain > (1.0 - sdef.steady_fraction) * sdef.strain);
    CHECK(saver.saved_state.strain < sdef.strain);

    rcdWorld *restored = NULL;
    CHECK_OK(rcdWorld_CreateFromState(saver.image, saver.size, &restored));
    if (restored) {
        rcdShearState resumed_state = saver.saved_state;
        rcdShearSummary resumed;
        CHECK_OK(rcdShear_Continue(restored, &sdef, &resumed_state, NULL, NULL, &resumed));
        CHECK(same_disks(world, restored));
        const rcdWallState wa = rcdWorld_GetWallState(world), wb = rcdWorld_GetWallState(restored);
        CHECK(memcmp(&wa, &wb, sizeof wa) == 0);
        const rcdCounters ca = rcdWorld_GetCounters(world), cb = rcdWorld_GetCounters(restored);
        CHECK(memcmp(&ca, &cb, sizeof ca) == 0);
        CHECK(same_summary(&full, &resumed));
        CHECK(rcdWorld_GetTime(world) == rcdWorld_GetTime(restored));
        printf("resumed at strain %.4f of %.4f: %lld steps, identical end state\n", saver.saved_state.strain,
               full.strain, (long long)full.steps);
        rcdWorld_Destroy(restored);
    }

    /* The image of a restored world is the image it came from. */
    rcdWorld *again = NULL;
    CHECK_OK(rcdWorld_CreateFromState(saver.image, saver.size, &again));
    check_saves_as(again, saver.image, saver.size);
    rcdWorld_Destroy(again);

    /* The header names the format; an image of another format is refused
     * but still named, and what is no image has none. */
    CHECK(rcdWorld_GetStateVersion(saver.image, saver.size) == RCD_WORLD_STATE_VERSION);
    CHECK(rcdWorld_GetStateVersion(saver.image, 15) == -1);
    CHECK(rcdWorld_GetStateVersion(NULL, 0) == -1);
    {
        uint8_t *older = malloc(saver.size);
        if (older) {
            memcpy(older, saver.image, saver.size);
            const int64_t version = RCD_WORLD_STATE_OLDEST_VERSION - 1;
            memcpy(older + 8, &version, sizeof version);
            CHECK(rcdWorld_GetStateVersion(older, saver.size) == RCD_WORLD_STATE_OLDEST_VERSION - 1);
            rcdWorld *w = NULL;
            CHECK(rcdWorld_CreateFromState(older, saver.size, &w) == RCD_ERR_INVALID_ARGUMENT && w == NULL);
            older[0] ^= 1;
            CHECK(rcdWorld_GetStateVersion(older, saver.size) == -1);
            free(older);
        }
    }

    /* Older images: version 3 lacks the lever and the overlap relaxation
     * with its slop (the 8, 16 and 24 bytes after the header, 16 doubles and
     * 7 integers), version 4 the relaxation and slop. Each, re-sealed with
     * its checksum, is read as it ran (lever R_i + R_j, relaxation off) and
     * saved again as this version's image with those values; a lever out of
     * range is refused. */
    {
        enum { LEVER_OFFSET = 8 + 8 + 16 * 8 + 7 * 8, RELAXATION_OFFSET = LEVER_OFFSET + 8 };
        uint8_t *expected = malloc(saver.size);
        if (expected) {
            memcpy(expected, saver.image, saver.size);
            const int64_t lever = RCD_LEVER_SUM;
            const double relaxation = 0.0, slop = rcdDefaultWorldDef().overlap_slop;
            memcpy(expected + LEVER_OFFSET, &lever, 8);
            memcpy(expected + RELAXATION_OFFSET, &relaxation, 8);
            memcpy(expected + RELAXATION_OFFSET + 8, &slop, 8);
            const uint64_t sum = rcdBytes_Checksum(expected, saver.size - 8);
            memcpy(expected + saver.size - 8, &sum, 8);
        }
        for (int64_t version = 3; version <= 4 && expected; version++) {
            const size_t missing = version == 3 ? 24 : 16, kept = version == 3 ? LEVER_OFFSET : RELAXATION_OFFSET;
            uint8_t *old = malloc(saver.size);
            if (!old) continue;
            memcpy(old, saver.image, kept);
            memcpy(old + kept, saver.image + kept + missing, saver.size - kept - missing);
            memcpy(old + 8, &version, sizeof version);
            const size_t size = saver.size - missing;
            const uint64_t sum = rcdBytes_Checksum(old, size - 8);
            memcpy(old + size - 8, &sum, 8);
            rcdWorld *w = NULL;
            CHECK_OK(rcdWorld_CreateFromState(old, size, &w));
            if (w) {
                CHECK(rcdWorld_GetDef(w)->rolling_lever == RCD_LEVER_SUM);
                CHECK(rcdWorld_GetDef(w)->overlap_relaxation == 0.0);
            }
            check_saves_as(w, expected, saver.size);
            rcdWorld_Destroy(w);
            free(old);
        }
        free(expected);
        uint8_t *bad = malloc(saver.size);
        if (bad) {
            memcpy(bad, saver.image, saver.size);
            int64_t lever;
            memcpy(&lever, bad + LEVER_OFFSET, sizeof lever);
            CHECK(lever == RCD_LEVER_SUM);
            lever = 3;
            memcpy(bad + LEVER_OFFSET, &lever, sizeof lever);
            const uint64_t sum = rcdBytes_Checksum(bad, saver.size - 8);
            memcpy(bad + saver.size - 8, &sum, 8);
            rcdWorld *w = NULL;
            CHECK(rcdWorld_CreateFromState(bad, saver.size, &w) == RCD_ERR_INVALID_ARGUMENT && w == NULL);
            free(bad);
        }
    }

    /* Every truncation and a flipped byte at many offsets are refused. */
    int accepted = 0;
    for (size_t cut = 0; cut < saver.size; cut += 1 + cut / 64) {
        rcdWorld *w = NULL;
        if (rcdWorld_CreateFromState(saver.image, cut, &w) == RCD_OK) accepted++;
        CHECK(w == NULL);
        rcdWorld_Destroy(w);
    }
    CHECK(accepted == 0);
    uint8_t *copy = malloc(saver.size);
    if (copy) {
        for (size_t offset = 0; offset < saver.size; offset += 1 + offset / 32) {
            memcpy(copy, saver.image, saver.size);
            copy[offset] ^= 0x5a;
            rcdWorld *w = NULL;
            CHECK(rcdWorld_CreateFromState(copy, saver.size, &w) == RCD_ERR_INVALID_ARGUMENT);
            CHECK(w == NULL);
        }
        /* Tampered but re-sealed: a negative radius of the first disk (its
         * fourth value, after the header, definition, time, counters, walls,
         * flags and disk count) is caught by the content checks. */
        const size_t radius_offset = 8 + 8 + 26 * 8 + 8 + 5 * 8 + 10 * 8 + 2 * 8 + 8 + 3 * 8;
        memcpy(copy, saver.image, saver.size);
        double radius;
        memcpy(&radius, copy + radius_offset, sizeof radius);
        CHECK(radius > 0.1 && radius < 2.0);
        radius = -radius;
        memcpy(copy + radius_offset, &radius, sizeof radius);
        const uint64_t sum = rcdBytes_Checksum(copy, saver.size - 8);
        /* Fed in two pieces (as the run's config checksum reads a file), the
         * same FNV-1a; the known value of "a" pins the algorithm. */
        const size_t half = (saver.size - 8) / 2;
        CHECK(rcdBytes_ChecksumMore(rcdBytes_ChecksumMore(RCD_CHECKSUM_START, copy, half), copy + half,
                                    saver.size - 8 - half) == sum);
        CHECK(rcdBytes_Checksum((const uint8_t *)"a", 1) == UINT64_C(0xaf63dc4c8601ec8c));
        memcpy(copy + saver.size - 8, &sum, 8);
        rcdWorld *w = NULL;
        CHECK(rcdWorld_CreateFromState(copy, saver.size, &w) == RCD_ERR_INVALID_ARGUMENT);
        CHECK(w == NULL);
        free(copy);
    }
    free(saver.image);
    rcdWorld_Destroy(world);
}

/* The narrowest box rcdWorld_AddDisk allows (2 (2 R_max + alert) = L)
 * must come back from its image: the loader once asked for 2 (4 R_max +
 * alert), so a run of a few dozen disks in the default box could not be
 * restored (found by rollcd_frozen_step's test). A box a hair narrower is
 * refused by AddDisk, so this is the limit itself; the loader's side of a
 * narrower box would need a crafted image and is not tested here. */
static void test_narrowest_box_restores(void) {
    rcdWorldDef def = rcdDefaultWorldDef();
    const double radius = 1.0;
    def.box_width = 2.0 * (2.0 * radius + def.alert_distance);
    def.top_wall_enabled = false;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    rcdDiskDef disk = rcdDefaultDiskDef();
    disk.radius = radius;
    disk.x = 0.5 * def.box_width;
    disk.y = 2.0;
    CHECK_OK(rcdWorld_AddDisk(world, &disk, NULL));
    CHECK_OK(rcdWorld_Step(world, NULL));
    uint8_t *image = NULL;
    size_t size = 0;
    CHECK_OK(rcdWorld_SaveState(world, &image, &size));
    rcdWorld *restored = NULL;
    CHECK_OK(rcdWorld_CreateFromState(image, size, &restored));
    CHECK(restored && same_disks(world, restored));
    free(image);
    rcdWorld_Destroy(restored);
    rcdWorld_Destroy(world);

    def.box_width *= 1.0 - 1e-9;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    CHECK(rcdWorld_AddDisk(world, &disk, NULL) == RCD_ERR_INVALID_ARGUMENT);
    rcdWorld_Destroy(world);
}

int main(void) {
    test_resume_is_exact();
    test_narrowest_box_restores();
    return check_report("test_world_state");
}
