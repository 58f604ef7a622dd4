/* rollcd's NLGS against Siconos numerics' NSGS (fc2d_nsgs for the 2D
 * frictional problem, rolling_fc2d_nsgs for the rolling one) on the same
 * stored problems: the time each takes to reach the same Siconos error,
 * measured by Siconos's own error function (fc2d_compute_error /
 * rolling_fc2d_compute_error, norm |q|) on each solver's result.
 *
 *   siconos_compare [--tolerances 1e-4,1e-6,1e-8] [--repeat R] [--max-iter N]
 *                   [--momentum] [--csv FILE] FILE.dat...
 *
 * --momentum: rollcd's NLGS with Nesterov momentum between sweeps
 * (rcdProblemSolverOptions.momentum), Siconos's NSGS unchanged.
 *
 * Each file is read twice, by Siconos's reader and by rollcd's, and the two
 * readings are compared (W r + q for a test vector), so the comparison also
 * checks the file format. Siconos 4.4's NSGS does not take a CSparse matrix
 * and its dense 2D NSGS stops on another measure, so Siconos solves every
 * problem with W converted to sparse-block storage (fc2d_nsgs_sbm). Both
 * solvers start from zero and use their default strategy: a relative-change
 * test each sweep, the full error when it passes, the change threshold
 * lowered when the error is still too large (Siconos's
 * LIGHT_WITH_FULL_FINAL; rollcd's check_interval 0). Times: the minimum over
 * R repeats, one thread. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "FrictionContactProblem.h"
#include "Friction_cst.h"
#include "NonSmoothDrivers.h"
#include "NumericsMatrix.h"
#include "RollingFrictionContactProblem.h"
#include "SolverOptions.h"
#include "SparseBlockMatrix.h"
#include "fc2d_compute_error.h"
#include "rolling_fc2d_compute_error.h"
#include "rollcd/problem.h"

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double norm2(const double *x, int n) {
    double s = 0.0;
    for (int i = 0; i < n; i++) s += x[i] * x[i];
    return sqrt(s);
}

/* Siconos's view of one file: the problem as its reader gives it, and its
 * W in sparse-block storage for the NSGS. */
typedef struct SiconosProblem {
    int dimension, contacts;
    FrictionContactProblem *fc;
    RollingFrictionContactProblem *rfc;
    NumericsMatrix *read_matrix; /* as read */
    double *q;
} SiconosProblem;

static int siconos_read(const char *path, int dimension, SiconosProblem *s) {
    memset(s, 0, sizeof *s);
    s->dimension = dimension;
    if (dimension == 2) {
        s->fc = frictionContact_new_from_filename(path);
        if (!s->fc) return 1;
        s->contacts = s->fc->numberOfContacts;
        s->read_matrix = s->fc->M;
        s->q = s->fc->q;
    } else {
        s->rfc = rollingFrictionContact_new_from_filename(path);
        if (!s->rfc) return 1;
        s->contacts = s->rfc->numberOfContacts;
        s->read_matrix = s->rfc->M;
        s->q = s->rfc->q;
    }
    return 0;
}

/* The same W in sparse-block storage, from Siconos's own reading. */
static NumericsMatrix *siconos_sparse_block(NumericsMatrix *M, int dimension) {
    if (M->storageType == NM_SPARSE_BLOCK) return M;
    SparseBlockStructuredMatrix *sbm = SBM_new();
    if (SBM_from_csparse(dimension, NM_csc(M), sbm) != 0) return NULL;
    NumericsMatrix *out = NM_new();
    NM_fill(out, NM_SPARSE_BLOCK, M->size0, M->size1, sbm);
    return out;
}

typedef struct Run {
    int iterations;
    double seconds, error;
    int info;
} Run;

