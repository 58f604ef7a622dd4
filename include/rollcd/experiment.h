/* rollcd's experiment: the article's measurements of a shear test,
 * accumulated one observation at a time, as a library API. `rollcd shear`
 * feeds it a frame at every measurement of a live run, `rollcd analyze` the
 * frames of a run's stored snapshots: the same code for both (docs/LAB.md,
 * docs/ANALYSIS.md).
 *
 *   rcdShearMeasurement m;
 *   rcdShearMeasurement_Init(&m, &def);
 *   for each frame: rcdShearMeasurement_Observe(&m, &frame, strain, wall_ratio, &measures);
 *   rcdShearMeasurement_Finish(&m, &results);   (means: m.averages)
 *   rcdShearResults_Free(&results); rcdShearMeasurement_Destroy(&m);
 *
 * A checkpoint saves it as a byte image (Save) and a resumed run continues
 * from it (Load) with the same bits as an uninterrupted one. */
#ifndef ROLLCD_EXPERIMENT_H
#define ROLLCD_EXPERIMENT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rollcd/analysis.h"
#include "rollcd/lab.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { RCD_FORCE_LEVEL_COUNT = 17 }; /* force levels xi = 0, 0.25, ..., 4 */
enum { RCD_ORIENTATION_BINS = 18 };  /* 10 degree bins of contact directions over [0, pi) */

typedef struct rcdShearMeasurementDef {
    rcdAnalysisDef analysis; /* coefficients and tolerance that classify the contacts */
    double steady_start;     /* the strain from which observations count as steady */
    double pdf_strain;       /* strain between frames pooled into the force PDFs; 0: every steady frame */
    double mean_diameter;    /* <d>: the series' volumes are per <d>^2 */
} rcdShearMeasurementDef;

/* Read its fields; change them only through the functions below. */
typedef struct rcdShearMeasurement {
    rcdShearMeasurementDef def;
    double next_pdf_strain;
    rcdMeasureAverages averages; /* every steady observation's measures */
    rcdForcePool pool;           /* the forces of the pooled frames */
    int64_t pooled_frames;
    /* a'(xi) and mu*(xi) by force level, summed over steady observations */
    double level_xi_sum[RCD_FORCE_LEVEL_COUNT], level_ap_sum[RCD_FORCE_LEVEL_COUNT],
        level_mu_sum[RCD_FORCE_LEVEL_COUNT];
    int level_samples[RCD_FORCE_LEVEL_COUNT];
    /* P(theta) of strong and weak contacts, summed over steady observations */
    double strong_sum[RCD_ORIENTATION_BINS], weak_sum[RCD_ORIENTATION_BINS];
    int orientation_samples;
    /* every observation, steady or not: strain, wall force ratio, mu*, volume / <d>^2 */
    double *series_strain, *series_wall_ratio, *series_mu_star, *series_volume;
    int series_count, series_capacity;
} rcdShearMeasurement;

rcdStatus rcdShearMeasurement_Init(rcdShearMeasurement *m, const rcdShearMeasurementDef *def);
void rcdShearMeasurement_Destroy(rcdShearMeasurement *m);

/* One observation of the sample at that strain, the top wall's force ratio
 * wall_ratio (for the series): the frame's measures into *measures, the
 * series extended, and from def.steady_start on the averages, force levels
 * and orientations; with def.pdf_strain = 0 the frame's forces are pooled
 * too (every steady observation). A measure that is not finite is refused
 * (RCD_ERR_NUMERICAL) and nothing is added. */
rcdStatus rcdShearMeasurement_Observe(rcdShearMeasurement *m, const rcdFrame *frame, double strain,
                                      double wall_ratio, rcdSnapshotMeasures *measures);

/* With def.pdf_strain > 0 the PDFs pool frames of their own schedule: the
 * first at the step where the strain reaches def.steady_start, then at the
 * step that crosses each multiple of def.pdf_strain. WantsFrame says
 * whether the step at this strain is one (read the frame then), PoolFrame
 * pools it. */
bool rcdShearMeasurement_WantsFrame(const rcdShearMeasurement *m, double strain);
rcdStatus rcdShearMeasurement_PoolFrame(rcdShearMeasurement *m, const rcdFrame *frame, double strain);

/* What the steady state gives besides the averages: the force-level curves
 * (levels with samples, xi increasing) and xi0, P(theta), and the PDFs of
 * f_n, |f_t|, |M| with their fits. */
