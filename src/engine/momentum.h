/* The momentum rule of the accelerated solvers, one definition for the
 * engine's accelerated and coloured-accelerated variants and the
 * stored-problem solver (problem_solver.c): Nesterov momentum on the
 * impulses between sweeps, beta_k = (t_k - 1) / t_{k+1},
 * t_{k+1} = (1 + sqrt(1 + 4 t_k^2)) / 2, with O'Donoghue and Candes'
 * adaptive restart on the change per sweep; and the engine's fallback of
 * half-relaxed sweeps after half of the sweep limit. The reasons are in
 * contact_solver_accelerated.c and docs/MODEL.md ("Restarts"). */
#ifndef ROLLCD_ENGINE_MOMENTUM_H
#define ROLLCD_ENGINE_MOMENTUM_H

#include <math.h>
#include <stdbool.h>

/* Momentum restarts (t = 1) when a sweep changed the impulses more than
 * this many times the change of the sweep before. A margin, not 1: while a
 * force network unloads along a slow mode the change creeps up by well
 * under 1 % a sweep, and restarting on any growth then leaves no momentum
 * at all (docs/MODEL.md, "Restarts"). */
#define RCD_RESTART_GROWTH 1.05

/* The relaxation of the sweeps after half of the sweep limit (each contact
 * moves half-way to its local solution): the fallback that breaks the limit
 * cycles of jammed steps (docs/MODEL.md, "Rough walls"). */
#define RCD_FALLBACK_RELAXATION 0.5

typedef struct rcdMomentum {
    double t, change_before;
    bool have_previous;
} rcdMomentum;

static inline rcdMomentum rcdMomentum_Start(void) { return (rcdMomentum){1.0, INFINITY, false}; }

/* After a sweep whose relative change of impulses was `change`: true with
 * *beta the factor to extrapolate by, y = r + beta (r - previous); false
 * for a restart (the first sweep, or a change above RCD_RESTART_GROWTH
 * times the one before), where the caller makes the current impulses the
 * previous ones and does not extrapolate. */
static inline bool rcdMomentum_Next(rcdMomentum *m, double change, double *beta) {
    bool extrapolate = false;
    if (!m->have_previous || change > RCD_RESTART_GROWTH * m->change_before) {
        m->t = 1.0;
        m->have_previous = true;
    } else {
        const double t = m->t, t_next = 0.5 * (1.0 + sqrt(1.0 + 4.0 * t * t));
        *beta = (t - 1.0) / t_next;
        m->t = t_next;
        extrapolate = true;
    }
    m->change_before = change;
    return extrapolate;
}

/* The relaxation of sweep `sweep` (0 first) of a solve with that sweep
 * limit: 1, or with the fallback on, RCD_FALLBACK_RELAXATION from half of
 * the limit on. */
static inline double rcdMomentum_Relaxation(int sweep, int max_sweeps, bool fallback) {
    return fallback && sweep >= max_sweeps / 2 ? RCD_FALLBACK_RELAXATION : 1.0;
}

#endif
