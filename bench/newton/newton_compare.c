/* A semismooth Newton method on rollcd's own contact problems, against
 * rollcd's NLGS: Siconos numerics' nonsmooth Newton on the Alart-Curnier
 * formulation (fc3d_driver, SICONOS_FRICTION_3D_NSN_AC), with a sparse LU at
 * every iteration (CSparse's cs_lusol or MUMPS), is the untried solver
 * family of issue 5. Siconos 4.4 has no Newton solver for the 2D problem,
 * so the 2D problem without rolling resistance is lifted to 3D: each
 * contact gets a second tangential row that nothing couples to (its own
 * diagonal W_tt, q = 0), whose impulse stays 0 in the solution, so the 3D
 * problem is the 2D one. Newton stops on Siconos's error of the lifted
 * problem, whose terms are the 2D ones; every result is also measured the
 * same way afterwards, by rollcd's implementation of Siconos's 2D error on
 * (r_n, r_t), and both are printed (on the problems of
 * bench/results/vm-2core-2026-12-24-newton.txt they are equal).
 *
 * Runs, per file and tolerance:
 *   nlgs         rollcd's NLGS with momentum from r = 0 (the engine's scheme)
 *   newton       NSN-AC from r = 0
 *   hybrid K     K NLGS sweeps from 0, then NSN-AC from there
 *   finish       NSN-AC from rollcd's NLGS solution at tolerance/100: the
 *                least a Newton step can cost once the answer is known,
 *                i.e. a lower bound for a perfectly warm-started step
 *   nsgs-3d      Siconos's 3D NSGS on the lifted problem from 0: a check
 *                of the lift
 * Each reports iterations, seconds (best of --repeat) and seconds per
 * Newton iteration, to compare with the time budget of an engine step.
 *
 * usage: newton_compare [--tolerances T1,T2] [--repeat R] [--max-iter N] [--newton-max-iter N]
 *                       [--hybrid K1,K2] [--linear-solver cslusol|mumps] [--rho STRATEGY]
 *                       [--linesearch goldstein-price|armijo|none] [--extragradient-first]
 *                       [--csv F] FILE.dat...
 * --max-iter bounds the NLGS sweeps, --newton-max-iter (default 500) the
 * Newton iterations; the others set Siconos's options of the same names. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "FrictionContactProblem.h"
#include "Friction_cst.h"
#include "NonSmoothDrivers.h"
#include "NumericsMatrix.h"
#include "SolverOptions.h"
#include "rollcd/problem.h"
#include "cholmod.h"

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The 2D problem as a 3D one with an uncoupled second tangential row. The
 * caller frees it with frictionContactProblem_free. */
static FrictionContactProblem *lift_to_3d(const rcdFrictionProblem *p) {
    const int nc = p->contact_count;
    const int64_t blocks = rcdBlockMatrix_BlockCount(&p->W);
    NumericsMatrix *M = NM_create(NM_SPARSE, 3 * nc, 3 * nc);
    NM_triplet_alloc(M, (CS_INT)(4 * blocks + nc));
    for (int i = 0; i < nc; i++) {
        for (int64_t b = p->W.row_start[i]; b < p->W.row_start[i + 1]; b++) {
            const int j = p->W.block_column[b];
            const double *w = p->W.values + 4 * b;
            for (int a = 0; a < 2; a++)
                for (int c = 0; c < 2; c++)
                    if (w[2 * a + c] != 0.0) NM_entry(M, 3 * i + a, 3 * j + c, w[2 * a + c]);
            if (j == i) NM_entry(M, 3 * i + 2, 3 * i + 2, w[3]);
        }
    }
    double *q = calloc((size_t)(3 * nc + 1), sizeof *q);
    double *mu = malloc((size_t)(nc + 1) * sizeof *mu);
    for (int i = 0; i < nc; i++) {
        q[3 * i] = p->q[2 * i];
        q[3 * i + 1] = p->q[2 * i + 1];
        mu[i] = p->mu[i];
    }
    return frictionContactProblem_new_with_data(3, nc, M, q, mu);
}

