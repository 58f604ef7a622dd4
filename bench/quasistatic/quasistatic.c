/* The quasi-static benchmark: steady shear at the article's inertial number
 * I = 1e-4, where a step needs 10-40 sweeps and the stages around the
 * sweeps weigh as much as the sweeps do.
 *
 *   rollcd_bench_quasistatic prepare --disks N [--seed S] -o STATE
 *       deposits and settles N disks under sigma = 1 (the lab's protocol,
 *       timed: settling is part of an article case), shears them at
 *       I = 1e-3 to gamma = 0.2 (the steady state, reached at a tenth of the
 *       cost at 1e-4) and then at I = 1e-4 for gamma = 0.01 (the change of
 *       rate), and writes the world's state image to STATE and what the
 *       preparation measured to STATE.txt.
 *   rollcd_bench_quasistatic measure --state STATE [--steps K] [--windows W]
 *       [--threads T] [--variant NAME] [--label TEXT] [--csv FILE]
 *       shears the prepared state at I = 1e-4 for W windows (default 1) of
 *       K steps (default 2000), one after the other, and prints for each
 *       window, per step: sweeps, the wall time by stage (rcdStepStats), the
 *       measurements the shear command takes at its default interval
 *       (output.sample_strain = 0.01, amortised over the steps between two),
 *       the memory, and the projected cost of one article case: settling
 *       plus 5e6 steps (gamma = 5 at dt = 0.01).
 *
 * The sample is the article's: sizes 0.6-2.4 d uniform by volume fraction,
 * box width 100 <d> sqrt(N / 7500), mu_s = 0.4, mu_r = 0.3 (the LAMMPS
 * comparison's pair), walls with coefficients 10 (the study's), dt = 0.01,
 * the default solver. The state image is the engine's (rcdWorld_SaveState):
 * a run from it steps bit for bit as the preparing run would have, on the
 * same build; a new image format needs a new `prepare`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rollcd/analysis.h"
#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

enum { ARTICLE_CASE_STEPS = 5000000 };
static const double QUASI_STATIC_I = 1e-4, SAMPLE_STRAIN = 0.01;

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int usage(void) {
    fprintf(stderr, "usage: rollcd_bench_quasistatic prepare --disks N [--seed S] -o STATE\n"
                    "       rollcd_bench_quasistatic measure --state STATE [--steps K] [--windows W] "
                    "[--threads T] [--variant NAME] [--label TEXT] [--csv FILE]\n");
    return 2;
}

static double mean_diameter(const rcdWorld *world) {
    const int n = rcdWorld_GetDiskCount(world);
    double sum = 0.0;
    for (int k = 0; k < n; k++) {
        rcdDiskState d;
        rcdWorld_GetDisks(world, k, 1, &d);
        sum += 2.0 * d.radius;
    }
    return sum / n;
}

static int shear_to(rcdWorld *world, double inertial_number, double strain, double diameter) {
    rcdShearDef def = rcdDefaultShearDef();
    def.inertial_number = inertial_number;
    def.strain = strain;
    def.mean_diameter = diameter;
    rcdShearSummary sum;
    const rcdStatus status = rcdShear_Run(world, &def, NULL, NULL, &sum);
    if (status != RCD_OK) {
        fprintf(stderr, "prepare: shear at I = %g failed: %s\n", inertial_number, rcdStatus_String(status));
        return 1;
    }
    printf("sheared at I = %g to gamma = %g: %lld steps, %.1f sweeps a step, mu_wall = %.4f\n", inertial_number,
           strain, (long long)sum.steps, sum.sweeps_mean, sum.wall_ratio_mean);
    return 0;
}

static int prepare(int disks, uint64_t seed, const char *out) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = disks;
    pdef.seed = seed;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    wdef.mu_r = 0.3;
    wdef.wall_mu_s = wdef.wall_mu_r = 10.0;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    const double t0 = now_seconds();
    rcdStatus status = rcdPacking_Create(&pdef, wdef, &world, &rep);
    const double settle_seconds = now_seconds() - t0;
    if (status != RCD_OK) {
        fprintf(stderr, "prepare: packing failed: %s\n", rcdStatus_String(status));
        return 1;
    }
    printf("settled %d disks in %d steps, %.1f s (settled: %s)\n", disks, rep.settle_steps, settle_seconds,
           rep.settled ? "yes" : "no");
    if (shear_to(world, 1e-3, 0.2, rep.mean_diameter) || shear_to(world, QUASI_STATIC_I, 0.01, rep.mean_diameter)) {
        rcdWorld_Destroy(world);
        return 1;
    }
    uint8_t *image = NULL;
    size_t size = 0;
    status = rcdWorld_SaveState(world, &image, &size);
    rcdWorld_Destroy(world);
    FILE *f = status == RCD_OK ? fopen(out, "wb") : NULL;
    const bool written = f && fwrite(image, 1, size, f) == size;
    free(image);
    if (!f || fclose(f) != 0 || !written) {
        fprintf(stderr, "prepare: cannot write %s\n", out);
        return 1;
    }
    char info[4096];
    snprintf(info, sizeof info, "%s.txt", out);
    f = fopen(info, "w");
    if (!f) {
        fprintf(stderr, "prepare: cannot write %s\n", info);
        return 1;
    }
    fprintf(f, "disks = %d\nseed = %llu\nmean_diameter = %.17g\nsettle_steps = %d\nsettle_seconds = %.3f\n"
               "settled = %d\n",
            disks, (unsigned long long)seed, rep.mean_diameter, rep.settle_steps, settle_seconds, rep.settled ? 1 : 0);
    if (fclose(f) != 0) {
        fprintf(stderr, "prepare: cannot write %s\n", info);
        return 1;
    }
    return 0;
}

static double info_value(const char *state, const char *key) {
    char path[4096], line[256];
    snprintf(path, sizeof path, "%s.txt", state);
    FILE *f = fopen(path, "r");
    double value = NAN;
    if (!f) return value;
    const size_t length = strlen(key);
    while (fgets(line, sizeof line, f))
        if (strncmp(line, key, length) == 0 && line[length] == ' ') value = strtod(strchr(line, '=') + 1, NULL);
    fclose(f);
    return value;
}

/* One measurement as the shear command takes it: the frame read from the
 * world, then every scalar of the snapshot. */
