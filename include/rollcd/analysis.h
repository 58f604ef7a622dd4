/* rollcd analysis: the micromechanical measurements of Estrada, Taboada &
 * Radjai, PRE 78, 021301 (2008), computed from a state given
 * as plain arrays. Nothing here steps or even reads a world: the caller fills
 * an rcdFrame from rcdWorld_GetDisks / rcdWorld_GetContacts or from a
 * snapshot file, so live runs and post-processing share one code path.
 * Outputs go to caller-owned structs and arrays. Formulas, sign conventions,
 * tolerances, bins and estimators are documented in docs/ANALYSIS.md.
 *
 * Conventions used throughout:
 * - Only force-carrying contacts (f_n > 0) enter any measurement: with
 *   |f_t| <= mu_s f_n and |M| <= mu_r l f_n a contact with f_n = 0 carries
 *   nothing, and dropping it keeps every decomposition exactly additive.
 * - The stress tensor is compression-positive: sigma = -(1/V) sum_p sum_c
 *   f^c (x) r^c with f^c the force on p. As a genuine tensor this makes
 *   sigma_xy NEGATIVE when the top wall drags the sample towards +x (major
 *   principal direction near 3 pi / 4). The shear stress is therefore
 *   tau = -sigma_xy, the x traction the top wall exerts on the sample, and
 *   mu* = tau / sigma_yy > 0 for a top wall moving in +x.
 * - "Network" measurements (coordination, fabric, mean force, force levels,
 *   PDFs) use disk-disk contacts only; stress sums include wall contacts
 *   through their disk, since the wall forces are what loads the sample. */
#ifndef ROLLCD_ANALYSIS_H
#define ROLLCD_ANALYSIS_H

#include <stdbool.h>
#include <stdint.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- input */

/* A read-only view of one state. Disks need x, y and radius only. Contacts
 * follow rollcd.h: n from i to j (minimum image), t = (-n_y, n_x), f_n n +
 * f_t t acts on j, the rolling torque M on i; the bottom wall is always
 * body_i and the top wall always body_j, with n = (0, 1). The contact
 * geometry is taken from the normal and the gap, never from positions, so
 * periodic images need no special handling: the branch from disk i to the
 * contact point is (R_i + g/2) n, from j it is -(R_j + g/2) n, and from a
 * disk to a wall it is (R + g) times -n (bottom) or +n (top). Set gap = 0
 * where a snapshot does not store it. */
typedef struct rcdFrame {
    const rcdDiskState *disks;
    int disk_count;
    const rcdContactData *contacts;
    int contact_count;
    double box_width;     /* L */
    double bottom_wall_y;
    double top_wall_y;    /* V = L (top_wall_y - bottom_wall_y) */
} rcdFrame;

/* RCD_ERR_INVALID_ARGUMENT for a malformed frame: missing arrays, a
 * non-positive box, radius or volume, a body index out of range, a wall on
 * the wrong side of its contact, a normal that is not a unit vector (1e-6)
 * or not (0, 1) at a wall, a non-finite position, gap, force or torque. */
rcdStatus rcdFrame_Validate(const rcdFrame *frame);

/* Buffers that a world's frames are read into, grown as needed: start from
 * a zeroed one, release it with rcdFrameBuffer_Free. */
typedef struct rcdFrameBuffer {
    rcdDiskState *disks;
    int disk_capacity;
    rcdContactData *contacts;
    int contact_capacity;
} rcdFrameBuffer;

/* The world's disks, the enforced contacts of its last step and its walls
 * as a frame whose arrays are the buffer's (valid until the buffer next
 * grows or is freed). RCD_ERR_OUT_OF_MEMORY when the buffer cannot grow. */
rcdStatus rcdFrame_FromWorld(const rcdWorld *world, rcdFrameBuffer *buffer, rcdFrame *frame);
void rcdFrameBuffer_Free(rcdFrameBuffer *buffer);

