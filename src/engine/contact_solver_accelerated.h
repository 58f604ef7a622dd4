/* The accelerated variant (contact_solver_accelerated.c): the solver
 * variant table's entries (solver_variants.c). */
#ifndef ROLLCD_ENGINE_CONTACT_SOLVER_ACCELERATED_H
#define ROLLCD_ENGINE_CONTACT_SOLVER_ACCELERATED_H

#include <stddef.h>

#include "engine/world_internal.h"

rcdStatus rcdAcceleratedSweep_Reserve(void **workspace, int contacts, int bodies);
void rcdAcceleratedSweep_Destroy(void *workspace);
size_t rcdAcceleratedSweep_MemoryBytes(const void *workspace);
void rcdContacts_SolveAccelerated(rcdWorld *world, rcdStepStats *stats);

#endif
