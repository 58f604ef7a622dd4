/* Research variants of the NLGS contact solver; see conv_solver.h.
 * The local solve, the impulse application and the local velocities are
 * those of src/engine/contact_solver.c (copied: they are static there). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "conv_solver.h"
#include "engine/local_solver.h"

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* held: the top wall's vy is not moved by its contacts (wall velocity held). */
static inline void apply_impulse(rcdVelocity *restrict v, const rcdContactRow *row, double dn, double dt, double dm,
                                 bool held) {
    const double tx = -row->ny, ty = row->nx;
    rcdVelocity *vi = &v[row->i], *vj = &v[row->j];
    if (!(held && row->j == BODY_TOP_WALL)) {
        vj->vx += row->inv_mass_n_j * dn * row->nx + row->inv_mass_t_j * dt * tx;
        vj->vy += row->inv_mass_n_j * dn * row->ny + row->inv_mass_t_j * dt * ty;
        vj->w += row->inv_inertia_j * (-row->radius_j * dt - dm);
    }
    vi->vx -= row->inv_mass_n_i * dn * row->nx + row->inv_mass_t_i * dt * tx;
    vi->vy -= row->inv_mass_n_i * dn * row->ny + row->inv_mass_t_i * dt * ty;
    vi->w += row->inv_inertia_i * (-row->radius_i * dt + dm);
}

static inline void local_velocity(const rcdVelocity *v, const rcdContactRow *row, double *un, double *ut, double *wr) {
    const rcdVelocity vi = v[row->i], vj = v[row->j];
    const double dvx = vj.vx - vi.vx, dvy = vj.vy - vi.vy;
    *un = dvx * row->nx + dvy * row->ny;
    *ut = -dvx * row->ny + dvy * row->nx - vi.w * row->radius_i - vj.w * row->radius_j;
    *wr = vi.w - vj.w;
}

static inline double clamp_b(double value, double bound) {
    if (value > bound) return bound;
    if (value < -bound) return -bound;
    return value;
}

/* The natural-map residual of rcdContacts_Residual with one correction: the
 * bounds of an opening contact (r_n = 0) are 0 also where mu is infinite
 * (rough walls), as in the local solver ("an opening contact transmits
 * nothing, whatever the coefficients"). The engine's function takes
 * inf * 0 as an infinite bound there, so an opening wall contact with a
 * sliding or rolling velocity counts as an error u_t / W_tt that no solver
 * can remove. */
double conv_residual(const rcdWorld *w) {
    double sum_error = 0.0, sum_impulse = 0.0;
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        double un, ut, wr;
        local_velocity(w->velocity, row, &un, &ut, &wr);
        const rcdImpulse r = row->impulse;
        const double en = r.normal - fmax(0.0, r.normal - un / row->w_nn);
        const double rn = fmax(r.normal, 0.0);
        const double bound_t = rn > 0.0 ? (isinf(row->mu_s) ? INFINITY : row->mu_s * rn) : 0.0;
        const double bound_m = rn > 0.0 ? (isinf(row->mu_r) ? INFINITY : row->mu_r * row->lever * rn) : 0.0;
        const double et = r.tangential - clamp_b(r.tangential - ut / row->w_tt, bound_t);
        const double em = (r.rolling - clamp_b(r.rolling - wr / row->w_mm, bound_m)) / row->lever;
        sum_error += en * en + et * et + em * em;
        const double rm = r.rolling / row->lever;
        sum_impulse += r.normal * r.normal + r.tangential * r.tangential + rm * rm;
    }
    if (sum_impulse > 0.0) return sqrt(sum_error / sum_impulse);
    return sqrt(sum_error);
}

typedef struct Solver {
    rcdWorld *w;
    const convOptions *o;
    int n;       /* contacts */
    int *perm;   /* sweep order */
    int *perm_down;
    double *height;
    bool held;   /* wall vy held during sweeps */
    double Vf, M, V; /* wall free velocity, mass, held velocity */
    uint64_t rng;
    int passes;
} Solver;

static int cmp_height_ctx_sign = 1;
static const double *cmp_height_ctx;
static int cmp_height(const void *a, const void *b) {
    const double ha = cmp_height_ctx[*(const int *)a], hb = cmp_height_ctx[*(const int *)b];
    if (ha < hb) return -cmp_height_ctx_sign;
    if (ha > hb) return cmp_height_ctx_sign;
    return (*(const int *)a - *(const int *)b);
}