typedef enum RunKind { RUN_NLGS, RUN_NEWTON, RUN_HYBRID, RUN_FINISH, RUN_NSGS_3D, RUN_KIND_COUNT } RunKind;
static const char *const RUN_NAMES[RUN_KIND_COUNT] = {"nlgs", "newton", "hybrid", "finish", "nsgs-3d"};

typedef struct Result {
    int iterations;     /* Newton iterations, or the sweeps of the nlgs and nsgs-3d runs */
    int sweeps;         /* NLGS sweeps before Newton (hybrid) */
    double seconds;     /* best of the repeats, whole run */
    double newton_seconds;
    double start_error; /* the same at Newton's (or NSGS's) start */
    double error;       /* rollcd's 2D Siconos error of (r_n, r_t) */
    double lifted_error;/* Siconos's own error of the 3D run (Newton runs) */
    double largest_t2;  /* largest |r_t2| relative to the largest |r_n| */
    int info;           /* 0 converged */
} Result;

/* rollcd's NLGS with momentum from r = 0. */
static double solve_nlgs(const rcdFrictionProblem *p, double tolerance, int sweeps_limit, double *r, double *u,
                         rcdProblemSolveReport *rep) {
    rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
    o.tolerance = tolerance;
    o.max_sweeps = sweeps_limit;
    o.momentum = true;
    const double t0 = now_seconds();
    rcdFrictionProblem_Solve(p, &o, r, u, rep);
    return now_seconds() - t0;
}

/* Newton's settings; -1 keeps Siconos's default (fc3d_nsn_ac_set_default:
 * rho from the spectral norm of W, Goldstein-Price line search, no hybrid,
 * MUMPS where Siconos was built with it). */
typedef struct NewtonSettings {
    int max_iter, linear_solver, rho_strategy, linesearch, hybrid_strategy;
} NewtonSettings;

/* Siconos's own NSGS on the lifted problem: a check of the lift, since it
 * should behave as fc2d_nsgs does on the 2D problem. */
static double solve_nsgs_3d(FrictionContactProblem *fc3, double tolerance, int max_iter, double *r3, double *u3,
                            int *iterations, int *info, double *lifted_error) {
    SolverOptions *o = solver_options_create(SICONOS_FRICTION_3D_NSGS);
    o->iparam[SICONOS_IPARAM_MAX_ITER] = max_iter;
    o->dparam[SICONOS_DPARAM_TOL] = tolerance;
    const double t0 = now_seconds();
    *info = fc3d_driver(fc3, r3, u3, o);
    const double t = now_seconds() - t0;
    *iterations = o->iparam[SICONOS_IPARAM_ITER_DONE];
    *lifted_error = o->dparam[SICONOS_DPARAM_RESIDU];
    solver_options_delete(o);
    return t;
}

/* NSN-AC from r3 (3 per contact) on the lifted problem. */
static double solve_newton(FrictionContactProblem *fc3, double tolerance, const NewtonSettings *ns, double *r3,
                           double *u3, int *iterations, int *info, double *lifted_error) {
    SolverOptions *o = solver_options_create(SICONOS_FRICTION_3D_NSN_AC);
    o->iparam[SICONOS_IPARAM_MAX_ITER] = ns->max_iter;
    o->dparam[SICONOS_DPARAM_TOL] = tolerance;
    if (ns->linear_solver >= 0) o->iparam[SICONOS_FRICTION_3D_NSN_LINEAR_SOLVER] = ns->linear_solver;
    if (ns->rho_strategy >= 0) o->iparam[SICONOS_FRICTION_3D_NSN_RHO_STRATEGY] = ns->rho_strategy;
    if (ns->linesearch != -2) o->iparam[SICONOS_FRICTION_3D_NSN_LINESEARCH] = ns->linesearch;
    if (ns->hybrid_strategy >= 0) o->iparam[SICONOS_FRICTION_3D_NSN_HYBRID_STRATEGY] = ns->hybrid_strategy;
    const double t0 = now_seconds();
    *info = fc3d_driver(fc3, r3, u3, o);
    const double t = now_seconds() - t0;
    *iterations = o->iparam[SICONOS_IPARAM_ITER_DONE];
    *lifted_error = o->dparam[SICONOS_DPARAM_RESIDU];
    solver_options_delete(o);
    return t;
}

