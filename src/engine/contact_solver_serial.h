/* The serial variant (contact_solver_serial.c): the solver variant table's
 * entry (solver_variants.c). */
#ifndef ROLLCD_ENGINE_CONTACT_SOLVER_SERIAL_H
#define ROLLCD_ENGINE_CONTACT_SOLVER_SERIAL_H

#include "engine/world_internal.h"

void rcdContacts_SolveSerial(rcdWorld *world, rcdStepStats *stats);

#endif