static double row_height(const rcdWorld *w, const rcdContactRow *row) {
    if (row->i == BODY_BOTTOM_WALL) return w->y[BODY_BOTTOM_WALL];
    if (row->j == BODY_TOP_WALL) return w->y[BODY_TOP_WALL];
    return 0.5 * (w->y[row->i] + w->y[row->j]);
}

static void build_orders(Solver *s) {
    rcdWorld *w = s->w;
    const int n = s->n;
    for (int c = 0; c < n; c++) {
        s->perm[c] = c;
        s->height[c] = row_height(w, &w->rows[c]);
    }
    switch (s->o->order) {
    case ORDER_LIST:
    case ORDER_SHUFFLE:
    case ORDER_LIST_SYM: break;
    case ORDER_UP:
    case ORDER_SYM:
    case ORDER_DOWN:
        cmp_height_ctx = s->height;
        cmp_height_ctx_sign = 1;
        qsort(s->perm, (size_t)n, sizeof(int), cmp_height);
        if (s->o->order == ORDER_DOWN)
            for (int a = 0, b = n - 1; a < b; a++, b--) { int t = s->perm[a]; s->perm[a] = s->perm[b]; s->perm[b] = t; }
        break;
    case ORDER_UP_TOPFIRST: {
        cmp_height_ctx = s->height;
        cmp_height_ctx_sign = 1;
        qsort(s->perm, (size_t)n, sizeof(int), cmp_height);
        int k = 0;
        int *tmp = malloc((size_t)n * sizeof(int));
        for (int c = 0; c < n; c++) if (w->rows[s->perm[c]].j == BODY_TOP_WALL) tmp[k++] = s->perm[c];
        for (int c = 0; c < n; c++) if (w->rows[s->perm[c]].j != BODY_TOP_WALL) tmp[k++] = s->perm[c];
        memcpy(s->perm, tmp, (size_t)n * sizeof(int));
        free(tmp);
        break;
    }
    }
    for (int c = 0; c < n; c++) s->perm_down[c] = s->perm[n - 1 - c];
}

