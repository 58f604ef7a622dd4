/* The shear test's measurement accumulator (rollcd/experiment.h): what the
 * article reads from the steady state of a sheared packing, gathered one
 * observation at a time so that a live run and a post-processing of stored
 * snapshots share one code path. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/experiment.h"
#include "util/byte_image.h"

static const char MEASUREMENT_MAGIC[8] = {'R', 'C', 'D', 'M', 'E', 'A', 'S', 'R'};
enum { MEASUREMENT_VERSION = 1 };

rcdStatus rcdShearMeasurement_Init(rcdShearMeasurement *m, const rcdShearMeasurementDef *def) {
    if (!m || !def || !(def->pdf_strain >= 0.0) || !(def->mean_diameter > 0.0) || isnan(def->steady_start))
        return RCD_ERR_INVALID_ARGUMENT;
    memset(m, 0, sizeof *m);
    m->def = *def;
    m->next_pdf_strain = def->steady_start;
    rcdMeasureAverages_Init(&m->averages);
    const rcdForcePoolDef pool_def = rcdDefaultForcePoolDef();
    rcdForcePool_Init(&m->pool, &pool_def);
    return RCD_OK;
}

void rcdShearMeasurement_Destroy(rcdShearMeasurement *m) {
    if (!m) return;
    rcdForcePool_Destroy(&m->pool);
    free(m->series_strain);
    free(m->series_wall_ratio);
    free(m->series_mu_star);
    free(m->series_volume);
    memset(m, 0, sizeof *m);
}

static rcdStatus grow_series(rcdShearMeasurement *m) {
    if (m->series_count < m->series_capacity) return RCD_OK;
    const int capacity = m->series_capacity ? 2 * m->series_capacity : 256;
    double **arrays[4] = {&m->series_strain, &m->series_wall_ratio, &m->series_mu_star, &m->series_volume};
    for (int a = 0; a < 4; a++) {
        double *grown = realloc(*arrays[a], (size_t)capacity * sizeof(double));
        if (!grown) return RCD_ERR_OUT_OF_MEMORY;
        *arrays[a] = grown;
    }
    m->series_capacity = capacity;
    return RCD_OK;
}

/* The steady state's force levels and orientations of one frame. A frame
 * where either is undefined (no contact carries a force) adds nothing to
 * it, as the article's averages over snapshots would. */
static void add_levels_and_orientations(rcdShearMeasurement *m, const rcdFrame *frame,
                                        const rcdSnapshotMeasures *measures) {
    double thresholds[RCD_FORCE_LEVEL_COUNT];
    for (int k = 0; k < RCD_FORCE_LEVEL_COUNT; k++) thresholds[k] = 0.25 * k;
    rcdForceLevel levels[RCD_FORCE_LEVEL_COUNT];
    if (rcdAnalysis_ForceLevels(frame, thresholds, RCD_FORCE_LEVEL_COUNT, RCD_FORCE_LEVEL_BANDS,
                                measures->principal.major_direction, levels, NULL) == RCD_OK) {
        for (int k = 0; k < RCD_FORCE_LEVEL_COUNT; k++) {
            if (levels[k].contact_count == 0) continue;
            m->level_xi_sum[k] += levels[k].xi;
            m->level_ap_sum[k] += levels[k].signed_anisotropy;
            m->level_mu_sum[k] += levels[k].mu_star;
            m->level_samples[k]++;
        }
    }
    double strong[RCD_ORIENTATION_BINS], weak[RCD_ORIENTATION_BINS];
    if (rcdAnalysis_OrientationDistribution(frame, RCD_ORIENTATION_BINS, strong, weak, NULL, NULL) == RCD_OK) {
        for (int k = 0; k < RCD_ORIENTATION_BINS; k++) {
            m->strong_sum[k] += strong[k];
            m->weak_sum[k] += weak[k];
        }
        m->orientation_samples++;
    }
}