typedef struct rcdShearResults {
    int level_count;
    double xi[RCD_FORCE_LEVEL_COUNT], signed_anisotropy[RCD_FORCE_LEVEL_COUNT], mu_star[RCD_FORCE_LEVEL_COUNT];
    double xi0;   /* NAN without levels */
    bool crossed; /* a'(xi) turns positive (rcdForceLevels_SignChange) */
    bool have_orientation;
    double strong[RCD_ORIENTATION_BINS], weak[RCD_ORIENTATION_BINS];
    int pdf_bins;
    bool pdf_ok[RCD_QUANTITY_COUNT];
    rcdPdf pdfs[RCD_QUANTITY_COUNT];
    double *pdf_edges[RCD_QUANTITY_COUNT], *pdf_density[RCD_QUANTITY_COUNT]; /* pdf_bins + 1, pdf_bins */
    double alpha[RCD_QUANTITY_COUNT], beta[RCD_QUANTITY_COUNT];             /* NAN where undefined */
} rcdShearResults;

/* Fills *results (free it with rcdShearResults_Free, also after a failure). */
rcdStatus rcdShearMeasurement_Finish(const rcdShearMeasurement *m, rcdShearResults *results);
void rcdShearResults_Free(rcdShearResults *results);

/* The accumulated state as a byte image (malloc'd, the caller frees it), and
 * back into a measurement initialised with the same def: false when the
 * image is corrupt (the measurement is then to be destroyed). */
rcdStatus rcdShearMeasurement_Save(const rcdShearMeasurement *m, uint8_t **image, size_t *size);
bool rcdShearMeasurement_Load(rcdShearMeasurement *m, const uint8_t *image, size_t size);

/* A shear test's own state between two steps, besides the world: the
 * packing it was built on, the protocol's state and the measurements. With
 * the world's image (rcdWorld_SaveState) it is all a resumed test needs to
 * go on with the same bits; a command adds only its files' state. */
typedef struct rcdShearTest {
    rcdPackingReport packing;
    rcdShearState state;
    rcdShearMeasurement measurement;
} rcdShearTest;

/* The test as a byte image (malloc'd, the caller frees it). */
rcdStatus rcdShearTest_Save(const rcdShearTest *test, uint8_t **image, size_t *size);
/* Back from an image: the measurement is initialised with def, its mean
 * diameter the packing's. false when the image is corrupt (destroy the
 * measurement all the same). */
bool rcdShearTest_Load(rcdShearTest *test, const rcdShearMeasurementDef *def, const uint8_t *image, size_t size);

/* The time series of a shear test (timeseries.csv): one row of these
 * columns per measurement. */
typedef enum rcdSeriesColumnId {
    RCD_SERIES_STRAIN,
    RCD_SERIES_WALL_RATIO,
    RCD_SERIES_MU_STAR,
    RCD_SERIES_VOLUME,
    RCD_SERIES_Y_WALL,
    RCD_SERIES_Z,
    RCD_SERIES_SLIDING_FRACTION,
    RCD_SERIES_ROLLING_FRACTION,
    RCD_SERIES_SWEEPS,
    RCD_SERIES_RESIDUAL,
    RCD_SERIES_MAX_OVERLAP,
    RCD_SERIES_SIGMA_YY,
    RCD_SERIES_MU_S_NR,
    RCD_SERIES_MU_NS_R,
    RCD_SERIES_MU_S_R,
    RCD_SERIES_MU_NS_NR,
    RCD_SERIES_K,
    RCD_SERIES_NU,
    RCD_SERIES_NU_STAR,
    RCD_SERIES_Z_LOAD,
    RCD_SERIES_ANISOTROPY,
    RCD_SERIES_SIGNED_ANISOTROPY,
    RCD_SERIES_LOAD_CARRYING_FRACTION,
    RCD_SERIES_COLUMN_COUNT
} rcdSeriesColumnId;
typedef struct rcdSeriesColumn {
    const char *name;   /* timeseries.csv's header */
    const char *unit;   /* timeseries_units.csv's: "1", "d", "<d>^2", "sigma" */
    const char *format; /* the printf conversion timeseries.csv writes it with */
} rcdSeriesColumn;

/* Column k in [0, RCD_SERIES_COLUMN_COUNT); NULL otherwise. */
const rcdSeriesColumn *rcdShearSeries_Column(int column);
/* One measurement's row: the protocol's progress, the frame's measures
 * (rcdShearMeasurement_Observe), the mean sweeps per step since the last
 * row, and <d>. */
void rcdShearSeries_Row(const rcdShearProgress *progress, const rcdSnapshotMeasures *measures, double sweeps,
                        double mean_diameter, double row[RCD_SERIES_COLUMN_COUNT]);

/* One measurement of a running test: the frame's measures observed into
 * the measurement (rcdShearMeasurement_Observe) and the series row, with
 * the mean sweeps a step since the last measurement (*steps_at_last and
 * *sweeps_at_last: the world's counters then, updated here). On failure
 * one line in message (may be NULL) and nothing updated. */
