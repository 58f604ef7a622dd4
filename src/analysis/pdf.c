/* Pooled force and torque distributions and their power-law / exponential
 * fits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/analysis.h"

rcdForcePoolDef rcdDefaultForcePoolDef(void) { return (rcdForcePoolDef){.include_wall_contacts = false}; }

void rcdForcePool_Init(rcdForcePool *pool, const rcdForcePoolDef *def) {
    if (!pool) return;
    memset(pool, 0, sizeof *pool);
    pool->def = def ? *def : rcdDefaultForcePoolDef();
}

void rcdForcePool_Destroy(rcdForcePool *pool) {
    if (!pool) return;
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) free(pool->values[q]);
    const rcdForcePoolDef def = pool->def;
    memset(pool, 0, sizeof *pool);
    pool->def = def;
}

static bool pooled(const rcdForcePool *pool, const rcdContactData *c) {
    if (!(c->normal_force > 0.0)) return false;
    return pool->def.include_wall_contacts || (c->body_i >= 0 && c->body_j >= 0);
}

static rcdStatus reserve(rcdForcePool *pool, int64_t needed) {
    if (needed <= pool->capacity) return RCD_OK;
    int64_t capacity = pool->capacity > 0 ? pool->capacity : 4096;
    while (capacity < needed) capacity *= 2;
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) {
        double *grown = realloc(pool->values[q], (size_t)capacity * sizeof *grown);
        if (!grown) return RCD_ERR_OUT_OF_MEMORY; /* arrays already grown keep their data */
        pool->values[q] = grown;
    }
    pool->capacity = capacity;
    return RCD_OK;
}

rcdStatus rcdForcePool_AddFrame(rcdForcePool *pool, const rcdFrame *frame) {
    if (!pool) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    int64_t added = 0;
    for (int k = 0; k < frame->contact_count; k++) added += pooled(pool, &frame->contacts[k]);
    status = reserve(pool, pool->count + added);
    if (status != RCD_OK) return status;
    for (int k = 0; k < frame->contact_count; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (!pooled(pool, c)) continue;
        pool->values[RCD_QUANTITY_NORMAL][pool->count] = c->normal_force;
        pool->values[RCD_QUANTITY_TANGENTIAL][pool->count] = fabs(c->tangential_force);
        pool->values[RCD_QUANTITY_TORQUE][pool->count] = fabs(c->rolling_torque);
        pool->count++;
    }
    return RCD_OK;
}

rcdPdfDef rcdDefaultPdfDef(void) {
    return (rcdPdfDef){.low_bin_count = 15, .high_bin_count = 25, .x_min = 1e-3, .x_max = 0.0};
}

static bool pdf_def_is_valid(const rcdPdfDef *def) {
    return def && def->low_bin_count >= 1 && def->high_bin_count >= 1 && isfinite(def->x_min) &&
           def->x_min > 0.0 && def->x_min < 1.0 && isfinite(def->x_max) && (def->x_max <= 0.0 || def->x_max > 1.0) &&
           def->low_bin_count < (1 << 24) && def->high_bin_count < (1 << 24);
}

int rcdPdfDef_BinCount(const rcdPdfDef *def) {
    return pdf_def_is_valid(def) ? 1 + def->low_bin_count + def->high_bin_count : 0;
}

/* Weighted least-squares slope of v on u over bins [first, last] with a
 * positive count. */
static bool fit_slope(const double *u, const double *v, const int64_t *counts, int first, int last, double *slope) {
    double sw = 0.0, su = 0.0, sv = 0.0;
    int used = 0;
    for (int b = first; b <= last; b++) {
        if (counts[b] <= 0) continue;
        const double w = (double)counts[b];
        sw += w;
        su += w * u[b];
        sv += w * v[b];
        used++;
    }
    if (used < 2) return false;
    const double u_mean = su / sw, v_mean = sv / sw;
    double suu = 0.0, suv = 0.0;
    for (int b = first; b <= last; b++) {
        if (counts[b] <= 0) continue;
        const double w = (double)counts[b];
        suu += w * (u[b] - u_mean) * (u[b] - u_mean);
        suv += w * (u[b] - u_mean) * (v[b] - v_mean);
    }
    if (!(suu > 0.0)) return false;
    *slope = suv / suu;
    return true;
}

