/* The engine's contact problem of the last step in the W-form:
 *
 *     u = W r + q,   W = H^T M^-1 H,   q = H^T v_free,
 *
 * H the contact Jacobian of the enforced contacts (rows of the last step, in
 * the solver's order), M^-1 the bodies' inverse masses as the solver applies
 * them (disks isotropic, the bottom wall fixed, the top wall along y only).
 * v_free is recovered from the final velocities, v_free = v+ - M^-1 H r,
 * which is the free velocity the step's sweeps started from whatever the
 * external loads were: the exported problem is the one the engine solved. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/world_internal.h"
#include "rollcd/problem.h"

rcdProblemExportDef rcdDefaultProblemExportDef(void) {
    rcdProblemExportDef def = {.dimension = 0, .infinite_mu = 0.0, .infinite_mu_r = 0.0};
    return def;
}

/* One side of a contact: its body and the Jacobian rows (n, t, m) over the
 * body's (vx, vy, w), and the body's inverse mass in the world frame. */
typedef struct Side {
    int contact, body;
    double J[3][3];
    double axx, axy, ayy, b; /* translational inverse mass tensor, inverse inertia */
} Side;

static void make_side(const rcdContactRow *row, int contact, bool first, Side *s) {
    const double nx = row->nx, ny = row->ny, tx = -ny, ty = nx;
    const double sign = first ? -1.0 : 1.0;
    s->contact = contact;
    s->body = first ? row->i : row->j;
    const double radius = first ? row->radius_i : row->radius_j;
    s->J[0][0] = sign * nx;
    s->J[0][1] = sign * ny;
    s->J[0][2] = 0.0;
    s->J[1][0] = sign * tx;
    s->J[1][1] = sign * ty;
    s->J[1][2] = -radius; /* u_t = (v_j - v_i).t - w_i R_i - w_j R_j */
    s->J[2][0] = 0.0;
    s->J[2][1] = 0.0;
    s->J[2][2] = -sign; /* omega_r = w_i - w_j */
    /* The solver applies impulses along n and t with separate inverse masses
     * (apply_impulse): the tensor a_n n n^T + a_t t t^T. For a disk both are
     * equal; a wall's n is always y, so every row of a body agrees. */
    const double an = first ? row->inv_mass_n_i : row->inv_mass_n_j;
    const double at = first ? row->inv_mass_t_i : row->inv_mass_t_j;
    s->axx = an * nx * nx + at * tx * tx;
    s->axy = an * nx * ny + at * tx * ty;
    s->ayy = an * ny * ny + at * ty * ty;
    s->b = first ? row->inv_inertia_i : row->inv_inertia_j;
}

/* y = M^-1 x for a body (vx, vy, w). */
static void apply_inverse_mass(const Side *s, const double x[3], double y[3]) {
    y[0] = s->axx * x[0] + s->axy * x[1];
    y[1] = s->axy * x[0] + s->ayy * x[1];
    y[2] = s->b * x[2];
}

static bool has_mass_inverse(const Side *s) { return s->axx != 0.0 || s->axy != 0.0 || s->ayy != 0.0 || s->b != 0.0; }

static int compare_sides(const void *a, const void *b) {
    const Side *x = a, *y = b;
    if (x->body != y->body) return x->body < y->body ? -1 : 1;
    return x->contact < y->contact ? -1 : x->contact > y->contact;
}

