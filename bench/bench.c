/* rollcd benchmark: named scenes, repeat counts, CSV output.
 *
 *   rollcd_bench [--scene NAME]... [--repeat R] [--steps K] [--csv FILE]
 *                [--solver serial|coloured|accelerated|coloured-accelerated] [--threads N]
 *                [--settle-steps K] [--startup-steps K]
 *
 * A scene builds a polydisperse packing (geometric deposition, then settling
 * under sigma = 1 with the lab's protocol, capped at a number of steps for
 * the large scenes; whether it met the settling criterion is in the CSV) and
 * then measures two workloads on it, each R times K steps:
 *   cold   the packing at rest, every step solved without warm start: the
 *          full static contact problem from zero impulses;
 *   shear  the top wall driven at the inertial number I = 1e-3 with warm
 *          start: the shear laboratory's workload.
 * Per repeat: solver time per step, broad-phase time per step, sweeps per
 * step, NLGS contact updates per second (contacts times sweeps, those left
 * alone as open included, / solver time). The
 * CSV has one row per scene and workload with the minimum and median over
 * repeats, and the solver variant and thread count it ran with. The packing
 * is always settled with the serial solver, so that every variant is
 * measured on the same sample. --settle-steps and --startup-steps replace
 * every chosen scene's caps on settling and on the shear start-up: a run
 * under valgrind (cache simulation) cannot afford the scenes' own. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>

#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

/* Settling a large packing to rest takes far more steps than a benchmark
 * can afford (NLGS needs many sweeps on tall packings), so the large scenes
 * cap it: they measure a loaded, nearly settled packing, flagged settled=0
 * in the CSV. A loose tolerance would be faster but lets overlaps drift. */
typedef struct Scene {
    const char *name;
    int disks;
    double mu_s, mu_r;
    int settle_max_steps;
    int startup_steps; /* sheared before the shear workload is measured */
    bool on_request;   /* left out of the default "every scene" */
} Scene;

/* packing_100k shows the cost per update at 10^5 disks (issue 5 asks for
 * 10^3 to 10^5): each of its steps costs about 10^8 updates, so it settles
 * and starts up for fewer steps, and runs only when named. */
