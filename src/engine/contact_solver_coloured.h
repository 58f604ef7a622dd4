/* The coloured variants' working set and colouring
 * (contact_solver_coloured.c), apart so that tests can check the
 * colouring. */
#ifndef ROLLCD_ENGINE_CONTACT_SOLVER_COLOURED_H
#define ROLLCD_ENGINE_CONTACT_SOLVER_COLOURED_H

#include <stddef.h>

#include "engine/world_internal.h"

/* The coloured variant's working set for one step (contact_solver_coloured.c).
 * Arrays grow like the contact rows and never shrink, so that once the
 * contact count has peaked a step allocates nothing. A slot is a lane of a
 * group: slot s is lane s % 4 of group s / 4. */
typedef struct rcdColouredSweep {
    rcdRowGroup *groups;  /* copies of the coloured rows, by colour in row order, but within each
                             block those without an impulse first */
    int *source_row;      /* index in rcdWorld.rows of each slot's copy; -1 for a pad */
    uint8_t *status;      /* sliding | rolling << 1 of each slot's last update */
    uint8_t *row_colour;  /* colour of each row of rcdWorld.rows; RCD_COLOUR_LIMIT: serial phase */
    int *serial_rows;     /* rows solved one by one after the colours, in row order: the top wall's,
                             and any that found no colour */
    rcdImpulseGroup *previous; /* coloured-accelerated: the sweep before's impulses of the groups */
    rcdImpulse *serial_previous; /* ... and of the serial rows */
    int row_capacity; /* groups and blocks follow from it (contact_solver_coloured.c) */
    /* Each colour is cut into blocks of consecutive groups; a block's sums
     * are added in order by the one thread that sweeps it, and the block sums
     * in block order, so the sums do not depend on the thread count. */
    int *block_first;     /* first group of each block, and the end as the last entry */
    double *block_change, *block_impulse;
    int colour_first_block[RCD_COLOUR_LIMIT + 1];
    uint64_t *body_colours; /* colours taken by each body's contacts, while colouring */
    rcdVelocity *velocity_before; /* coloured-accelerated: each body's velocity after the sweep before */
    int body_capacity;
    int colour_count, group_count, serial_count, block_count;
} rcdColouredSweep;

/* The solver variant table's entries (solver_variants.c). */
rcdStatus rcdColouredSweep_Reserve(void **workspace, int contacts, int bodies);
void rcdColouredSweep_Destroy(void *workspace);
size_t rcdColouredSweep_MemoryBytes(const void *workspace);
void rcdContacts_SolveColoured(rcdWorld *world, rcdStepStats *stats);
void rcdContacts_SolveColouredAccelerated(rcdWorld *world, rcdStepStats *stats);

/* Colours the current rows into the world's coloured working set, whose
 * capacity must have been reserved for them: the first part of
 * rcdContacts_SolveColoured, separate so that tests can check it. */
void rcdContacts_Colour(rcdWorld *world);

#endif