rcdStatus rcdWorld_GetContactProblem(const rcdWorld *w, const rcdProblemExportDef *def_in, rcdFrictionProblem *out,
                                     double *solution, rcdProblemExportReport *report) {
    if (report) memset(report, 0, sizeof *report);
    if (!w || !out) return RCD_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    const rcdProblemExportDef def = def_in ? *def_in : rcdDefaultProblemExportDef();
    if ((def.dimension != 0 && def.dimension != 2 && def.dimension != 3) ||
        !(isfinite(def.infinite_mu) && def.infinite_mu >= 0.0) ||
        !(isfinite(def.infinite_mu_r) && def.infinite_mu_r >= 0.0))
        return RCD_ERR_INVALID_ARGUMENT;
    if (w->counters.steps == 0) return RCD_ERR_STATE;

    const int nc = w->contact_count;
    bool rolling = false;
    double ratio_t = 0.0, ratio_m = 0.0, lever_max = 0.0;
    bool infinite_t = false, infinite_m = false;
    int wall_contacts = 0;
    for (int c = 0; c < nc; c++) {
        const rcdContactRow *row = &w->rows[c];
        rolling = rolling || row->mu_r != 0.0;
        lever_max = fmax(lever_max, row->lever);
        wall_contacts += row->i < BODY_FIRST_DISK || row->j < BODY_FIRST_DISK;
        const double rn = row->impulse.normal;
        if (isinf(row->mu_s)) {
            infinite_t = true;
            if (rn > 0.0) ratio_t = fmax(ratio_t, fabs(row->impulse.tangential) / rn);
        }
        if (isinf(row->mu_r)) {
            infinite_m = true;
            if (rn > 0.0) ratio_m = fmax(ratio_m, fabs(row->impulse.rolling) / rn);
        }
    }
    const int d = def.dimension ? def.dimension : rolling ? 3 : 2;
    /* Dropping m is only the same problem when every m is pinned at 0. */
    if (d == 2 && rolling) return RCD_ERR_INVALID_ARGUMENT;
    const double mu_hat = def.infinite_mu > 0.0 ? def.infinite_mu : 10.0 * fmax(1.0, ratio_t);
    const double mu_r_hat = def.infinite_mu_r > 0.0 ? def.infinite_mu_r : 10.0 * fmax(lever_max, ratio_m);

    const int n = d * nc;
    Side *sides = malloc((size_t)(2 * nc > 0 ? 2 * nc : 1) * sizeof *sides);
    double *impulse_sum = calloc((size_t)w->body_count * 3, sizeof *impulse_sum);
    int *rows_e = NULL, *cols_e = NULL;
    double *vals_e = NULL;
    rcdStatus status = RCD_ERR_OUT_OF_MEMORY;
    out->q = calloc((size_t)(n > 0 ? n : 1), sizeof *out->q);
    out->mu = malloc((size_t)(nc > 0 ? nc : 1) * sizeof *out->mu);
    if (d == 3) out->mu_r = malloc((size_t)(nc > 0 ? nc : 1) * sizeof *out->mu_r);
    if (!sides || !impulse_sum || !out->q || !out->mu || (d == 3 && !out->mu_r)) goto done;

    for (int c = 0; c < nc; c++) {
        const rcdContactRow *row = &w->rows[c];
        make_side(row, c, true, &sides[2 * c]);
        make_side(row, c, false, &sides[2 * c + 1]);
        out->mu[c] = isinf(row->mu_s) ? mu_hat : row->mu_s;
        if (d == 3) out->mu_r[c] = isinf(row->mu_r) ? mu_r_hat : row->mu_r * row->lever;
        const double r[3] = {row->impulse.normal, row->impulse.tangential, row->impulse.rolling};
        if (solution)
            for (int k = 0; k < d; k++) solution[c * d + k] = r[k];
        /* H r per body, to undo the impulses on the final velocities. */
        for (int s = 0; s < 2; s++) {
            const Side *side = &sides[2 * c + s];
            double *acc = &impulse_sum[(size_t)side->body * 3];
            for (int a = 0; a < 3; a++)
                for (int k = 0; k < 3; k++) acc[a] += side->J[k][a] * r[k];
        }
    }
    /* q = H^T v_free, v_free = v+ - M^-1 H r. */
    for (int c = 0; c < nc; c++) {
        for (int s = 0; s < 2; s++) {
            const Side *side = &sides[2 * c + s];
            const rcdVelocity v = w->velocity[side->body];
            const double *P = &impulse_sum[(size_t)side->body * 3];
            double dv[3];
            apply_inverse_mass(side, P, dv);
            const double vfree[3] = {v.vx - dv[0], v.vy - dv[1], v.w - dv[2]};
            for (int k = 0; k < d; k++)
                for (int a = 0; a < 3; a++) out->q[c * d + k] += side->J[k][a] * vfree[a];
        }
        /* The bias is part of the law the engine solved, u_n + b >= 0:
         * in the W-form it shifts q_n. */
        out->q[c * d] += w->rows[c].normal_bias;
    }

    /* W: every pair of sides on one movable body adds J_c M^-1 J_e^T to the
     * block (c, e). Sorting the sides by body groups them. */
    qsort(sides, (size_t)(2 * nc), sizeof *sides, compare_sides);
    int64_t entries = 0;
    for (int a = 0; a < 2 * nc;) {
        int b = a;
        while (b < 2 * nc && sides[b].body == sides[a].body) b++;
        if (has_mass_inverse(&sides[a])) entries += (int64_t)(b - a) * (b - a) * d * d;
        a = b;
    }
    rows_e = malloc((size_t)(entries > 0 ? entries : 1) * sizeof *rows_e);
    cols_e = malloc((size_t)(entries > 0 ? entries : 1) * sizeof *cols_e);
    vals_e = malloc((size_t)(entries > 0 ? entries : 1) * sizeof *vals_e);
    if (!rows_e || !cols_e || !vals_e) goto done;
    int64_t e = 0;
    for (int a = 0; a < 2 * nc;) {
        int b = a;
        while (b < 2 * nc && sides[b].body == sides[a].body) b++;
        if (has_mass_inverse(&sides[a])) {
            for (int x = a; x < b; x++) {
                /* M^-1 J_x^T, column by column. */
                double MJ[3][3];
                for (int k = 0; k < d; k++) {
                    double y[3];
                    apply_inverse_mass(&sides[a], sides[x].J[k], y);
                    for (int t = 0; t < 3; t++) MJ[t][k] = y[t];
                }
                for (int z = a; z < b; z++)
                    for (int i = 0; i < d; i++)
                        for (int k = 0; k < d; k++) {
                            double v = 0.0;
                            for (int t = 0; t < 3; t++) v += sides[z].J[i][t] * MJ[t][k];
                            rows_e[e] = sides[z].contact * d + i;
                            cols_e[e] = sides[x].contact * d + k;
                            vals_e[e++] = v;
                        }
            }
        }
        a = b;
    }
    status = rcdBlockMatrix_FromEntries(d, nc, e, rows_e, cols_e, vals_e, &out->W);
    if (status != RCD_OK) goto done;
    out->dimension = d;
    out->contact_count = nc;
    out->storage = RCD_STORAGE_SPARSE_BLOCK;
    if (report) {
        report->contact_count = nc;
        report->wall_contact_count = wall_contacts;
        report->mu_stand_in = infinite_t ? mu_hat : 0.0;
        report->mu_r_stand_in = d == 3 && infinite_m ? mu_r_hat : 0.0;
    }
done:
    free(sides);
    free(impulse_sum);
    free(rows_e);
    free(cols_e);
    free(vals_e);
    if (status != RCD_OK) rcdFrictionProblem_Free(out);
    return status;
}