static double measurement_seconds(const rcdWorld *world) {
    const double t0 = now_seconds();
    const int n = rcdWorld_GetDiskCount(world), m = rcdWorld_GetContactCount(world);
    rcdDiskState *disks = malloc((size_t)n * sizeof *disks);
    rcdContactData *contacts = malloc((size_t)(m > 0 ? m : 1) * sizeof *contacts);
    if (!disks || !contacts) {
        free(disks);
        free(contacts);
        return NAN;
    }
    rcdWorld_GetDisks(world, 0, n, disks);
    rcdWorld_GetContacts(world, 0, m, contacts);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const rcdFrame frame = {disks, n, contacts, m, rcdWorld_GetDef(world)->box_width, walls.bottom_y, walls.top_y};
    const rcdAnalysisDef def = rcdAnalysisDef_FromWorldDef(rcdWorld_GetDef(world));
    rcdSnapshotMeasures measures;
    const rcdStatus status = rcdAnalysis_MeasureSnapshot(&frame, &def, &measures);
    free(disks);
    free(contacts);
    return status == RCD_OK ? now_seconds() - t0 : NAN;
}

typedef struct Stages {
    double detect, build, solve, closing, residual, integrate;
} Stages;

/* The world of a state image; NULL (after saying why) when there is none. */
static rcdWorld *load_world(const char *state) {
    FILE *f = fopen(state, "rb");
    if (!f) {
        fprintf(stderr, "measure: cannot open %s (make it with 'prepare')\n", state);
        return NULL;
    }
    long size = -1;
    if (fseek(f, 0, SEEK_END) == 0) size = ftell(f);
    uint8_t *image = size > 0 ? malloc((size_t)size) : NULL;
    const bool read = image && fseek(f, 0, SEEK_SET) == 0 && fread(image, 1, (size_t)size, f) == (size_t)size;
    fclose(f);
    rcdWorld *world = NULL;
    if (!read) fprintf(stderr, "measure: cannot read %s\n", state);
    else if (rcdWorld_CreateFromState(image, (size_t)size, &world) != RCD_OK)
        fprintf(stderr, "measure: %s is not a state image of this build (run 'prepare' again)\n", state);
    free(image);
    return world;
}