rcdStatus rcdShearMeasurement_Sample(rcdShearMeasurement *m, const rcdWorld *world, const rcdFrame *frame,
                                     const rcdShearProgress *progress, int64_t *steps_at_last,
                                     int64_t *sweeps_at_last, double row[RCD_SERIES_COLUMN_COUNT],
                                     char *message, size_t capacity);

/* The largest overlap a rigid-contact run should keep in quasi-static
 * shear, in <d> (docs/MODEL.md, "Time stepping"): a run past it is flagged,
 * not stopped. */
#define RCD_OVERLAP_BOUND 1e-3

/* The steady-state measures a summary reports, in its order, with their
 * keys ("mu_star", "mu_star_wall", "mu_s_nr", ..., "sigma_yy", ...) and
 * their standard errors' ("mu_star_error", ...). */
typedef struct rcdMeasureKey {
    rcdMeasureId id;
    const char *key, *error_key;
} rcdMeasureKey;
const rcdMeasureKey *rcdShearSummary_MeasureKeys(int *count);

/* One value of a finished test's summary (summary.json's numbers and
 * flags): flag values are 0 or 1, undefined ones NAN. */
typedef struct rcdSummaryValue {
    const char *name;
    double value;
    bool flag;
} rcdSummaryValue;
enum { RCD_SUMMARY_VALUE_CAPACITY = 96 };

/* A finished test's summary from its state, its protocol's summary and
 * results, the shear definition it ran with: mu_s, mu_r, each steady
 * measure as KEY and KEY_error, the PDF fits, xi0, the sample and the
 * solver's statistics. Writes up to capacity values and returns how many
 * there are (at most RCD_SUMMARY_VALUE_CAPACITY). */
int rcdShearTest_Summarize(const rcdShearTest *test, const rcdShearDef *def, const rcdShearSummary *summary,
                           const rcdShearResults *results, rcdSummaryValue *out, int capacity);
/* Which of the three cases xi0 is (docs/ANALYSIS.md): "crossed", "never
 * negative" (xi0 = 0) or "negative throughout". */
const char *rcdShearResults_Xi0Status(const rcdShearResults *results);

/* A whole shear test in memory, no files: the packing built and settled,
 * sheared to def.shear.strain with a measurement every sample_strain, and
 * its summary; what `rollcd shear` runs, less its files, snapshots and
 * checkpoints. The library's way to script a test (the Python package). */
typedef struct rcdShearLabDef {
    rcdPackingDef packing;
    rcdWorldDef world;   /* solver settings and coefficients */
    rcdShearDef shear;   /* mean_diameter and observe_interval are set from the packing and sample_strain */
    double sample_strain; /* strain between measurements, > 0 */
    double pdf_strain;    /* strain between frames pooled into the force PDFs; 0: every steady one */
} rcdShearLabDef;

/* The defaults of rcdDefaultPackingDef, rcdDefaultWorldDef and
 * rcdDefaultShearDef; sample_strain 0.01, pdf_strain 0.05. */
rcdShearLabDef rcdDefaultShearLabDef(void);

/* Called at every measurement with the world and the row of the series
 * (RCD_SERIES_COLUMN_COUNT values); a non-zero return stops the run
 * (RCD_ERR_STATE). */
typedef int (*rcdShearSampleCallback)(const rcdWorld *world, const double *row, void *user);

typedef struct rcdShearLab rcdShearLab;

/* Builds and settles the packing (rcdPacking_Create); *out is NULL on failure. */
rcdStatus rcdShearLab_Create(const rcdShearLabDef *def, rcdShearLab **out);
/* Shears to the target strain, calling callback (may be NULL) at each
 * measurement, then finishes the measurements. Once per lab: a second call
 * is RCD_ERR_STATE. A fault stops it with RCD_ERR_NUMERICAL, the test's
 * state saying which. */
rcdStatus rcdShearLab_Run(rcdShearLab *lab, rcdShearSampleCallback callback, void *user);
/* The world: the settled packing before the run, the sheared one after. */
rcdWorld *rcdShearLab_GetWorld(rcdShearLab *lab);
/* The test's packing report, protocol state and measurements. */
const rcdShearTest *rcdShearLab_GetTest(const rcdShearLab *lab);
/* After a finished run: its results, and its summary as rcdShearTest_Summarize;
 * NULL and 0 before. */
const rcdShearResults *rcdShearLab_GetResults(const rcdShearLab *lab);
int rcdShearLab_GetSummary(const rcdShearLab *lab, rcdSummaryValue *out, int capacity);
/* Why the last run stopped early, one line ("" when it did not): the
 * fault and its value, a measurement that failed, or the callback. */
const char *rcdShearLab_GetMessage(const rcdShearLab *lab);
void rcdShearLab_Destroy(rcdShearLab *lab);

#ifdef __cplusplus
}
#endif

#endif
