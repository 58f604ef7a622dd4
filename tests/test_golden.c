/* The golden run: the quick test (examples/quick.ini) over its first
 * gamma = 0.2, pinned to the last bit. Its steps, sweeps, final state (every
 * disk's position, angle and velocities, every contact's forces, the walls)
 * and the measures of its last snapshot (mu*, the wall ratio's steady mean)
 * must equal tests/data/golden.txt, so that a change meant to leave the bits
 * alone (a refactoring, a faster kernel) is proved to, and a change of bits
 * is seen. The checksum is FNV-1a over the values, not over the engine's
 * state image, so that a new image layout alone does not change it.
 *
 * After a deliberate change of bits, rewrite the file and say why in the
 * commit, from the source folder:  ROLLCD_GOLDEN_UPDATE=1 ./build/test_golden
 * (ctest passes the source folder as ROLLCD_SOURCE_DIR; else it is "."). */
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rollcd/analysis.h"
#include "rollcd/config.h"
#include "util/byte_image.h"

enum { LINE = 256 };

static uint64_t hash_doubles(uint64_t hash, const double *values, size_t count) {
    return rcdBytes_ChecksumMore(hash, (const uint8_t *)values, count * sizeof *values);
}

typedef struct Golden {
    char lines[12][LINE];
    int count;
} Golden;

static void add(Golden *g, const char *format, ...) __attribute__((format(printf, 2, 3)));
static void add(Golden *g, const char *format, ...) {
    va_list args;
    va_start(args, format);
    vsnprintf(g->lines[g->count++], LINE, format, args);
    va_end(args);
}

static int run(const char *source, Golden *g) {
    char path[4096], message[512];
    snprintf(path, sizeof path, "%s/examples/quick.ini", source);
    rcdConfig config = rcdDefaultConfig();
    if (rcdConfig_LoadFile(&config, path, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "test_golden: %s\n", message);
        return 1;
    }
    config.shear.strain = 0.2;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&config.packing, config.world, &world, &rep));
    if (!world) return 1;
    config.shear.mean_diameter = rep.mean_diameter;
    rcdShearSummary sum;
    CHECK_OK(rcdShear_Run(world, &config.shear, NULL, NULL, &sum));

    const int n = rcdWorld_GetDiskCount(world), m = rcdWorld_GetContactCount(world);
    rcdDiskState *disks = malloc((size_t)n * sizeof *disks);
    rcdContactData *contacts = malloc((size_t)(m > 0 ? m : 1) * sizeof *contacts);
    if (!disks || !contacts) return 1;
    rcdWorld_GetDisks(world, 0, n, disks);
    rcdWorld_GetContacts(world, 0, m, contacts);
    uint64_t hash = RCD_CHECKSUM_START;
    for (int k = 0; k < n; k++) {
        const rcdDiskState *d = &disks[k];
        const double v[] = {d->x, d->y, d->angle, d->velocity_x, d->velocity_y, d->angular_velocity};
        hash = hash_doubles(hash, v, 6);
    }
    for (int c = 0; c < m; c++) {
        const rcdContactData *k = &contacts[c];
        const double v[] = {(double)k->body_i, (double)k->body_j, k->normal_force, k->tangential_force,
                            k->rolling_torque};
        hash = hash_doubles(hash, v, 5);
    }
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const double w[] = {walls.top_y, walls.top_velocity_y, walls.top_x_displacement, walls.top_force_x,
                        walls.top_force_y, walls.bottom_force_x, walls.bottom_force_y};
    hash = hash_doubles(hash, w, 7);

    const rcdFrame frame = {disks, n, contacts, m, config.world.box_width, walls.bottom_y, walls.top_y};
    const rcdAnalysisDef adef = rcdAnalysisDef_FromWorldDef(rcdWorld_GetDef(world));
    rcdSnapshotMeasures measures;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &adef, &measures));
    const rcdCounters counters = rcdWorld_GetCounters(world);
    add(g, "steps %lld", (long long)sum.steps);
    add(g, "sweeps %lld", (long long)counters.sweeps);
    add(g, "contacts %d", m);
    add(g, "state_checksum %016llx", (unsigned long long)hash);
    add(g, "mu_star_last %.17g", measures.mu_star);
    add(g, "wall_ratio_mean %.17g", sum.wall_ratio_mean);
    add(g, "max_overlap %.17g", sum.max_overlap);
    add(g, "max_residual %.17g", sum.max_residual);
    free(disks);
    free(contacts);
    rcdWorld_Destroy(world);
    return 0;
}

int main(void) {
    const char *source = getenv("ROLLCD_SOURCE_DIR");
    if (!source) source = ".";
    Golden now = {0};
    if (run(source, &now) != 0) return check_report("test_golden");
    char path[4096];
    snprintf(path, sizeof path, "%s/tests/data/golden.txt", source);
    for (int k = 0; k < now.count; k++) printf("%s\n", now.lines[k]);
    if (getenv("ROLLCD_GOLDEN_UPDATE")) {
        FILE *f = fopen(path, "w");
        CHECK(f != NULL);
        if (f) {
            fprintf(f, "# The golden run (tests/test_golden.c): examples/quick.ini to gamma = 0.2.\n"
                       "# Rewritten only for a deliberate change of bits: ROLLCD_GOLDEN_UPDATE=1 ./build/test_golden\n");
            for (int k = 0; k < now.count; k++) fprintf(f, "%s\n", now.lines[k]);
            CHECK(fclose(f) == 0);
        }
        printf("test_golden: wrote %s\n", path);
        return check_report("test_golden");
    }
    FILE *f = fopen(path, "r");
    CHECK(f != NULL);
    if (!f) return check_report("test_golden");
    char line[LINE];
    int k = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#') continue;
        line[strcspn(line, "\n")] = '\0';
        const bool same = k < now.count && strcmp(line, now.lines[k]) == 0;
        if (!same) fprintf(stderr, "golden: expected '%s', got '%s'\n", line, k < now.count ? now.lines[k] : "");
        CHECK(same);
        k++;
    }
    fclose(f);
    CHECK(k == now.count);
    return check_report("test_golden");
}