/* The windows of one run from a loaded world (the caller destroys it). */
static int measure_world(rcdWorld *world, const char *state, int steps, int windows, int threads,
                         const char *variant_name, const char *label, const char *csv_path) {
    rcdSolverVariant variant = rcdWorld_GetDef(world)->solver_variant;
    if (variant_name && !rcdSolverVariant_FromString(variant_name, &variant)) {
        fprintf(stderr, "measure: unknown variant '%s'\n", variant_name);
        return 2;
    }
    if (rcdWorld_SetSolverVariant(world, variant, threads) != RCD_OK) {
        fprintf(stderr, "measure: variant or threads refused\n");
        return 2;
    }
    const double diameter = mean_diameter(world);
    const double settle_seconds = info_value(state, "settle_seconds");
    rcdShearDef def = rcdDefaultShearDef();
    def.inertial_number = QUASI_STATIC_I;
    def.mean_diameter = diameter;
    rcdShearState shear;
    if (rcdShear_Start(world, &def, &shear) != RCD_OK) {
        fprintf(stderr, "measure: the state has no top wall to drive\n");
        return 2;
    }
    /* The drive is set from the height now, within a fraction of a percent
     * of the preparing run's: the flow goes on at I = 1e-4. */
    const char *header = "label,window,disks,variant,threads,steps,contacts,sweeps_per_step,closing_rounds_per_step,"
                         "nonconverged_fraction,step_ms,detect_ms,build_ms,solve_ms,closing_ms,residual_ms,"
                         "integrate_ms,other_ms,measure_ms,memory_bytes,max_overlap_d,settle_s,article_case_h";
    FILE *csv = NULL;
    if (csv_path) {
        csv = fopen(csv_path, "a");
        if (!csv) {
            fprintf(stderr, "measure: cannot open %s\n", csv_path);
            return 1;
        }
        if (ftell(csv) == 0) fprintf(csv, "%s\n", header);
    }
    printf("%s\n", header);
    /* The shear command measures every sample_strain, i.e. every this many
     * steps at I = 1e-4: the cost of one measurement spread over them. */
    const double steps_per_measurement =
        SAMPLE_STRAIN / (QUASI_STATIC_I / diameter * rcdWorld_GetDef(world)->time_step);
    for (int window = 0; window < windows; window++) {
        const rcdCounters c0 = rcdWorld_GetCounters(world);
        Stages t = {0};
        double max_overlap = 0.0, contacts = 0.0;
        int64_t rounds = 0;
        const double t0 = now_seconds();
        for (int k = 0; k < steps; k++) {
            rcdStepStats st;
            const rcdStatus status = rcdWorld_Step(world, &st);
            if (status != RCD_OK) {
                fprintf(stderr, "measure: step %d failed: %s\n", k, rcdStatus_String(status));
                if (csv) fclose(csv);
                return 1;
            }
            t.detect += st.detect_seconds;
            t.build += st.build_seconds;
            t.solve += st.solve_seconds;
            t.closing += st.closing_seconds;
            t.residual += st.residual_seconds;
            t.integrate += st.integrate_seconds;
            rounds += st.contact_rounds;
            contacts += st.contact_count;
            max_overlap = fmax(max_overlap, st.max_overlap);
        }
        const double total = now_seconds() - t0;
        const rcdCounters c1 = rcdWorld_GetCounters(world);
        const double measure_per_step = measurement_seconds(world) / steps_per_measurement;
        const double step_seconds = total / steps + measure_per_step;
        const double sweeps = (double)(c1.sweeps - c0.sweeps) / steps;
        const double nonconverged = (double)(c1.nonconverged_steps - c0.nonconverged_steps) / steps;
        const double hours = (settle_seconds + ARTICLE_CASE_STEPS * step_seconds) / 3600.0;
        const double other = total - (t.detect + t.build + t.solve + t.closing + t.residual + t.integrate);
        char row[1024];
        snprintf(row, sizeof row,
                 "%s,%d,%d,%s,%d,%d,%.1f,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%zu,%.3e,"
                 "%.1f,%.2f",
                 label, window, rcdWorld_GetDiskCount(world), rcdSolverVariant_String(variant), threads, steps,
                 contacts / steps, sweeps, (double)rounds / steps, nonconverged, 1e3 * step_seconds,
                 1e3 * t.detect / steps, 1e3 * t.build / steps, 1e3 * t.solve / steps, 1e3 * t.closing / steps,
                 1e3 * t.residual / steps, 1e3 * t.integrate / steps, 1e3 * other / steps, 1e3 * measure_per_step,
                 rcdWorld_GetMemoryBytes(world), max_overlap / diameter, settle_seconds, hours);
        printf("%s\n", row);
        fflush(stdout);
        if (csv) {
            fprintf(csv, "%s\n", row);
            fflush(csv);
        }
    }
    if (csv && fclose(csv) != 0) {
        fprintf(stderr, "measure: cannot write %s\n", csv_path);
        return 1;
    }
    return 0;
}

