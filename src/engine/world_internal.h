/* The world's internal layout, shared by the engine's modules.
 *
 * Bodies live in one index space: 0 is the bottom wall, 1 the top wall and
 * disk k is body k + 2, so the solver treats walls and disks alike (a wall is
 * a body of radius 0 whose inverse masses are zero or act along y only).
 * What the Gauss-Seidel sweep touches (velocities, the hot contact rows) is
 * kept in compact arrays apart from what only detection and queries need. */
#ifndef ROLLCD_ENGINE_WORLD_INTERNAL_H
#define ROLLCD_ENGINE_WORLD_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "rollcd/rollcd.h"

enum { BODY_BOTTOM_WALL = 0, BODY_TOP_WALL = 1, BODY_FIRST_DISK = 2 };

/* 32 bytes, so that the coloured sweeps' wide kernel reads and updates a
 * body's velocity with one vector load and store (contact_kernel_wide.c);
 * unused stays 0. */
typedef struct rcdVelocity {
    double vx, vy, w, unused;
} rcdVelocity;

typedef struct rcdImpulse {
    double normal, tangential, rolling;
} rcdImpulse;

/* A disk pair of the broad-phase list: candidates whose gap was below the
 * alert distance when the list was built. Carries the impulse of the last
 * step for the warm start, and the verdict of the last detection pass. */
typedef struct rcdPair {
    int i, j; /* body indices, i < j */
    rcdImpulse impulse;
    double gap;
    int active;
} rcdPair;

/* One enforced contact, as the sweep needs it. The inverse masses are split
 * into the normal and tangential directions because the top wall moves along
 * its normal (y) but not along its tangent. */
typedef struct rcdContactRow {
    int i, j;
    double nx, ny;
    double radius_i, radius_j;
    double inv_mass_n_i, inv_mass_t_i, inv_inertia_i;
    double inv_mass_n_j, inv_mass_t_j, inv_inertia_j;
    double w_nn, w_tt, w_tm, w_mm;
    double mu_s, mu_r, lever;
    /* Signorini reads u_n + normal_bias >= 0: the closing speed a
     * speculative contact may still have (0 for a closed contact). */
    double normal_bias;
    rcdImpulse impulse;
} rcdContactRow;

typedef enum rcdContactKind { CONTACT_DISK_DISK, CONTACT_BOTTOM_WALL, CONTACT_TOP_WALL } rcdContactKind;

/* What queries and the warm-start write-back need about a contact. */
typedef struct rcdContactInfo {
    rcdContactKind kind;
    int source; /* pair index for disk pairs, disk index for walls */
    double gap;
    bool sliding, rolling;
} rcdContactInfo;

/* Colours a coloured sweep may use: a contact whose two disks have taken
 * all of them between them is solved in the sweep's serial phase instead.
 * One bit each in a per-body mask; a disk has at most about 15 contacts (a
 * 2.4 d disk ringed by 0.6 d ones), so two disks never get near 64. */
enum { RCD_COLOUR_LIMIT = 64 };

/* Four contacts of one colour, field by field, so that the wide kernel
 * (contact_kernel_wide.c) loads a field of four contacts with one load
 * instead of four. A colour's last group may hold fewer than four: its
 * other lanes are inert pads (contact_kernel_wide.h). */
typedef struct rcdRowGroup {
    double nx[4], ny[4];
    double radius_i[4], radius_j[4];
    double inv_mass_n_i[4], inv_mass_t_i[4], inv_inertia_i[4];
    double inv_mass_n_j[4], inv_mass_t_j[4], inv_inertia_j[4];
    double w_nn[4], w_tt[4], w_tm[4], w_mm[4];
    double mu_s[4], mu_r[4], lever[4];
    double normal_bias[4];
    double impulse_n[4], impulse_t[4], impulse_m[4];
    int i[4], j[4];
    int lanes; /* contacts in lanes [0, lanes) */
} rcdRowGroup;

/* Four contacts' impulses, for the momentum step's previous sweep. */
typedef struct rcdImpulseGroup {
    double n[4], t[4], m[4];
} rcdImpulseGroup;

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

/* The accelerated variant's working set (contact_solver_accelerated.c): the
 * height keys that sort the rows into the sweep order (the rows and their
 * infos are permuted in place) and the impulses of the sweep before, for
 * the extrapolation. */
typedef struct rcdHeightKey {
    double height;
    int row;
} rcdHeightKey;

typedef struct rcdAcceleratedSweep {
    rcdHeightKey *keys;
    rcdImpulse *previous;
    int capacity;
} rcdAcceleratedSweep;

