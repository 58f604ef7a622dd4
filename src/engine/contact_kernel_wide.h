/* The coloured sweeps' per-contact update, four contacts at a time
 * (contact_kernel_wide.c). */
#ifndef ROLLCD_ENGINE_CONTACT_KERNEL_WIDE_H
#define ROLLCD_ENGINE_CONTACT_KERNEL_WIDE_H

#include <stdint.h>

#include "engine/world_internal.h"

/* Groups per block of a coloured sweep: the unit of work a thread takes
 * within a colour (contact_solver_coloured.c), and the wide sweep's chunk.
 * Small enough that a 1,000-disk packing's colours (about 100 contacts
 * each) still split between threads, large enough that a thread streams
 * through its groups. */
enum { RCD_WIDE_BLOCK_GROUPS = 8 };

/* Updates the contacts of groups[0..group_count) in order, as
 * update_contact_relaxed would with body i fixed where it is the bottom
 * wall, and with the same bits, given that no two of them write the same
 * body (one colour's groups); status[4 g + l] gets sliding | rolling << 1
 * of lane l of group g, and the sums are those of sweep_relative_change,
 * added contact after contact. */
void rcdWide_SweepGroups(rcdVelocity *restrict v, rcdRowGroup *restrict groups, uint8_t *restrict status,
                         int group_count, double relaxation, double *sum_change, double *sum_impulse);

/* The same with the momentum step fused in (update_contact_extrapolated),
 * previous[0..group_count) the groups' impulses of the sweep before: the
 * bodies must carry the extrapolated impulses (extrapolate_body). */
void rcdWide_SweepGroupsExtrapolated(rcdVelocity *restrict v, rcdRowGroup *restrict groups,
                                     rcdImpulseGroup *restrict previous, double beta, uint8_t *restrict status,
                                     int group_count, double relaxation, double *sum_change, double *sum_impulse);

/* Copies a row into lane `lane` of a group. */
void rcdWide_PutRow(rcdRowGroup *group, int lane, const rcdContactRow *row);

/* Fills lane `lane` of a group with an inert pad: both bodies the bottom
 * wall, no impulse, unit Delassus diagonal. Its local problem opens (its
 * impulses stay 0) and the kernels above write no body for it, sum nothing
 * of it and leave its status alone. */
void rcdWide_PutPad(rcdRowGroup *group, int lane);

/* Lane `lane`'s impulse. */
rcdImpulse rcdWide_LaneImpulse(const rcdRowGroup *group, int lane);

#endif