/* How contacts are classified. The coefficients are the ones the run used:
 * walls inhibit sliding and rolling with INFINITY, so such a contact is
 * never sliding nor rolling. */
typedef struct rcdAnalysisDef {
    double mu_s, mu_r;           /* disk-disk */
    double wall_mu_s, wall_mu_r; /* disk-wall, INFINITY = inhibited */
    /* eps: sliding iff |f_t| >= (1 - eps) mu_s f_n, rolling iff
     * |M| >= (1 - eps) mu_r l f_n. The solver projects onto the bound
     * exactly, so mobilised contacts sit on it to round-off. With mu = 0
     * every force-carrying contact is sliding (rolling): 0 >= 0. */
    double mobilization_tolerance;
    rcdRollingLever rolling_lever; /* the disk-disk lever l the run used */
} rcdAnalysisDef;

/* mu_s = mu_r = 0, wall coefficients INFINITY, tolerance 1e-6, the lever
 * R_i + R_j. */
rcdAnalysisDef rcdDefaultAnalysisDef(void);

/* The coefficients and lever of a world definition, default tolerance. */
rcdAnalysisDef rcdAnalysisDef_FromWorldDef(const rcdWorldDef *world_def);

/* ------------------------------------------------------- contact classes */

typedef enum rcdContactClass {
    RCD_CLASS_S_NR = 0,  /* sliding, not rolling */
    RCD_CLASS_NS_R = 1,  /* not sliding, rolling */
    RCD_CLASS_S_R = 2,   /* sliding and rolling */
    RCD_CLASS_NS_NR = 3, /* interlocked */
    RCD_CLASS_COUNT = 4,
    RCD_CLASS_NO_FORCE = 4 /* f_n <= 0: not classified, in no sum */
} rcdContactClass;

/* Writes one class per contact into classes (contact_count entries). */
rcdStatus rcdAnalysis_ClassifyContacts(const rcdFrame *frame, const rcdAnalysisDef *def,
                                       rcdContactClass *classes);

/* ---------------------------------------------------------------- stress */

/* Compression-positive, first index the force component: xy = -(1/V)
 * sum f_x r_y. In the simple shear of the lab xy < 0 (see above). The
 * tensor is not symmetric in general: the wall contacts' rolling torques
 * make xy - yx = -(sum of wall torques on disks) / V in equilibrium. */
typedef struct rcdStress {
    double xx, xy, yx, yy;
} rcdStress;

/* Stress of the force-carrying contacts with selected[c] true (selected
 * NULL: all of them), divided by the full volume V, so that stresses of
 * disjoint selections add up to the stress of their union. */
rcdStatus rcdAnalysis_Stress(const rcdFrame *frame, const bool *selected, rcdStress *out);

/* Principal values of the symmetric part and the direction of the major
 * (most compressive) one, in [0, pi); 0 for an isotropic tensor. */
typedef struct rcdPrincipalStress {
    double major, minor, major_direction;
} rcdPrincipalStress;

rcdPrincipalStress rcdStress_Principal(rcdStress stress);

/* -------------------------------------------- network and solid fraction */

typedef struct rcdNetwork {
    int disk_count;
    int contact_count;          /* force-carrying disk-disk contacts N_c */
    int wall_contact_count;     /* force-carrying disk-wall contacts */
    int rattler_count;          /* disks without any force-carrying contact */
    int load_carrying_count;    /* N*: disks left by the iterative removal */
    int load_contact_count;     /* disk-disk contacts between two of them */
    double coordination;        /* z = 2 N_c / N (disk-disk contacts only) */
    double load_coordination;   /* z* = 2 N_c* / N*, 0 when N* = 0 */
    double solid_fraction;      /* nu = sum pi R^2 / V */
    double load_solid_fraction; /* nu* = sum over load-carrying disks / V */
} rcdNetwork;

/* The load-carrying network: disks with fewer than two force-carrying
 * contacts (a wall contact counts for its disk) are removed, their contacts
 * taken off their neighbours' counts, until no such disk remains.
 * load_carrying (disk_count entries) may be NULL. Allocates scratch. */