static int measure(const char *state, int steps, int windows, int threads, const char *variant_name, const char *label,
                   const char *csv_path) {
    rcdWorld *world = load_world(state);
    if (!world) return 2;
    const int status = measure_world(world, state, steps, windows, threads, variant_name, label, csv_path);
    rcdWorld_Destroy(world);
    return status;
}

int main(int argc, char **argv) {
    if (argc < 2) return usage();
    setvbuf(stdout, NULL, _IOLBF, 0); /* progress of a long prepare, also into a file */
    const char *mode = argv[1], *out = NULL, *state = NULL, *variant = NULL, *label = "run", *csv = NULL;
    int disks = 0, steps = 2000, windows = 1, threads = 1;
    uint64_t seed = 1;
    for (int a = 2; a < argc; a++) {
        if (a + 1 >= argc) return usage();
        const char *opt = argv[a], *val = argv[++a];
        if (strcmp(opt, "--disks") == 0) disks = atoi(val);
        else if (strcmp(opt, "--seed") == 0) seed = strtoull(val, NULL, 10);
        else if (strcmp(opt, "-o") == 0) out = val;
        else if (strcmp(opt, "--state") == 0) state = val;
        else if (strcmp(opt, "--steps") == 0) steps = atoi(val);
        else if (strcmp(opt, "--windows") == 0) windows = atoi(val);
        else if (strcmp(opt, "--threads") == 0) threads = atoi(val);
        else if (strcmp(opt, "--variant") == 0) variant = val;
        else if (strcmp(opt, "--label") == 0) label = val;
        else if (strcmp(opt, "--csv") == 0) csv = val;
        else return usage();
    }
    if (strcmp(mode, "prepare") == 0) return disks > 0 && out ? prepare(disks, seed, out) : usage();
    if (strcmp(mode, "measure") == 0)
        return state && steps > 0 && windows > 0 && threads >= 0
                   ? measure(state, steps, windows, threads, variant, label, csv)
                   : usage();
    return usage();
}
