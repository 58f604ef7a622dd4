/* rollcd: contact dynamics of rigid disks with sliding friction and rolling
 * resistance. Public engine API.
 *
 * A world holds disks in a box that is periodic in x, between a fixed bottom
 * wall and a top wall whose horizontal velocity is imposed and whose vertical
 * motion is free under an applied force. Every step solves the contact laws
 * (Signorini, Coulomb, rolling resistance) exactly with non-linear
 * Gauss-Seidel inside a Moreau-Jean theta time step.
 *
 * Conventions (see docs/MODEL.md): for a contact between bodies i and j the
 * normal n points from i to j, t = (-n_y, n_x); the impulse r_n n + r_t t acts
 * on j (its opposite on i) and the rolling torque impulse m acts on i (-m on
 * j). For a wall contact the wall is i for the bottom wall and j for the top
 * wall, so n = (0, 1) always. Forces reported are impulses divided by the
 * time step. */
#ifndef ROLLCD_ROLLCD_H
#define ROLLCD_ROLLCD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* What every function of rollcd returns:
 *   INVALID_ARGUMENT  the input is not acceptable: an argument, or the
 *                     content of a file read (missing, malformed, corrupt)
 *   OUT_OF_MEMORY     an allocation failed
 *   NUMERICAL         the computation left the finite numbers, or a
 *                     quantity is undefined for these data
 *   STATE             not possible now: called out of order, stopped by
 *                     its caller (an observer), or a helper program
 *                     (gnuplot) missing or failing
 *   IO                the file system refused to create, write, sync or
 *                     rename a file (a full disk, no permission, no folder) */
typedef enum rcdStatus {
    RCD_OK = 0,
    RCD_ERR_INVALID_ARGUMENT = 1,
    RCD_ERR_OUT_OF_MEMORY = 2,
    RCD_ERR_NUMERICAL = 3,
    RCD_ERR_STATE = 4,
    RCD_ERR_IO = 5
} rcdStatus;

/* A static string naming the status. */
const char *rcdStatus_String(rcdStatus status);

/* Body identifiers used in contact queries: disks are 0..N-1. */
enum { RCD_BOTTOM_WALL = -1, RCD_TOP_WALL = -2 };

/* Which contacts a step enforces (docs/MODEL.md, "Time stepping"); g' is a
 * contact's anticipated gap g + (1 - theta) dt u_n. */
typedef enum rcdContactRule {
    /* Also the open contacts the step is predicted to close, with
     * u_n >= -g'/dt: they close to contact instead of overlapping. */
    RCD_CONTACT_RULE_SPECULATIVE,
    /* The plain rule: enforced when g' <= 0, with u_n >= 0. */
    RCD_CONTACT_RULE_PLAIN,
} rcdContactRule;

/* "speculative", "plain"; NULL for a value out of range. */
const char *rcdContactRule_String(rcdContactRule rule);

/* The lever l of a disk-disk contact's rolling law |M| <= mu_r l f_n
 * (a disk-wall contact's lever is the disk's radius R whatever this is).
 * The article's, and the default, is R_i + R_j; the others are there to
 * test how the map's symmetry about mu_s = mu_r depends on it (issue 41). */
typedef enum rcdRollingLever {
    RCD_LEVER_SUM,          /* R_i + R_j ("sum") */
    RCD_LEVER_MEAN,         /* (R_i + R_j) / 2 ("mean") */
    RCD_LEVER_HARMONIC_MEAN /* 2 R_i R_j / (R_i + R_j) ("harmonic_mean") */
} rcdRollingLever;