rcdStatus rcdAnalysis_Network(const rcdFrame *frame, bool *load_carrying, rcdNetwork *out);

/* ----------------------------------------------------------------- fabric */

typedef struct rcdFabric {
    int contact_count;          /* contacts in the average */
    double xx, xy, yy;          /* F = <n (x) n>; xx + yy = 1 when count > 0 */
    double major, minor;        /* F1 >= F2 */
    double anisotropy;          /* a = 2 (F1 - F2) in [0, 2] */
    double direction;           /* theta_a in [0, pi); 0 when a = 0 */
} rcdFabric;

/* Fabric of the force-carrying disk-disk contacts with selected[c] true
 * (NULL: all). All zero when no contact is selected. */
rcdStatus rcdAnalysis_Fabric(const rcdFrame *frame, const bool *selected, rcdFabric *out);

/* a' = a cos 2 (theta_a - theta_sigma), article Eq. (20). */
double rcdFabric_SignedAnisotropy(const rcdFabric *fabric, double stress_direction);

/* <f_n> over force-carrying disk-disk contacts; 0 with count 0 if none. */
rcdStatus rcdAnalysis_MeanNormalForce(const rcdFrame *frame, double *mean, int *count);

/* Force-level classes of xi = f_n / <f_n> (<f_n> as above). BANDS follows
 * the article (Sec. V B, text before Eq. (21), Figs. 18-19): disjoint sets
 * S(xi), each contact in one, here [xi_k, xi_{k+1}) and [xi_last, inf).
 * ABOVE uses the cumulative sets xi > xi_k instead. */
typedef enum rcdForceLevelMode {
    RCD_FORCE_LEVEL_BANDS = 0,
    RCD_FORCE_LEVEL_ABOVE = 1
} rcdForceLevelMode;

typedef struct rcdForceLevel {
    double xi_lower, xi_upper; /* the set's range; upper INFINITY if open */
    double xi;                 /* abscissa: mean xi of its disk-disk contacts
                                * (BANDS; xi_lower when empty), xi_lower (ABOVE) */
    int contact_count;         /* disk-disk contacts (the fabric's) */
    int wall_contact_count;    /* wall contacts (in mu_star only) */
    rcdFabric fabric;
    double signed_anisotropy;  /* a'(xi), Eq. (20) on the set */
    double mu_star;            /* Eq. (22): tau(set) / sigma_yy(all contacts) */
} rcdForceLevel;

/* thresholds: level_count values, strictly increasing, >= 0 (e.g. 0, 0.25,
 * ..., 5). stress_direction: theta_sigma for a' (rcdStress_Principal of the
 * frame, or 3 pi / 4 as in the article). Wall contacts join the sets by their
 * own f_n / <f_n>, so in BANDS mode with thresholds[0] = 0 the mu_star add
 * up to mu*. xi0 (may be NULL) is rcdForceLevels_SignChange over the
 * non-empty levels. RCD_ERR_STATE when there is no force-carrying disk-disk
 * contact or sigma_yy <= 0. */
rcdStatus rcdAnalysis_ForceLevels(const rcdFrame *frame, const double *thresholds, int level_count,
                                  rcdForceLevelMode mode, double stress_direction,
                                  rcdForceLevel *levels, double *xi0);

/* xi0, where a'(xi) turns positive: after the first negative value, the
 * first value >= 0, linearly interpolated with the value before it. 0 when
 * no value is negative; the last xi, with *crossed false, when a' stays
 * negative to the end. xi strictly increasing. crossed may be NULL. Works
 * equally on one frame's levels and on a'(xi) averaged over snapshots. */
rcdStatus rcdForceLevels_SignChange(const double *xi, const double *signed_anisotropy, int count,
                                    double *xi0, bool *crossed);