static Run run_siconos(SiconosProblem *s, NumericsMatrix *sbm, double tolerance, int max_iter, int repeat) {
    const int n = s->dimension * s->contacts;
    double *r = calloc((size_t)n + 1, sizeof *r), *u = calloc((size_t)n + 1, sizeof *u);
    Run best = {0, INFINITY, NAN, 0};
    NumericsMatrix *as_read = s->dimension == 2 ? s->fc->M : s->rfc->M;
    for (int k = 0; k < repeat; k++) {
        memset(r, 0, (size_t)n * sizeof *r);
        memset(u, 0, (size_t)n * sizeof *u);
        SolverOptions *o = solver_options_create(s->dimension == 2 ? SICONOS_FRICTION_2D_NSGS
                                                                   : SICONOS_ROLLING_FRICTION_2D_NSGS);
        o->iparam[SICONOS_IPARAM_MAX_ITER] = max_iter;
        o->dparam[SICONOS_DPARAM_TOL] = tolerance;
        if (s->dimension == 2) s->fc->M = sbm;
        else s->rfc->M = sbm;
        const double t0 = now_seconds();
        const int info = s->dimension == 2 ? fc2d_driver(s->fc, r, u, o) : rolling_fc2d_driver(s->rfc, r, u, o);
        const double t = now_seconds() - t0;
        if (t < best.seconds) {
            best.seconds = t;
            best.iterations = o->iparam[SICONOS_IPARAM_ITER_DONE];
            best.info = info;
        }
        solver_options_delete(o);
    }
    const double nq = norm2(s->q, n);
    if (s->dimension == 2) fc2d_compute_error(s->fc, r, u, tolerance, nq, &best.error);
    else rolling_fc2d_compute_error(s->rfc, r, u, tolerance, NULL, nq, &best.error);
    if (s->dimension == 2) s->fc->M = as_read;
    else s->rfc->M = as_read;
    free(r);
    free(u);
    return best;
}

/* Siconos's error of r; u receives the W r + q it computed. */
static double siconos_error_of(SiconosProblem *s, double *r, double *u, double tolerance) {
    const int n = s->dimension * s->contacts;
    double e = NAN;
    const double nq = norm2(s->q, n);
    if (s->dimension == 2) fc2d_compute_error(s->fc, r, u, tolerance, nq, &e);
    else rolling_fc2d_compute_error(s->rfc, r, u, tolerance, NULL, nq, &e);
    return e;
}

static Run run_rollcd(const rcdFrictionProblem *p, SiconosProblem *s, double tolerance, int max_iter, int repeat,
                      bool momentum, double *error_here) {
    const int64_t n = (int64_t)p->dimension * p->contact_count;
    double *r = calloc((size_t)n + 1, sizeof *r), *u = calloc((size_t)n + 1, sizeof *u);
    rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
    o.tolerance = tolerance;
    o.max_sweeps = max_iter;
    o.momentum = momentum;
    Run best = {0, INFINITY, NAN, 0};
    for (int k = 0; k < repeat; k++) {
        rcdProblemSolveReport rep;
        const double t0 = now_seconds();
        rcdFrictionProblem_Solve(p, &o, r, u, &rep);
        const double t = now_seconds() - t0;
        if (t < best.seconds) {
            best.seconds = t;
            best.iterations = rep.sweeps;
            best.info = !rep.converged;
        }
    }
    /* rollcd's implementation on Siconos's own u: the same inputs, so any
     * difference is the definition, not round-off of two products W r. */
    best.error = siconos_error_of(s, r, u, tolerance);
    *error_here = rcdFrictionProblem_SiconosError(p, r, u);
    free(r);
    free(u);
    return best;
}

/* The largest difference between the two readings' W x + q for a fixed x,
 * relative to |W x + q|. */
static double reading_difference(const rcdFrictionProblem *p, SiconosProblem *s) {
    const int n = p->dimension * p->contact_count;
    double *x = malloc((size_t)n * sizeof *x + 8), *u1 = malloc((size_t)n * sizeof *u1 + 8);
    double *u2 = malloc((size_t)n * sizeof *u2 + 8);
    for (int i = 0; i < n; i++) x[i] = sin(1.0 + 0.7 * i);
    rcdFrictionProblem_Velocity(p, x, u1);
    memcpy(u2, s->q, (size_t)n * sizeof *u2);
    NM_gemv(1.0, s->read_matrix, x, 1.0, u2);
    double diff = 0.0, scale = 0.0;
    for (int i = 0; i < n; i++) {
        diff = fmax(diff, fabs(u1[i] - u2[i]));
        scale = fmax(scale, fabs(u2[i]));
    }
    free(x);
    free(u1);
    free(u2);
    return scale > 0.0 ? diff / scale : diff;
}

