/* rollcd laboratory: sample preparation (size distribution, geometric
 * deposition, settling under the confining pressure) and the simple-shear
 * protocol with its fault checks (docs/LAB.md). Builds the initial state
 * that the engine then steps, and drives the top wall. */
#ifndef ROLLCD_LAB_H
#define ROLLCD_LAB_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Draws count diameters in [d_min, d_max] whose number density is
 * proportional to d^-2, so that every diameter interval holds the same solid
 * area ("uniform by volume fraction" in 2D). Deterministic for a seed. */
rcdStatus rcdSample_Diameters(uint64_t seed, int count, double d_min, double d_max,
                              double *diameters);

/* Sequential geometric deposition in a box periodic in x over [0, L) with a
 * bottom wall at y = 0: the disks are placed one at a time, in the given
 * order, each at the lowest position where it rests either on the bottom or
 * on two disks already placed (its centre between theirs), without
 * overlapping any placed disk. Writes centres into x (in [0, L)) and y.
 * The rule is geometric: a hole left under earlier disks counts when a
 * later disk fits it, reachable from above or not; in a box narrower than
 * a disk's reach, the two supports may be periodic images of one disk.
 * Ties in height go to the earliest-created candidate (the first disk is at
 * x = 0, the bottom row then grows from it in both directions). On failure
 * the contents of x and y are unspecified. */
rcdStatus rcdDeposit_Disks(double box_width, int count, const double *radii, double *x,
                           double *y);


/* The smallest sample a run configuration accepts (rcdConfig_Validate):
 * fewer disks cannot stack the few layers between the walls that a shear
 * test measures (one disk gave mu* = 6421, two an overlap of 3e-2 <d>). */
enum { RCD_SAMPLE_MIN_DISKS = 20 };
/* The narrowest box a run configuration accepts, in largest diameters: a
 * row holds a few of the largest disks side by side. rcdPacking_Create's
 * automatic width is never below it either. */
#define RCD_SAMPLE_MIN_WIDTH_IN_D_MAX 4.0

/* Where settling stands, after a quench. */
typedef struct rcdSettleProgress {
    int step, max_steps;
    double wall_move;     /* the top wall's move over the last interval, units of d */
    double settled_below; /* settle_displacement: settled once wall_move is below it */
} rcdSettleProgress;

/* A dense polydisperse packing settled under a confining pressure: the
 * starting point of shear tests and benchmarks. */
typedef struct rcdPackingDef {
    int disk_count;          /* N >= 1 */
    uint64_t seed;           /* diameters and deposition order */
    double d_min, d_max;     /* diameter range, default [0.6, 2.4] */
    double box_width;        /* L; 0 picks 100 <d> sqrt(N / 7500), the article's aspect, or
                              * RCD_SAMPLE_MIN_WIDTH_IN_D_MAX d_max or the narrowest box the
                              * engine allows, whichever is wider */
    double pressure;         /* sigma: top wall force -sigma L, default 1 */
    double top_wall_mass_per_width; /* wall mass = this * L, default 1 */
    /* Settling runs the real dynamics with two interventions, since only its
     * end state matters: all kinetic energy is removed every
     * settle_quench_interval steps (rattlers would drift for ever in zero
     * gravity), and velocities are scaled down whenever a disk moves faster
     * than settle_speed_cap (in units of sqrt(sigma/rho)): an impact at
     * relative speed u leaves an overlap up to dt u with rigid contacts.
     * It is settled when the top wall moved less than settle_displacement
     * over one interval. */
    int settle_quench_interval;  /* default 300 steps */
    double settle_speed_cap;     /* default 0.03 */
    double settle_displacement;  /* default 1e-4 (units of d) */
    int settle_max_steps;        /* default 30000 */
    double settle_tolerance;     /* NLGS tolerance while settling (default 1e-5); 0: the world's */
    int settle_max_sweeps;       /* NLGS sweep limit while settling (default 0: the world's), so that a
                                  * run with another sweep limit can start from the same packing */
    double settle_time_step;     /* time step while settling (default 0: the world's), so that a run
                                  * with another time step can start from the same packing */
    int settle_variant;          /* NLGS variant while settling (default -1: the world's), so that runs
                                  * with other variants can start from the same packing */
    /* Called after every quench while settling (NULL, the default: not
     * at all), so that a long settling can report how it goes. */
    void (*settle_progress)(const rcdSettleProgress *progress, void *user);
    void *settle_progress_user;
} rcdPackingDef;


rcdPackingDef rcdDefaultPackingDef(void);