/* Distributions P(theta) of disk-disk contact directions on [0, pi) (n and
 * -n are one direction) for strong (f_n > <f_n>) and weak (f_n <= <f_n>)
 * contacts, in bin_count equal bins [k pi / B, (k + 1) pi / B). Each is
 * normalised: sum P dtheta = 1 (isotropic: P = 1 / pi, as in Eq. (17)); all
 * zero for an empty set. Any output may be NULL. */
rcdStatus rcdAnalysis_OrientationDistribution(const rcdFrame *frame, int bin_count,
                                              double *strong, double *weak,
                                              int *strong_count, int *weak_count);

/* ------------------------------------------------------------------ PDFs */

typedef enum rcdForceQuantity {
    RCD_QUANTITY_NORMAL = 0,     /* f_n / <f_n> */
    RCD_QUANTITY_TANGENTIAL = 1, /* |f_t| / <|f_t|> */
    RCD_QUANTITY_TORQUE = 2,     /* |M| / <|M|> */
    RCD_QUANTITY_COUNT = 3
} rcdForceQuantity;

typedef struct rcdForcePoolDef {
    /* Wall contacts carry tangential forces and torques bounded by no
     * friction law (walls inhibit both); they are boundary loads, not the
     * bulk network, and are left out by default. */
    bool include_wall_contacts;
} rcdForcePoolDef;

rcdForcePoolDef rcdDefaultForcePoolDef(void);

/* The pooled raw values f_n, |f_t|, |M| of force-carrying contacts, fed
 * snapshot after snapshot and normalised by their pooled means when a PDF
 * is taken (the article's single <f_n> over the cumulated data). Zero it
 * with rcdForcePool_Init, release with rcdForcePool_Destroy. */
typedef struct rcdForcePool {
    rcdForcePoolDef def;
    int64_t count;
    int64_t capacity;
    double *values[RCD_QUANTITY_COUNT];
} rcdForcePool;

void rcdForcePool_Init(rcdForcePool *pool, const rcdForcePoolDef *def);
rcdStatus rcdForcePool_AddFrame(rcdForcePool *pool, const rcdFrame *frame);
void rcdForcePool_Destroy(rcdForcePool *pool);

/* Bins: [0, x_min), then low_bin_count log-spaced bins on [x_min, 1), then
 * high_bin_count linear bins on [1, x_max], x = value / pooled mean. The
 * first bin holds the smallest values (exact zeros included) and is not
 * fitted; it is linear because log bins cannot reach 0. */
typedef struct rcdPdfDef {
    int low_bin_count;   /* >= 1 */
    int high_bin_count;  /* >= 1 */
    double x_min;        /* in (0, 1) */
    double x_max;        /* > 1; <= 0: the largest sample (or 2 if that is
                          * <= 1), so that no sample overflows */
} rcdPdfDef;

/* 15 log bins from 1e-3 (5 per decade), 25 linear bins to the largest. */
rcdPdfDef rcdDefaultPdfDef(void);

/* 1 + low_bin_count + high_bin_count, or 0 for an invalid def. */
int rcdPdfDef_BinCount(const rcdPdfDef *def);

typedef struct rcdPdf {
    int bin_count;
    int64_t sample_count;   /* all samples, overflow included */
    int64_t overflow_count; /* samples above x_max (only with a given x_max) */
    double mean;            /* pooled mean of the raw values */
    double x_max;           /* the upper edge used */
    /* P ~ x^-alpha below the mean: weighted least squares of log P on log x
     * over the non-empty log bins (x at each bin's geometric centre). */
    double alpha;
    bool alpha_defined;     /* at least two non-empty log bins */
    /* P ~ exp(beta (1 - x)) above the mean: weighted least squares of log P
     * on x over the non-empty linear bins (x at the bin's middle). */
    double beta;
    bool beta_defined;
} rcdPdf;

/* The histogram of one pooled quantity. Arrays: edges bin_count + 1,
 * density and counts bin_count (bin_count from rcdPdfDef_BinCount); counts
 * may be NULL. density = count / (sample_count * width), so sum density *
 * width = 1 - overflow fraction (1 with the default x_max). Fits weight
 * each bin by its count (the inverse variance of log count for Poisson
 * counts), so sparse tail bins do not dominate. RCD_ERR_STATE when the pool
 * is empty or the mean is 0 (e.g. |M| with mu_r = 0). */