static void measure_2d(const rcdFrictionProblem *p, const double *r3, Result *out) {
    const int nc = p->contact_count;
    double *r = calloc((size_t)(2 * nc + 1), sizeof *r), *u = calloc((size_t)(2 * nc + 1), sizeof *u);
    double largest_n = 0.0, largest_t2 = 0.0;
    for (int i = 0; i < nc; i++) {
        r[2 * i] = r3[3 * i];
        r[2 * i + 1] = r3[3 * i + 1];
        if (fabs(r3[3 * i]) > largest_n) largest_n = fabs(r3[3 * i]);
        if (fabs(r3[3 * i + 2]) > largest_t2) largest_t2 = fabs(r3[3 * i + 2]);
    }
    rcdFrictionProblem_Velocity(p, r, u);
    out->error = rcdFrictionProblem_SiconosError(p, r, u);
    out->largest_t2 = largest_n > 0.0 ? largest_t2 / largest_n : largest_t2;
    free(r);
    free(u);
}

/* One kind of run, best of `repeat`; `sweeps` is the hybrid's NLGS part. */
static Result run(const rcdFrictionProblem *p, FrictionContactProblem *fc3, RunKind kind, int sweeps, double tolerance,
                  int max_iter, const NewtonSettings *ns, int repeat) {
    const int nc = p->contact_count;
    double *r = calloc((size_t)(2 * nc + 1), sizeof *r), *u = calloc((size_t)(2 * nc + 1), sizeof *u);
    double *r3 = calloc((size_t)(3 * nc + 1), sizeof *r3), *u3 = calloc((size_t)(3 * nc + 1), sizeof *u3);
    Result best = {0};
    best.seconds = INFINITY;
    for (int k = 0; k < repeat; k++) {
        Result now = {0};
        now.start_error = now.lifted_error = NAN;
        rcdProblemSolveReport rep = {0};
        double t = 0.0;
        memset(r, 0, (size_t)(2 * nc) * sizeof *r);
        if (kind == RUN_NLGS) {
            t = solve_nlgs(p, tolerance, max_iter, r, u, &rep);
            now.iterations = rep.sweeps;
            now.info = !rep.converged;
        } else if (kind == RUN_HYBRID) {
            t = solve_nlgs(p, 1e-300, sweeps, r, u, &rep);
            now.sweeps = rep.sweeps;
        } else if (kind == RUN_FINISH) {
            /* Not timed: the answer this run starts from. */
            solve_nlgs(p, tolerance / 100.0, max_iter, r, u, &rep);
        }
        /* The 2D impulses (0 for the runs from 0) as the lifted start. */
        for (int i = 0; i < nc; i++) {
            r3[3 * i] = r[2 * i];
            r3[3 * i + 1] = r[2 * i + 1];
            r3[3 * i + 2] = 0.0;
        }
        if (kind == RUN_NSGS_3D) {
            t = solve_nsgs_3d(fc3, tolerance, max_iter, r3, u3, &now.iterations, &now.info, &now.lifted_error);
        } else if (kind != RUN_NLGS) {
            measure_2d(p, r3, &now);
            now.start_error = now.error;
            now.newton_seconds = solve_newton(fc3, tolerance, ns, r3, u3, &now.iterations, &now.info, &now.lifted_error);
            t += now.newton_seconds;
        }
        now.seconds = t;
        measure_2d(p, r3, &now);
        if (now.seconds < best.seconds) best = now;
    }
    free(r);
    free(u);
    free(r3);
    free(u3);
    return best;
}

/* The least a Newton iteration's linear algebra can cost: a Cholesky
 * factorisation (CHOLMOD, its default ordering) of W itself, the
 * matrix every Newton system on the W-form carries (Alart-Curnier's is
 * unsymmetric with the same pattern, so an LU costs about twice as much),
 * with the symbolic analysis done once and not timed, as a solver that
 * reuses it across iterations would. W is only semi-definite where contacts
 * outnumber the bodies' freedoms, so delta = 1e-10 max(W_ii) is added to
 * its diagonal. Best of `repeat` numeric factorisations plus one solve,
 * for the supernodal and the simplicial (up-looking LDL') factorisation
 * each, and the faster of the two kept: at this size BLAS calls on small
 * supernodes need not pay. */