rcdStatus rcdShearMeasurement_Observe(rcdShearMeasurement *m, const rcdFrame *frame, double strain,
                                      double wall_ratio, rcdSnapshotMeasures *measures) {
    if (!m || !frame || !measures) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdAnalysis_MeasureSnapshot(frame, &m->def.analysis, measures);
    if (status != RCD_OK) return status;
    status = grow_series(m);
    if (status != RCD_OK) return status;
    const double d2 = m->def.mean_diameter * m->def.mean_diameter;
    m->series_strain[m->series_count] = strain;
    m->series_wall_ratio[m->series_count] = wall_ratio;
    m->series_mu_star[m->series_count] = measures->mu_star;
    m->series_volume[m->series_count] = measures->volume / d2;
    m->series_count++;
    if (!(strain >= m->def.steady_start)) return RCD_OK;
    if (rcdMeasureAverages_Add(&m->averages, measures) != RCD_OK) return RCD_ERR_NUMERICAL;
    add_levels_and_orientations(m, frame, measures);
    /* Without a PDF schedule every steady observation is pooled. */
    if (m->def.pdf_strain == 0.0) return rcdShearMeasurement_PoolFrame(m, frame, strain);
    return RCD_OK;
}

bool rcdShearMeasurement_WantsFrame(const rcdShearMeasurement *m, double strain) {
    return m->def.pdf_strain > 0.0 && strain >= m->def.steady_start && strain >= m->next_pdf_strain;
}

rcdStatus rcdShearMeasurement_PoolFrame(rcdShearMeasurement *m, const rcdFrame *frame, double strain) {
    const rcdStatus status = rcdForcePool_AddFrame(&m->pool, frame);
    if (status != RCD_OK) return status;
    m->pooled_frames++;
    if (m->def.pdf_strain > 0.0) m->next_pdf_strain = rcdStrainSchedule_Next(strain, m->def.pdf_strain);
    return RCD_OK;
}

rcdStatus rcdShearMeasurement_Finish(const rcdShearMeasurement *m, rcdShearResults *r) {
    if (!r) return RCD_ERR_INVALID_ARGUMENT;
    memset(r, 0, sizeof *r);
    r->xi0 = NAN;
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) r->alpha[q] = r->beta[q] = NAN;
    if (!m) return RCD_ERR_INVALID_ARGUMENT;
    /* xi0 from a'(xi) averaged over the steady observations; a level whose
     * mean xi does not exceed the one below (too few contacts above it) is
     * left out, so that the curve is a function of xi. */
    for (int k = 0; k < RCD_FORCE_LEVEL_COUNT; k++) {
        if (m->level_samples[k] == 0) continue;
        const int l = r->level_count;
        r->xi[l] = m->level_xi_sum[k] / m->level_samples[k];
        r->signed_anisotropy[l] = m->level_ap_sum[k] / m->level_samples[k];
        r->mu_star[l] = m->level_mu_sum[k] / m->level_samples[k];
        if (l > 0 && r->xi[l] <= r->xi[l - 1]) continue;
        r->level_count++;
    }
    if (r->level_count > 0) rcdForceLevels_SignChange(r->xi, r->signed_anisotropy, r->level_count, &r->xi0, &r->crossed);
    r->have_orientation = m->orientation_samples > 0;
    for (int k = 0; k < RCD_ORIENTATION_BINS; k++) {
        r->strong[k] = r->have_orientation ? m->strong_sum[k] / m->orientation_samples : 0.0;
        r->weak[k] = r->have_orientation ? m->weak_sum[k] / m->orientation_samples : 0.0;
    }
    const rcdPdfDef pdf_def = rcdDefaultPdfDef();
    r->pdf_bins = rcdPdfDef_BinCount(&pdf_def);
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) {
        r->pdf_edges[q] = malloc((size_t)(r->pdf_bins + 1) * sizeof(double));
        r->pdf_density[q] = malloc((size_t)r->pdf_bins * sizeof(double));
        if (!r->pdf_edges[q] || !r->pdf_density[q]) return RCD_ERR_OUT_OF_MEMORY;
        r->pdf_ok[q] = rcdForcePool_Pdf(&m->pool, (rcdForceQuantity)q, &pdf_def, r->pdf_edges[q],
                                        r->pdf_density[q], NULL, &r->pdfs[q]) == RCD_OK;
        if (r->pdf_ok[q] && r->pdfs[q].alpha_defined) r->alpha[q] = r->pdfs[q].alpha;
        if (r->pdf_ok[q] && r->pdfs[q].beta_defined) r->beta[q] = r->pdfs[q].beta;
    }
    return RCD_OK;
}

