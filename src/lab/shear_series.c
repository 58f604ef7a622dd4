/* What a shear test reports: its time series' columns and rows, and its
 * summary's values. One list of each, for the command's files
 * (timeseries.csv, summary.json) and the library's callers alike. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rollcd/experiment.h"

static const rcdSeriesColumn COLUMNS[RCD_SERIES_COLUMN_COUNT] = {
    {"strain", "1", "%.6f"},
    {"wall_ratio", "1", "%.6f"},
    {"mu_star", "1", "%.6f"},
    {"volume_over_d2", "<d>^2", "%.4f"},
    {"y_wall", "d", "%.6f"},
    {"z", "1", "%.4f"},
    {"sliding_fraction", "1", "%.4f"},
    {"rolling_fraction", "1", "%.4f"},
    {"sweeps", "1", "%.2f"},
    {"residual", "1", "%.3e"},
    {"max_overlap", "d", "%.3e"},
    {"sigma_yy", "sigma", "%.6f"},
    {"mu_s_nr", "1", "%.6f"},
    {"mu_ns_r", "1", "%.6f"},
    {"mu_s_r", "1", "%.6f"},
    {"mu_ns_nr", "1", "%.6f"},
    {"k", "1", "%.6f"},
    {"nu", "1", "%.6f"},
    {"nu_star", "1", "%.6f"},
    {"z_load", "1", "%.6f"},
    {"anisotropy", "1", "%.6f"},
    {"signed_anisotropy", "1", "%.6f"},
    {"load_carrying_fraction", "1", "%.6f"},
};

const rcdSeriesColumn *rcdShearSeries_Column(int column) {
    return column >= 0 && column < RCD_SERIES_COLUMN_COUNT ? &COLUMNS[column] : NULL;
}

void rcdShearSeries_Row(const rcdShearProgress *p, const rcdSnapshotMeasures *m, double sweeps, double mean_diameter,
                        double row[RCD_SERIES_COLUMN_COUNT]) {
    const double values[RCD_SERIES_COLUMN_COUNT] = {
        p->strain,
        p->wall_ratio,
        m->mu_star,
        m->volume / (mean_diameter * mean_diameter),
        p->height,
        m->network.coordination,
        m->sliding_fraction,
        m->rolling_fraction,
        sweeps,
        p->stats.residual,
        p->stats.max_overlap,
        m->pressure,
        m->partial_mu[RCD_CLASS_S_NR],
        m->partial_mu[RCD_CLASS_NS_R],
        m->partial_mu[RCD_CLASS_S_R],
        m->partial_mu[RCD_CLASS_NS_NR],
        m->k,
        m->network.solid_fraction,
        m->network.load_solid_fraction,
        m->network.load_coordination,
        m->fabric.anisotropy,
        m->signed_anisotropy,
        (double)m->network.load_carrying_count / (double)(m->network.disk_count > 0 ? m->network.disk_count : 1),
    };
    memcpy(row, values, sizeof values);
}

rcdStatus rcdShearMeasurement_Sample(rcdShearMeasurement *m, const rcdWorld *world, const rcdFrame *frame,
                                     const rcdShearProgress *p, int64_t *steps_at_last, int64_t *sweeps_at_last,
                                     double row[RCD_SERIES_COLUMN_COUNT], char *message, size_t capacity) {
    rcdSnapshotMeasures measures;
    const rcdStatus status = rcdShearMeasurement_Observe(m, frame, p->strain, p->wall_ratio, &measures);
    if (status != RCD_OK) {
        if (message)
            snprintf(message, capacity, "measurement failed at strain %.4f: %s", p->strain,
                     status == RCD_ERR_NUMERICAL ? "a measure is not finite" : rcdStatus_String(status));
        return status;
    }
    const rcdCounters counters = rcdWorld_GetCounters(world);
    const int64_t steps = counters.steps - *steps_at_last;
    const double sweeps = steps > 0 ? (double)(counters.sweeps - *sweeps_at_last) / (double)steps : 0.0;
    *steps_at_last = counters.steps;
    *sweeps_at_last = counters.sweeps;
    rcdShearSeries_Row(p, &measures, sweeps, m->def.mean_diameter, row);
    return RCD_OK;
}

static const rcdMeasureKey MEASURE_KEYS[] = {
    {RCD_MEASURE_MU_STAR, "mu_star", "mu_star_error"},
    {RCD_MEASURE_WALL_RATIO, "mu_star_wall", "mu_star_wall_error"},
    {RCD_MEASURE_MU_S_NR, "mu_s_nr", "mu_s_nr_error"},
    {RCD_MEASURE_MU_NS_R, "mu_ns_r", "mu_ns_r_error"},
    {RCD_MEASURE_MU_S_R, "mu_s_r", "mu_s_r_error"},
    {RCD_MEASURE_MU_NS_NR, "mu_ns_nr", "mu_ns_nr_error"},
    {RCD_MEASURE_PRESSURE, "sigma_yy", "sigma_yy_error"},
    {RCD_MEASURE_SHEAR_STRESS, "tau", "tau_error"},
    {RCD_MEASURE_K, "k", "k_error"},
    {RCD_MEASURE_SOLID_FRACTION, "nu", "nu_error"},
    {RCD_MEASURE_LOAD_SOLID_FRACTION, "nu_star", "nu_star_error"},
    {RCD_MEASURE_COORDINATION, "z", "z_error"},
    {RCD_MEASURE_LOAD_COORDINATION, "z_load", "z_load_error"},
    {RCD_MEASURE_SLIDING_FRACTION, "sliding_fraction", "sliding_fraction_error"},
    {RCD_MEASURE_ROLLING_FRACTION, "rolling_fraction", "rolling_fraction_error"},
    {RCD_MEASURE_ANISOTROPY, "anisotropy", "anisotropy_error"},
    {RCD_MEASURE_SIGNED_ANISOTROPY, "signed_anisotropy", "signed_anisotropy_error"},
    {RCD_MEASURE_WALL_SLIDING_FRACTION, "wall_sliding_fraction", "wall_sliding_fraction_error"},
    {RCD_MEASURE_WALL_ROLLING_FRACTION, "wall_rolling_fraction", "wall_rolling_fraction_error"},
};
enum { MEASURE_KEY_COUNT = sizeof MEASURE_KEYS / sizeof MEASURE_KEYS[0] };

const rcdMeasureKey *rcdShearSummary_MeasureKeys(int *count) {
    if (count) *count = MEASURE_KEY_COUNT;
    return MEASURE_KEYS;
}

const char *rcdShearResults_Xi0Status(const rcdShearResults *results) {
    /* A boolean "crossed" read as a contradiction beside xi0 = 0. */
    return !results->crossed ? "negative throughout" : results->xi0 == 0.0 ? "never negative" : "crossed";
}

