/* rollcd solve FILE.dat: a stored Siconos problem solved by rollcd's NLGS,
 * with both residuals and the time; rollcd export-problem: the contact
 * problem of a settled packing's step written as such a file. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/json.h"
#include "io/atomic_file.h"
#include "cli/solve.h"
#include "util/vector.h"
#include "rollcd/lab.h"
#include "rollcd/problem.h"

void rcdCommand_SolveUsage(FILE *out) {
    fprintf(out,
            "  solve FILE.dat [--tolerance X] [--max-sweeps N] [--stop siconos|natural-map|change]\n"
            "        [--check-interval K] [--order forward|symmetric|shuffle] [--seed S] [--no-momentum]\n"
            "        [--json] [--solution OUT] [--breakdown]\n"
            "                   solve a stored Siconos 2D (rolling) frictional contact problem with\n"
            "                   rollcd's NLGS; exit 0 converged, 1 not converged, 2 bad input;\n"
            "                   --breakdown: Siconos's error split by contact state and component\n"
            "  export-problem -o FILE.dat [--disks N] [--seed S] [--mu-s X] [--mu-r X]\n"
            "        [--wall-mu-s X] [--wall-mu-r X] [--steps K] [--dimension 2|3]\n"
            "        [--infinite-mu X] [--infinite-mu-r X] [--storage dense|sparse-block|sparse]\n"
            "        [--variant serial|coloured|accelerated|coloured-accelerated]\n"
            "                   the contact problem of a settled packing's last step as a .dat file\n"
            "                   (docs/PROBLEMS.md); --variant: the NLGS variant that settles and steps it\n"
            "                   (default: the engine's, coloured-accelerated on one thread)\n");
}

/* Indexed by the enums' values. */
static const char *const stop_names[] = {"change", "natural-map", "siconos"};
static const char *const order_names[] = {"forward", "symmetric", "shuffle"};
static const char *const storage_names[] = {"dense", "sparse-block", "sparse"};

static const char *storage_name(rcdMatrixStorage s) { return (unsigned)s < 3 ? storage_names[s] : "unknown"; }
static const char *stop_name(rcdStopMeasure s) { return (unsigned)s < 3 ? stop_names[s] : "unknown"; }
static const char *order_name(rcdSweepOrder o) { return (unsigned)o < 3 ? order_names[o] : "unknown"; }

static const char *problem_name(int dimension) {
    return dimension == 3 ? "RollingFrictionContactProblem 2D" : "FrictionContactProblem 2D";
}

/* Where Siconos's error sits (--breakdown): its squared terms summed by the
 * contact's state in the solution and by component, as shares of the whole.
 * A slow mode shows as a large share on contacts that should be converged
 * (stuck, with a residual velocity), which one number cannot tell. */
enum { STATE_COUNT = 5 };
static const char *const state_names[STATE_COUNT] = {"open", "stick", "slide", "stick-roll", "slide-roll"};
static const char *const component_names[3] = {"normal", "tangential", "rolling"};

typedef struct ErrorBreakdown {
    double divisor, norm_r, norm_u, norm_q, squares_total;
    int contacts[STATE_COUNT];
    double squares[STATE_COUNT][3];
} ErrorBreakdown;

/* A bound counts as reached to a relative 1e-9, as the local solver leaves it. */
static bool at_bound(double value, double coefficient, double normal) {
    return !isinf(coefficient) && fabs(value) >= coefficient * normal * (1.0 - 1e-9);
}

static bool error_breakdown(const rcdFrictionProblem *p, const double *r, ErrorBreakdown *b) {
    const int d = p->dimension;
    const int64_t n = (int64_t)d * p->contact_count;
    double *u = malloc((size_t)n * sizeof *u + 1), *terms = malloc((size_t)n * sizeof *terms + 1);
    if (!u || !terms) {
        free(u);
        free(terms);
        return false;
    }
    *b = (ErrorBreakdown){0};
    rcdFrictionProblem_Velocity(p, r, u);
    b->divisor = rcdFrictionProblem_SiconosErrorTerms(p, r, u, terms);
    b->norm_r = rcdVector_Norm(r, n);
    b->norm_u = rcdVector_Norm(u, n);
    b->norm_q = rcdVector_Norm(p->q, n);
    for (int c = 0; c < p->contact_count; c++) {
        const double *rc = r + (int64_t)c * d, *ec = terms + (int64_t)c * d;
        int state = 0;
        if (rc[0] > 0.0)
            state = 1 + (at_bound(rc[1], p->mu[c], rc[0]) ? 1 : 0) +
                    (d == 3 && at_bound(rc[2], p->mu_r[c], rc[0]) ? 2 : 0);
        b->contacts[state]++;
        for (int k = 0; k < d; k++) {
            b->squares[state][k] += ec[k] * ec[k];
            b->squares_total += ec[k] * ec[k];
        }
    }
    free(u);
    free(terms);
    return true;
}