typedef struct rcdPackingReport {
    int disk_count;
    double mean_diameter;      /* measured <d> */
    double box_width;
    double deposited_height;   /* max(y + R) after deposition */
    double initial_solid_fraction; /* disk area / (L * deposited height) */
    double solid_fraction;     /* disk area / (L * (y_top - y_bottom)) after settling */
    int settle_steps;
    int64_t settle_nonconverged_steps; /* NLGS steps that hit the sweep limit while settling */
    bool settled;              /* the wall criterion was met within the step limit */
} rcdPackingReport;

/* Draws the sizes, deposits the disks, puts the top wall on the packing and
 * steps until the packing is at rest under the pressure. world_def supplies
 * the solver settings and coefficients (time step, tolerance, mu_s, mu_r,
 * wall coefficients, ...); the box, walls and drive are set from def. The
 * world is the caller's to destroy. report may be NULL. */
rcdStatus rcdPacking_Create(const rcdPackingDef *def, rcdWorldDef world_def, rcdWorld **out,
                            rcdPackingReport *report);

/* Disks of the caller's own, to settle instead of drawn and deposited ones:
 * centres and radii (units of d) in a box of width box_width, periodic in
 * x, above the bottom wall at y = 0. */
typedef struct rcdPackingDisks {
    int count;
    double box_width;
    const double *x, *y, *radius;
} rcdPackingDisks;

/* What is wrong with a rcdPackingDisks, so that a reader can name it. */
typedef enum rcdPackingProblemKind {
    RCD_PACKING_OK,
    RCD_PACKING_BAD_DISK, /* first: a radius that is not positive, or a position that is not finite */
    RCD_PACKING_OUTSIDE,  /* first: a centre outside [0, box_width) in x, or a disk below the bottom wall */
    RCD_PACKING_NARROW,   /* the box is narrower than the engine allows: 2 (d_max + alert distance) */
    RCD_PACKING_OVERLAP,  /* first and second overlap by more than RCD_PACKING_OVERLAP_TOLERANCE */
} rcdPackingProblemKind;
typedef struct rcdPackingProblem {
    rcdPackingProblemKind kind;
    int first, second; /* disk indices, -1 where none */
} rcdPackingProblem;
/* Rigid disks must not interpenetrate: an overlap of a packing read back
 * from a snapshot (at most 1e-3 <d> in a run) passes, a larger one does not. */
#define RCD_PACKING_OVERLAP_TOLERANCE 1e-2

/* What, if anything, keeps the disks from making a packing for a world of
 * that alert distance: the first problem found. */
rcdPackingProblem rcdPackingDisks_Check(const rcdPackingDisks *disks, double alert_distance);

/* As rcdPacking_Create, from those disks: def's disk_count, seed, d_min,
 * d_max and box_width are not used, its pressure, wall mass and settling
 * parameters are. The top wall starts on the highest disk; a disk at most
 * the tolerance below the bottom wall is lifted onto it. Disks that cannot
 * make a packing give RCD_ERR_INVALID_ARGUMENT, and *problem (may be NULL)
 * says which (rcdPackingDisks_Check). */
rcdStatus rcdPacking_CreateFromDisks(const rcdPackingDef *def, rcdWorldDef world_def, const rcdPackingDisks *disks,
                                     rcdWorld **out, rcdPackingReport *report, rcdPackingProblem *problem);


/* Simple shear under constant confining pressure: the top wall moves at a
 * constant horizontal velocity v = I sqrt(sigma/rho) h0 / <d>, h0 the sample
 * height at the start, so that the shear rate v/h follows the target
 * inertial number I = gamma_dot <d> / sqrt(sigma/rho); its vertical motion
 * stays free under -sigma L. The cumulative strain adds v dt / h each step. */
typedef struct rcdShearDef {
    double inertial_number;  /* target I, default 1e-3 */
    double strain;           /* cumulative strain to reach, default 2 */
    double pressure;         /* sigma, default 1 (must match the packing's) */
    double mean_diameter;    /* <d> of the sample, > 0 (from rcdPackingReport) */
    double steady_fraction;  /* averages over the last fraction of the strain, default 0.6 */
    int observe_interval;    /* steps between observer calls, default 100 */
    /* Faults stop the run with RCD_ERR_NUMERICAL, the state saying which
     * (rcdShearState.fault); 0 switches a check off. */
    /* Runaway: a disk faster than the top wall's speed plus this many
     * sqrt(sigma/rho), default 10. Judged on the pressure's velocity scale,
     * not the wall's: a dense flow under sigma moves no disk faster than
     * about sqrt(sigma/rho) relative to the wall (a disk pushed by sigma d
     * over one diameter reaches 1.6 sqrt(sigma/rho)), whatever the shear
     * rate, while a rattler's bounce in a quasi-static flow can exceed 100
     * times the wall's speed (docs/LAB.md, "Faults"). */
    double max_speed;
    int max_nonconverged_streak; /* this many steps in a row ending at the sweep limit, default 10000 */
    int max_detached_steps;      /* this many steps in a row without a force on the top wall, default 1000 */
    /* Call the observer after every step, not every observe_interval
     * steps (default false): for an observer that keeps schedules of its
     * own on the strain (rcdStrainSchedule_Next). */
    bool observe_every_step;
} rcdShearDef;

