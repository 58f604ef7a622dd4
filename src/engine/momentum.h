/* What the engine's accelerated NLGS (contact_solver_accelerated.c) and the
 * stored-problem solver (problem_solver.c) share about momentum. */
#ifndef ROLLCD_ENGINE_MOMENTUM_H
#define ROLLCD_ENGINE_MOMENTUM_H

/* Momentum restarts (t = 1) when a sweep changed the impulses more than
 * this many times the change of the sweep before. A margin, not 1: while a
 * force network unloads along a slow mode the change creeps up by well
 * under 1 % a sweep, and restarting on any growth then leaves no momentum
 * at all (docs/MODEL.md, "Restarts"). */
#define RCD_RESTART_GROWTH 1.05

#endif