rcdStatus rcdForcePool_Pdf(const rcdForcePool *pool, rcdForceQuantity quantity, const rcdPdfDef *def,
                           double *edges, double *density, int64_t *counts, rcdPdf *out);

/* ------------------------------------------------- displacement profile */

typedef struct rcdProfileBin {
    double position_lower, position_upper; /* of eta = (y - y_b) / (y_t - y_b) */
    double mean_position;      /* mean eta of its disks; 0 when empty */
    double displacement_ratio; /* <dx> / dx_wall over its disks; 0 when empty */
    int count;
} rcdProfileBin;

/* Mean horizontal displacement in bin_count equal slabs of eta over [0, 1]
 * (disks outside are put in the end slabs), normalised by the top wall's
 * displacement: the article's <x>(y)/x_wall, Fig. 6. displacement_x holds
 * one unwrapped displacement per disk since the reference state. */
rcdStatus rcdAnalysis_DisplacementProfile(const rcdFrame *frame, const double *displacement_x,
                                          double wall_displacement_x, int bin_count,
                                          rcdProfileBin *bins);

/* --------------------------------------------------- snapshot measures */

typedef struct rcdSnapshotMeasures {
    double volume;
    rcdStress stress;
    rcdPrincipalStress principal;  /* major_direction is theta_sigma */
    double pressure;               /* sigma_yy */
    double shear_stress;           /* tau = -sigma_xy */
    double mu_star;                /* tau / sigma_yy */
    bool stress_defined;           /* sigma_yy > 0; else mu* and partials 0 */
    /* Top-wall contacts: sum of f_t (the +x force on the sample) over the
     * sum of f_n. */
    double wall_ratio;
    bool wall_ratio_defined;       /* some top-wall contact carries force */
    /* Partial coefficients tau(class) / sigma_yy over all force-carrying
     * contacts, walls in their class (ns-nr with infinite wall
     * coefficients); they add up to mu*. */
    double partial_mu[RCD_CLASS_COUNT];
    double k;                      /* (s-nr - ns-r) / (s-nr + ns-r) */
    bool k_defined;                /* denominator != 0; else k = 0 */
    int class_counts[RCD_CLASS_COUNT];      /* disk-disk contacts */
    int wall_class_counts[RCD_CLASS_COUNT]; /* disk-wall contacts */
    double sliding_fraction;       /* (s-nr + s-r) / N_c, disk-disk */
    double rolling_fraction;       /* (ns-r + s-r) / N_c, disk-disk */
    /* The same over the force-carrying wall contacts (0 when none): how
     * rough the walls are in effect (docs/MODEL.md, "Rough walls"). */
    double wall_sliding_fraction, wall_rolling_fraction;
    bool wall_contacts_defined;    /* some wall contact carries force */
    rcdNetwork network;            /* nu, nu*, z, z*, counts */
    double mean_normal_force;      /* <f_n>, disk-disk */
    rcdFabric fabric;              /* all force-carrying disk-disk contacts */
    double signed_anisotropy;      /* a' against principal.major_direction */
} rcdSnapshotMeasures;

/* All scalar measures of one frame. Allocates scratch. */
rcdStatus rcdAnalysis_MeasureSnapshot(const rcdFrame *frame, const rcdAnalysisDef *def,
                                      rcdSnapshotMeasures *out);

/* ------------------------------------------------------ running averages */

/* Mean and standard error of one scalar series by batch means, in constant
 * memory: values are summed into batches of batch_size (a power of two);
 * when RCD_BATCH_CAPACITY batches are full, neighbours merge and the size
 * doubles, so there are always between half and all of the capacity once
 * more than that many values came. The mean is over all values; the
 * standard error is s_B / sqrt(B) over the B complete batches, s_B the
 * sample deviation of the batch means. With batches longer than the
 * correlation time it is honest for correlated snapshots; with fewer values
 * than the capacity each batch is one value (the independent estimator). */