int main(int argc, char **argv) {
    double tolerances[16] = {1e-4, 1e-6, 1e-8};
    int tolerance_count = 3, repeat = 3, max_iter = 100000;
    const char *csv_path = NULL;
    bool momentum = false;
    int first_file = argc;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--tolerances") == 0 && a + 1 < argc) {
            tolerance_count = 0;
            for (char *t = strtok(argv[++a], ","); t && tolerance_count < 16; t = strtok(NULL, ","))
                tolerances[tolerance_count++] = atof(t);
        } else if (strcmp(argv[a], "--repeat") == 0 && a + 1 < argc) {
            repeat = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--max-iter") == 0 && a + 1 < argc) {
            max_iter = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--momentum") == 0) {
            momentum = true;
        } else if (strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
            csv_path = argv[++a];
        } else if (argv[a][0] == '-') {
            fprintf(stderr, "usage: siconos_compare [--tolerances T1,T2,..] [--repeat R] [--max-iter N] [--momentum] "
                            "[--csv FILE] FILE.dat...\n");
            return 2;
        } else {
            first_file = a;
            break;
        }
    }
    if (first_file >= argc || repeat < 1 || max_iter < 1 || tolerance_count < 1) {
        fprintf(stderr, "siconos_compare: no problem files (or a bad option value)\n");
        return 2;
    }
    FILE *csv = csv_path ? fopen(csv_path, "w") : NULL;
    if (csv_path && !csv) {
        fprintf(stderr, "siconos_compare: cannot write %s\n", csv_path);
        return 2;
    }
    if (csv)
        fprintf(csv, "file,dimension,contacts,tolerance,siconos_iterations,siconos_seconds,siconos_error,siconos_info,"
                     "rollcd_sweeps,rollcd_seconds,rollcd_error,rollcd_converged,speedup\n");
    printf("%-40s %1s %6s %7s | %8s %9s %9s | %8s %9s %9s | %7s\n", "problem", "d", "nc", "tol", "sic.it", "sic.s",
           "sic.err", "rcd.sw", "rcd.s", "rcd.err", "speedup");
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
        SiconosProblem s;
        if (siconos_read(path, p.dimension, &s) != 0) {
            fprintf(stderr, "%s: Siconos cannot read it\n", path);
            rcdFrictionProblem_Free(&p);
            status = 1;
            continue;
        }
        const double reading = reading_difference(&p, &s);
        NumericsMatrix *sbm = siconos_sparse_block(s.read_matrix, p.dimension);
        if (!sbm) {
            fprintf(stderr, "%s: cannot convert W to sparse-block storage\n", path);
            status = 1;
        }
        for (int t = 0; sbm && t < tolerance_count; t++) {
            const double tol = tolerances[t];
            const Run sic = run_siconos(&s, sbm, tol, max_iter, repeat);
            double here;
            const Run rcd = run_rollcd(&p, &s, tol, max_iter, repeat, momentum, &here);
            const double speedup = sic.seconds / rcd.seconds;
            printf("%-40.40s %1d %6d %7.0e | %8d %9.3g %9.2e | %8d %9.3g %9.2e | %7.2f%s%s\n", name, p.dimension,
                   p.contact_count, tol, sic.iterations, sic.seconds, sic.error, rcd.iterations, rcd.seconds,
                   rcd.error, speedup, sic.info ? " (Siconos: not converged)" : "",
                   rcd.info ? " (rollcd: not converged)" : "");
            /* rollcd's own Siconos error must be Siconos's number. */
            if (fabs(here - rcd.error) > 1e-12 * rcd.error + 1e-300)
                printf("    warning: rollcd's Siconos error %.6e differs from Siconos's %.6e\n", here, rcd.error);
            if (csv)
                fprintf(csv, "%s,%d,%d,%g,%d,%.6g,%.6g,%d,%d,%.6g,%.6g,%d,%.4g\n", name, p.dimension, p.contact_count,
                        tol, sic.iterations, sic.seconds, sic.error, sic.info, rcd.iterations, rcd.seconds, rcd.error,
                        !rcd.info, speedup);
        }
        if (reading > 1e-12) printf("    warning: the two readings differ by %.3e (relative)\n", reading);
        if (sbm && sbm != s.read_matrix) NM_free(sbm);
        if (s.fc) frictionContactProblem_free(s.fc);
        if (s.rfc) rollingFrictionContactProblem_free(s.rfc);
        rcdFrictionProblem_Free(&p);
    }
    if (csv) fclose(csv);
    return status;
}
