/* The rollcd command. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/commands.h"
#include "cli/solve.h"
#include "rollcd/config.h"
#include "rollcd/lab.h"
#include "rollcd/rollcd.h"
#include "util/nearest.h"

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* rollcd demo's settings, and the table of its options over them. */
typedef struct DemoOptions {
    rcdPackingDef packing;
    rcdWorldDef world;
    int steps;
} DemoOptions;

static DemoOptions demo_defaults(void) {
    DemoOptions d = {rcdDefaultPackingDef(), rcdDefaultWorldDef(), 200};
    d.packing.disk_count = 500;
    d.world.mu_s = 0.4;
    d.world.mu_r = 0.1;
    return d;
}

enum { DEMO_OPTION_COUNT = 8 };
static void demo_options(DemoOptions *d, rcdCliOption options[DEMO_OPTION_COUNT]) {
    const rcdCliOption table[DEMO_OPTION_COUNT] = {
        {"--disks", "N", "number of disks (default 500)", RCD_OPTION_INT, &d->packing.disk_count, 1, 1e9, false,
         NULL, 0},
        {"--seed", "S", "random seed (default 1)", RCD_OPTION_SEED, &d->packing.seed, 0, 2147483647, false, NULL, 0},
        {"--mu-s", "X", "sliding friction coefficient (default 0.4)", RCD_OPTION_NUMBER, &d->world.mu_s, 0, 0,
         false, NULL, 0},
        {"--mu-r", "X", "rolling friction coefficient (default 0.1)", RCD_OPTION_NUMBER, &d->world.mu_r, 0, 0,
         false, NULL, 0},
        {"--steps", "K", "steps run after settling (default 200)", RCD_OPTION_INT, &d->steps, 0, 1e9, false, NULL,
         0},
        {"--tolerance", "X", "NLGS tolerance (default 1e-4)", RCD_OPTION_NUMBER, &d->world.tolerance, 0, 0, true,
         NULL, 0},
        {"--variant", "NAME",
         "NLGS variant: serial, coloured, accelerated or coloured-accelerated (default coloured-accelerated)",
         RCD_OPTION_VARIANT, &d->world.solver_variant, 0, 0, false, NULL, 0},
        {"--threads", "N", "threads of the coloured variants, 0 for OpenMP's default (default 1)", RCD_OPTION_INT,
         &d->world.solver_threads, 0, RCD_SOLVER_MAX_THREADS, false, NULL, 0},
    };
    memcpy(options, table, sizeof table);
}

static void usage(FILE *out) {
    fprintf(out,
            "usage: rollcd COMMAND [options]\n"
            "commands:\n"
            "  shear [CONFIG.ini] [--preset NAME] [--set section.key=value]... [-o DIR]\n"
            "                   one simple-shear test (rollcd shear --help)\n"
            "  sweep STUDY.ini [-j N] [-o DIR] [--emit-slurm | --case NAME | --collect]\n"
            "                   the study over (mu_s, mu_r): a shear test per case, locally, over MPI\n"
            "                   (mpirun -n P rollcd sweep ...) or as a Slurm array (rollcd sweep --help)\n"
            "  resume DIR       continue a shear test from its last checkpoint (rollcd resume --help)\n"
            "  analyze DIR      recompute the measurements of a run from its stored snapshots\n"
            "  config-reference print every configuration key with its default (Markdown)\n"
            "  demo [options]   a settled packing and its force balance (below)\n"
            "  --version        the release and the source revision it was built from\n");
    rcdCommand_SolveUsage(out);
    fprintf(out,
            "\n"
            "usage: rollcd demo [options]\n"
            "  A settled polydisperse packing under confining pressure: prints the\n"
            "  wall force balance and solver statistics.\n"
            "options:\n");
    DemoOptions demo = demo_defaults();
    rcdCliOption options[DEMO_OPTION_COUNT];
    demo_options(&demo, options);
    rcdCli_PrintOptions(out, options, DEMO_OPTION_COUNT);
}

