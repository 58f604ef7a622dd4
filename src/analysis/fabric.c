/* Fabric, force-level classes and contact direction distributions. */
#include <math.h>
#include <stdlib.h>

#include "rollcd/analysis.h"

static bool carries_force(const rcdContactData *c) { return c->normal_force > 0.0; }
static bool is_disk_pair(const rcdContactData *c) { return c->body_i >= 0 && c->body_j >= 0; }

static void finish_fabric(double sxx, double sxy, double syy, int count, rcdFabric *out) {
    *out = (rcdFabric){.contact_count = count};
    if (count == 0) return;
    out->xx = sxx / count;
    out->xy = sxy / count;
    out->yy = syy / count;
    const double mean = 0.5 * (out->xx + out->yy);
    const double radius = hypot(0.5 * (out->xx - out->yy), out->xy);
    out->major = mean + radius;
    out->minor = mean - radius;
    out->anisotropy = 2.0 * (out->major - out->minor);
    if (radius > 0.0) {
        double direction = 0.5 * atan2(out->xy, 0.5 * (out->xx - out->yy));
        if (direction < 0.0) direction += M_PI;
        if (direction >= M_PI) direction -= M_PI;
        out->direction = direction;
    }
}

rcdStatus rcdAnalysis_Fabric(const rcdFrame *frame, const bool *selected, rcdFabric *out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    int count = 0;
    for (int k = 0; k < frame->contact_count; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if ((selected && !selected[k]) || !carries_force(c) || !is_disk_pair(c)) continue;
        sxx += c->normal_x * c->normal_x;
        sxy += c->normal_x * c->normal_y;
        syy += c->normal_y * c->normal_y;
        count++;
    }
    finish_fabric(sxx, sxy, syy, count, out);
    return RCD_OK;
}

double rcdFabric_SignedAnisotropy(const rcdFabric *fabric, double stress_direction) {
    if (!fabric) return 0.0;
    return fabric->anisotropy * cos(2.0 * (fabric->direction - stress_direction));
}

rcdStatus rcdForceLevels_SignChange(const double *xi, const double *signed_anisotropy, int count,
                                    double *xi0, bool *crossed) {
    if (!xi0 || count < 0 || (count > 0 && (!xi || !signed_anisotropy))) return RCD_ERR_INVALID_ARGUMENT;
    for (int k = 0; k < count; k++) {
        if (!isfinite(xi[k]) || !isfinite(signed_anisotropy[k])) return RCD_ERR_INVALID_ARGUMENT;
        if (k > 0 && !(xi[k] > xi[k - 1])) return RCD_ERR_INVALID_ARGUMENT;
    }
    int first_negative = -1;
    for (int k = 0; k < count && first_negative < 0; k++)
        if (signed_anisotropy[k] < 0.0) first_negative = k;
    if (first_negative < 0) {
        *xi0 = 0.0;
        if (crossed) *crossed = true;
        return RCD_OK;
    }
    for (int k = first_negative + 1; k < count; k++) {
        if (signed_anisotropy[k] >= 0.0) {
            const double a0 = signed_anisotropy[k - 1], a1 = signed_anisotropy[k];
            *xi0 = xi[k - 1] + (0.0 - a0) * (xi[k] - xi[k - 1]) / (a1 - a0);
            if (crossed) *crossed = true;
            return RCD_OK;
        }
    }
    *xi0 = xi[count - 1];
    if (crossed) *crossed = false;
    return RCD_OK;
}

