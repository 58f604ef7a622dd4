/* Non-linear Gauss-Seidel on a W-form problem: sweeps over the contacts,
 * each one's local problem (the others' impulses fixed) solved exactly by
 * its states (rcdLocal_SolveCoupled). The stopping rule is one of three
 * measures; the residuals reported at the end do not depend on it. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engine/contact_law.h"
#include "engine/local_coupled.h"
#include "engine/momentum.h"
#include "rollcd/problem.h"

rcdProblemSolverOptions rcdDefaultProblemSolverOptions(void) {
    rcdProblemSolverOptions o = {
        .tolerance = 1e-6,
        .max_sweeps = 10000,
        .stop = RCD_STOP_SICONOS,
        .check_interval = 0,
        .order = RCD_ORDER_FORWARD,
        .seed = 1,
        .warm_start = false,
        .momentum = false,
    };
    return o;
}

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t splitmix64(uint64_t *state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static bool valid_options(const rcdProblemSolverOptions *o) {
    return o && isfinite(o->tolerance) && o->tolerance > 0.0 && o->max_sweeps >= 1 && o->check_interval >= 0 &&
           (o->stop == RCD_STOP_CHANGE || o->stop == RCD_STOP_NATURAL_MAP || o->stop == RCD_STOP_SICONOS) &&
           (o->order == RCD_ORDER_FORWARD || o->order == RCD_ORDER_SYMMETRIC || o->order == RCD_ORDER_SHUFFLE);
}

/* Moves r along r - previous by beta and projects it onto each contact's
 * admissible set (rcdLaw_project, lever 1: the stored mu_r bounds m by
 * mu_r r_n); previous receives r as it was. */
static void extrapolate(const rcdFrictionProblem *p, double beta, double *r, double *previous) {
    const int d = p->dimension;
    for (int c = 0; c < p->contact_count; c++) {
        double *rc = r + (int64_t)c * d, *pc = previous + (int64_t)c * d;
        double y[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < d; k++) {
            y[k] = rc[k] + beta * (rc[k] - pc[k]);
            pc[k] = rc[k];
        }
        rcdLaw_project(p->mu[c], d == 3 ? p->mu_r[c] : 0.0, 1.0, &y[0], &y[1], &y[2]);
        for (int k = 0; k < d; k++) rc[k] = y[k];
    }
}

static double stop_residual(const rcdFrictionProblem *p, rcdStopMeasure stop, const double *r, double *u) {
    rcdFrictionProblem_Velocity(p, r, u);
    return stop == RCD_STOP_SICONOS ? rcdFrictionProblem_SiconosError(p, r, u)
                                    : rcdFrictionProblem_NaturalMapResidual(p, r, u);
}

/* One local solve: the free velocity of contact c with every other impulse
 * in place, then the exact solution with its own block. Returns whether the
 * local problem had an exact solution. */
static inline bool relax_contact(const rcdFrictionProblem *p, int c, const int64_t *diagonal, double *r,
                                 double *delta2, double *norm2) {
    const int d = p->dimension, dd = d * d;
    const rcdBlockMatrix *W = &p->W;
    rcdCoupledProblem local = {.dimension = d, .mu = p->mu[c], .mu_r = d == 3 ? p->mu_r[c] : 0.0};
    double *rc = r + (int64_t)c * d;
    for (int k = 0; k < d; k++) local.q[k] = p->q[(int64_t)c * d + k];
    for (int64_t b = W->row_start[c]; b < W->row_start[c + 1]; b++) {
        const int col = W->block_column[b];
        if (col == c) continue;
        const double *block = W->values + b * dd;
        const double *x = r + (int64_t)col * d;
        for (int i = 0; i < d; i++)
            for (int j = 0; j < d; j++) local.q[i] += block[i * d + j] * x[j];
    }
    if (diagonal[c] >= 0) memcpy(local.w, W->values + diagonal[c] * dd, (size_t)dd * sizeof(double));
    const rcdCoupledSolution s = rcdLocal_SolveCoupled(&local);
    for (int k = 0; k < d; k++) {
        const double change = s.r[k] - rc[k];
        *delta2 += change * change;
        *norm2 += s.r[k] * s.r[k];
        rc[k] = s.r[k];
    }
    return s.exact;
}