typedef struct FactorTime {
    double factor_seconds, solve_seconds, flops, factor_entries;
    int ok, supernodal;
} FactorTime;

static FactorTime time_cholesky_with(const rcdFrictionProblem *p, int repeat, int supernodal) {
    FactorTime out = {INFINITY, INFINITY, NAN, NAN, 0, 0};
    const int d = p->dimension, n = d * p->contact_count;
    double largest = 0.0;
    for (int i = 0; i < p->contact_count; i++) {
        const double *w = rcdBlockMatrix_Find(&p->W, i, i);
        for (int a = 0; w && a < d; a++)
            if (w[a * d + a] > largest) largest = w[a * d + a];
    }
    cholmod_common c;
    cholmod_start(&c);
    c.supernodal = supernodal;
    c.final_ll = 1; /* keep L L' in both, so that both do the same work */
    const int64_t blocks = rcdBlockMatrix_BlockCount(&p->W);
    cholmod_triplet *T = cholmod_allocate_triplet((size_t)n, (size_t)n, (size_t)(blocks * d * d + n), 1, CHOLMOD_REAL, &c);
    int *ti = T->i, *tj = T->j;
    double *tx = T->x;
    size_t k = 0;
    for (int i = 0; i < p->contact_count; i++)
        for (int64_t b = p->W.row_start[i]; b < p->W.row_start[i + 1]; b++) {
            const int j = p->W.block_column[b];
            for (int a = 0; a < d; a++)
                for (int e = 0; e < d; e++) {
                    const int row = d * i + a, col = d * j + e;
                    double v = p->W.values[(size_t)b * d * d + a * d + e];
                    if (row == col) v += 1e-10 * largest;
                    if (row > col || v == 0.0) continue; /* upper triangle: stype 1 */
                    ti[k] = row;
                    tj[k] = col;
                    tx[k] = v;
                    k++;
                }
        }
    T->nnz = k;
    cholmod_sparse *A = cholmod_triplet_to_sparse(T, k, &c);
    cholmod_factor *L = A ? cholmod_analyze(A, &c) : NULL;
    cholmod_dense *rhs = cholmod_ones((size_t)n, 1, CHOLMOD_REAL, &c);
    for (int r = 0; L && r < repeat; r++) {
        const double t0 = now_seconds();
        cholmod_factorize(A, L, &c);
        const double t1 = now_seconds();
        if (c.status != CHOLMOD_OK) break;
        cholmod_dense *x = cholmod_solve(CHOLMOD_A, L, rhs, &c);
        const double t2 = now_seconds();
        cholmod_free_dense(&x, &c);
        if (t1 - t0 < out.factor_seconds) out.factor_seconds = t1 - t0;
        if (t2 - t1 < out.solve_seconds) out.solve_seconds = t2 - t1;
        out.ok = 1;
    }
    if (L) {
        out.flops = c.fl;
        out.factor_entries = c.lnz;
    }
    cholmod_free_dense(&rhs, &c);
    cholmod_free_factor(&L, &c);
    cholmod_free_sparse(&A, &c);
    cholmod_free_triplet(&T, &c);
    cholmod_finish(&c);
    out.supernodal = supernodal == CHOLMOD_SUPERNODAL;
    return out;
}

static FactorTime time_cholesky(const rcdFrictionProblem *p, int repeat) {
    const FactorTime a = time_cholesky_with(p, repeat, CHOLMOD_SUPERNODAL);
    const FactorTime b = time_cholesky_with(p, repeat, CHOLMOD_SIMPLICIAL);
    if (!a.ok) return b;
    if (!b.ok) return a;
    return a.factor_seconds + a.solve_seconds <= b.factor_seconds + b.solve_seconds ? a : b;
}

static int parse_list(char *text, double *values, int capacity) {
    int n = 0;
    for (char *t = strtok(text, ","); t && n < capacity; t = strtok(NULL, ",")) values[n++] = atof(t);
    return n;
}

