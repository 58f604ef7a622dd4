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

typedef struct rcdVelocity {
    double vx, vy, w;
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

    rcdContactRow *rows;
    rcdContactInfo *infos;
    int contact_count, contact_capacity;

    rcdWallState walls;
    rcdCounters counters;
};

/* world.c */
/* Grows every per-body array to capacity bodies. */
rcdStatus rcdBodies_Grow(rcdWorld *world, int capacity);

/* broad_phase.c */
rcdStatus rcdBroadPhase_Update(rcdWorld *world, bool *rebuilt);
void rcdBroadPhase_Free(rcdBroadPhase *broad);

/* contact_solver.c */
rcdStatus rcdContacts_Detect(rcdWorld *world, bool *rebuilt);
rcdStatus rcdContacts_Build(rcdWorld *world);
void rcdContacts_WarmStart(rcdWorld *world);
void rcdContacts_Solve(rcdWorld *world, rcdStepStats *stats);
/* How far beyond the predicted gap speculative contacts are enforced (0
 * under the plain rule). */
double rcdContacts_SpeculativeMargin(const rcdWorld *world);
double rcdContacts_Residual(const rcdWorld *world);
void rcdContacts_StoreImpulses(rcdWorld *world);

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