/* "sum", "mean", "harmonic_mean"; NULL for a value out of range. */
const char *rcdRollingLever_String(rcdRollingLever lever);
/* How NLGS sweeps the contacts of one step. */
typedef enum rcdSolverVariant {
    /* One thread, contacts in row order (bottom wall, disk pairs, top wall):
     * the reference. */
    RCD_SOLVER_SERIAL = 0,
    /* Contacts coloured each step so that no two of a colour share a disk,
     * each colour's contacts solved in parallel (OpenMP), the top wall's
     * contacts last in every sweep. Another Gauss-Seidel order, hence other
     * iterates than serial; the same bits for every thread count. */
    RCD_SOLVER_COLOURED = 1,
    /* One thread, contacts by height (bottom to top), Nesterov momentum on
     * the impulses between sweeps with adaptive restart, stopped when both
     * the change per sweep and the natural-map residual are below the
     * tolerance; past half the sweep limit, under-relaxed sweeps. Fewer
     * sweeps than serial in shear (docs/MODEL.md, "Variants"). The only
     * variant whose sweep order does not depend on where the cells cut the
     * box (tests/test_periodic.c). */
    RCD_SOLVER_ACCELERATED = 2,
    /* The coloured sweeps with the accelerated variant's momentum, restart,
     * residual stop and fallback: threads and fewer sweeps together; the
     * same bits for every thread count. The default (on one thread): the
     * fastest on the shear benchmarks (docs/PERFORMANCE.md), with the
     * accelerated variant's readings within what the seeds resolve
     * (docs/VALIDATION.md, "The colour order at the corners of the map"). */
    RCD_SOLVER_COLOURED_ACCELERATED = 3,
    RCD_SOLVER_VARIANT_COUNT
} rcdSolverVariant;

/* "serial", "coloured", "accelerated", "coloured-accelerated"; NULL for a
 * value that is not a variant. */
const char *rcdSolverVariant_String(rcdSolverVariant variant);
/* The variant of that name (not NULL) into *variant, left alone
 * otherwise; false for a name that is none of them. */
bool rcdSolverVariant_FromString(const char *name, rcdSolverVariant *variant);

/* More threads than this for one world is a mistake, not a machine. */
enum { RCD_SOLVER_MAX_THREADS = 1024 };

typedef struct rcdWorldDef {
    double box_width;            /* L: the box is periodic in x over [0, L) */
    double bottom_wall_y;        /* fixed bottom wall */
    double top_wall_y;           /* initial top wall position */
    bool top_wall_enabled;       /* false: no top wall (deposition, free tests) */
    double top_wall_mass;        /* mass of the top wall's vertical motion, > 0 */
    double top_wall_velocity_x;  /* imposed horizontal velocity */
    double top_wall_force_y;     /* applied vertical force, e.g. -sigma * L */
    double gravity_x, gravity_y; /* body acceleration on disks (0 in the lab) */
    double time_step;            /* dt > 0 */
    double theta;                /* Moreau-Jean theta in (0, 1], default 1/2 */
    double mu_s, mu_r;           /* disk-disk sliding and rolling coefficients */
    double wall_mu_s, wall_mu_r; /* wall coefficients; INFINITY = inhibited */
    double alert_distance;       /* broad-phase margin on the gap, > 0 */
    double tolerance;            /* NLGS stop: relative impulse change per sweep */
    int max_sweeps;              /* NLGS sweep limit per step */
    bool warm_start;             /* start each step from the last impulses (default) */
    rcdContactRule contact_rule; /* which contacts are enforced, and how (default speculative) */
    rcdSolverVariant solver_variant; /* default RCD_SOLVER_COLOURED_ACCELERATED */
    int solver_threads;          /* coloured variants: 0 = OpenMP's default, else 1..RCD_SOLVER_MAX_THREADS
                                  * (default 1) */
    int closing_rounds;          /* speculative rule: solves redone per step with the contacts the step
                                  * closed (default 8; 0: the first solve stands) */
    rcdRollingLever rolling_lever; /* disk-disk lever of the rolling law (default R_i + R_j) */
    double overlap_relaxation;   /* speculative rule: an enforced contact overlapping by more than
                                  * overlap_slop times its size R_i + R_j (R at a wall) must open at
                                  * this fraction of the excess a step, u_n >= beta (delta - slop)/dt
                                  * (default 1e-3; 0: off) */
    double overlap_slop;         /* the overlap, in units of the contact's size, left alone by
                                  * overlap_relaxation (default 2e-4) */
} rcdWorldDef;