void rcdShearResults_Free(rcdShearResults *r) {
    if (!r) return;
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) {
        free(r->pdf_edges[q]);
        free(r->pdf_density[q]);
        r->pdf_edges[q] = r->pdf_density[q] = NULL;
    }
}

static void put_mean(rcdByteWriter *w, const rcdRunningMean *m) {
    rcdBytes_PutInt(w, m->count);
    rcdBytes_PutDouble(w, m->sum);
    rcdBytes_PutInt(w, m->batch_size);
    rcdBytes_PutInt(w, m->batch_count);
    rcdBytes_PutDoubles(w, m->batch_sums, RCD_BATCH_CAPACITY);
    rcdBytes_PutDouble(w, m->open_sum);
    rcdBytes_PutInt(w, m->open_count);
}

static bool get_mean(rcdByteReader *r, rcdRunningMean *m) {
    m->count = rcdBytes_GetInt(r);
    m->sum = rcdBytes_GetDouble(r);
    m->batch_size = rcdBytes_GetInt(r);
    const int64_t batches = rcdBytes_GetInt(r);
    rcdBytes_GetDoubles(r, m->batch_sums, RCD_BATCH_CAPACITY);
    m->open_sum = rcdBytes_GetDouble(r);
    m->open_count = rcdBytes_GetInt(r);
    m->batch_count = batches >= 0 && batches <= RCD_BATCH_CAPACITY ? (int)batches : 0;
    return batches >= 0 && batches <= RCD_BATCH_CAPACITY && m->count >= 0 && m->batch_size >= 1 &&
           m->open_count >= 0 && isfinite(m->sum) && isfinite(m->open_sum);
}

rcdStatus rcdShearMeasurement_Save(const rcdShearMeasurement *m, uint8_t **image, size_t *size) {
    if (!m || !image || !size) return RCD_ERR_INVALID_ARGUMENT;
    rcdByteWriter w = {0};
    rcdBytes_Put(&w, MEASUREMENT_MAGIC, sizeof MEASUREMENT_MAGIC);
    rcdBytes_PutInt(&w, MEASUREMENT_VERSION);
    rcdBytes_PutDouble(&w, m->next_pdf_strain);
    rcdBytes_PutInt(&w, m->pooled_frames);
    rcdBytes_PutDoubles(&w, m->level_xi_sum, RCD_FORCE_LEVEL_COUNT);
    rcdBytes_PutDoubles(&w, m->level_ap_sum, RCD_FORCE_LEVEL_COUNT);
    rcdBytes_PutDoubles(&w, m->level_mu_sum, RCD_FORCE_LEVEL_COUNT);
    for (int k = 0; k < RCD_FORCE_LEVEL_COUNT; k++) rcdBytes_PutInt(&w, m->level_samples[k]);
    rcdBytes_PutDoubles(&w, m->strong_sum, RCD_ORIENTATION_BINS);
    rcdBytes_PutDoubles(&w, m->weak_sum, RCD_ORIENTATION_BINS);
    rcdBytes_PutInt(&w, m->orientation_samples);
    rcdBytes_PutInt(&w, m->averages.snapshot_count);
    for (int k = 0; k < RCD_MEASURE_COUNT; k++) put_mean(&w, &m->averages.series[k]);
    rcdBytes_PutInt(&w, m->pool.count);
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) rcdBytes_PutDoubles(&w, m->pool.values[q], (size_t)m->pool.count);
    rcdBytes_PutInt(&w, m->series_count);
    rcdBytes_PutDoubles(&w, m->series_strain, (size_t)m->series_count);
    rcdBytes_PutDoubles(&w, m->series_wall_ratio, (size_t)m->series_count);
    rcdBytes_PutDoubles(&w, m->series_mu_star, (size_t)m->series_count);
    rcdBytes_PutDoubles(&w, m->series_volume, (size_t)m->series_count);
    rcdBytes_Seal(&w);
    if (w.failed) {
        rcdBytes_Free(&w);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    *image = w.data;
    *size = w.size;
    return RCD_OK;
}