typedef enum rcdShearFault {
    RCD_SHEAR_FAULT_NONE,
    RCD_SHEAR_FAULT_NOT_FINITE,     /* a position, velocity or the residual became NaN or infinite */
    RCD_SHEAR_FAULT_RUNAWAY,        /* fault_value: the largest disk speed */
    RCD_SHEAR_FAULT_NOT_CONVERGING, /* fault_value: steps in a row at the sweep limit */
    RCD_SHEAR_FAULT_DETACHED,       /* fault_value: steps in a row without a top wall force */
} rcdShearFault;

/* "runaway velocity", ... */
const char *rcdShearFault_String(rcdShearFault fault);

rcdShearDef rcdDefaultShearDef(void);

typedef struct rcdShearProgress {
    int64_t step;
    double strain;
    double shear_rate;       /* v / h now */
    double wall_ratio;       /* tau_wall / sigma_wall from the top wall's contact forces */
    double height;           /* y_top - y_bottom */
    rcdStepStats stats;      /* of the last step */
    bool last;               /* the run's last step: the target strain is reached */
} rcdShearProgress;

/* A schedule every `step` of strain: the first multiple of step above
 * strain (INFINITY for step <= 0). An observer called after every step
 * acts at the step where the strain crosses each multiple, whatever the
 * steps' size, and once. */
double rcdStrainSchedule_Next(double strain, double step);

/* Called every observe_interval steps and after the last step; a non-zero
 * return stops the run (reported as RCD_ERR_STATE). */
typedef int (*rcdShearObserver)(const rcdWorld *world, const rcdShearProgress *progress, void *user);

typedef struct rcdShearSummary {
    int64_t steps;
    double strain;
    double initial_height;       /* h0, which set the wall velocity */
    double wall_ratio_mean;      /* over the steady-state window */
    double inertial_number_mean; /* achieved, over the steady-state window */
    double height_mean;          /* over the steady-state window */
    double sweeps_mean;
    double closing_rounds_mean;  /* solves redone per step with the contacts a step closed (speculative rule) */
    int64_t nonconverged_steps;
    double max_overlap;          /* over the whole run */
    double max_residual;
    double max_disk_speed;       /* over the whole run, in units of sqrt(sigma/rho) since rho = 1 */
} rcdShearSummary;

/* Shears a world built by rcdPacking_Create (or any world with a top wall)
 * to the target strain. observer may be NULL; summary may be NULL. */
rcdStatus rcdShear_Run(rcdWorld *world, const rcdShearDef *def, rcdShearObserver observer, void *user,
                       rcdShearSummary *summary);

/* Everything the protocol carries from step to step, so that a run can be
 * checkpointed and continued: rcdShear_Run is rcdShear_Start followed by
 * rcdShear_Continue. The state is plain data (saved by checkpoints); when
 * the observer is called it is up to date with the step just taken. */
typedef struct rcdShearState {
    double wall_velocity;   /* imposed, from h0 */
    double initial_height;  /* h0 */
    double strain;
    int64_t steps;
    int64_t steady_steps;
    double ratio_sum, rate_sum, height_sum; /* over the steady-state window */
    double max_overlap, max_residual;
    double max_disk_speed;  /* the largest disk speed after any step (the runaway check's quantity) */
    int64_t sweeps_at_start, nonconverged_at_start; /* world counters when the shear began */
    int64_t nonconverged_streak, detached_streak;    /* steps in a row, for the fault checks */
    int64_t closing_rounds;                          /* over the shear, rcdStepStats.contact_rounds summed */
    /* Set when rcdShear_Continue stops on a fault, at step `steps`. */
    rcdShearFault fault;
    double fault_value, fault_limit;
} rcdShearState;

/* Sets the wall drive and the starting state. */
rcdStatus rcdShear_Start(rcdWorld *world, const rcdShearDef *def, rcdShearState *state);
/* Steps from state until the target strain. The world must be the one the
 * state belongs to (or its restored copy). */
rcdStatus rcdShear_Continue(rcdWorld *world, const rcdShearDef *def, rcdShearState *state,
                            rcdShearObserver observer, void *user, rcdShearSummary *summary);
/* One line saying where and why the run stopped on its fault: "stopped at
 * step S (strain G): runaway velocity: largest disk speed V (limit W)". */
void rcdShearState_DescribeFault(const rcdShearState *state, char *message, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