/* Defaults: L = 10, walls at 0 and 10, top wall mass 1, no gravity,
 * dt = 0.01, theta = 0.5, mu_s = mu_r = 0, wall coefficients INFINITY,
 * alert 0.1, tolerance 1e-4, 1000 sweeps, warm start, coloured-accelerated
 * solver on one thread,
 * speculative contacts. */
/* The lever l of the rolling law |M| <= mu_r l f_n for a contact between
 * radii radius_i and radius_j, a wall counting as radius 0: the kind's
 * formula for two disks, the disk's radius against a wall. One definition
 * for the engine and the analysis that classifies contacts from stored
 * forces. */
double rcdContactLaw_RollingLever(rcdRollingLever lever, double radius_i, double radius_j);

rcdWorldDef rcdDefaultWorldDef(void);

typedef struct rcdDiskDef {
    double x, y, angle;
    double velocity_x, velocity_y, angular_velocity;
    double radius;  /* > 0 */
    double density; /* > 0; mass = density * pi R^2, inertia = m R^2 / 2 */
} rcdDiskDef;

rcdDiskDef rcdDefaultDiskDef(void);

typedef struct rcdWorld rcdWorld;

/* Creates a world; *out is NULL on failure. */
rcdStatus rcdWorld_Create(const rcdWorldDef *def, rcdWorld **out);
void rcdWorld_Destroy(rcdWorld *world);

/* Appends a disk; its index is the current disk count. The disk must lie
 * between the walls, and the box must be wide enough that no two disks can
 * reach each other through two periodic images: L >= 2 (2 R_max + alert). */
rcdStatus rcdWorld_AddDisk(rcdWorld *world, const rcdDiskDef *def, int *index);

typedef struct rcdStepStats {
    int sweeps;              /* NLGS sweeps done this step, all rounds */
    int contact_rounds;      /* solves redone with contacts the step closed */
    bool converged;          /* stopping tolerance reached within max_sweeps */
    double change;           /* relative impulse change of the last sweep */
    double residual;         /* complementarity residual of the final state */
    int contact_count;       /* enforced contacts (walls included) */
    int candidate_count;     /* disk pairs in the broad-phase list */
    bool broad_phase_rebuilt;
    double max_overlap;      /* largest overlap, over all candidates, after the step */
    double broad_phase_seconds; /* detection, contact building and integration */
    double solver_seconds;      /* the solves, closing rounds and residual */
    /* The same wall time by stage (they add up to the two above): */
    double detect_seconds;      /* broad phase and narrow phase */
    double build_seconds;       /* the step's contact rows (local frames, Delassus blocks, colours) */
    double solve_seconds;       /* the warm start and the first NLGS solve */
    double closing_seconds;     /* the closing rounds, their rebuilds included */
    double residual_seconds;    /* the stop-independent residual and storing the impulses */
    double integrate_seconds;   /* positions */
} rcdStepStats;

/* Advances one time step. stats may be NULL. */
rcdStatus rcdWorld_Step(rcdWorld *world, rcdStepStats *stats);

typedef struct rcdCounters {
    int64_t steps;
    int64_t nonconverged_steps;
    int64_t sweeps;
    int64_t broad_phase_rebuilds;
    int64_t contact_updates; /* contacts times sweeps, the ones left alone as open included */
} rcdCounters;

rcdCounters rcdWorld_GetCounters(const rcdWorld *world);

int rcdWorld_GetDiskCount(const rcdWorld *world);
const rcdWorldDef *rcdWorld_GetDef(const rcdWorld *world);
double rcdWorld_GetTime(const rcdWorld *world);

typedef struct rcdDiskState {
    double x, y, angle;
    double velocity_x, velocity_y, angular_velocity;
    double radius, mass, inertia;
} rcdDiskState;

/* Copies up to capacity disks starting at first into out; returns the count. */
int rcdWorld_GetDisks(const rcdWorld *world, int first, int capacity, rcdDiskState *out);

/* Overwrites a disk's velocities (for tests and protocols). */
rcdStatus rcdWorld_SetDiskVelocity(rcdWorld *world, int index, double vx, double vy, double w);

/* Changes the NLGS stopping tolerance, sweep limit and warm start. */
rcdStatus rcdWorld_SetSolverSettings(rcdWorld *world, double tolerance, int max_sweeps, bool warm_start);