bool rcdShearMeasurement_Load(rcdShearMeasurement *m, const uint8_t *image, size_t size) {
    rcdByteReader r;
    if (!m || !rcdBytes_Open(&r, image, size)) return false;
    char magic[sizeof MEASUREMENT_MAGIC];
    rcdBytes_Get(&r, magic, sizeof magic);
    if (r.failed || memcmp(magic, MEASUREMENT_MAGIC, sizeof magic) != 0 ||
        rcdBytes_GetInt(&r) != MEASUREMENT_VERSION)
        return false;
    m->next_pdf_strain = rcdBytes_GetDouble(&r);
    m->pooled_frames = rcdBytes_GetInt(&r);
    bool ok = isfinite(m->next_pdf_strain) && m->pooled_frames >= 0;
    rcdBytes_GetDoubles(&r, m->level_xi_sum, RCD_FORCE_LEVEL_COUNT);
    rcdBytes_GetDoubles(&r, m->level_ap_sum, RCD_FORCE_LEVEL_COUNT);
    rcdBytes_GetDoubles(&r, m->level_mu_sum, RCD_FORCE_LEVEL_COUNT);
    for (int k = 0; k < RCD_FORCE_LEVEL_COUNT; k++) {
        const int64_t samples = rcdBytes_GetInt(&r);
        ok = ok && samples >= 0 && samples <= INT32_MAX;
        m->level_samples[k] = ok ? (int)samples : 0;
    }
    rcdBytes_GetDoubles(&r, m->strong_sum, RCD_ORIENTATION_BINS);
    rcdBytes_GetDoubles(&r, m->weak_sum, RCD_ORIENTATION_BINS);
    const int64_t orientation_samples = rcdBytes_GetInt(&r);
    ok = ok && orientation_samples >= 0 && orientation_samples <= INT32_MAX;
    m->orientation_samples = ok ? (int)orientation_samples : 0;
    m->averages.snapshot_count = rcdBytes_GetInt(&r);
    ok = ok && m->averages.snapshot_count >= 0;
    for (int k = 0; k < RCD_MEASURE_COUNT; k++) ok = get_mean(&r, &m->averages.series[k]) && ok;
    if (!ok || r.failed) return false;

    const int64_t pooled = rcdBytes_GetCount(&r, RCD_QUANTITY_COUNT, INT64_MAX / 16);
    if (r.failed) return false;
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) {
        free(m->pool.values[q]);
        m->pool.values[q] = rcdBytes_TakeDoubles(&r, pooled);
        if (!m->pool.values[q] || !rcdBytes_AllFinite(m->pool.values[q], pooled)) return false;
    }
    m->pool.count = pooled;
    m->pool.capacity = pooled;
    const int64_t series = rcdBytes_GetCount(&r, 4, INT32_MAX);
    if (r.failed) return false;
    double **arrays[4] = {&m->series_strain, &m->series_wall_ratio, &m->series_mu_star, &m->series_volume};
    for (int a = 0; a < 4; a++) {
        free(*arrays[a]);
        *arrays[a] = rcdBytes_TakeDoubles(&r, series);
        if (!*arrays[a]) return false;
    }
    m->series_capacity = (int)(series > 0 ? series : 1);
    m->series_count = (int)series;
    return rcdBytes_Done(&r);
}