static double share(double part, double total) { return total > 0.0 ? part / total : 0.0; }

/* The breakdown as the "breakdown" object of the JSON output. */
static void add_breakdown(rcdJson *json, const ErrorBreakdown *b, int dimension) {
    const int states = dimension == 3 ? STATE_COUNT : 3;
    rcdJson object = rcdJson_Nested(json, "breakdown");
    rcdJson_Number(&object, "divisor", b->divisor);
    rcdJson_Number(&object, "norm_r", b->norm_r);
    rcdJson_Number(&object, "norm_u", b->norm_u);
    rcdJson_Number(&object, "norm_q", b->norm_q);
    rcdJson_Number(&object, "error_from_terms", sqrt(b->squares_total) / b->divisor);
    rcdJson list = rcdJson_Array(&object, "states");
    for (int s = 0; s < states; s++) {
        rcdJson state = rcdJson_Element(&list);
        rcdJson_String(&state, "state", state_names[s]);
        rcdJson_Number(&state, "contacts", b->contacts[s]);
        for (int k = 0; k < dimension; k++) {
            char key[32];
            snprintf(key, sizeof key, "%s_share", component_names[k]);
            rcdJson_Number(&state, key, share(b->squares[s][k], b->squares_total));
        }
    }
}

static void print_breakdown(const ErrorBreakdown *b, int dimension) {
    const int states = dimension == 3 ? STATE_COUNT : 3;
    printf("Siconos error by contact state: shares of its square; divided by %.3e (|r| %.3e, |u| %.3e, |q| %.3e)\n",
           b->divisor, b->norm_r, b->norm_u, b->norm_q);
    printf("  %-11s %9s", "state", "contacts");
    for (int k = 0; k < dimension; k++) printf(" %11s", component_names[k]);
    printf("\n");
    for (int s = 0; s < states; s++) {
        printf("  %-11s %9d", state_names[s], b->contacts[s]);
        for (int k = 0; k < dimension; k++) printf(" %10.2f%%", 100.0 * share(b->squares[s][k], b->squares_total));
        printf("\n");
    }
}

/* r, one contact a line, written atomically (io/atomic_file.h). */
static bool write_solution(const char *path, const double *r, int contacts, int dimension) {
    rcdAtomicFile file;
    int error = rcdAtomicFile_Open(&file, path);
    if (error == 0) {
        for (int c = 0; c < contacts; c++) {
            for (int k = 0; k < dimension; k++)
                fprintf(file.stream, "%.17g%s", r[(int64_t)c * dimension + k], k + 1 < dimension ? " " : "\n");
        }
        error = rcdAtomicFile_Commit(&file);
    }
    if (error != 0) fprintf(stderr, "rollcd solve: %s: cannot write the solution: %s\n", path, strerror(error));
    return error == 0;
}

