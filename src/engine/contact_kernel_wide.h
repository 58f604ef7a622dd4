/* The coloured sweeps' per-contact update, four contacts at a time
 * (contact_kernel_wide.c). */
#ifndef ROLLCD_ENGINE_CONTACT_KERNEL_WIDE_H
#define ROLLCD_ENGINE_CONTACT_KERNEL_WIDE_H

#include <stdint.h>

#include "engine/world_internal.h"

/* Updates rows[0..count) in order, as update_contact_relaxed would with body
 * i fixed where it is the bottom wall, and with the same bits, given that no
 * two of the rows write the same body (one colour's rows); status[k] gets
 * sliding | rolling << 1 of row k, and the sums are those of
 * sweep_relative_change, added row after row. */
void rcdWide_SweepRows(rcdVelocity *restrict v, rcdContactRow *restrict rows, uint8_t *restrict status, int count,
                       double relaxation, double *sum_change, double *sum_impulse);

/* project_extrapolated_row on rows[0..count) with previous[0..count), body
 * i fixed where it is the bottom wall, the same bits, on one colour's rows
 * (the bodies having moved by extrapolate_body first). */
void rcdWide_ProjectExtrapolatedRows(rcdVelocity *restrict v, rcdContactRow *restrict rows,
                                     rcdImpulse *restrict previous, int count, double beta);

#endif
