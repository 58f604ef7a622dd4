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
            "options:\n"
            "  --disks N        number of disks (default 500)\n"
            "  --seed S         random seed (default 1)\n"
            "  --mu-s X         sliding friction coefficient (default 0.4)\n"
            "  --mu-r X         rolling friction coefficient (default 0.1)\n"
            "  --steps K        steps run after settling (default 200)\n"
            "  --tolerance X    NLGS tolerance (default 1e-4)\n"
            "  --variant NAME   NLGS variant: serial, coloured, accelerated or coloured-accelerated\n"
            "                   (default coloured-accelerated)\n"
            "  --threads N      threads of the coloured variants, 0 for OpenMP's default (default 1)\n");
}

static int run_demo(int argc, char **argv) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 500;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    wdef.mu_r = 0.1;
    int extra_steps = 200;
    for (int a = 0; a < argc; a++) {
        const char *opt = argv[a];
        if (strcmp(opt, "-h") == 0 || strcmp(opt, "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (a + 1 >= argc) {
            fprintf(stderr, "rollcd demo: unknown option or missing value: %s\n", opt);
            return 2;
        }
        const char *val = argv[++a];
        long n = 0;
        bool ok = true;
        if (strcmp(opt, "--disks") == 0) {
            ok = rcdCli_OptionInt("demo", opt, val, 1, 1000000000, &n);
            pdef.disk_count = (int)n;
        } else if (strcmp(opt, "--seed") == 0) {
            ok = rcdCli_OptionInt("demo", opt, val, 0, 2147483647, &n);
            pdef.seed = (uint64_t)n;
        } else if (strcmp(opt, "--steps") == 0) {
            ok = rcdCli_OptionInt("demo", opt, val, 0, 1000000000, &n);
            extra_steps = (int)n;
        } else if (strcmp(opt, "--threads") == 0) {
            ok = rcdCli_OptionInt("demo", opt, val, 0, RCD_SOLVER_MAX_THREADS, &n);
            wdef.solver_threads = (int)n;
        } else if (strcmp(opt, "--variant") == 0) {
            ok = rcdCli_OptionVariant("demo", opt, val, &wdef.solver_variant);
        } else if (strcmp(opt, "--mu-s") == 0) ok = rcdCli_OptionNumber("demo", opt, val, false, &wdef.mu_s);
        else if (strcmp(opt, "--mu-r") == 0) ok = rcdCli_OptionNumber("demo", opt, val, false, &wdef.mu_r);
        else if (strcmp(opt, "--tolerance") == 0) ok = rcdCli_OptionNumber("demo", opt, val, false, &wdef.tolerance);
        else {
            fprintf(stderr, "rollcd demo: unknown option: %s\n", opt);
            return 2;
        }
        if (!ok) return 2;
    }
    if (wdef.mu_s < 0.0 || wdef.mu_r < 0.0 || !(wdef.tolerance > 0.0)) {
        fprintf(stderr, "rollcd demo: coefficients must be >= 0 and the tolerance > 0\n");
        return 2;
    }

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