typedef struct Values {
    rcdSummaryValue *out;
    int capacity, count;
} Values;

static void add(Values *v, const char *name, double value, bool flag) {
    if (v->count < v->capacity) v->out[v->count] = (rcdSummaryValue){name, value, flag};
    v->count++;
}

static double mean_of(const rcdMeasureAverages *a, rcdMeasureId id) {
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&a->series[id]);
    return e.count > 0 ? e.mean : NAN;
}

int rcdShearTest_Summarize(const rcdShearTest *test, const rcdShearDef *def, const rcdShearSummary *summary,
                           const rcdShearResults *results, rcdSummaryValue *out, int capacity) {
    Values v = {out, out ? capacity : 0, 0};
    const rcdAnalysisDef *analysis = &test->measurement.def.analysis;
    const rcdMeasureAverages *averages = &test->measurement.averages;
    const rcdPackingReport *packing = &test->packing;
    add(&v, "mu_s", analysis->mu_s, false);
    add(&v, "mu_r", analysis->mu_r, false);
    for (int k = 0; k < MEASURE_KEY_COUNT; k++) {
        const rcdMeanEstimate e = rcdRunningMean_Estimate(&averages->series[MEASURE_KEYS[k].id]);
        add(&v, MEASURE_KEYS[k].key, e.count > 0 ? e.mean : NAN, false);
        add(&v, MEASURE_KEYS[k].error_key, e.error_defined ? e.standard_error : NAN, false);
    }
    add(&v, "pressure", def->pressure, false);
    add(&v, "alpha_n", results->alpha[RCD_QUANTITY_NORMAL], false);
    add(&v, "beta_n", results->beta[RCD_QUANTITY_NORMAL], false);
    add(&v, "alpha_t", results->alpha[RCD_QUANTITY_TANGENTIAL], false);
    add(&v, "beta_t", results->beta[RCD_QUANTITY_TANGENTIAL], false);
    add(&v, "alpha_m", results->alpha[RCD_QUANTITY_TORQUE], false);
    add(&v, "beta_m", results->beta[RCD_QUANTITY_TORQUE], false);
    add(&v, "xi0", results->xi0, false);
    add(&v, "inertial_number", summary->inertial_number_mean, false);
    add(&v, "dissipation_rate",
        mean_of(averages, RCD_MEASURE_MU_STAR) * summary->inertial_number_mean / packing->mean_diameter *
            sqrt(def->pressure) * mean_of(averages, RCD_MEASURE_PRESSURE),
        false);
    add(&v, "mean_diameter", packing->mean_diameter, false);
    add(&v, "box_width", packing->box_width, false);
    add(&v, "n_particles", packing->disk_count, false);
    add(&v, "strain", summary->strain, false);
    add(&v, "steady_snapshots", (double)averages->snapshot_count, false);
    add(&v, "pdf_frames", (double)test->measurement.pooled_frames, false);
    add(&v, "max_overlap", summary->max_overlap / packing->mean_diameter, false);
    add(&v, "max_overlap_above_bound", summary->max_overlap / packing->mean_diameter > RCD_OVERLAP_BOUND, true);
    /* The runaway check's quantity and the wall's speed, in sqrt(sigma/rho):
     * how far a run stayed from its max_speed. */
    add(&v, "max_disk_speed", summary->max_disk_speed / sqrt(def->pressure), false);
    add(&v, "wall_velocity", test->state.wall_velocity / sqrt(def->pressure), false);
    add(&v, "sweeps_mean", summary->sweeps_mean, false);
    add(&v, "closing_rounds_mean", summary->closing_rounds_mean, false);
    add(&v, "steps", (double)summary->steps, false);
    add(&v, "nonconverged_steps", (double)summary->nonconverged_steps, false);
    add(&v, "settled", packing->settled, true);
    return v.count;
}