static const Scene scenes[] = {
    {"packing_1k", 1000, 0.4, 0.1, 30000, 100, false},
    {"packing_10k", 10000, 0.4, 0.1, 300, 100, false},
    {"packing_50k", 50000, 0.4, 0.1, 150, 100, false},
    {"packing_1k_frictionless", 1000, 0.0, 0.0, 30000, 100, false},
    {"packing_100k", 100000, 0.4, 0.1, 30, 10, true},
};
enum { SCENE_COUNT = sizeof scenes / sizeof scenes[0] };

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int compare_doubles(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Minimum and median of v (sorted in place). */
static void summarise(double *v, int n, double *min, double *med) {
    qsort(v, (size_t)n, sizeof *v, compare_doubles);
    *min = v[0];
    *med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct Samples {
    double *rate, *solver, *broad, *sweeps;
} Samples;

/* The solver a run measures with. */
typedef struct SolverChoice {
    rcdSolverVariant variant;
    int threads; /* as asked (0: OpenMP's default) */
} SolverChoice;

static int measure(rcdWorld *world, const Scene *scene, const rcdPackingReport *rep, const char *workload,
                   const SolverChoice *solver_choice, int repeat, int steps, double build_seconds, FILE *csv) {
    Samples s = {calloc((size_t)repeat, sizeof(double)), calloc((size_t)repeat, sizeof(double)),
                 calloc((size_t)repeat, sizeof(double)), calloc((size_t)repeat, sizeof(double))};
    if (!s.rate || !s.solver || !s.broad || !s.sweeps) {
        fprintf(stderr, "bench: out of memory\n");
        return 1;
    }
    double contacts = 0.0, max_overlap = 0.0;
    int64_t nonconverged = 0;
    for (int r = 0; r < repeat; r++) {
        const rcdCounters c0 = rcdWorld_GetCounters(world);
        double solver = 0.0, broad = 0.0;
        for (int k = 0; k < steps; k++) {
            rcdStepStats st;
            rcdStatus status = rcdWorld_Step(world, &st);
            if (status != RCD_OK) {
                fprintf(stderr, "bench: scene %s: step failed: %s\n", scene->name, rcdStatus_String(status));
                return 1;
            }
            solver += st.solver_seconds;
            broad += st.broad_phase_seconds;
            contacts = st.contact_count;
            max_overlap = fmax(max_overlap, st.max_overlap);
        }
        const rcdCounters c1 = rcdWorld_GetCounters(world);
        s.rate[r] = (double)(c1.contact_updates - c0.contact_updates) / solver;
        s.solver[r] = solver / steps;
        s.broad[r] = broad / steps;
        s.sweeps[r] = (double)(c1.sweeps - c0.sweeps) / steps;
        nonconverged += c1.nonconverged_steps - c0.nonconverged_steps;
    }
    double rate_min, rate_med, solver_min, solver_med, broad_min, broad_med, sweeps_min, sweeps_med;
    summarise(s.rate, repeat, &rate_min, &rate_med);
    summarise(s.solver, repeat, &solver_min, &solver_med);
    summarise(s.broad, repeat, &broad_min, &broad_med);
    summarise(s.sweeps, repeat, &sweeps_min, &sweeps_med);
    const double bytes_per_disk = (double)rcdWorld_GetMemoryBytes(world) / scene->disks;
    /* The last step's contact states: a contact at a bound costs the local
     * solver a search over the box's edges, a stuck one a single 2x2 solve,
     * so the mix is part of what an update costs; a contact enforced but
     * carrying nothing is left alone by the sweeps while it stays open
     * (contact_kernel.h, row_stays_open; contact_kernel_wide.c,
     * group_stays_open). */
    double sliding_fraction = NAN, rolling_fraction = NAN, unloaded_fraction = NAN;
    const int contact_count = (int)contacts;
    rcdContactData *data = contact_count > 0 ? malloc((size_t)contact_count * sizeof *data) : NULL;
    if (data) {
        const int got = rcdWorld_GetContacts(world, 0, contact_count, data);
        int sliding = 0, rolling = 0, unloaded = 0;
        for (int c = 0; c < got; c++) {
            const rcdContactData *d = &data[c];
            sliding += d->sliding;
            rolling += d->rolling;
            unloaded += d->normal_force == 0.0 && d->tangential_force == 0.0 && d->rolling_torque == 0.0;
        }
        if (got > 0) {
            sliding_fraction = (double)sliding / got;
            rolling_fraction = (double)rolling / got;
            unloaded_fraction = (double)unloaded / got;
        }
        free(data);
    }
    const char *variant = rcdSolverVariant_String(solver_choice->variant);
    printf("%-24s %-5s %s/%d N=%6d contacts/disk=%.2f sweeps/step=%7.1f updates/s=%.3g solver=%.3g s/step "
           "broad=%.3g s/step %.0f B/disk sliding=%.3f rolling=%.3f unloaded=%.3f%s\n",
           scene->name, workload, variant, solver_choice->threads, scene->disks, contacts / scene->disks, sweeps_med,
           rate_med, solver_med, broad_med, bytes_per_disk, sliding_fraction, rolling_fraction, unloaded_fraction,
           rep->settled ? "" : " (settling capped)");
    fprintf(csv, "%s,%s,%s,%d,%d,%.0f,%d,%d,%.2f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.0f,%lld,%.3g,%.2f,%d,%d,%.4f,%.4f,%.4f\n",
            scene->name, workload, variant, solver_choice->threads, scene->disks, contacts, repeat, steps, sweeps_med,
            rate_med, rate_min, solver_min, solver_med, broad_min, broad_med, bytes_per_disk, (long long)nonconverged,
            max_overlap, build_seconds, rep->settle_steps, rep->settled ? 1 : 0, sliding_fraction, rolling_fraction,
            unloaded_fraction);
    fflush(csv);
    free(s.rate);
    free(s.solver);
    free(s.broad);
    free(s.sweeps);
    return 0;
}

static int run_scene(const Scene *scene, const SolverChoice *solver_choice, int repeat, int steps, FILE *csv) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = scene->disks;
    pdef.settle_max_steps = scene->settle_max_steps;
    /* At the solver's tolerance, as before the lab's default became 1e-5:
     * the samples stay those of the rows already recorded, and the serial
     * sweep at 1e-5 would take most of an hour to settle packing_1k. */
    pdef.settle_tolerance = 0.0;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = scene->mu_s;
    wdef.mu_r = scene->mu_r;
    /* Settled by the reference sweep whatever the default variant is, so
     * that the sample stays the same when a variant changes. */
    wdef.solver_variant = RCD_SOLVER_SERIAL;
    const double t0 = now_seconds();
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    rcdStatus status = rcdPacking_Create(&pdef, wdef, &world, &rep);
    if (status != RCD_OK) {
        fprintf(stderr, "bench: scene %s: packing failed: %s\n", scene->name, rcdStatus_String(status));
        return 1;
    }
    const double build_seconds = now_seconds() - t0;
    int failures = 0;
    if (rcdWorld_SetSolverVariant(world, solver_choice->variant, solver_choice->threads) != RCD_OK) {
        fprintf(stderr, "bench: scene %s: solver settings refused\n", scene->name);
        rcdWorld_Destroy(world);
        return 1;
    }
    rcdWorld_SetSolverSettings(world, wdef.tolerance, wdef.max_sweeps, false);
    failures += measure(world, scene, &rep, "cold", solver_choice, repeat, steps, build_seconds, csv);
    rcdWorld_SetSolverSettings(world, wdef.tolerance, wdef.max_sweeps, true);
    /* Shear rate from I = gamma_dot <d> / sqrt(sigma / rho). */
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const double inertial_number = 1e-3;
    const double shear_rate = inertial_number * sqrt(pdef.pressure) / rep.mean_diameter;
    rcdWorld_SetTopWallDrive(world, shear_rate * (walls.top_y - walls.bottom_y), -pdef.pressure * rep.box_width);
    for (int k = 0; k < scene->startup_steps; k++) rcdWorld_Step(world, NULL); /* leave the start-up transient */
    failures += measure(world, scene, &rep, "shear", solver_choice, repeat, steps, build_seconds, csv);
    rcdWorld_Destroy(world);
    return failures;
}

static void usage(FILE *out) {
    fprintf(out, "usage: rollcd_bench [--scene NAME]... [--repeat R] [--steps K] [--csv FILE]\n"
                 "                    [--solver serial|coloured|accelerated|coloured-accelerated]\n"
                 "                    [--threads N (0: OpenMP's default)] [--settle-steps K] [--startup-steps K]\n"
                 "scenes:");
    for (int s = 0; s < SCENE_COUNT; s++) fprintf(out, " %s", scenes[s].name);
    fprintf(out, "\n(default: every scene but packing_100k)\n");
}

int main(int argc, char **argv) {
    int repeat = 5, steps = 20;
    SolverChoice solver_choice = {RCD_SOLVER_SERIAL, 0};
    const char *csv_path = NULL;
    bool selected[SCENE_COUNT] = {false};
    bool any = false;
    int settle_steps = -1, startup_steps = -1; /* -1: the scene's own */
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--help") == 0 || strcmp(argv[a], "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (a + 1 >= argc) {
            fprintf(stderr, "bench: missing value for %s\n", argv[a]);
            return 2;
        }
        const char *opt = argv[a], *val = argv[++a];
        if (strcmp(opt, "--scene") == 0) {
            bool found = false;
            for (int s = 0; s < SCENE_COUNT; s++)
                if (strcmp(scenes[s].name, val) == 0) selected[s] = found = any = true;
            if (!found) {
                fprintf(stderr, "bench: unknown scene '%s'\n", val);
                usage(stderr);
                return 2;
            }
        } else if (strcmp(opt, "--repeat") == 0) {
            repeat = atoi(val);
        } else if (strcmp(opt, "--steps") == 0) {
            steps = atoi(val);
        } else if (strcmp(opt, "--csv") == 0) {
            csv_path = val;
        } else if (strcmp(opt, "--solver") == 0) {
            if (!rcdSolverVariant_FromString(val, &solver_choice.variant)) {
                fprintf(stderr, "bench: unknown solver '%s' (serial, coloured, accelerated or coloured-accelerated)\n", val);
                return 2;
            }
        } else if (strcmp(opt, "--settle-steps") == 0 || strcmp(opt, "--startup-steps") == 0) {
            char *end = NULL;
            const long count = strtol(val, &end, 10);
            if (end == val || *end != '\0' || count < 0 || count > 1000000) {
                fprintf(stderr, "bench: %s must be an integer from 0 to 1000000\n", opt);
                return 2;
            }
            if (strcmp(opt, "--settle-steps") == 0) settle_steps = (int)count;
            else startup_steps = (int)count;
        } else if (strcmp(opt, "--threads") == 0) {
            char *end = NULL;
            const long threads = strtol(val, &end, 10);
            if (end == val || *end != '\0' || threads < 0 || threads > RCD_SOLVER_MAX_THREADS) {
                fprintf(stderr, "bench: --threads must be an integer from 0 to %d\n", RCD_SOLVER_MAX_THREADS);
                return 2;
            }
            solver_choice.threads = (int)threads;
        } else {
            fprintf(stderr, "bench: unknown option %s\n", opt);
            return 2;
        }
    }
    if (repeat < 1 || steps < 1) {
        fprintf(stderr, "bench: --repeat and --steps must be positive integers\n");
        return 2;
    }
    FILE *csv = csv_path ? fopen(csv_path, "w") : stdout;
    if (!csv) {
        fprintf(stderr, "bench: cannot write %s\n", csv_path);
        return 2;
    }
    struct utsname host;
    if (uname(&host) == 0) fprintf(csv, "# machine: %s %s %s\n", host.nodename, host.sysname, host.machine);
    fprintf(csv, "scene,workload,solver,threads,disks,contacts,repeat,steps,sweeps_per_step,updates_per_s_median,updates_per_s_min,"
                 "solver_s_per_step_min,solver_s_per_step_median,broad_s_per_step_min,broad_s_per_step_median,"
                 "bytes_per_disk,nonconverged_steps,max_overlap,build_s,settle_steps,settled,sliding_fraction,"
                 "rolling_fraction,unloaded_fraction\n");
    int failures = 0;
    for (int s = 0; s < SCENE_COUNT; s++) {
        if (!(any ? selected[s] : !scenes[s].on_request)) continue;
        Scene scene = scenes[s];
        if (settle_steps >= 0) scene.settle_max_steps = settle_steps;
        if (startup_steps >= 0) scene.startup_steps = startup_steps;
        failures += run_scene(&scene, &solver_choice, repeat, steps, csv);
    }
    if (csv != stdout) fclose(csv);
    return failures ? 1 : 0;
}
