/* The contact law: one contact's local problem, its exact solution, the
 * projection onto the admissible set and the natural-map residual. The
 * formulas themselves are in contact_law_formulas.h, instantiated here for
 * one contact and in contact_kernel_wide.c for four at a time.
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
#ifndef ROLLCD_ENGINE_CONTACT_LAW_H
#define ROLLCD_ENGINE_CONTACT_LAW_H

#include <math.h>
#include <stdbool.h>

#include "rollcd/rollcd.h"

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
    double mu_s, mu_r, lever;               /* coefficients (INFINITY allowed), the run's lever l */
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
 * comparison for the same reason (a libm call otherwise; same values).
 *
 * gcc 12 at -O2, left to its size heuristics, kept the kernel's update as
 * an out-of-line call per contact in the serial-order sweeps (39 % of the
 * accelerated variant's samples on its return, the result coming back
 * through memory); forced inline, the sums stay in registers: about 10 %
 * more contact updates a second, the same bits (commit c9347f8). */
#if defined(__GNUC__)
#define RCD_ALWAYS_INLINE __attribute__((always_inline))
#else
#define RCD_ALWAYS_INLINE
#endif

#define LAW_REAL double
#define LAW_MASK bool
#define LAW_FN(name) rcdLaw_##name
#define LAW_SELECT(mask, yes, no) ((mask) ? (yes) : (no))
#define LAW_ABS(x) fabs(x)
#define LAW_CONSTANT(x) (x)
#include "engine/contact_law_formulas.h"

/* The rolling law's lever: the article's l = R_i + R_j (Eq. 5) by default,
 * or the mean or harmonic mean of the radii (rcdRollingLever). A wall has
 * radius 0: against it every kind is the disk's radius R (R_i + R_j gives
 * it as it is; the harmonic mean would give 0). */
static inline double rcdLaw_lever(rcdRollingLever kind, double radius_i, double radius_j) {
    if (radius_i == 0.0 || radius_j == 0.0 || kind == RCD_LEVER_SUM) return radius_i + radius_j;
    if (kind == RCD_LEVER_MEAN) return 0.5 * (radius_i + radius_j);
    return 2.0 * radius_i * radius_j / (radius_i + radius_j);
}

/* The exact solution of the 2x2 box problem, by its active sets. */
static inline rcdBoxSolution rcdLocal_SolveBox(const rcdBoxBlock *block) {
    const double a = block->w_tt, c = block->w_tm, d = block->w_mm;
    const double bt = block->free_t, bm = block->free_m;
    const double Bt = block->bound_t, Bm = block->bound_m;
    rcdBoxSolution sol = {0.0, 0.0, false, false};

    /* Both components free: the sticking, non-rolling contact, by far the
     * most common state in a quasi-static packing. */
    double xt_free, xm_free;
    rcdLaw_box_free(a, c, d, bt, bm, &xt_free, &xm_free);
    if (fabs(xt_free) <= Bt && fabs(xm_free) <= Bm) {
        sol.impulse_t = xt_free;
        sol.impulse_m = xm_free;
        goto done;
    }

    /* Otherwise at least one bound is active at the solution: one of the
     * four candidates with a component held at a bound (rcdLaw_box_candidate).
     * Exactly one of them has no violation in exact arithmetic; in floating
     * point we keep the one with the smallest violation so that ties at a
     * corner cannot leave us without an answer. */
    double best_violation = INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        const bool hold_t = pass == 0;
        if (!isfinite(hold_t ? Bt : Bm)) continue;
        for (int sign = 1; sign >= -1; sign -= 2) {
            double xt, xm;
            const double violation = rcdLaw_box_candidate(hold_t, (double)sign, a, c, d, bt, bm, Bt, Bm, &xt, &xm);
            if (violation < best_violation) {
                best_violation = violation;
                sol.impulse_t = xt;
                sol.impulse_m = xm;
                if (violation == 0.0) goto done;
            }
        }
    }
done:
    sol.at_bound_t = rcdLaw_at_threshold(sol.impulse_t, Bt);
    sol.at_bound_m = rcdLaw_at_threshold(sol.impulse_m, Bm);
    return sol;
}

/* Signorini for r_n, then the box problem with bounds mu_s r_n, mu_r l r_n. */
static inline rcdLocalSolution rcdLocal_Solve(const rcdLocalProblem *p) {
    rcdLocalSolution sol = {0.0, 0.0, 0.0, false, false};
    const double rn = rcdLaw_signorini_impulse(p->w_nn, p->free_n);
    if (!(rn > 0.0)) {
        /* Opening contact: no impulse at all, and no sliding or rolling
         * status either (it carries no force to be at a threshold). */
        return sol;
    }
    sol.impulse_n = rn;
    rcdBoxBlock block = {
        .w_tt = p->w_tt, .w_tm = p->w_tm, .w_mm = p->w_mm,
        .free_t = p->free_t, .free_m = p->free_m,
        .bound_t = rcdLaw_sliding_threshold(p->mu_s, rn),
        .bound_m = rcdLaw_rolling_threshold(p->mu_r, p->lever, rn),
    };
    const rcdBoxSolution box = rcdLocal_SolveBox(&block);
    sol.impulse_t = box.impulse_t;
    sol.impulse_m = box.impulse_m;
    sol.sliding = box.at_bound_t;
    sol.rolling = box.at_bound_m;
    return sol;
}

/* One contact's terms of the natural-map residual r - proj(r - u / diag),
 * component by component, with the diagonal of its Delassus block as the
 * scaling: the squared error and the squared impulse. It is zero exactly at
 * a solution whatever stopped the solver. The torque row enters over
 * torque_length, so that all three terms are impulses: the engine's lever
 * l (R_i + R_j by default); a stored problem has no lever and gives sqrt(W_tt / W_mm)
 * (for a disk about R), its m threshold mu_r r_n with lever 1. An opening
 * contact (r_n <= 0) has zero thresholds whatever mu is: with mu = inf,
 * inf * 0 would leave its sliding velocity as an error no solver can
 * remove. */
typedef struct rcdLawResidualTerms {
    double error2, impulse2;
} rcdLawResidualTerms;

static inline RCD_ALWAYS_INLINE rcdLawResidualTerms rcdLaw_ResidualTerms(const double impulse[3], const double velocity[3],
                                                       const double diagonal[3], double mu_s, double mu_r,
                                                       double lever, double torque_length) {
    const double rn = fmax(impulse[0], 0.0);
    const double en = impulse[0] - fmax(0.0, impulse[0] - velocity[0] / diagonal[0]);
    const double bound_t = rn == 0.0 ? 0.0 : rcdLaw_sliding_threshold(mu_s, rn);
    const double bound_m = rn == 0.0 ? 0.0 : rcdLaw_rolling_threshold(mu_r, lever, rn);
    const double et = impulse[1] - rcdLaw_clamp(impulse[1] - velocity[1] / diagonal[1], bound_t);
    const double em = (impulse[2] - rcdLaw_clamp(impulse[2] - velocity[2] / diagonal[2], bound_m)) / torque_length;
    const double rm = impulse[2] / torque_length;
    return (rcdLawResidualTerms){en * en + et * et + em * em, impulse[0] * impulse[0] + impulse[1] * impulse[1] + rm * rm};
}

#endif