static int run_demo(int argc, char **argv) {
    DemoOptions demo = demo_defaults();
    rcdCliOption options[DEMO_OPTION_COUNT];
    demo_options(&demo, options);
    const int parsed = rcdCli_ParseOptions("demo", options, DEMO_OPTION_COUNT, argc, argv, NULL, 0, NULL);
    if (parsed == 1) {
        usage(stdout);
        return 0;
    }
    if (parsed != 0) return 2;
    rcdPackingDef pdef = demo.packing;
    rcdWorldDef wdef = demo.world;
    const int extra_steps = demo.steps;
    const double t0 = now_seconds();
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    rcdStatus status = rcdPacking_Create(&pdef, wdef, &world, &rep);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd demo: packing failed: %s\n", rcdStatus_String(status));
        return 1;
    }
    const double t1 = now_seconds();
    printf("packing: N = %d, <d> = %.4f, L = %.3f (%.1f <d>), deposited solid fraction %.4f\n",
           rep.disk_count, rep.mean_diameter, rep.box_width, rep.box_width / rep.mean_diameter,
           rep.initial_solid_fraction);
    printf("settling under sigma = %g: %d steps, %s, solid fraction %.4f (%.2f s)\n", pdef.pressure,
           rep.settle_steps, rep.settled ? "at rest" : "NOT at rest (step limit)", rep.solid_fraction, t1 - t0);

    const rcdCounters before = rcdWorld_GetCounters(world);
    double residual_max = 0.0, overlap_max = 0.0, fx_bottom = 0.0, fy_bottom = 0.0, fx_top = 0.0, fy_top = 0.0;
    rcdStepStats stats = {0};
    for (int s = 0; s < extra_steps; s++) {
        status = rcdWorld_Step(world, &stats);
        if (status != RCD_OK) {
            fprintf(stderr, "rollcd demo: step %d failed: %s\n", s, rcdStatus_String(status));
            rcdWorld_Destroy(world);
            return 1;
        }
        residual_max = fmax(residual_max, stats.residual);
        overlap_max = fmax(overlap_max, stats.max_overlap);
        const rcdWallState walls = rcdWorld_GetWallState(world);
        fx_bottom += walls.bottom_force_x;
        fy_bottom += walls.bottom_force_y;
        fy_top += walls.top_force_y;
        fx_top += walls.top_force_x;
    }
    const double t2 = now_seconds();
    const rcdCounters after = rcdWorld_GetCounters(world);
    const int64_t steps = after.steps - before.steps;
    const double applied = pdef.pressure * rep.box_width;
    if (steps > 0) {
        printf("over %lld steps at rest (mu_s = %g, mu_r = %g, %s variant):\n", (long long)steps, wdef.mu_s, wdef.mu_r,
               rcdSolverVariant_String(wdef.solver_variant));
        printf("  applied top force  sigma L = %.6f\n", applied);
        printf("  top wall reaction          = %.6f   (relative misfit %.2e)\n", fy_top / steps,
               fabs(fy_top / steps - applied) / applied);
        printf("  bottom wall reaction       = %.6f   (relative misfit %.2e)\n", -fy_bottom / steps,
               fabs(-fy_bottom / steps - applied) / applied);
        printf("  shear force on the walls   = %.3e (bottom), %.3e (top): a locked-in stress of the packing\n",
               fx_bottom / steps, fx_top / steps);
        printf("  contacts %d, mean sweeps %.1f, max residual %.2e, max overlap %.2e <d>\n",
               stats.contact_count, (double)(after.sweeps - before.sweeps) / steps, residual_max,
               overlap_max / rep.mean_diameter);
        printf("  non-converged steps %lld (over the whole run, settling included: %lld), %.3f s, %.3g contact updates/s\n",
               (long long)(after.nonconverged_steps - before.nonconverged_steps),
               (long long)after.nonconverged_steps, t2 - t1,
               (double)(after.contact_updates - before.contact_updates) / (t2 - t1));
    }
    rcdWorld_Destroy(world);
    return 0;
}

int main(int argc, char **argv) {
    /* Line by line also into a pipe or a log file, so that the report lines
     * and the progress lines on stderr come in the order they were made. */
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "demo") == 0) return run_demo(argc - 2, argv + 2);
    if (strcmp(argv[1], "shear") == 0) return rcdCommand_Shear(argc - 2, argv + 2);
    if (strcmp(argv[1], "analyze") == 0) return rcdCommand_Analyze(argc - 2, argv + 2);
    if (strcmp(argv[1], "resume") == 0) return rcdCommand_Resume(argc - 2, argv + 2);
    if (strcmp(argv[1], "solve") == 0) return rcdCommand_Solve(argc - 2, argv + 2);
    if (strcmp(argv[1], "export-problem") == 0) return rcdCommand_ExportProblem(argc - 2, argv + 2);
    if (strcmp(argv[1], "sweep") == 0) return rcdCommand_Sweep(argc - 2, argv + 2);
    if (strcmp(argv[1], "config-reference") == 0) {
        rcdConfig_PrintReference(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("rollcd %s\n", rcdCli_Version());
        return 0;
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
        usage(stdout);
        return 0;
    }
    /* One line, with the nearest command when the name is a typo of one. */
    static const char *const commands[] = {"shear", "resume", "sweep", "analyze", "solve", "export-problem",
                                           "demo", "config-reference"};
    const char *nearest = NULL;
    int best = rcdNearest_Reach(argv[1]) + 1;
    for (size_t k = 0; k < sizeof commands / sizeof commands[0]; k++) {
        const int d = rcdNearest_Distance(argv[1], commands[k]);
        if (d < best) {
            best = d;
            nearest = commands[k];
        }
    }
    if (nearest) fprintf(stderr, "rollcd: unknown command '%s' (did you mean %s?); rollcd --help lists them\n",
                         argv[1], nearest);
    else fprintf(stderr, "rollcd: unknown command '%s'; rollcd --help lists the commands\n", argv[1]);
    return 2;
}
