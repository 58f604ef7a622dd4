/* The exact solution of one contact's local problem.
 *
 * For a disk-disk or disk-wall contact the local Delassus block in the
 * unknowns (r_n, r_t, m) has no normal-tangential coupling, so the normal
 * impulse follows from Signorini alone and the pair (r_t, m) solves a
 * box-constrained quadratic problem whose box is set by r_n:
 *
 *     minimise 1/2 x^T W x + b^T x,  |x_t| <= bound_t, |x_m| <= bound_m,
 *
 * with W = [[w_tt, w_tm], [w_tm, w_mm]] symmetric positive definite and b the
 * free local velocities (u_t, omega_r). Its optimality conditions are exactly
 * Coulomb's law and the rolling law, and the strict convexity makes the
 * solution unique. See docs/MODEL.md for the derivation. */
#ifndef ROLLCD_ENGINE_LOCAL_SOLVER_H
#define ROLLCD_ENGINE_LOCAL_SOLVER_H

#include <math.h>
#include <stdbool.h>

typedef struct rcdBoxBlock {
    double w_tt, w_tm, w_mm;    /* SPD 2x2 block */
    double free_t, free_m;      /* local velocities at zero impulse */
    double bound_t, bound_m;    /* >= 0, INFINITY allowed */
} rcdBoxBlock;

typedef struct rcdBoxSolution {
    double impulse_t, impulse_m;
    bool at_bound_t, at_bound_m; /* sliding, rolling: at a finite bound (0 included) */
} rcdBoxSolution;


typedef struct rcdLocalProblem {
    double w_nn, w_tt, w_tm, w_mm;          /* Delassus block (w_nt = w_nm = 0) */
    double free_n, free_t, free_m;          /* local velocities at zero impulse */
    double mu_s, mu_r, lever;               /* coefficients (INFINITY allowed), l = R_i + R_j */
} rcdLocalProblem;

/* sliding / rolling: r_n > 0 and the impulse at its (finite) threshold; an
 * opening contact is neither. */
typedef struct rcdLocalSolution {
    double impulse_n, impulse_t, impulse_m;
    bool sliding, rolling;
} rcdLocalSolution;


/* The definitions are here, inline, because they are the innermost work of
 * every sweep: in their own translation unit they were two calls per
 * contact update that the compiler could not inline, and 63 % of a sweep's
 * samples on a 1k-disk shear (perf, 2026-12-15). fmax is written out as a
 * comparison for the same reason (a libm call otherwise; same values). */

static inline double local_clamp_symmetric(double value, double bound) {
    if (value > bound) return bound;
    if (value < -bound) return -bound;
    return value;
}

/* The exact solution of the 2x2 box problem, by its active sets. */
static inline rcdBoxSolution rcdLocal_SolveBox(const rcdBoxBlock *block) {
    const double a = block->w_tt, c = block->w_tm, d = block->w_mm;
    const double bt = block->free_t, bm = block->free_m;
    const double Bt = block->bound_t, Bm = block->bound_m;
    rcdBoxSolution sol = {0.0, 0.0, false, false};

    /* Both components free: the sticking, non-rolling contact, by far the
     * most common state in a quasi-static packing. */
    const double det = a * d - c * c;
    const double xt_free = (c * bm - d * bt) / det;
    const double xm_free = (c * bt - a * bm) / det;
    if (fabs(xt_free) <= Bt && fabs(xm_free) <= Bm) {
        sol.impulse_t = xt_free;
        sol.impulse_m = xm_free;
        goto done;
    }

    /* Otherwise at least one bound is active at the solution. With one
     * component held at a bound, the other is the 1D minimiser clamped to its
     * box; the candidate is the solution iff the held component's velocity
     * does not push it back inside (x = +B needs y <= 0, x = -B needs y >= 0).
     * Exactly one of these four candidates satisfies that in exact
     * arithmetic; in floating point we keep the one with the smallest
     * violation so that ties at a corner cannot leave us without an answer. */
    double best_violation = INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        for (int sign = 1; sign >= -1; sign -= 2) {
            double xt, xm, violation;
            if (pass == 0) {
                if (!isfinite(Bt)) continue;
                xt = sign * Bt;
                xm = local_clamp_symmetric(-(bm + c * xt) / d, Bm);
                const double yt = a * xt + c * xm + bt;
                violation = (sign * yt > 0.0 ? sign * yt : 0.0) / a;
            } else {
                if (!isfinite(Bm)) continue;
                xm = sign * Bm;
                xt = local_clamp_symmetric(-(bt + c * xm) / a, Bt);
                const double ym = c * xt + d * xm + bm;
                violation = (sign * ym > 0.0 ? sign * ym : 0.0) / d;
            }
            if (violation < best_violation) {
                best_violation = violation;
                sol.impulse_t = xt;
                sol.impulse_m = xm;
                if (violation == 0.0) goto done;
            }
        }
    }
done:
    sol.at_bound_t = isfinite(Bt) && fabs(sol.impulse_t) >= Bt;
    sol.at_bound_m = isfinite(Bm) && fabs(sol.impulse_m) >= Bm;
    return sol;
}

/* Signorini for r_n, then the box problem with bounds mu_s r_n, mu_r l r_n. */
static inline rcdLocalSolution rcdLocal_Solve(const rcdLocalProblem *p) {
    rcdLocalSolution sol = {0.0, 0.0, 0.0, false, false};
    const double rn = -p->free_n / p->w_nn;
    if (!(rn > 0.0)) {
        /* Opening contact: no impulse at all, and no sliding or rolling
         * status either (it carries no force to be at a threshold). */
        return sol;
    }
    sol.impulse_n = rn;
    rcdBoxBlock block = {
        .w_tt = p->w_tt, .w_tm = p->w_tm, .w_mm = p->w_mm,
        .free_t = p->free_t, .free_m = p->free_m,
        .bound_t = isinf(p->mu_s) ? INFINITY : p->mu_s * rn,
        .bound_m = isinf(p->mu_r) ? INFINITY : p->mu_r * p->lever * rn,
    };
    const rcdBoxSolution box = rcdLocal_SolveBox(&block);
    sol.impulse_t = box.impulse_t;
    sol.impulse_m = box.impulse_m;
    sol.sliding = box.at_bound_t;
    sol.rolling = box.at_bound_m;
    return sol;
}

#endif
