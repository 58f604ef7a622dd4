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
    /* The solver variant's own working set, which only its file reads
     * (solver_variants.c's table creates, grows and frees it); NULL until
     * the variant's first step, and for the serial variant. */
    void *solver_workspace;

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
void rcdContacts_StoreImpulses(rcdWorld *world);

/* contact_residual.c */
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

/* solver_variants.c: the table of solver variants. */
/* Sweeps with the world's solver variant. */
void rcdContacts_Solve(rcdWorld *world, rcdStepStats *stats);
/* Grows the variant's working set for that many contacts and the world's
 * bodies; rcdContacts_Build calls it before the step changes anything. */
rcdStatus rcdSolverWorkspace_Reserve(rcdWorld *world, int contacts);
/* Frees the working set (a variant change, or the world's end). */
void rcdSolverWorkspace_Free(rcdWorld *world);
size_t rcdSolverWorkspace_MemoryBytes(const rcdWorld *world);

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