/* Changes the time step. The warm-start impulses are rescaled by the ratio
 * of the steps, so that they stand for the same forces and the next solve
 * starts as close as it did. */
rcdStatus rcdWorld_SetTimeStep(rcdWorld *world, double time_step);

/* Changes the NLGS variant and its thread count (as in rcdWorldDef), e.g. to
 * compare variants on one packing. */
rcdStatus rcdWorld_SetSolverVariant(rcdWorld *world, rcdSolverVariant variant, int threads);

/* Multiplies every disk velocity and the top wall's vertical velocity by
 * factor in [0, 1] (the imposed horizontal wall velocity stays). With 0 it is
 * a quench that removes the kinetic energy: for preparing samples, never
 * called by the engine itself. */
rcdStatus rcdWorld_ScaleVelocities(rcdWorld *world, double factor);

/* The largest disk speed |v| (translation only). */
double rcdWorld_GetMaxDiskSpeed(const rcdWorld *world);

typedef struct rcdWallState {
    double top_y, top_velocity_y, top_x_displacement, top_velocity_x;
    double bottom_y;
    /* Contact forces of the last step exerted by the disks on the wall. */
    double bottom_force_x, bottom_force_y, top_force_x, top_force_y;
} rcdWallState;

rcdWallState rcdWorld_GetWallState(const rcdWorld *world);

/* Changes the imposed horizontal velocity and applied vertical force of the
 * top wall, e.g. to switch from settling to shear. */
rcdStatus rcdWorld_SetTopWallDrive(rcdWorld *world, double velocity_x, double force_y);

typedef struct rcdContactData {
    int body_i, body_j;       /* disk indices or RCD_BOTTOM_WALL / RCD_TOP_WALL */
    double normal_x, normal_y;
    double point_x, point_y;  /* x_i + (R_i + gap/2) n; may lie outside [0, L) */
    double gap;               /* gap at the start of the step */
    double normal_force, tangential_force, rolling_torque;
    /* Statuses of the final local solve: only for f_n > 0 and a finite
     * coefficient (mu = 0 included); enforced contacts may carry f_n = 0. */
    bool sliding;             /* |f_t| = mu_s f_n: tangential impulse at its bound */
    bool rolling;             /* |M| = mu_r l f_n: rolling impulse at its bound */
} rcdContactData;

/* Enforced contacts of the last step. */
int rcdWorld_GetContactCount(const rcdWorld *world);
int rcdWorld_GetContacts(const rcdWorld *world, int first, int capacity, rcdContactData *out);

/* Memory held by the world, in bytes (for benchmarks). */
size_t rcdWorld_GetMemoryBytes(const rcdWorld *world);

/* The complete dynamic state of a world (definition, bodies, walls,
 * warm-start impulses, broad-phase list, counters, time) as a byte image
 * that ends with a checksum: a world created from it steps bit for bit as
 * the original would have, the basis of checkpoints. Native byte order.
 * *image is allocated; release it with free(). */
rcdStatus rcdWorld_SaveState(const rcdWorld *world, uint8_t **image, size_t *size);
/* Rebuilds a world from rcdWorld_SaveState's image. A truncated, corrupted
 * or inconsistent image, or one of another format version, gives
 * RCD_ERR_INVALID_ARGUMENT and *out = NULL. */
rcdStatus rcdWorld_CreateFromState(const uint8_t *image, size_t size, rcdWorld **out);
/* The format this library writes; it changes whenever the image layout
 * does. It reads that one and RCD_WORLD_STATE_OLDEST_VERSION to it: 4 added
 * the rolling lever, which every version 3 image had as R_i + R_j; 5 the
 * overlap relaxation, off in every earlier image. */
enum { RCD_WORLD_STATE_VERSION = 5, RCD_WORLD_STATE_OLDEST_VERSION = 3 };
/* The format version an image declares, read from its header alone: -1
 * when it is not a world image. Tells an image of another rollcd from a
 * corrupt one. */
int rcdWorld_GetStateVersion(const uint8_t *image, size_t size);

#ifdef __cplusplus
}
#endif

#endif
