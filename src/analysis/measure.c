/* All scalar measures of a snapshot, and their averages over snapshots. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/analysis.h"

rcdStatus rcdAnalysis_MeasureSnapshot(const rcdFrame *frame, const rcdAnalysisDef *def,
                                      rcdSnapshotMeasures *out) {
    if (!out || !def) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    const int nc = frame->contact_count;
    rcdContactClass *classes = malloc(((size_t)nc + 1) * sizeof *classes);
    bool *selected = malloc(((size_t)nc + 1) * sizeof *selected);
    if (!classes || !selected) {
        free(classes), free(selected);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    rcdSnapshotMeasures m;
    memset(&m, 0, sizeof m);
    status = rcdAnalysis_ClassifyContacts(frame, def, classes);

    /* The total is the sum of the class stresses, so that the partial
     * coefficients add up to mu* by construction. */
    rcdStress class_stress[RCD_CLASS_COUNT];
    for (int cls = 0; cls < RCD_CLASS_COUNT && status == RCD_OK; cls++) {
        for (int k = 0; k < nc; k++) selected[k] = classes[k] == (rcdContactClass)cls;
        status = rcdAnalysis_Stress(frame, selected, &class_stress[cls]);
        m.stress.xx += class_stress[cls].xx;
        m.stress.xy += class_stress[cls].xy;
        m.stress.yx += class_stress[cls].yx;
        m.stress.yy += class_stress[cls].yy;
    }
    if (status == RCD_OK) status = rcdAnalysis_Network(frame, NULL, &m.network);
    int mean_count = 0;
    if (status == RCD_OK) status = rcdAnalysis_MeanNormalForce(frame, &m.mean_normal_force, &mean_count);
    if (status == RCD_OK) status = rcdAnalysis_Fabric(frame, NULL, &m.fabric);
    if (status != RCD_OK) {
        free(classes), free(selected);
        return status;
    }

    m.volume = frame->box_width * (frame->top_wall_y - frame->bottom_wall_y);
    m.principal = rcdStress_Principal(m.stress);
    m.pressure = m.stress.yy;
    m.shear_stress = -m.stress.xy;
    m.stress_defined = m.stress.yy > 0.0;
    if (m.stress_defined) {
        m.mu_star = m.shear_stress / m.pressure;
        for (int cls = 0; cls < RCD_CLASS_COUNT; cls++) m.partial_mu[cls] = -class_stress[cls].xy / m.pressure;
    }
    const double k_denominator = m.partial_mu[RCD_CLASS_S_NR] + m.partial_mu[RCD_CLASS_NS_R];
    if (k_denominator != 0.0) {
        m.k = (m.partial_mu[RCD_CLASS_S_NR] - m.partial_mu[RCD_CLASS_NS_R]) / k_denominator;
        m.k_defined = true;
    }

    double wall_tangential = 0.0, wall_normal = 0.0;
    for (int k = 0; k < nc; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (classes[k] == RCD_CLASS_NO_FORCE) continue;
        const bool wall = c->body_i < 0 || c->body_j < 0;
        if (wall) m.wall_class_counts[classes[k]]++;
        else m.class_counts[classes[k]]++;
        if (c->body_j == RCD_TOP_WALL) {
            /* t = (-1, 0) at the wall, so the wall's force on the disk,
             * -(f_n n + f_t t), is (f_t, -f_n). */
            wall_tangential += c->tangential_force;
            wall_normal += c->normal_force;
        }
    }
    if (wall_normal > 0.0) {
        m.wall_ratio = wall_tangential / wall_normal;
        m.wall_ratio_defined = true;
    }
    const int disk_contacts = m.network.contact_count;
    if (disk_contacts > 0) {
        m.sliding_fraction =
            (double)(m.class_counts[RCD_CLASS_S_NR] + m.class_counts[RCD_CLASS_S_R]) / disk_contacts;
        m.rolling_fraction =
            (double)(m.class_counts[RCD_CLASS_NS_R] + m.class_counts[RCD_CLASS_S_R]) / disk_contacts;
    }
    int wall_contacts = 0;
    for (int cls = 0; cls < RCD_CLASS_COUNT; cls++) wall_contacts += m.wall_class_counts[cls];
    if (wall_contacts > 0) {
        m.wall_sliding_fraction =
            (double)(m.wall_class_counts[RCD_CLASS_S_NR] + m.wall_class_counts[RCD_CLASS_S_R]) / wall_contacts;
        m.wall_rolling_fraction =
            (double)(m.wall_class_counts[RCD_CLASS_NS_R] + m.wall_class_counts[RCD_CLASS_S_R]) / wall_contacts;
        m.wall_contacts_defined = true;
    }
    m.signed_anisotropy = rcdFabric_SignedAnisotropy(&m.fabric, m.principal.major_direction);
    *out = m;
    free(classes), free(selected);
    return RCD_OK;
}

