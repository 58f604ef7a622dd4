/* rollcd benchmark: named scenes, repeat counts, CSV output.
 *
 *   rollcd_bench [--scene NAME]... [--repeat R] [--steps K] [--csv FILE]
 *
 * A scene builds a settled polydisperse packing under pressure (not timed
 * in the solver figures; its build time is reported apart), then runs K
 * steps at rest R times. Per repeat we record the solver time per step, the
 * broad-phase time per step, sweeps per step and contact updates per second;
 * the CSV has one row per scene with the minimum and median over repeats. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>

#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

typedef struct Scene {
    const char *name;
    int disks;
    double mu_s, mu_r;
} Scene;

static const Scene scenes[] = {
    {"packing_1k", 1000, 0.4, 0.1},
    {"packing_10k", 10000, 0.4, 0.1},
    {"packing_50k", 50000, 0.4, 0.1},
    {"packing_1k_frictionless", 1000, 0.0, 0.0},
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

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, compare_doubles);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double minimum(const double *v, int n) {
    double m = INFINITY;
    for (int k = 0; k < n; k++) m = fmin(m, v[k]);
    return m;
}

static int run_scene(const Scene *scene, int repeat, int steps, FILE *csv) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = scene->disks;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = scene->mu_s;
    wdef.mu_r = scene->mu_r;
    const double t0 = now_seconds();
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    rcdStatus status = rcdPacking_Create(&pdef, wdef, &world, &rep);
    if (status != RCD_OK) {
        fprintf(stderr, "bench: scene %s: packing failed: %s\n", scene->name, rcdStatus_String(status));
        return 1;
    }
    const double build_seconds = now_seconds() - t0;
    double *updates_rate = calloc((size_t)repeat, sizeof(double));
    double *solver_step = calloc((size_t)repeat, sizeof(double));
    double *broad_step = calloc((size_t)repeat, sizeof(double));
    double *sweeps_step = calloc((size_t)repeat, sizeof(double));
    double *sweep_seconds = calloc((size_t)repeat, sizeof(double));
    if (!updates_rate || !solver_step || !broad_step || !sweeps_step || !sweep_seconds) {
        fprintf(stderr, "bench: out of memory\n");
        return 1;
    }
    double contacts = 0.0;
    for (int r = 0; r < repeat; r++) {
        const rcdCounters c0 = rcdWorld_GetCounters(world);
        double solver = 0.0, broad = 0.0;
        for (int s = 0; s < steps; s++) {
            rcdStepStats st;
            status = rcdWorld_Step(world, &st);
            if (status != RCD_OK) {
                fprintf(stderr, "bench: scene %s: step failed: %s\n", scene->name, rcdStatus_String(status));
                return 1;
            }
            solver += st.solver_seconds;
            broad += st.broad_phase_seconds;
            contacts = st.contact_count;
        }
        const rcdCounters c1 = rcdWorld_GetCounters(world);
        const double updates = (double)(c1.contact_updates - c0.contact_updates);
        const double sweeps = (double)(c1.sweeps - c0.sweeps);
        updates_rate[r] = updates / solver;
        solver_step[r] = solver / steps;
        broad_step[r] = broad / steps;
        sweeps_step[r] = sweeps / steps;
        sweep_seconds[r] = solver / sweeps;
    }
    const double memory_per_disk = (double)rcdWorld_GetMemoryBytes(world) / scene->disks;
    const double sweeps_mean = median(sweeps_step, repeat);
    double rates_sorted_min = minimum(updates_rate, repeat);
    double rates_median = median(updates_rate, repeat);
    double solver_min = minimum(solver_step, repeat), solver_median = median(solver_step, repeat);
    double broad_min = minimum(broad_step, repeat), broad_median = median(broad_step, repeat);
    double sweep_min = minimum(sweep_seconds, repeat), sweep_median = median(sweep_seconds, repeat);
    printf("%-26s N=%6d contacts=%7.0f sweeps/step=%6.1f  updates/s median %.3g (min %.3g)  "
           "solver %.3g s/step  broad %.3g s/step  %.0f B/disk  build %.1f s\n",
           scene->name, scene->disks, contacts, sweeps_mean, rates_median, rates_sorted_min, solver_median,
           broad_median, memory_per_disk, build_seconds);
    fprintf(csv,
            "%s,%d,%.0f,%d,%d,%.2f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.0f,%.3f,%d\n",
            scene->name, scene->disks, contacts, repeat, steps, sweeps_mean, rates_median, rates_sorted_min,
            solver_min, solver_median, broad_min, broad_median, sweep_min, sweep_median, memory_per_disk,
            build_seconds, rep.settle_steps);
    fflush(csv);
    free(updates_rate);
    free(solver_step);
    free(broad_step);
    free(sweeps_step);
    free(sweep_seconds);
    rcdWorld_Destroy(world);
    return 0;
}

static void usage(FILE *out) {
    fprintf(out, "usage: rollcd_bench [--scene NAME]... [--repeat R] [--steps K] [--csv FILE]\nscenes:");
    for (int s = 0; s < SCENE_COUNT; s++) fprintf(out, " %s", scenes[s].name);
    fprintf(out, "\n");
}

int main(int argc, char **argv) {
    int repeat = 5, steps = 20;
    const char *csv_path = NULL;
    bool selected[SCENE_COUNT] = {false};
    bool any = false;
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
    fprintf(csv, "scene,disks,contacts,repeat,steps,sweeps_per_step,updates_per_s_median,updates_per_s_min,"
                 "solver_s_per_step_min,solver_s_per_step_median,broad_s_per_step_min,broad_s_per_step_median,"
                 "sweep_s_min,sweep_s_median,bytes_per_disk,build_s,settle_steps\n");
    int failures = 0;
    for (int s = 0; s < SCENE_COUNT; s++) {
        if (any ? selected[s] : s != 2) failures += run_scene(&scenes[s], repeat, steps, csv);
    }
    if (csv != stdout) fclose(csv);
    return failures ? 1 : 0;
}