static uint64_t next_rng(uint64_t *x) {
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

/* One sweep; returns the relative change (engine's definition). */
static double sweep(Solver *s, int index) {
    rcdWorld *w = s->w;
    rcdVelocity *v = w->velocity;
    const int n = s->n;
    const int *perm = s->perm;
    if (s->o->order == ORDER_SYM && (index & 1)) perm = s->perm_down;
    if (s->o->order == ORDER_LIST_SYM && (index & 1)) perm = s->perm_down;
    if (s->o->order == ORDER_SHUFFLE) {
        for (int c = n - 1; c > 0; c--) {
            const int k = (int)(next_rng(&s->rng) % (uint64_t)(c + 1));
            const int t = s->perm[c]; s->perm[c] = s->perm[k]; s->perm[k] = t;
        }
    }
    double sum_change = 0.0, sum_impulse = 0.0;
    const bool held = s->held;
    for (int k = 0; k < n; k++) {
        const int c = perm[k];
        rcdContactRow *row = &w->rows[c];
        double un, ut, wr;
        local_velocity(v, row, &un, &ut, &wr);
        const rcdImpulse old = row->impulse;
        const double w_nn = (held && row->j == BODY_TOP_WALL) ? row->inv_mass_n_i : row->w_nn;
        const rcdLocalProblem problem = {
            .w_nn = w_nn, .w_tt = row->w_tt, .w_tm = row->w_tm, .w_mm = row->w_mm,
            .free_n = un - w_nn * old.normal,
            .free_t = ut - row->w_tt * old.tangential - row->w_tm * old.rolling,
            .free_m = wr - row->w_tm * old.tangential - row->w_mm * old.rolling,
            .mu_s = row->mu_s, .mu_r = row->mu_r, .lever = row->lever,
        };
        const rcdLocalSolution ls = rcdLocal_Solve(&problem);
        const double dn = ls.impulse_n - old.normal;
        const double dt = ls.impulse_t - old.tangential;
        const double dm = ls.impulse_m - old.rolling;
        apply_impulse(v, row, dn, dt, dm, held);
        row->impulse = (rcdImpulse){ls.impulse_n, ls.impulse_t, ls.impulse_m};
        w->infos[c].sliding = ls.sliding;
        w->infos[c].rolling = ls.rolling;
        const double il = 1.0 / row->lever;
        sum_change += dn * dn + dt * dt + dm * dm * il * il;
        sum_impulse += ls.impulse_n * ls.impulse_n + ls.impulse_t * ls.impulse_t +
                       ls.impulse_m * ls.impulse_m * il * il;
    }
    return sum_impulse > 0.0 ? sqrt(sum_change / sum_impulse) : (sum_change > 0.0 ? INFINITY : 0.0);
}

static double top_normal_sum(const rcdWorld *w) {
    double P = 0.0;
    for (int c = w->contact_count - 1; c >= 0 && w->rows[c].j == BODY_TOP_WALL; c--) P += w->rows[c].impulse.normal;
    return P;
}

/* Wall velocity consistent with the impulses. */
static double consistent_vy(const Solver *s) { return s->Vf + top_normal_sum(s->w) / s->M; }

/* Natural-map residual with the wall made consistent with the impulses. */
static double residual_now(Solver *s) {
    s->passes++;
    if (!s->held) return conv_residual(s->w);
    rcdVelocity *vw = &s->w->velocity[BODY_TOP_WALL];
    const double keep = vw->vy;
    vw->vy = consistent_vy(s);
    const double r = conv_residual(s->w);
    vw->vy = keep;
    return r;
}

/* The unknown vector: (r_n, r_t, m / l) per contact, then M V when held. */
static int vec_len(const Solver *s) { return 3 * s->n + 1; }

static void get_vec(const Solver *s, double *x) {
    for (int c = 0; c < s->n; c++) {
        const rcdContactRow *row = &s->w->rows[c];
        x[3 * c] = row->impulse.normal;
        x[3 * c + 1] = row->impulse.tangential;
        x[3 * c + 2] = row->impulse.rolling / row->lever;
    }
    x[3 * s->n] = s->held ? s->M * s->V : 0.0;
}

static void project_vec(const Solver *s, double *x) {
    for (int c = 0; c < s->n; c++) {
        const rcdContactRow *row = &s->w->rows[c];
        double *r = &x[3 * c];
        if (r[0] < 0.0) r[0] = 0.0;
        if (!isinf(row->mu_s)) r[1] = fmax(-row->mu_s * r[0], fmin(row->mu_s * r[0], r[1]));
        if (!isinf(row->mu_r)) r[2] = fmax(-row->mu_r * r[0], fmin(row->mu_r * r[0], r[2]));
    }
}

/* Sets the impulses to x and the velocities to match (one pass). */
static void set_vec(Solver *s, const double *x) {
    rcdWorld *w = s->w;
    for (int c = 0; c < s->n; c++) {
        rcdContactRow *row = &w->rows[c];
        const double rn = x[3 * c], rt = x[3 * c + 1], rm = x[3 * c + 2] * row->lever;
        apply_impulse(w->velocity, row, rn - row->impulse.normal, rt - row->impulse.tangential,
                      rm - row->impulse.rolling, s->held);
        row->impulse = (rcdImpulse){rn, rt, rm};
    }
    if (s->held) {
        s->V = x[3 * s->n] / s->M;
        w->velocity[BODY_TOP_WALL].vy = s->V;
    }
    s->passes++;
}

/* Least squares min |f - dF g| by the normal equations (m small). */
static void small_lsq(int m, int len, double *const *dF, const double *f, double *gamma) {
    double A[16][16], b[16];
    for (int a = 0; a < m; a++) {
        for (int c = a; c < m; c++) {
            double sum = 0.0;
            for (int k = 0; k < len; k++) sum += dF[a][k] * dF[c][k];
            A[a][c] = A[c][a] = sum;
        }
        double sum = 0.0;
        for (int k = 0; k < len; k++) sum += dF[a][k] * f[k];
        b[a] = sum;
    }
    double tr = 0.0;
    for (int a = 0; a < m; a++) tr += A[a][a];
    for (int a = 0; a < m; a++) A[a][a] += 1e-12 * tr + 1e-300;
    /* Gaussian elimination with partial pivoting */
    for (int col = 0; col < m; col++) {
        int p = col;
        for (int r = col + 1; r < m; r++) if (fabs(A[r][col]) > fabs(A[p][col])) p = r;
        if (p != col) {
            for (int k = 0; k < m; k++) { double t = A[col][k]; A[col][k] = A[p][k]; A[p][k] = t; }
            double t = b[col]; b[col] = b[p]; b[p] = t;
        }
        for (int r = col + 1; r < m; r++) {
            const double f2 = A[r][col] / A[col][col];
            for (int k = col; k < m; k++) A[r][k] -= f2 * A[col][k];
            b[r] -= f2 * b[col];
        }
    }
    for (int r = m - 1; r >= 0; r--) {
        double sum = b[r];
        for (int k = r + 1; k < m; k++) sum -= A[r][k] * gamma[k];
        gamma[r] = sum / A[r][r];
    }
}

void conv_solve(rcdWorld *w, const rcdVelocity *v_free, const convOptions *o, convSolveInfo *info,
                convSweepObserver obs, void *user) {
    const double t0 = now_s();
    Solver s = {.w = w, .o = o, .n = w->contact_count, .rng = 0x9E3779B97F4A7C15ull};
    memset(info, 0, sizeof *info);
    const int n = s.n;
    if (n == 0) {
        info->converged = true;
        return;
    }
    s.perm = malloc((size_t)n * sizeof(int));
    s.perm_down = malloc((size_t)n * sizeof(int));
    s.height = malloc((size_t)n * sizeof(double));
    build_orders(&s);
    s.held = o->wall != WALL_COUPLED && w->def.top_wall_enabled && w->top_inv_mass > 0.0;
    if (s.held) {
        s.M = 1.0 / w->top_inv_mass;
        s.Vf = v_free[BODY_TOP_WALL].vy;
        s.V = o->wall == WALL_ORACLE ? o->oracle_vy : w->velocity[BODY_TOP_WALL].vy;
        w->velocity[BODY_TOP_WALL].vy = s.V;
    }
    const int len = vec_len(&s);
    const int m = o->aa_memory > 0 ? (o->aa_memory > 16 ? 16 : o->aa_memory) : 1;
    double *x = malloc((size_t)len * sizeof(double));
    double *g = malloc((size_t)len * sizeof(double));
    double *f = malloc((size_t)len * sizeof(double));
    double *g_prev = malloc((size_t)len * sizeof(double));
    double *f_prev = malloc((size_t)len * sizeof(double));
    double *xa = malloc((size_t)len * sizeof(double));
    double *dF[16], *dG[16];
    for (int k = 0; k < m; k++) {
        dF[k] = malloc((size_t)len * sizeof(double));
        dG[k] = malloc((size_t)len * sizeof(double));
    }
    rcdVelocity *v_save = malloc((size_t)w->body_count * sizeof(rcdVelocity));
    int hist = 0, head = 0;
    bool have_prev = false;
    double t_nest = 1.0, change_prev = INFINITY;
    /* secant state */
    double V_old = NAN, F_old = NAN;

    int sweepno = 0;
    double change = INFINITY, resid = NAN;
    bool converged = false;
    while (sweepno < o->max_sweeps) {
        get_vec(&s, x);
        change = sweep(&s, sweepno);
        sweepno++;
        s.passes++;
        /* wall update (held modes) */
        double wall_gap = 0.0;
        if (s.held) {
            const double P = top_normal_sum(w);
            const double F = s.M * (s.V - s.Vf) - P;
            wall_gap = fabs(F) / fmax(P, 1e-300);
            if (o->wall == WALL_SECANT && (sweepno % (o->wall_every > 0 ? o->wall_every : 1)) == 0) {
                double slope = s.M;
                if (isfinite(V_old) && s.V != V_old) {
                    const double sl = (F - F_old) / (s.V - V_old);
                    if (isfinite(sl)) slope = fmin(fmax(sl, s.M), 1e8 * s.M);
                }
                V_old = s.V;
                F_old = F;
                s.V -= F / slope;
                w->velocity[BODY_TOP_WALL].vy = s.V;
            }
        }
        resid = NAN;
        if (o->stop == STOP_RESIDUAL || obs || (o->accel == ACCEL_ANDERSON && o->aa_guard) || o->restart_residual)
            resid = residual_now(&s);
        if (obs) {
            rcdVelocity *vw = &w->velocity[BODY_TOP_WALL];
            const double keep = vw->vy;
            if (s.held) vw->vy = consistent_vy(&s);
            obs(w, sweepno, change, resid, now_s() - t0, s.passes, user);
            vw->vy = keep;
        }
        if (o->stop == STOP_CHANGE && change <= o->tolerance && wall_gap <= o->tolerance) {
            if (!o->residual_check) { converged = true; break; }
            if (isnan(resid)) resid = residual_now(&s);
            if (resid <= o->tolerance) { converged = true; break; }
        }
        if (o->stop == STOP_RESIDUAL && resid <= o->tolerance) { converged = true; break; }
        if (sweepno >= o->max_sweeps) break;

        if (o->accel == ACCEL_NONE || sweepno <= o->accel_start) continue;
        get_vec(&s, g);
        for (int k = 0; k < len; k++) f[k] = g[k] - x[k];
        if (o->accel == ACCEL_ANDERSON) {
            if (have_prev) {
                for (int k = 0; k < len; k++) {
                    dF[head][k] = f[k] - f_prev[k];
                    dG[head][k] = g[k] - g_prev[k];
                }
                head = (head + 1) % m;
                if (hist < m) hist++;
            }
            memcpy(f_prev, f, (size_t)len * sizeof(double));
            memcpy(g_prev, g, (size_t)len * sizeof(double));
            have_prev = true;
            if (hist == 0) continue;
            double gamma[16];
            small_lsq(hist, len, dF, f, gamma);
            for (int k = 0; k < len; k++) {
                double sum = g[k];
                for (int a = 0; a < hist; a++) sum -= gamma[a] * dG[a][k];
                xa[k] = sum;
            }
            project_vec(&s, xa);
            bool finite = true;
            for (int k = 0; k < len; k++) finite = finite && isfinite(xa[k]);
            if (!finite) { hist = 0; head = 0; info->rejected++; continue; }
            const double V_keep = s.V;
            memcpy(v_save, w->velocity, (size_t)w->body_count * sizeof(rcdVelocity));
            set_vec(&s, xa);
            bool accept = true;
            if (o->aa_guard) {
                const double ra = residual_now(&s);
                accept = ra < resid;
            }
            if (accept) {
                info->accepted++;
                /* the secant history refers to held V values; keep it */
            } else {
                info->rejected++;
                memcpy(w->velocity, v_save, (size_t)w->body_count * sizeof(rcdVelocity));
                for (int c = 0; c < n; c++) {
                    rcdContactRow *row = &w->rows[c];
                    row->impulse = (rcdImpulse){g[3 * c], g[3 * c + 1], g[3 * c + 2] * row->lever};
                }
                s.V = V_keep;
                hist = 0;
                head = 0;
            }
        } else if (o->accel == ACCEL_NESTEROV || o->accel == ACCEL_HEAVYBALL) {
            const double monitor = o->restart_residual ? resid : change;
            if (!have_prev || monitor > change_prev) {
                t_nest = 1.0; /* restart */
                if (have_prev) info->rejected++;
                memcpy(g_prev, g, (size_t)len * sizeof(double));
                have_prev = true;
                change_prev = monitor;
                continue;
            }
            const double t_next = 0.5 * (1.0 + sqrt(1.0 + 4.0 * t_nest * t_nest));
            const double beta = o->accel == ACCEL_HEAVYBALL ? o->beta : (t_nest - 1.0) / t_next;
            t_nest = t_next;
            for (int k = 0; k < len; k++) xa[k] = g[k] + beta * (g[k] - g_prev[k]);
            memcpy(g_prev, g, (size_t)len * sizeof(double));
            change_prev = monitor;
            project_vec(&s, xa);
            set_vec(&s, xa);
            info->accepted++;
        }
    }
    if (s.held) w->velocity[BODY_TOP_WALL].vy = consistent_vy(&s);
    info->sweeps = sweepno;
    info->passes = s.passes;
    info->change = change;
    info->residual = resid;
    info->converged = converged;
    w->counters.sweeps += sweepno;
    w->counters.contact_updates += (int64_t)sweepno * n;
    for (int k = 0; k < m; k++) { free(dF[k]); free(dG[k]); }
    free(x); free(g); free(f); free(g_prev); free(f_prev); free(xa); free(v_save);
    free(s.perm); free(s.perm_down); free(s.height);
}
