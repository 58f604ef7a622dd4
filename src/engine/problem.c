/* W-form frictional contact problems: the block matrix, validation, the
 * product W r + q and the two residuals (rollcd's natural map and Siconos's
 * error). The definitions are in rollcd/problem.h and docs/PROBLEMS.md. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/contact_law.h"
#include "rollcd/problem.h"
#include "util/vector.h"

void rcdBlockMatrix_Free(rcdBlockMatrix *m) {
    if (!m) return;
    free(m->row_start);
    free(m->block_column);
    free(m->values);
    memset(m, 0, sizeof *m);
}

int64_t rcdBlockMatrix_BlockCount(const rcdBlockMatrix *m) {
    return m && m->row_start ? m->row_start[m->block_rows] : 0;
}

const double *rcdBlockMatrix_Find(const rcdBlockMatrix *m, int row, int column) {
    if (!m || !m->row_start || row < 0 || row >= m->block_rows) return NULL;
    int64_t lo = m->row_start[row], hi = m->row_start[row + 1];
    while (lo < hi) {
        const int64_t mid = lo + (hi - lo) / 2;
        if (m->block_column[mid] < column) lo = mid + 1;
        else hi = mid;
    }
    if (lo < m->row_start[row + 1] && m->block_column[lo] == column)
        return m->values + lo * m->block_size * m->block_size;
    return NULL;
}

typedef struct EntryKey {
    int column; /* block column */
    int64_t index;
} EntryKey;

static int compare_keys(const void *a, const void *b) {
    const EntryKey *x = a, *y = b;
    if (x->column != y->column) return x->column < y->column ? -1 : 1;
    return x->index < y->index ? -1 : x->index > y->index;
}

rcdStatus rcdBlockMatrix_FromEntries(int block_size, int block_rows, int64_t count, const int *rows,
                                     const int *columns, const double *values, rcdBlockMatrix *out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    if (block_size < 1 || block_size > 3 || block_rows < 0 || count < 0) return RCD_ERR_INVALID_ARGUMENT;
    if (count > 0 && (!rows || !columns || !values)) return RCD_ERR_INVALID_ARGUMENT;
    const int64_t size = (int64_t)block_size * block_rows;
    for (int64_t k = 0; k < count; k++)
        if (rows[k] < 0 || rows[k] >= size || columns[k] < 0 || columns[k] >= size) return RCD_ERR_INVALID_ARGUMENT;

    /* Bucket the nonzero entries by block row (counting sort), then order
     * each row's entries by block column to find its distinct blocks. */
    int64_t *start = calloc((size_t)block_rows + 1, sizeof *start);
    int64_t *fill = calloc((size_t)block_rows + 1, sizeof *fill);
    int64_t nonzero = 0;
    for (int64_t k = 0; k < count; k++) nonzero += values[k] != 0.0;
    EntryKey *keys = malloc((size_t)(nonzero > 0 ? nonzero : 1) * sizeof *keys);
    rcdStatus status = RCD_ERR_OUT_OF_MEMORY;
    if (!start || !fill || !keys) goto fail;
    for (int64_t k = 0; k < count; k++)
        if (values[k] != 0.0) start[rows[k] / block_size + 1]++;
    for (int r = 0; r < block_rows; r++) start[r + 1] += start[r];
    memcpy(fill, start, ((size_t)block_rows + 1) * sizeof *fill);
    for (int64_t k = 0; k < count; k++) {
        if (values[k] == 0.0) continue;
        keys[fill[rows[k] / block_size]++] = (EntryKey){columns[k] / block_size, k};
    }
    int64_t blocks = 0;
    for (int r = 0; r < block_rows; r++) {
        qsort(keys + start[r], (size_t)(start[r + 1] - start[r]), sizeof *keys, compare_keys);
        for (int64_t e = start[r]; e < start[r + 1]; e++)
            if (e == start[r] || keys[e].column != keys[e - 1].column) blocks++;
    }
    const int64_t bb = (int64_t)block_size * block_size;
    out->block_size = block_size;
    out->block_rows = block_rows;
    out->row_start = calloc((size_t)block_rows + 1, sizeof *out->row_start);
    out->block_column = malloc((size_t)(blocks > 0 ? blocks : 1) * sizeof *out->block_column);
    out->values = calloc((size_t)(blocks > 0 ? blocks : 1) * (size_t)bb, sizeof *out->values);
    if (!out->row_start || !out->block_column || !out->values) goto fail;
    int64_t b = -1;
    for (int r = 0; r < block_rows; r++) {
        for (int64_t e = start[r]; e < start[r + 1]; e++) {
            if (e == start[r] || keys[e].column != keys[e - 1].column) out->block_column[++b] = keys[e].column;
            const int64_t k = keys[e].index;
            out->values[b * bb + (rows[k] % block_size) * block_size + columns[k] % block_size] += values[k];
        }
        out->row_start[r + 1] = b + 1;
    }
    status = RCD_OK;
fail:
    free(start);
    free(fill);
    free(keys);
    if (status != RCD_OK) rcdBlockMatrix_Free(out);
    return status;
}