int rcdCommand_Solve(int argc, char **argv) {
    const char *command = "solve";
    const char *path = NULL, *solution_path = NULL;
    bool json = false, breakdown = false;
    rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
    /* The command's default is its fastest: with momentum it needs 1.2-5
     * times fewer sweeps on every stored problem that takes more than two
     * (docs/PROBLEMS.md); the library's default stays the plain NLGS. */
    o.momentum = true;
    int stop = (int)o.stop, order = (int)o.order;
    const rcdCliOption options[] = {
        {"--tolerance", "X", "the stopping tolerance", RCD_OPTION_NUMBER, &o.tolerance, 0, 0, true, NULL, 0},
        {"--max-sweeps", "N", "the sweep limit", RCD_OPTION_INT, &o.max_sweeps, 1, 1e9, false, NULL, 0},
        {"--stop", "NAME", "the stopping measure: change, natural-map or siconos", RCD_OPTION_CHOICE, &stop, 0, 0,
         false, stop_names, 3},
        {"--check-interval", "K", "sweeps between stopping tests", RCD_OPTION_INT, &o.check_interval, 0, 1e9, false,
         NULL, 0},
        {"--order", "NAME", "the sweep order: forward, symmetric or shuffle", RCD_OPTION_CHOICE, &order, 0, 0, false,
         order_names, 3},
        {"--seed", "S", "the shuffled order's seed", RCD_OPTION_SEED, &o.seed, 0, 2147483647, false, NULL, 0},
        {"--momentum", NULL, "Nesterov momentum between sweeps (the default)", RCD_OPTION_FLAG, &o.momentum, 0, 0,
         false, NULL, 0},
        {"--no-momentum", NULL, "plain NLGS", RCD_OPTION_CLEAR, &o.momentum, 0, 0, false, NULL, 0},
        {"--json", NULL, "the report as JSON", RCD_OPTION_FLAG, &json, 0, 0, false, NULL, 0},
        {"--solution", "OUT", "write the impulses found", RCD_OPTION_TEXT, &solution_path, 0, 0, false, NULL, 0},
        {"--breakdown", NULL, "Siconos's error split by contact state and component", RCD_OPTION_FLAG, &breakdown,
         0, 0, false, NULL, 0},
    };
    const int option_count = (int)(sizeof options / sizeof options[0]);
    const char *files[2];
    int file_count = 0;
    const int parsed = rcdCli_ParseOptions(command, options, option_count, argc, argv, files, 2, &file_count);
    if (parsed == 1) {
        printf("usage: rollcd\n");
        rcdCommand_SolveUsage(stdout);
        printf("options of solve:\n");
        rcdCli_PrintOptions(stdout, options, option_count);
        return 0;
    }
    if (parsed != 0) return 2;
    if (file_count > 1) {
        fprintf(stderr, "rollcd solve: one problem file only ('%s' and '%s')\n", files[0], files[1]);
        return 2;
    }
    path = file_count == 1 ? files[0] : NULL;
    o.stop = (rcdStopMeasure)stop;
    o.order = (rcdSweepOrder)order;
    if (!path) {
        fprintf(stderr, "rollcd solve: missing the problem file (rollcd solve FILE.dat)\n");
        return 2;
    }
    rcdFrictionProblem p;
    char message[1024];
    rcdStatus status = rcdFrictionProblem_Read(path, &p, message, sizeof message);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd solve: %s\n", message);
        return status == RCD_ERR_OUT_OF_MEMORY ? 1 : 2;
    }
    const int64_t n = (int64_t)p.dimension * p.contact_count;
    double *r = calloc((size_t)n + 1, sizeof *r);
    if (!r) {
        fprintf(stderr, "rollcd solve: %s: out of memory\n", path);
        rcdFrictionProblem_Free(&p);
        return 1;
    }
    rcdProblemSolveReport rep;
    status = rcdFrictionProblem_Solve(&p, &o, r, NULL, &rep);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd solve: %s: the solver failed: %s\n", path, rcdStatus_String(status));
        free(r);
        rcdFrictionProblem_Free(&p);
        return 1;
    }
    const long long blocks = (long long)rcdBlockMatrix_BlockCount(&p.W);
    ErrorBreakdown parts = {0};
    if (breakdown && !error_breakdown(&p, r, &parts)) {
        fprintf(stderr, "rollcd solve: %s: out of memory\n", path);
        free(r);
        rcdFrictionProblem_Free(&p);
        return 1;
    }
    if (json) {
        rcdJson js;
        rcdJson_Start(&js);
        rcdJson_String(&js, "file", path);
        rcdJson_String(&js, "problem", problem_name(p.dimension));
        rcdJson_Number(&js, "dimension", p.dimension);
        rcdJson_Number(&js, "contacts", p.contact_count);
        rcdJson_String(&js, "storage", storage_name(p.storage));
        rcdJson_Number(&js, "blocks", (double)blocks);
        rcdJson_String(&js, "stop", stop_name(o.stop));
        rcdJson_Number(&js, "tolerance", o.tolerance);
        rcdJson_Number(&js, "max_sweeps", o.max_sweeps);
        rcdJson_String(&js, "order", order_name(o.order));
        rcdJson_Bool(&js, "momentum", o.momentum);
        rcdJson_Bool(&js, "converged", rep.converged);
        rcdJson_Number(&js, "sweeps", rep.sweeps);
        rcdJson_Number(&js, "seconds", rep.seconds);
        rcdJson_Number(&js, "siconos_error", rep.siconos_error);
        rcdJson_Number(&js, "natural_map", rep.natural_map);
        rcdJson_Number(&js, "change", rep.change);
        if (breakdown) add_breakdown(&js, &parts, p.dimension);
        rcdJson_Number(&js, "inexact_local_solves", (double)rep.inexact_local_solves);
        if (rcdJson_Print(&js, stdout) != 0) fprintf(stderr, "rollcd solve: out of memory writing the JSON\n");
    } else {
        printf("%s: %s, %d contacts, W %s (%lld blocks of %dx%d)\n", path, problem_name(p.dimension),
               p.contact_count, storage_name(p.storage), blocks, p.dimension, p.dimension);
        const char *momentum = o.momentum ? " with momentum" : "";
        if (o.stop == RCD_STOP_CHANGE)
            printf("NLGS%s, order %s: stop when the relative change of r over a sweep is <= %g\n", momentum,
                   order_name(o.order), o.tolerance);
        else if (o.check_interval > 0)
            printf("NLGS%s, order %s: stop when the %s residual is <= %g (checked every %d sweeps)\n", momentum,
                   order_name(o.order), o.stop == RCD_STOP_SICONOS ? "Siconos" : "natural-map", o.tolerance,
                   o.check_interval);
        else
            printf("NLGS%s, order %s: stop when the %s residual is <= %g (checked when the change falls below its "
                   "threshold)\n",
                   momentum, order_name(o.order), o.stop == RCD_STOP_SICONOS ? "Siconos" : "natural-map", o.tolerance);
        printf("%s after %d sweeps (limit %d), %.4g s\n", rep.converged ? "converged" : "NOT converged", rep.sweeps,
               o.max_sweeps, rep.seconds);
        printf("residuals: Siconos error %.3e, natural map %.3e; last relative change %.3e\n", rep.siconos_error,
               rep.natural_map, rep.change);
        if (rep.inexact_local_solves > 0)
            printf("local problems without an exact solution: %lld (least violation kept)\n",
                   (long long)rep.inexact_local_solves);
        if (breakdown) print_breakdown(&parts, p.dimension);
    }
    bool ok = true;
    if (solution_path) ok = write_solution(solution_path, r, p.contact_count, p.dimension);
    free(r);
    rcdFrictionProblem_Free(&p);
    if (!ok) return 1;
    return rep.converged ? 0 : 1;
}