void rcdRunningMean_Init(rcdRunningMean *running) {
    if (!running) return;
    memset(running, 0, sizeof *running);
    running->batch_size = 1;
}

rcdStatus rcdRunningMean_Add(rcdRunningMean *running, double value) {
    if (!running || !isfinite(value) || running->batch_size < 1) return RCD_ERR_INVALID_ARGUMENT;
    running->count++;
    running->sum += value;
    running->open_sum += value;
    running->open_count++;
    if (running->open_count < running->batch_size) return RCD_OK;
    if (running->batch_count == RCD_BATCH_CAPACITY) {
        /* Full: merge neighbours; the batch just completed becomes the first
         * half of the next, longer one. */
        for (int b = 0; b < RCD_BATCH_CAPACITY / 2; b++)
            running->batch_sums[b] = running->batch_sums[2 * b] + running->batch_sums[2 * b + 1];
        running->batch_count = RCD_BATCH_CAPACITY / 2;
        running->batch_size *= 2;
        return RCD_OK;
    }
    running->batch_sums[running->batch_count++] = running->open_sum;
    running->open_sum = 0.0;
    running->open_count = 0;
    return RCD_OK;
}

rcdMeanEstimate rcdRunningMean_Estimate(const rcdRunningMean *running) {
    rcdMeanEstimate e = {0};
    if (!running || running->count == 0) return e;
    e.count = running->count;
    e.mean = running->sum / (double)running->count;
    e.batch_count = running->batch_count;
    e.batch_size = running->batch_size;
    const int nb = running->batch_count;
    if (nb < 2) return e;
    double batch_mean = 0.0;
    for (int b = 0; b < nb; b++) batch_mean += running->batch_sums[b] / (double)running->batch_size;
    batch_mean /= nb;
    double squares = 0.0;
    for (int b = 0; b < nb; b++) {
        const double d = running->batch_sums[b] / (double)running->batch_size - batch_mean;
        squares += d * d;
    }
    e.standard_error = sqrt(squares / (nb - 1) / nb);
    e.error_defined = true;
    return e;
}

static const char *const measure_names[RCD_MEASURE_COUNT] = {
    [RCD_MEASURE_MU_STAR] = "mu_star",
    [RCD_MEASURE_WALL_RATIO] = "wall_ratio",
    [RCD_MEASURE_PRESSURE] = "sigma_yy",
    [RCD_MEASURE_SHEAR_STRESS] = "tau",
    [RCD_MEASURE_STRESS_XX] = "stress_xx",
    [RCD_MEASURE_STRESS_XY] = "stress_xy",
    [RCD_MEASURE_STRESS_YX] = "stress_yx",
    [RCD_MEASURE_STRESS_YY] = "stress_yy",
    [RCD_MEASURE_MU_S_NR] = "mu_s_nr",
    [RCD_MEASURE_MU_NS_R] = "mu_ns_r",
    [RCD_MEASURE_MU_S_R] = "mu_s_r",
    [RCD_MEASURE_MU_NS_NR] = "mu_ns_nr",
    [RCD_MEASURE_K] = "k",
    [RCD_MEASURE_SLIDING_FRACTION] = "sliding_fraction",
    [RCD_MEASURE_ROLLING_FRACTION] = "rolling_fraction",
    [RCD_MEASURE_SOLID_FRACTION] = "nu",
    [RCD_MEASURE_LOAD_SOLID_FRACTION] = "nu_star",
    [RCD_MEASURE_COORDINATION] = "z",
    [RCD_MEASURE_LOAD_COORDINATION] = "z_star",
    [RCD_MEASURE_LOAD_CARRYING_FRACTION] = "load_carrying_fraction",
    [RCD_MEASURE_MEAN_NORMAL_FORCE] = "mean_fn",
    [RCD_MEASURE_FABRIC_XX] = "fabric_xx",
    [RCD_MEASURE_FABRIC_XY] = "fabric_xy",
    [RCD_MEASURE_ANISOTROPY] = "anisotropy",
    [RCD_MEASURE_SIGNED_ANISOTROPY] = "signed_anisotropy",
    [RCD_MEASURE_WALL_SLIDING_FRACTION] = "wall_sliding_fraction",
    [RCD_MEASURE_WALL_ROLLING_FRACTION] = "wall_rolling_fraction",
};

const char *rcdMeasure_Name(rcdMeasureId id) {
    if ((int)id < 0 || id >= RCD_MEASURE_COUNT) return NULL;
    return measure_names[id];
}

