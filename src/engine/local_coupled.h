/* The exact solution of one contact's local problem with a general block.
 *
 * Unlike the engine's own blocks (rcdLocal_Solve, where W_nt = W_nm = 0), a
 * stored problem's block couples the normal and tangential rows, so
 * Signorini no longer fixes r_n alone and Coulomb's law is not a
 * minimisation. The contact laws are then solved by their states: open
 * (r = 0), or closed (u_n = 0) with each of t and m either stuck (u = 0,
 * strictly inside its bound) or at +bound or -bound (opposing its velocity).
 * Each closed state is a small linear system; the solution is the state whose
 * system's solution satisfies all of its inequalities. See docs/PROBLEMS.md. */
#ifndef ROLLCD_ENGINE_LOCAL_COUPLED_H
#define ROLLCD_ENGINE_LOCAL_COUPLED_H

#include <stdbool.h>

typedef struct rcdCoupledProblem {
    int dimension;   /* 2: (r_n, r_t); 3: (r_n, r_t, m) */
    double w[9];     /* the d x d block, row-major; positive semi-definite in practice */
    double q[3];     /* free local velocity */
    double mu, mu_r; /* >= 0, INFINITY allowed; bounds mu r_n, mu_r r_n */
} rcdCoupledProblem;

typedef struct rcdCoupledSolution {
    double r[3];
    double u[3];         /* W r + q */
    bool open;           /* r = 0 */
    /* Per tangential component (t, m): 0 stuck inside its bound, +1 / -1 at
     * +bound / -bound; for a zero coefficient the sign opposes u. */
    int state_t, state_m;
    /* false when no state satisfies the laws to round-off (a singular or
     * infeasible block, e.g. W_nn = 0 with q_n < 0): the state with the
     * smallest relative violation is returned. */
    bool exact;
    double violation;    /* relative violation of the returned state */
} rcdCoupledSolution;

/* With several exact solutions (Coulomb's law is not monotone), the first in
 * the order open, stuck, sliding, rolling, sliding and rolling is returned.
 * Two exact shortcuts come first: the engine's decoupled blocks through
 * rcdLocal_SolveBox, and 2D blocks whose state holds exactly in closed form;
 * everything else goes to the general search below. */
rcdCoupledSolution rcdLocal_SolveCoupled(const rcdCoupledProblem *problem);

/* The general search alone: every state's linear system, the least
 * violating state kept (exact when its violation is at round-off level). */
rcdCoupledSolution rcdLocal_SolveCoupledByStates(const rcdCoupledProblem *problem);

#endif