int rcdCommand_ExportProblem(int argc, char **argv) {
    const char *command = "export-problem";
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 500;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    wdef.mu_r = 0.1;
    rcdProblemExportDef edef = rcdDefaultProblemExportDef();
    rcdMatrixStorage storage = RCD_STORAGE_SPARSE_BLOCK;
    int steps = 1;
    const char *out = NULL;
    int storage_index = (int)storage;
    const rcdCliOption options[] = {
        {"-o", "FILE.dat", "the problem file to write", RCD_OPTION_TEXT, &out, 0, 0, false, NULL, 0},
        {"--disks", "N", "number of disks (default 500)", RCD_OPTION_INT, &pdef.disk_count, 1, 1e7, false, NULL, 0},
        {"--seed", "S", "random seed (default 1)", RCD_OPTION_SEED, &pdef.seed, 0, 2147483647, false, NULL, 0},
        {"--mu-s", "X", "sliding friction (default 0.4)", RCD_OPTION_NUMBER, &wdef.mu_s, 0, 0, false, NULL, 0},
        {"--mu-r", "X", "rolling friction (default 0.1)", RCD_OPTION_NUMBER, &wdef.mu_r, 0, 0, false, NULL, 0},
        {"--wall-mu-s", "X", "the walls' sliding friction, inf: inhibited (default)", RCD_OPTION_COEFFICIENT,
         &wdef.wall_mu_s, 0, 0, false, NULL, 0},
        {"--wall-mu-r", "X", "the walls' rolling friction, inf: inhibited (default)", RCD_OPTION_COEFFICIENT,
         &wdef.wall_mu_r, 0, 0, false, NULL, 0},
        {"--steps", "K", "steps after settling, the last one's problem written (default 1)", RCD_OPTION_INT, &steps,
         1, 1e6, false, NULL, 0},
        {"--dimension", "2|3", "2: no rolling rows; 3: with them (default)", RCD_OPTION_INT, &edef.dimension, 2, 3,
         false, NULL, 0},
        {"--infinite-mu", "X", "the coefficient written for an inhibited wall's sliding", RCD_OPTION_NUMBER,
         &edef.infinite_mu, 0, 0, false, NULL, 0},
        {"--infinite-mu-r", "X", "the coefficient written for an inhibited wall's rolling", RCD_OPTION_NUMBER,
         &edef.infinite_mu_r, 0, 0, false, NULL, 0},
        {"--storage", "NAME", "the matrix: dense, sparse-block (default) or sparse", RCD_OPTION_CHOICE,
         &storage_index, 0, 0, false, storage_names, 3},
        {"--variant", "NAME", "the NLGS variant that settles and steps the packing", RCD_OPTION_VARIANT,
         &wdef.solver_variant, 0, 0, false, NULL, 0},
    };
    const int option_count = (int)(sizeof options / sizeof options[0]);
    const int parsed = rcdCli_ParseOptions(command, options, option_count, argc, argv, NULL, 0, NULL);
    if (parsed == 1) {
        printf("usage: rollcd\n");
        rcdCommand_SolveUsage(stdout);
        printf("options of export-problem:\n");
        rcdCli_PrintOptions(stdout, options, option_count);
        return 0;
    }
    if (parsed != 0) return 2;
    storage = (rcdMatrixStorage)storage_index;
    if (!out) {
        fprintf(stderr, "rollcd export-problem: missing -o FILE.dat\n");
        return 2;
    }
    const bool rolling = wdef.mu_r != 0.0 || wdef.wall_mu_r != 0.0;
    if (edef.dimension == 2 && rolling) {
        fprintf(stderr,
                "rollcd export-problem: --dimension 2 drops the rolling torques: it needs --mu-r 0 --wall-mu-r 0\n");
        return 2;
    }

    rcdWorld *world = NULL;
    rcdPackingReport rep;
    rcdStatus status = rcdPacking_Create(&pdef, wdef, &world, &rep);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd export-problem: packing failed: %s\n", rcdStatus_String(status));
        return 1;
    }
    printf("packing: N = %d, <d> = %.4f, L = %.3f, %s after %d settling steps\n", rep.disk_count, rep.mean_diameter,
           rep.box_width, rep.settled ? "at rest" : "NOT at rest (step limit)", rep.settle_steps);
    rcdStepStats stats = {0};
    for (long s = 0; s < steps && status == RCD_OK; s++) status = rcdWorld_Step(world, &stats);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd export-problem: step failed: %s\n", rcdStatus_String(status));
        rcdWorld_Destroy(world);
        return 1;
    }
    printf("exported step: %d contacts, engine NLGS (%s) %d sweeps (%s), residual %.3e\n", stats.contact_count,
           rcdSolverVariant_String(rcdWorld_GetDef(world)->solver_variant), stats.sweeps,
           stats.converged ? "converged" : "NOT converged", stats.residual);
    rcdFrictionProblem p;
    rcdProblemExportReport er;
    double *engine = malloc((size_t)(3 * stats.contact_count + 1) * sizeof *engine);
    status = engine ? rcdWorld_GetContactProblem(world, &edef, &p, engine, &er) : RCD_ERR_OUT_OF_MEMORY;
    rcdWorld_Destroy(world);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd export-problem: export failed: %s\n", rcdStatus_String(status));
        free(engine);
        return 1;
    }
    const int64_t n = (int64_t)p.dimension * p.contact_count;
    double *u = malloc((size_t)n * sizeof *u + 1);
    char message[1024];
    status = u ? rcdFrictionProblem_Write(out, &p, storage, message, sizeof message) : RCD_ERR_OUT_OF_MEMORY;
    if (status == RCD_OK) {
        rcdFrictionProblem_Velocity(&p, engine, u);
        printf("%s: %s, %d contacts (%d on walls), W %s (%lld blocks)\n", out, problem_name(p.dimension),
               p.contact_count, er.wall_contact_count, storage_name(storage),
               (long long)rcdBlockMatrix_BlockCount(&p.W));
        if (er.mu_stand_in > 0.0 || er.mu_r_stand_in > 0.0)
            printf("infinite coefficients written as mu = %.6g, mu_r = %.6g\n", er.mu_stand_in, er.mu_r_stand_in);
        printf("the engine's impulses on it: Siconos error %.3e, natural map %.3e\n",
               rcdFrictionProblem_SiconosError(&p, engine, u), rcdFrictionProblem_NaturalMapResidual(&p, engine, u));
    } else {
        fprintf(stderr, "rollcd export-problem: %s\n", u ? message : "out of memory");
    }
    free(u);
    free(engine);
    rcdFrictionProblem_Free(&p);
    return status == RCD_OK ? 0 : status == RCD_ERR_INVALID_ARGUMENT ? 2 : 1;
}