int main(int argc, char **argv) {
    double tolerances[8] = {1e-4}, hybrid[8] = {32, 128};
    int tolerance_count = 1, hybrid_count = 2, repeat = 3, max_iter = 20000;
    /* linesearch -2: Siconos's default (-1 is its "no line search"). */
    NewtonSettings ns = {500, -1, -1, -2, -1};
    const char *csv_path = NULL;
    int first_file = argc;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--tolerances") == 0 && a + 1 < argc) {
            tolerance_count = parse_list(argv[++a], tolerances, 8);
        } else if (strcmp(argv[a], "--hybrid") == 0 && a + 1 < argc) {
            hybrid_count = parse_list(argv[++a], hybrid, 8);
        } else if (strcmp(argv[a], "--repeat") == 0 && a + 1 < argc) {
            repeat = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--max-iter") == 0 && a + 1 < argc) {
            max_iter = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--linear-solver") == 0 && a + 1 < argc) {
            const char *v = argv[++a];
            if (strcmp(v, "cslusol") == 0) ns.linear_solver = SICONOS_FRICTION_3D_NSN_USE_CSLUSOL;
            else if (strcmp(v, "mumps") == 0) ns.linear_solver = SICONOS_FRICTION_3D_NSN_USE_MUMPS;
            else {
                fprintf(stderr, "newton_compare: --linear-solver: '%s' is not cslusol or mumps\n", v);
                return 2;
            }
        } else if (strcmp(argv[a], "--newton-max-iter") == 0 && a + 1 < argc) {
            ns.max_iter = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--rho") == 0 && a + 1 < argc) {
            const char *v = argv[++a];
            const char *names[] = {"constant", "spectral-norm", "split-spectral-norm-cond", "split-spectral-norm",
                                   "adaptive"};
            ns.rho_strategy = -1;
            for (int k = 0; k < 5; k++)
                if (strcmp(v, names[k]) == 0) ns.rho_strategy = k;
            if (ns.rho_strategy < 0) {
                fprintf(stderr, "newton_compare: --rho: '%s' is not one of Siconos's rho strategies\n", v);
                return 2;
            }
        } else if (strcmp(argv[a], "--linesearch") == 0 && a + 1 < argc) {
            const char *v = argv[++a];
            if (strcmp(v, "goldstein-price") == 0) ns.linesearch = SICONOS_FRICTION_3D_NSN_LINESEARCH_GOLDSTEINPRICE;
            else if (strcmp(v, "armijo") == 0) ns.linesearch = SICONOS_FRICTION_3D_NSN_LINESEARCH_ARMIJO;
            else if (strcmp(v, "none") == 0) ns.linesearch = SICONOS_FRICTION_3D_NSN_LINESEARCH_NO;
            else {
                fprintf(stderr, "newton_compare: --linesearch: '%s' is not goldstein-price, armijo or none\n", v);
                return 2;
            }
        } else if (strcmp(argv[a], "--extragradient-first") == 0) {
            ns.hybrid_strategy = SICONOS_FRICTION_3D_NSN_HYBRID_STRATEGY_VI_EG_NSN;
        } else if (strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
            csv_path = argv[++a];
        } else if (argv[a][0] == '-') {
            fprintf(stderr, "usage: newton_compare [--tolerances T1,T2] [--repeat R] [--max-iter N] [--newton-max-iter N] "
                            "[--hybrid K1,K2] [--linear-solver cslusol|mumps] [--rho STRATEGY] "
                            "[--linesearch goldstein-price|armijo|none] [--extragradient-first] [--csv FILE] "
                            "FILE.dat...\n");
            return 2;
        } else {
            first_file = a;
            break;
        }
    }
    if (first_file >= argc || repeat < 1 || max_iter < 1 || ns.max_iter < 1 || tolerance_count < 1) {
        fprintf(stderr, "newton_compare: no problem files (or a bad option value)\n");
        return 2;
    }
    FILE *csv = csv_path ? fopen(csv_path, "w") : NULL;
    if (csv_path && !csv) {
        fprintf(stderr, "newton_compare: cannot write %s\n", csv_path);
        return 2;
    }
    if (csv)
        fprintf(csv, "file,contacts,tolerance,run,nlgs_sweeps,newton_iterations,seconds,newton_seconds,"
                     "seconds_per_newton_iteration,start_error_2d,error_2d,lifted_error,largest_t2,not_converged\n");
    printf("%-28s %6s %7s %-12s | %7s %7s %10s %12s | %9s %9s %9s %8s\n", "problem", "nc", "tol", "run", "sweeps",
           "newton", "seconds", "s/newton it", "err start", "err 2D", "err lift", "|r_t2|");
    int status = 0;
    for (int a = first_file; a < argc; a++) {
        const char *path = argv[a];
        const char *name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
        rcdFrictionProblem p;
        char message[512];
        if (rcdFrictionProblem_Read(path, &p, message, sizeof message) != RCD_OK) {
            fprintf(stderr, "%s\n", message);
            status = 1;
            continue;
        }
        if (p.dimension != 2) {
            fprintf(stderr, "%s: dimension %d: only the 2D problem (no rolling resistance) lifts to Siconos's 3D\n",
                    path, p.dimension);
            rcdFrictionProblem_Free(&p);
            status = 1;
            continue;
        }
        const FactorTime ft = time_cholesky(&p, repeat < 5 ? 5 : repeat);
        if (ft.ok)
            printf("%-28.28s %6d  Cholesky of W (CHOLMOD %s, %d unknowns): %.3g s to factor, %.3g s to solve, "
                   "%.3g flops, %.3g entries in L\n",
                   name, p.contact_count, ft.supernodal ? "supernodal" : "simplicial", 2 * p.contact_count,
                   ft.factor_seconds, ft.solve_seconds, ft.flops, ft.factor_entries);
        else
            printf("%-28.28s %6d  Cholesky of W (CHOLMOD): failed\n", name, p.contact_count);
        if (csv)
            fprintf(csv, "%s,%d,,cholesky,,,%.6g,,,,,,,%d\n", name, p.contact_count, ft.factor_seconds + ft.solve_seconds,
                    !ft.ok);
        FrictionContactProblem *fc3 = lift_to_3d(&p);
        for (int t = 0; t < tolerance_count; t++) {
            const double tol = tolerances[t];
            for (RunKind kind = 0; kind < RUN_KIND_COUNT; kind++) {
                for (int h = 0; h < (kind == RUN_HYBRID ? hybrid_count : 1); h++) {
                    const int sweeps = kind == RUN_HYBRID ? (int)hybrid[h] : 0;
                    const Result res = run(&p, fc3, kind, sweeps, tol, max_iter, &ns, repeat);
                    char label[32];
                    if (kind == RUN_HYBRID) snprintf(label, sizeof label, "hybrid %d", sweeps);
                    else snprintf(label, sizeof label, "%s", RUN_NAMES[kind]);
                    /* Siconos's info alone is not enough: with the extragradient
                     * first it can report success above the tolerance. */
                    const bool converged =
                        !res.info && (kind == RUN_NLGS ? res.error <= tol : res.lifted_error <= tol);
                    const bool newton = kind != RUN_NLGS && kind != RUN_NSGS_3D;
                    const int sweeps_done = newton ? res.sweeps : res.iterations;
                    const double per_it = !newton || res.iterations == 0 ? NAN
                                                                         : res.newton_seconds / res.iterations;
                    printf("%-28.28s %6d %7.0e %-12s | %7d %7d %10.4g %12.4g | %9.2e %9.2e %9.2e %8.1e%s\n", name,
                           p.contact_count, tol, label, sweeps_done, newton ? res.iterations : 0, res.seconds, per_it,
                           res.start_error, res.error, res.lifted_error, res.largest_t2,
                           converged ? "" : " (not converged)");
                    if (csv)
                        fprintf(csv, "%s,%d,%g,%s,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3g,%d\n", name,
                                p.contact_count, tol, label, sweeps_done, newton ? res.iterations : 0, res.seconds,
                                res.newton_seconds, per_it, res.start_error, res.error, res.lifted_error,
                                res.largest_t2, !converged);
                    fflush(stdout);
                }
            }
        }
        frictionContactProblem_free(fc3);
        rcdFrictionProblem_Free(&p);
    }
    if (csv) fclose(csv);
    return status;
}