rcdStatus rcdFrictionProblem_Solve(const rcdFrictionProblem *p, const rcdProblemSolverOptions *options, double *r,
                                   double *u, rcdProblemSolveReport *report) {
    if (report) memset(report, 0, sizeof *report);
    if (!valid_options(options) || rcdFrictionProblem_Validate(p) != RCD_OK) return RCD_ERR_INVALID_ARGUMENT;
    const int nc = p->contact_count, d = p->dimension;
    const int64_t n = (int64_t)nc * d;
    if (nc > 0 && !r) return RCD_ERR_INVALID_ARGUMENT;
    const double t0 = now_seconds();

    int64_t *diagonal = malloc((size_t)(nc > 0 ? nc : 1) * sizeof *diagonal);
    int *order = malloc((size_t)(nc > 0 ? nc : 1) * sizeof *order);
    double *velocity = u ? u : malloc((size_t)(n > 0 ? n : 1) * sizeof *velocity);
    double *previous = options->momentum ? malloc((size_t)(n > 0 ? n : 1) * sizeof *previous) : NULL;
    if (!diagonal || !order || !velocity || (options->momentum && !previous)) {
        free(diagonal);
        free(order);
        free(previous);
        if (!u) free(velocity);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    for (int c = 0; c < nc; c++) {
        const double *block = rcdBlockMatrix_Find(&p->W, c, c);
        diagonal[c] = block ? (int64_t)((block - p->W.values) / (d * d)) : -1;
        order[c] = c;
    }
    if (!options->warm_start)
        for (int64_t i = 0; i < n; i++) r[i] = 0.0;

    const double tol = options->tolerance;
    double change_threshold = tol; /* for the adaptive residual check */
    uint64_t rng = options->seed;
    int sweep = 0;
    double change = 0.0;
    rcdMomentum momentum = rcdMomentum_Start();
    /* A start that already solves the problem (r = 0 when no contact
     * closes, a warm start at the solution) needs no sweep. */
    bool converged = options->stop != RCD_STOP_CHANGE && stop_residual(p, options->stop, r, velocity) <= tol;
    int64_t inexact = 0;
    while (!converged && sweep < options->max_sweeps) {
        if (options->order == RCD_ORDER_SHUFFLE) {
            for (int k = nc - 1; k > 0; k--) {
                const int j = (int)(splitmix64(&rng) % (uint64_t)(k + 1));
                const int tmp = order[k];
                order[k] = order[j];
                order[j] = tmp;
            }
        }
        const bool backward = options->order == RCD_ORDER_SYMMETRIC && sweep % 2 == 1;
        double delta2 = 0.0, norm2 = 0.0;
        for (int k = 0; k < nc; k++) {
            const int c = backward ? nc - 1 - k : order[k];
            inexact += !relax_contact(p, c, diagonal, r, &delta2, &norm2);
        }
        sweep++;
        change = norm2 > 0.0 ? sqrt(delta2 / norm2) : (delta2 > 0.0 ? INFINITY : 0.0);
        if (options->stop == RCD_STOP_CHANGE) {
            converged = change <= tol;
        } else if (options->check_interval > 0) {
            if (sweep % options->check_interval == 0 || sweep == options->max_sweeps)
                converged = stop_residual(p, options->stop, r, velocity) <= tol;
        } else if (change <= change_threshold) {
            const double residual = stop_residual(p, options->stop, r, velocity);
            converged = residual <= tol;
            /* A sweep that changes nothing cannot improve the residual. */
            if (!converged && !(change > 0.0)) break;
            if (!converged) change_threshold = change * tol / residual;
        }
        if (options->momentum && !converged && sweep < options->max_sweeps) {
            /* The engine's restart rule, margin included: on rollcd's own
             * packings restarting on any growth left the 1,000-disk
             * rolling export unconverged at 10^-4 after 20,000 sweeps;
             * with the margin it converges in 10,815 (docs/PERFORMANCE.md). */
            double beta;
            if (rcdMomentum_Next(&momentum, change, &beta)) extrapolate(p, beta, r, previous);
            else memcpy(previous, r, (size_t)n * sizeof *r);
        }
    }

    rcdFrictionProblem_Velocity(p, r, velocity);
    if (report) {
        report->sweeps = sweep;
        report->converged = converged || nc == 0;
        report->change = change;
        report->natural_map = rcdFrictionProblem_NaturalMapResidual(p, r, velocity);
        report->siconos_error = rcdFrictionProblem_SiconosError(p, r, velocity);
        report->inexact_local_solves = inexact;
        report->seconds = now_seconds() - t0;
    }
    free(diagonal);
    free(order);
    free(previous);
    if (!u) free(velocity);
    for (int64_t i = 0; i < n; i++)
        if (!isfinite(r[i])) return RCD_ERR_NUMERICAL;
    return RCD_OK;
}