double rcdSnapshotMeasures_Get(const rcdSnapshotMeasures *m, rcdMeasureId id, bool *defined) {
    bool ok = m != NULL;
    double value = 0.0;
    if (ok) {
        const bool has_contacts = m->network.contact_count > 0;
        const bool has_disks = m->network.disk_count > 0;
        switch (id) {
        case RCD_MEASURE_MU_STAR: value = m->mu_star, ok = m->stress_defined; break;
        case RCD_MEASURE_WALL_RATIO: value = m->wall_ratio, ok = m->wall_ratio_defined; break;
        case RCD_MEASURE_PRESSURE: value = m->pressure; break;
        case RCD_MEASURE_SHEAR_STRESS: value = m->shear_stress; break;
        case RCD_MEASURE_STRESS_XX: value = m->stress.xx; break;
        case RCD_MEASURE_STRESS_XY: value = m->stress.xy; break;
        case RCD_MEASURE_STRESS_YX: value = m->stress.yx; break;
        case RCD_MEASURE_STRESS_YY: value = m->stress.yy; break;
        case RCD_MEASURE_MU_S_NR: value = m->partial_mu[RCD_CLASS_S_NR], ok = m->stress_defined; break;
        case RCD_MEASURE_MU_NS_R: value = m->partial_mu[RCD_CLASS_NS_R], ok = m->stress_defined; break;
        case RCD_MEASURE_MU_S_R: value = m->partial_mu[RCD_CLASS_S_R], ok = m->stress_defined; break;
        case RCD_MEASURE_MU_NS_NR: value = m->partial_mu[RCD_CLASS_NS_NR], ok = m->stress_defined; break;
        case RCD_MEASURE_K: value = m->k, ok = m->k_defined; break;
        case RCD_MEASURE_SLIDING_FRACTION: value = m->sliding_fraction, ok = has_contacts; break;
        case RCD_MEASURE_ROLLING_FRACTION: value = m->rolling_fraction, ok = has_contacts; break;
        case RCD_MEASURE_SOLID_FRACTION: value = m->network.solid_fraction; break;
        case RCD_MEASURE_LOAD_SOLID_FRACTION: value = m->network.load_solid_fraction; break;
        case RCD_MEASURE_COORDINATION: value = m->network.coordination, ok = has_disks; break;
        case RCD_MEASURE_LOAD_COORDINATION:
            value = m->network.load_coordination, ok = m->network.load_carrying_count > 0;
            break;
        case RCD_MEASURE_LOAD_CARRYING_FRACTION:
            value = has_disks ? (double)m->network.load_carrying_count / m->network.disk_count : 0.0;
            ok = has_disks;
            break;
        case RCD_MEASURE_MEAN_NORMAL_FORCE: value = m->mean_normal_force, ok = has_contacts; break;
        case RCD_MEASURE_FABRIC_XX: value = m->fabric.xx, ok = has_contacts; break;
        case RCD_MEASURE_FABRIC_XY: value = m->fabric.xy, ok = has_contacts; break;
        case RCD_MEASURE_ANISOTROPY: value = m->fabric.anisotropy, ok = has_contacts; break;
        case RCD_MEASURE_SIGNED_ANISOTROPY: value = m->signed_anisotropy, ok = has_contacts; break;
        case RCD_MEASURE_WALL_SLIDING_FRACTION: value = m->wall_sliding_fraction, ok = m->wall_contacts_defined; break;
        case RCD_MEASURE_WALL_ROLLING_FRACTION: value = m->wall_rolling_fraction, ok = m->wall_contacts_defined; break;
        default: ok = false; break;
        }
    }
    if (!ok) value = 0.0;
    if (defined) *defined = ok;
    return value;
}

void rcdMeasureAverages_Init(rcdMeasureAverages *averages) {
    if (!averages) return;
    averages->snapshot_count = 0;
    for (int id = 0; id < RCD_MEASURE_COUNT; id++) rcdRunningMean_Init(&averages->series[id]);
}

rcdStatus rcdMeasureAverages_Add(rcdMeasureAverages *averages, const rcdSnapshotMeasures *measures) {
    if (!averages || !measures) return RCD_ERR_INVALID_ARGUMENT;
    double values[RCD_MEASURE_COUNT];
    bool defined[RCD_MEASURE_COUNT];
    /* Check every value before adding any, so a bad snapshot leaves the
     * averages as they were. */
    for (int id = 0; id < RCD_MEASURE_COUNT; id++) {
        values[id] = rcdSnapshotMeasures_Get(measures, (rcdMeasureId)id, &defined[id]);
        if (defined[id] && !isfinite(values[id])) return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int id = 0; id < RCD_MEASURE_COUNT; id++) {
        if (!defined[id]) continue;
        rcdStatus status = rcdRunningMean_Add(&averages->series[id], values[id]);
        if (status != RCD_OK) return status;
    }
    averages->snapshot_count++;
    return RCD_OK;
}

rcdMeanEstimate rcdMeasureAverages_Get(const rcdMeasureAverages *averages, rcdMeasureId id) {
    if (!averages || (int)id < 0 || id >= RCD_MEASURE_COUNT) return (rcdMeanEstimate){0};
    return rcdRunningMean_Estimate(&averages->series[id]);
}