typedef struct rcdBroadPhase {
    rcdPair *pairs;
    int pair_count, pair_capacity;
    rcdPair *scratch; /* previous list while merging warm starts */
    int scratch_capacity;
    double *x_built, *y_built; /* disk positions when the list was built */
    int *cell_start, *cell_items;
    int cell_capacity, item_capacity;
    bool valid;
} rcdBroadPhase;

struct rcdWorld {
    rcdWorldDef def;
    double time;

    int body_count, body_capacity; /* walls included */
    double *x, *y, *angle;
    double *radius, *mass, *inv_mass, *inv_inertia;
    rcdVelocity *velocity;
    rcdVelocity *velocity_start; /* v at the start of the step, for theta */
    double max_radius;

    double top_x_displacement;
    double top_inv_mass;

    /* Wall contacts, per disk: warm start and detection verdict. */
    rcdImpulse *bottom_impulse, *top_impulse;
    double *bottom_gap, *top_gap;
    uint8_t *bottom_active, *top_active;

    rcdBroadPhase broad;
    bool detection_valid; /* gaps and verdicts match the current state */
    double max_overlap;   /* over all candidates, from the last detection */
    /* The residual a solve stopped on, when its stop test computed it and
     * nothing moved after: the step's own residual is then that value, not
     * another pass over the rows (reset before every solve). */
    bool solve_residual_valid;
    double solve_residual;

    rcdContactRow *rows;
    rcdContactInfo *infos;
    int contact_count, contact_capacity;
    rcdColouredSweep coloured;
    rcdAcceleratedSweep accelerated;

    rcdWallState walls;
    rcdCounters counters;
};

/* world.c */
/* Grows every per-body array to capacity bodies. */
rcdStatus rcdBodies_Grow(rcdWorld *world, int capacity);
/* A variant of the enum and a thread count in [0, RCD_SOLVER_MAX_THREADS]. */
bool rcdSolverSettings_Valid(rcdSolverVariant variant, int threads);

/* broad_phase.c */
rcdStatus rcdBroadPhase_Update(rcdWorld *world, bool *rebuilt);
void rcdBroadPhase_Free(rcdBroadPhase *broad);

/* contact_solver.c */
rcdStatus rcdContacts_Detect(rcdWorld *world, bool *rebuilt);
rcdStatus rcdContacts_Build(rcdWorld *world);
/* After a solve: enforces the candidates the step would close without
 * them; returns how many (rcdWorld_Step then solves again). */
int rcdContacts_EnforceClosing(rcdWorld *world);
void rcdContacts_WarmStart(rcdWorld *world);
/* Sweeps with the world's solver variant. */
void rcdContacts_Solve(rcdWorld *world, rcdStepStats *stats);
double rcdContacts_Residual(const rcdWorld *world);
/* The stop test's residual: rcdContacts_Residual, remembered as the final
 * one when it ends the solve (converged). */
static inline bool rcdContacts_ResidualStops(rcdWorld *world, double tolerance) {
    const double residual = rcdContacts_Residual(world);
    const bool stops = residual <= tolerance;
    world->solve_residual_valid = stops;
    world->solve_residual = residual;
    return stops;
}
void rcdContacts_StoreImpulses(rcdWorld *world);

/* contact_solver_accelerated.c */
rcdStatus rcdAcceleratedSweep_Reserve(rcdAcceleratedSweep *sweep, int contacts);
void rcdAcceleratedSweep_Free(rcdAcceleratedSweep *sweep);
void rcdContacts_SolveAccelerated(rcdWorld *world, rcdStepStats *stats);

/* contact_solver_coloured.c */
/* Grows the working set for that many contacts and bodies; rcdContacts_Build
 * calls it for the coloured variant, before the step changes anything. */
rcdStatus rcdColouredSweep_Reserve(rcdColouredSweep *sweep, int contacts, int bodies);
void rcdContacts_SolveColoured(rcdWorld *world, rcdStepStats *stats);
void rcdContacts_SolveColouredAccelerated(rcdWorld *world, rcdStepStats *stats);
/* Colours the current rows into world->coloured, whose capacity must have
 * been reserved for them: the first part of rcdContacts_SolveColoured,
 * separate so that tests can check it. */
void rcdContacts_Colour(rcdWorld *world);
void rcdColouredSweep_Free(rcdColouredSweep *sweep);
size_t rcdColouredSweep_MemoryBytes(const rcdColouredSweep *sweep);

static inline double rcd_wrap_periodic(double x, double width) {
    x = fmod(x, width);
    if (x < 0.0) x += width;
    if (x >= width) x -= width;
    return x;
}

static inline double rcd_minimum_image(double dx, double width) {
    return dx - width * nearbyint(dx / width);
}

#endif