rcdStatus rcdForcePool_Pdf(const rcdForcePool *pool, rcdForceQuantity quantity, const rcdPdfDef *def,
                           double *edges, double *density, int64_t *counts, rcdPdf *out) {
    if (!pool || !out || !edges || !density || !pdf_def_is_valid(def) || quantity < 0 ||
        quantity >= RCD_QUANTITY_COUNT)
        return RCD_ERR_INVALID_ARGUMENT;
    if (pool->count == 0) return RCD_ERR_STATE;
    const double *values = pool->values[quantity];
    double sum = 0.0, largest = 0.0;
    for (int64_t s = 0; s < pool->count; s++) {
        sum += values[s];
        if (values[s] > largest) largest = values[s];
    }
    const double mean = sum / (double)pool->count;
    if (!(mean > 0.0)) return RCD_ERR_STATE;

    const int low = def->low_bin_count, high = def->high_bin_count;
    const int bin_count = 1 + low + high;
    double x_max = def->x_max;
    if (x_max <= 0.0) x_max = largest / mean > 1.0 ? largest / mean : 2.0;

    edges[0] = 0.0;
    const double log_span = -log(def->x_min); /* log(1 / x_min) */
    for (int k = 0; k < low; k++) edges[1 + k] = def->x_min * exp(log_span * k / low);
    for (int k = 0; k < high; k++) edges[1 + low + k] = 1.0 + (x_max - 1.0) * k / high;
    edges[bin_count] = x_max;

    int64_t *bin_counts = counts ? counts : calloc((size_t)bin_count, sizeof *bin_counts);
    double *u = malloc((size_t)bin_count * sizeof *u);
    double *v = malloc((size_t)bin_count * sizeof *v);
    if (!bin_counts || !u || !v) {
        if (!counts) free(bin_counts);
        free(u), free(v);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    for (int b = 0; b < bin_count; b++) bin_counts[b] = 0;
    int64_t overflow = 0;
    const double high_width = (x_max - 1.0) / high;
    for (int64_t s = 0; s < pool->count; s++) {
        const double x = values[s] / mean;
        int bin;
        if (x < def->x_min) bin = 0;
        else if (x < 1.0) bin = 1 + (int)(low * log(x / def->x_min) / log_span);
        else if (x <= x_max) bin = 1 + low + (int)((x - 1.0) / high_width);
        else {
            overflow++;
            continue;
        }
        if (bin > bin_count - 1) bin = bin_count - 1;
        /* The formulas can miss by one at an edge through round-off; the
         * edges array is the definition. */
        while (bin > 0 && x < edges[bin]) bin--;
        while (bin < bin_count - 1 && x >= edges[bin + 1]) bin++;
        bin_counts[bin]++;
    }
    for (int b = 0; b < bin_count; b++) {
        const double width = edges[b + 1] - edges[b];
        density[b] = (double)bin_counts[b] / ((double)pool->count * width);
    }

    rcdPdf result = {
        .bin_count = bin_count,
        .sample_count = pool->count,
        .overflow_count = overflow,
        .mean = mean,
        .x_max = x_max,
    };
    for (int b = 1; b < bin_count; b++) {
        const bool log_bin = b <= low;
        u[b] = log_bin ? log(sqrt(edges[b] * edges[b + 1])) : 0.5 * (edges[b] + edges[b + 1]);
        v[b] = bin_counts[b] > 0 ? log(density[b]) : 0.0;
    }
    double slope;
    if (fit_slope(u, v, bin_counts, 1, low, &slope)) {
        result.alpha = -slope;
        result.alpha_defined = true;
    }
    if (fit_slope(u, v, bin_counts, 1 + low, bin_count - 1, &slope)) {
        result.beta = -slope;
        result.beta_defined = true;
    }
    *out = result;
    if (!counts) free(bin_counts);
    free(u), free(v);
    return RCD_OK;
}
