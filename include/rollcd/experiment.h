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
 * and orientations; every def.pdf_strain of strain the frame's forces are
 * pooled. A measure that is not finite is refused (RCD_ERR_NUMERICAL) and
 * nothing is added. */
rcdStatus rcdShearMeasurement_Observe(rcdShearMeasurement *m, const rcdFrame *frame, double strain,
                                      double wall_ratio, rcdSnapshotMeasures *measures);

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

#ifdef __cplusplus
}
#endif

#endif
