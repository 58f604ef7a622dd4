/* Research variants of the NLGS contact solver (bench/convergence).
 *
 * Every variant works on the rows the engine built (world_internal.h) with
 * the same contract as rcdContacts_Solve: on entry the rows hold the warm
 * start and the body velocities include it (rcdContacts_WarmStart); on exit
 * the rows hold the final impulses and the velocities are consistent with
 * them, and stats->sweeps / converged / change / contact_count are filled.
 * The free velocities (after the external impulses, before the warm start)
 * are needed by the variants that set the impulse vector globally; the step
 * driver passes them in. */
#ifndef CONV_SOLVER_H
#define CONV_SOLVER_H

#include <stdbool.h>

#include "engine/world_internal.h"

typedef enum {
    ORDER_LIST,        /* engine order: bottom wall, pairs in list order, top wall */
    ORDER_UP,          /* by contact height, bottom to top */
    ORDER_DOWN,        /* by contact height, top to bottom */
    ORDER_SYM,         /* alternating up / down sweeps */
    ORDER_UP_TOPFIRST, /* top wall contacts first, then bottom to top */
    ORDER_SHUFFLE,     /* a new random permutation every sweep */
    ORDER_LIST_SYM,    /* list order forward, then backward */
} convOrder;

typedef enum { STOP_CHANGE, STOP_RESIDUAL, STOP_NONE } convStop;
typedef enum { ACCEL_NONE, ACCEL_ANDERSON, ACCEL_NESTEROV, ACCEL_HEAVYBALL } convAccel;
typedef enum {
    WALL_COUPLED, /* engine: the wall's vy is updated by each of its contacts */
    WALL_SECANT,  /* wall vy held during sweeps, updated by a secant on its momentum balance */
    WALL_ORACLE,  /* wall vy held at a given value (diagnostic only: not a solver) */
} convWall;

typedef struct convOptions {
    const char *name;
    convOrder order;
    convStop stop;
    double tolerance;
    int max_sweeps;
    convAccel accel;
    int aa_memory;       /* Anderson memory m */
    bool aa_guard;       /* accept an Anderson step only if the natural-map residual falls */
    int accel_start;     /* plain sweeps before acceleration starts */
    convWall wall;
    int wall_every;      /* sweeps between wall updates (WALL_SECANT) */
    double oracle_vy;    /* WALL_ORACLE */
    bool restart_residual; /* Nesterov: restart when the natural-map residual rises (else: the change) */
    bool residual_check; /* STOP_CHANGE: also require the natural-map residual <= tolerance */
    double beta;         /* heavy ball: fixed momentum, restart as Nesterov */
} convOptions;

/* Per-sweep observer (curve mode): called after every sweep with the state
 * consistent (impulses in the rows, velocities matching them). */
typedef void (*convSweepObserver)(rcdWorld *w, int sweep, double change, double residual_or_nan, double seconds,
                                  int passes, void *user);

typedef struct convSolveInfo {
    int sweeps;   /* Gauss-Seidel sweeps */
    int passes;   /* sweeps + extra passes over the contacts (residuals, state updates) */
    int accepted; /* Anderson / momentum steps accepted */
    int rejected;
    double change, residual;
    bool converged;
} convSolveInfo;

void conv_solve(rcdWorld *w, const rcdVelocity *v_free, const convOptions *o, convSolveInfo *info,
                convSweepObserver obs, void *user);

/* Natural-map residual of the current state: rcdContacts_Residual's definition with
 * zero bounds for opening contacts also where mu is infinite (see conv_solver.c). */
double conv_residual(const rcdWorld *w);

#endif
