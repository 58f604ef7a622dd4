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

/* The exact solution of the 2x2 box problem, by its active sets. */
rcdBoxSolution rcdLocal_SolveBox(const rcdBoxBlock *block);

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

/* Signorini for r_n, then the box problem with bounds mu_s r_n, mu_r l r_n. */
rcdLocalSolution rcdLocal_Solve(const rcdLocalProblem *problem);

#endif