/* The set of a contact at force level x, or -1 when it is in none. */
static int band_of(const double *thresholds, int level_count, double x) {
    if (x < thresholds[0]) return -1;
    int lo = 0, hi = level_count - 1; /* largest k with thresholds[k] <= x */
    while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (thresholds[mid] <= x) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

typedef struct LevelSums {
    double xx, xy, yy, xi;
    int count, wall_count;
    rcdStress stress;
} LevelSums;

static void add_to_level(LevelSums *s, const rcdContactData *c, double x, double branch) {
    const double nx = c->normal_x, ny = c->normal_y;
    const double fx = c->normal_force * nx - c->tangential_force * ny;
    const double fy = c->normal_force * ny + c->tangential_force * nx;
    s->stress.xy += branch * fx * ny;
    s->stress.yy += branch * fy * ny;
    if (!is_disk_pair(c)) {
        s->wall_count++;
        return;
    }
    s->xx += nx * nx;
    s->xy += nx * ny;
    s->yy += ny * ny;
    s->xi += x;
    s->count++;
}

rcdStatus rcdAnalysis_ForceLevels(const rcdFrame *frame, const double *thresholds, int level_count,
                                  rcdForceLevelMode mode, double stress_direction,
                                  rcdForceLevel *levels, double *xi0) {
    if (level_count < 1 || !thresholds || !levels || !isfinite(stress_direction) ||
        (mode != RCD_FORCE_LEVEL_BANDS && mode != RCD_FORCE_LEVEL_ABOVE))
        return RCD_ERR_INVALID_ARGUMENT;
    for (int k = 0; k < level_count; k++) {
        if (!isfinite(thresholds[k]) || thresholds[k] < 0.0) return RCD_ERR_INVALID_ARGUMENT;
        if (k > 0 && !(thresholds[k] > thresholds[k - 1])) return RCD_ERR_INVALID_ARGUMENT;
    }
    double mean = 0.0;
    int mean_count = 0;
    rcdStatus status = rcdAnalysis_MeanNormalForce(frame, &mean, &mean_count);
    if (status != RCD_OK) return status;
    rcdStress total;
    status = rcdAnalysis_Stress(frame, NULL, &total);
    if (status != RCD_OK) return status;
    if (mean_count == 0 || !(total.yy > 0.0)) return RCD_ERR_STATE;

    LevelSums *sums = calloc((size_t)level_count, sizeof *sums);
    double *abscissa = malloc((size_t)level_count * sizeof *abscissa);
    double *values = malloc((size_t)level_count * sizeof *values);
    if (!sums || !abscissa || !values) {
        free(sums), free(abscissa), free(values);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    const double volume = frame->box_width * (frame->top_wall_y - frame->bottom_wall_y);
    for (int k = 0; k < frame->contact_count; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (!carries_force(c)) continue;
        const double x = c->normal_force / mean;
        double branch = c->gap;
        if (c->body_i >= 0) branch += frame->disks[c->body_i].radius;
        if (c->body_j >= 0) branch += frame->disks[c->body_j].radius;
        branch /= volume;
        if (mode == RCD_FORCE_LEVEL_BANDS) {
            const int band = band_of(thresholds, level_count, x);
            if (band >= 0) add_to_level(&sums[band], c, x, branch);
        } else {
            /* Strictly above, as "f_n > xi <f_n>" reads. */
            for (int b = 0; b < level_count && thresholds[b] < x; b++) add_to_level(&sums[b], c, x, branch);
        }
    }

    int filled = 0;
    for (int b = 0; b < level_count; b++) {
        const LevelSums *s = &sums[b];
        rcdForceLevel *level = &levels[b];
        *level = (rcdForceLevel){0};
        level->xi_lower = thresholds[b];
        level->xi_upper = (mode == RCD_FORCE_LEVEL_BANDS && b + 1 < level_count) ? thresholds[b + 1] : INFINITY;
        level->contact_count = s->count;
        level->wall_contact_count = s->wall_count;
        finish_fabric(s->xx, s->xy, s->yy, s->count, &level->fabric);
        level->signed_anisotropy = rcdFabric_SignedAnisotropy(&level->fabric, stress_direction);
        level->mu_star = -s->stress.xy / total.yy;
        if (mode == RCD_FORCE_LEVEL_BANDS) level->xi = s->count > 0 ? s->xi / s->count : thresholds[b];
        else level->xi = thresholds[b];
        if (s->count > 0) {
            abscissa[filled] = level->xi;
            values[filled] = level->signed_anisotropy;
            filled++;
        }
    }
    if (xi0) {
        /* Band means are increasing since the bands are disjoint and ordered. */
        status = rcdForceLevels_SignChange(abscissa, values, filled, xi0, NULL);
    }
    free(sums), free(abscissa), free(values);
    return status;
}

rcdStatus rcdAnalysis_OrientationDistribution(const rcdFrame *frame, int bin_count,
                                              double *strong, double *weak,
                                              int *strong_count, int *weak_count) {
    if (bin_count < 1) return RCD_ERR_INVALID_ARGUMENT;
    double mean = 0.0;
    rcdStatus status = rcdAnalysis_MeanNormalForce(frame, &mean, NULL);
    if (status != RCD_OK) return status;
    for (int b = 0; b < bin_count; b++) {
        if (strong) strong[b] = 0.0;
        if (weak) weak[b] = 0.0;
    }
    int n_strong = 0, n_weak = 0;
    const double width = M_PI / bin_count;
    for (int k = 0; k < frame->contact_count; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (!carries_force(c) || !is_disk_pair(c)) continue;
        double theta = atan2(c->normal_y, c->normal_x);
        if (theta < 0.0) theta += M_PI;
        if (theta >= M_PI) theta -= M_PI; /* n = (-1, 0) is the direction 0 */
        int bin = (int)(theta / width);
        if (bin >= bin_count) bin = bin_count - 1; /* theta rounded up to pi */
        if (bin < 0) bin = 0;
        if (c->normal_force > mean) {
            n_strong++;
            if (strong) strong[bin] += 1.0;
        } else {
            n_weak++;
            if (weak) weak[bin] += 1.0;
        }
    }
    for (int b = 0; b < bin_count; b++) {
        if (strong && n_strong > 0) strong[b] /= n_strong * width;
        if (weak && n_weak > 0) weak[b] /= n_weak * width;
    }
    if (strong_count) *strong_count = n_strong;
    if (weak_count) *weak_count = n_weak;
    return RCD_OK;
}