void rcdFrictionProblem_Free(rcdFrictionProblem *p) {
    if (!p) return;
    rcdBlockMatrix_Free(&p->W);
    free(p->q);
    free(p->mu);
    free(p->mu_r);
    memset(p, 0, sizeof *p);
}

static bool is_coefficient(double mu) { return mu >= 0.0; /* false for NaN */ }

rcdStatus rcdFrictionProblem_Validate(const rcdFrictionProblem *p) {
    if (!p || (p->dimension != 2 && p->dimension != 3) || p->contact_count < 0 ||
        p->contact_count > RCD_PROBLEM_MAX_CONTACTS)
        return RCD_ERR_INVALID_ARGUMENT;
    const rcdBlockMatrix *W = &p->W;
    if (W->block_size != p->dimension || W->block_rows != p->contact_count || !W->row_start)
        return RCD_ERR_INVALID_ARGUMENT;
    const int nc = p->contact_count, d = p->dimension;
    if (nc > 0 && (!p->q || !p->mu || (d == 3 && !p->mu_r))) return RCD_ERR_INVALID_ARGUMENT;
    if (W->row_start[0] != 0) return RCD_ERR_INVALID_ARGUMENT;
    for (int r = 0; r < nc; r++) {
        if (W->row_start[r + 1] < W->row_start[r]) return RCD_ERR_INVALID_ARGUMENT;
        for (int64_t b = W->row_start[r]; b < W->row_start[r + 1]; b++) {
            const int c = W->block_column[b];
            if (c < 0 || c >= nc || (b > W->row_start[r] && c <= W->block_column[b - 1]))
                return RCD_ERR_INVALID_ARGUMENT;
            for (int k = 0; k < d * d; k++)
                if (!isfinite(W->values[b * d * d + k])) return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    for (int64_t i = 0; i < (int64_t)d * nc; i++)
        if (!isfinite(p->q[i])) return RCD_ERR_INVALID_ARGUMENT;
    for (int c = 0; c < nc; c++) {
        if (!is_coefficient(p->mu[c])) return RCD_ERR_INVALID_ARGUMENT;
        if (d == 3 && !is_coefficient(p->mu_r[c])) return RCD_ERR_INVALID_ARGUMENT;
    }
    return RCD_OK;
}

void rcdFrictionProblem_Velocity(const rcdFrictionProblem *p, const double *r, double *u) {
    const int d = p->dimension, dd = d * d;
    const rcdBlockMatrix *W = &p->W;
    for (int c = 0; c < p->contact_count; c++) {
        double acc[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < d; k++) acc[k] = p->q[c * d + k];
        for (int64_t b = W->row_start[c]; b < W->row_start[c + 1]; b++) {
            const double *block = W->values + b * dd;
            const double *x = r + (int64_t)W->block_column[b] * d;
            for (int i = 0; i < d; i++)
                for (int j = 0; j < d; j++) acc[i] += block[i * d + j] * x[j];
        }
        for (int k = 0; k < d; k++) u[c * d + k] = acc[k];
    }
}

/* The engine's residual (rcdLaw_ResidualTerms) on a stored problem's
 * blocks: the diagonal of each contact's own block as the scaling (1 where
 * it is not positive), lever 1 (its mu_r bounds m by mu_r r_n), and the
 * torque row over sqrt(W_tt / W_mm) in place of the lever it does not
 * store. */
double rcdFrictionProblem_NaturalMapResidual(const rcdFrictionProblem *p, const double *r, const double *u) {
    const int d = p->dimension;
    double sum_error = 0.0, sum_impulse = 0.0;
    for (int c = 0; c < p->contact_count; c++) {
        const double *W = rcdBlockMatrix_Find(&p->W, c, c);
        const double *rc = r + (int64_t)c * d, *uc = u + (int64_t)c * d;
        double diagonal[3] = {1.0, 1.0, 1.0}, impulse[3] = {0.0, 0.0, 0.0}, velocity[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < d; k++) {
            if (W && W[k * d + k] > 0.0) diagonal[k] = W[k * d + k];
            impulse[k] = rc[k];
            velocity[k] = uc[k];
        }
        const double torque_length = d == 3 && W && W[4] > 0.0 && W[8] > 0.0 ? sqrt(W[4] / W[8]) : 1.0;
        const rcdLawResidualTerms terms =
            rcdLaw_ResidualTerms(impulse, velocity, diagonal, p->mu[c], d == 3 ? p->mu_r[c] : 0.0, 1.0, torque_length);
        sum_error += terms.error2;
        sum_impulse += terms.impulse2;
    }
    return sum_impulse > 0.0 ? sqrt(sum_error / sum_impulse) : sqrt(sum_error);
}

/* Projection on the cone {|x_t| <= mu x_n} (dimension 2), the case analysis
 * of Siconos's fc2d error. mu = inf: the half-plane x_n >= 0. */
static void project_friction_cone(double x[2], double mu) {
    if (isinf(mu)) {
        x[0] = fmax(x[0], 0.0);
        return;
    }
    const double abs_t = fabs(x[1]);
    if (mu * abs_t <= -x[0]) {
        x[0] = x[1] = 0.0;
    } else if (abs_t > mu * x[0]) {
        x[0] = (mu * abs_t + x[0]) / (mu * mu + 1.0);
        x[1] = x[1] > 0.0 ? mu * x[0] : x[1] < 0.0 ? -mu * x[0] : 0.0;
    }
}

/* Projection on {|x_t| <= mu x_n, |x_m| <= mu_r x_n}, a polyhedral cone:
 * inside, the polar cone (apex), one face (t or m at its bound) or the edge
 * where both are, tried in Siconos's order (projectionOn2DRollingCone; like
 * it, a point that fits none of the cases, which only round-off produces, is
 * left as it is). An infinite coefficient leaves its component free: the
 * cone is then a product of a line and a 2D cone (or a half-space). */
static void project_rolling_cone(double x[3], double mu, double mu_r) {
    if (isinf(mu) || isinf(mu_r)) {
        if (!isinf(mu)) {
            double y[2] = {x[0], x[1]};
            project_friction_cone(y, mu);
            x[0] = y[0];
            x[1] = y[1];
        } else if (!isinf(mu_r)) {
            double y[2] = {x[0], x[2]};
            project_friction_cone(y, mu_r);
            x[0] = y[0];
            x[2] = y[1];
        } else {
            x[0] = fmax(x[0], 0.0);
        }
        return;
    }
    const double at = fabs(x[1]), am = fabs(x[2]);
    if (mu * at + mu_r * am <= -x[0]) {
        x[0] = x[1] = x[2] = 0.0;
        return;
    }
    if (at <= mu * x[0] && am <= mu_r * x[0]) return;
    double rn = (mu * at + mu_r * am + x[0]) / (mu * mu + mu_r * mu_r + 1.0);
    if (at > mu * rn && am > mu_r * rn) {
        x[0] = rn;
        x[1] = mu * rn * x[1] / at;
        x[2] = mu_r * rn * x[2] / am;
        return;
    }
    rn = (mu * at + x[0]) / (mu * mu + 1.0);
    if (at > mu * rn && am <= mu_r * rn) {
        x[0] = rn;
        x[1] = mu * rn * x[1] / at;
        return;
    }
    rn = (mu_r * am + x[0]) / (mu_r * mu_r + 1.0);
    if (at <= mu * rn && am > mu_r * rn) {
        x[0] = rn;
        x[2] = mu_r * rn * x[2] / am;
    }
}

/* Contact c's share of Siconos's error: e = r_c - proj_K(r_c - u~_c). */
static void siconos_contact_term(const rcdFrictionProblem *p, int c, const double *r, const double *u, double *e) {
    const int d = p->dimension;
    const double *rc = r + (int64_t)c * d, *uc = u + (int64_t)c * d;
    const double mu = p->mu[c];
    /* De Saxce's modified velocity; an infinite coefficient contributes
     * nothing (its component's velocity is in the residual directly). */
    /* Evaluated in Siconos's order, so that the number is Siconos's to
     * the last bit as far as possible. */
    double x[3];
    x[0] = rc[0] - uc[0];
    if (!isinf(mu)) x[0] -= mu * fabs(uc[1]);
    if (d == 3 && !isinf(p->mu_r[c])) x[0] -= p->mu_r[c] * fabs(uc[2]);
    for (int k = 1; k < d; k++) x[k] = rc[k] - uc[k];
    if (d == 2) project_friction_cone(x, mu);
    else project_rolling_cone(x, mu, p->mu_r[c]);
    for (int k = 0; k < d; k++) e[k] = rc[k] - x[k];
}

/* fc2d_compute_error divides by max(|r|, |u|, |q|) (fc2d_nsgs passes |q| as
 * its norm); rolling_fc2d_compute_error by the norm alone, |q|. 1 when that
 * is not above DBL_EPSILON, where Siconos does not divide. */
static double siconos_divisor(const rcdFrictionProblem *p, const double *r, const double *u) {
    const int64_t n = (int64_t)p->dimension * p->contact_count;
    const double scale =
        p->dimension == 2 ? fmax(rcdVector_Norm(r, n), fmax(rcdVector_Norm(u, n), rcdVector_Norm(p->q, n)))
                           : rcdVector_Norm(p->q, n);
    return scale > DBL_EPSILON ? scale : 1.0;
}

double rcdFrictionProblem_SiconosError(const rcdFrictionProblem *p, const double *r, const double *u) {
    double sum = 0.0;
    for (int c = 0; c < p->contact_count; c++) {
        double e[3];
        siconos_contact_term(p, c, r, u, e);
        for (int k = 0; k < p->dimension; k++) sum += e[k] * e[k];
    }
    return sqrt(sum) / siconos_divisor(p, r, u);
}

double rcdFrictionProblem_SiconosErrorTerms(const rcdFrictionProblem *p, const double *r, const double *u,
                                            double *terms) {
    for (int c = 0; c < p->contact_count; c++) siconos_contact_term(p, c, r, u, terms + (int64_t)c * p->dimension);
    return siconos_divisor(p, r, u);
}