#define RCD_BATCH_CAPACITY 32

typedef struct rcdRunningMean {
    int64_t count;
    double sum;
    int64_t batch_size;
    int batch_count;
    double batch_sums[RCD_BATCH_CAPACITY];
    double open_sum;
    int64_t open_count;
} rcdRunningMean;

typedef struct rcdMeanEstimate {
    int64_t count;
    double mean;           /* 0 when count is 0 */
    double standard_error; /* 0 when undefined */
    bool error_defined;    /* at least two complete batches */
    int batch_count;
    int64_t batch_size;
} rcdMeanEstimate;

void rcdRunningMean_Init(rcdRunningMean *running);
/* RCD_ERR_INVALID_ARGUMENT for a non-finite value (not added). */
rcdStatus rcdRunningMean_Add(rcdRunningMean *running, double value);
rcdMeanEstimate rcdRunningMean_Estimate(const rcdRunningMean *running);

/* The scalars of rcdSnapshotMeasures that are averaged. Directions are not
 * (an angle mod pi has no plain mean); the tensor components are, and give
 * the direction of the mean tensor. */
typedef enum rcdMeasureId {
    RCD_MEASURE_MU_STAR,
    RCD_MEASURE_WALL_RATIO,
    RCD_MEASURE_PRESSURE,
    RCD_MEASURE_SHEAR_STRESS,
    RCD_MEASURE_STRESS_XX,
    RCD_MEASURE_STRESS_XY,
    RCD_MEASURE_STRESS_YX,
    RCD_MEASURE_STRESS_YY,
    RCD_MEASURE_MU_S_NR,
    RCD_MEASURE_MU_NS_R,
    RCD_MEASURE_MU_S_R,
    RCD_MEASURE_MU_NS_NR,
    RCD_MEASURE_K,
    RCD_MEASURE_SLIDING_FRACTION,
    RCD_MEASURE_ROLLING_FRACTION,
    RCD_MEASURE_SOLID_FRACTION,
    RCD_MEASURE_LOAD_SOLID_FRACTION,
    RCD_MEASURE_COORDINATION,
    RCD_MEASURE_LOAD_COORDINATION,
    RCD_MEASURE_LOAD_CARRYING_FRACTION,
    RCD_MEASURE_MEAN_NORMAL_FORCE,
    RCD_MEASURE_FABRIC_XX,
    RCD_MEASURE_FABRIC_XY,
    RCD_MEASURE_ANISOTROPY,
    RCD_MEASURE_SIGNED_ANISOTROPY,
    RCD_MEASURE_WALL_SLIDING_FRACTION,
    RCD_MEASURE_WALL_ROLLING_FRACTION,
    RCD_MEASURE_COUNT
} rcdMeasureId;

/* A short snake_case name for column headers; NULL for an unknown id. */
const char *rcdMeasure_Name(rcdMeasureId id);

/* The value of one measure; *defined false (value 0) where the snapshot
 * leaves it undefined (mu* without stress, k with a zero denominator, the
 * wall ratio without a loaded top wall, anything of an empty network). */
double rcdSnapshotMeasures_Get(const rcdSnapshotMeasures *measures, rcdMeasureId id, bool *defined);

typedef struct rcdMeasureAverages {
    int64_t snapshot_count;
    rcdRunningMean series[RCD_MEASURE_COUNT];
} rcdMeasureAverages;

void rcdMeasureAverages_Init(rcdMeasureAverages *averages);
/* Adds every defined measure of a snapshot (undefined ones are skipped, so
 * counts may differ between measures). */
rcdStatus rcdMeasureAverages_Add(rcdMeasureAverages *averages, const rcdSnapshotMeasures *measures);
rcdMeanEstimate rcdMeasureAverages_Get(const rcdMeasureAverages *averages, rcdMeasureId id);

#ifdef __cplusplus
}
#endif

#endif
