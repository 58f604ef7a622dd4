#include "engine/local_coupled.h"

#include <math.h>
#include <string.h>

#include "engine/contact_law.h"

/* A state whose relative violation is below this is exact: its conditions
 * hold up to the round-off of a 3x3 solve on a reasonably conditioned block. */
#define ACCEPTED_VIOLATION 1e-12
/* Pivots below this fraction of the system's largest entry make the state's
 * system singular: another state (a boundary of the same solution set)
 * covers it. */
#define SINGULAR_PIVOT 1e-14

/* fmax is a library call that honours NaN; nothing here is NaN, and this
 * is the innermost loop of the NLGS. */
static inline double max2(double a, double b) { return a > b ? a : b; }

typedef struct Scales {
    double w_max, q_max;
} Scales;

/* Solves the n x n system a x = b (n <= 3, rows of stride 3) by Gaussian
 * elimination with partial pivoting; false when singular. */
static bool solve_small(int n, double a[9], double b[3], double x[3]) {
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) scale = max2(scale, fabs(a[i * 3 + j]));
    if (!(scale > 0.0)) return false;
    int perm[3] = {0, 1, 2};
    for (int col = 0; col < n; col++) {
        int pivot = col;
        for (int row = col + 1; row < n; row++)
            if (fabs(a[perm[row] * 3 + col]) > fabs(a[perm[pivot] * 3 + col])) pivot = row;
        const int tmp = perm[col];
        perm[col] = perm[pivot];
        perm[pivot] = tmp;
        const double p = a[perm[col] * 3 + col];
        if (!(fabs(p) > SINGULAR_PIVOT * scale)) return false;
        for (int row = col + 1; row < n; row++) {
            const double f = a[perm[row] * 3 + col] / p;
            for (int k = col; k < n; k++) a[perm[row] * 3 + k] -= f * a[perm[col] * 3 + k];
            b[perm[row]] -= f * b[perm[col]];
        }
    }
    for (int col = n - 1; col >= 0; col--) {
        double s = b[perm[col]];
        for (int k = col + 1; k < n; k++) s -= a[perm[col] * 3 + k] * x[k];
        x[col] = s / a[perm[col] * 3 + col];
    }
    for (int k = 0; k < n; k++)
        if (!isfinite(x[k])) return false;
    return true;
}

/* The relative violation of the laws by r in the given states (state 2:
 * open). Velocities are compared with max(|q|, |W||r|), impulses with
 * max(|r|, |q|/|W|), so that the measure does not depend on units. */
static double violation(const rcdCoupledProblem *p, const Scales *s, const int states[2], bool open,
                        const double r[3], double u[3]) {
    const int d = p->dimension;
    double r_max = 0.0;
    for (int i = 0; i < d; i++) {
        u[i] = p->q[i];
        for (int j = 0; j < d; j++) u[i] += p->w[i * d + j] * r[j];
        r_max = max2(r_max, fabs(r[i]));
    }
    double R = max2(r_max, s->w_max > 0.0 ? s->q_max / s->w_max : 0.0);
    double U = max2(s->q_max, s->w_max * r_max);
    if (!(R > 0.0)) R = 1.0;
    if (!(U > 0.0)) U = 1.0;
    if (open) return max2(0.0, -u[0]) / U;
    double v = max2(0.0, -r[0]) / R;
    v = max2(v, fabs(u[0]) / U);
    const double mus[2] = {p->mu, p->mu_r};
    for (int k = 1; k < d; k++) {
        const double mu = mus[k - 1];
        if (states[k - 1] == 0) {
            v = max2(v, fabs(u[k]) / U);
            if (isfinite(mu)) v = max2(v, (fabs(r[k]) - mu * max2(r[0], 0.0)) / R);
        } else if (mu > 0.0) {
            /* At +bound the impulse is positive and must oppose u: u <= 0. */
            v = max2(v, max2(0.0, states[k - 1] * u[k]) / U);
        }
    }
    return v;
}

/* The candidate impulse of a closed state: u_n = 0 and u_k = 0 for the stuck
 * components, the others at their bound s_k mu_k r_n. */
static bool closed_candidate(const rcdCoupledProblem *p, const int states[2], double r[3]) {
    const int d = p->dimension;
    const double mus[2] = {p->mu, p->mu_r};
    double a[3] = {1.0, 0.0, 0.0}; /* r = r_n a + stuck components */
    int rows[3] = {0}, n = 1;
    for (int k = 1; k < d; k++) {
        if (states[k - 1] == 0) rows[n++] = k;
        else a[k] = states[k - 1] * mus[k - 1];
    }
    double A[9], b[3], x[3];
    for (int i = 0; i < n; i++) {
        const int e = rows[i];
        double wa = 0.0;
        for (int j = 0; j < d; j++) wa += p->w[e * d + j] * a[j];
        A[i * 3 + 0] = wa;
        for (int j = 1; j < n; j++) A[i * 3 + j] = p->w[e * d + rows[j]];
        b[i] = -p->q[e];
    }
    if (!solve_small(n, A, b, x)) return false;
    for (int k = 0; k < d; k++) r[k] = x[0] * a[k];
    for (int j = 1; j < n; j++) r[rows[j]] = x[j];
    return true;
}

/* The states a component can take: stuck only (mu = inf), pinned at 0
 * (mu = 0, represented as +1 with no sign condition), or all three. */
static int component_states(double mu, int out[3]) {
    if (isinf(mu)) {
        out[0] = 0;
        return 1;
    }
    if (mu == 0.0) {
        out[0] = 1;
        return 1;
    }
    out[0] = 0;
    out[1] = 1;
    out[2] = -1;
    return 3;
}

static int reported_state(int state, double mu, double u) {
    if (state != 0 && mu == 0.0) return u > 0.0 ? -1 : 1;
    return state;
}

/* u, the states and exactness of a solution found by a fast path. */
static rcdCoupledSolution finish(const rcdCoupledProblem *p, const double r[3], bool open) {
    const int d = p->dimension;
    rcdCoupledSolution s;
    memset(&s, 0, sizeof s);
    for (int i = 0; i < d; i++) {
        s.r[i] = r[i];
        s.u[i] = p->q[i];
        for (int j = 0; j < d; j++) s.u[i] += p->w[i * d + j] * r[j];
    }
    s.open = open;
    s.exact = true;
    if (!open) {
        const double mus[2] = {p->mu, p->mu_r};
        int states[2] = {0, 0};
        for (int k = 1; k < d; k++) {
            const double mu = mus[k - 1];
            if (isinf(mu)) continue;
            if (mu == 0.0) states[k - 1] = s.u[k] > 0.0 ? -1 : 1;
            else if (fabs(r[k]) >= mu * r[0]) states[k - 1] = r[k] > 0.0 ? 1 : -1;
        }
        s.state_t = states[0];
        s.state_m = states[1];
    }
    return s;
}

/* The engine's blocks (W_nt = W_nm = 0, an SPD tangential part): Signorini
 * alone fixes r_n and the tangential part is the box problem the engine
 * solves exactly (rcdLocal_SolveBox); its solution is the only one. */
static bool solve_decoupled(const rcdCoupledProblem *p, rcdCoupledSolution *out) {
    const double *w = p->w;
    const double zero[3] = {0.0, 0.0, 0.0};
    if (p->dimension == 2) {
        if (w[1] != 0.0 || w[2] != 0.0 || !(w[0] > 0.0) || !(w[3] > 0.0)) return false;
        const double rn = -p->q[0] / w[0];
        if (!(rn > 0.0)) {
            *out = finish(p, zero, true);
            return true;
        }
        double rt = -p->q[1] / w[3];
        if (isfinite(p->mu)) {
            const double bound = p->mu * rn;
            rt = rt > bound ? bound : rt < -bound ? -bound : rt;
        }
        const double r[3] = {rn, rt, 0.0};
        *out = finish(p, r, false);
        return true;
    }
    if (w[1] != 0.0 || w[2] != 0.0 || w[3] != 0.0 || w[6] != 0.0 || w[5] != w[7]) return false;
    if (!(w[0] > 0.0) || !(w[4] > 0.0) || !(w[4] * w[8] - w[5] * w[5] > 0.0)) return false;
    const double rn = -p->q[0] / w[0];
    if (!(rn > 0.0)) {
        *out = finish(p, zero, true);
        return true;
    }
    const rcdBoxBlock box = {
        .w_tt = w[4], .w_tm = w[5], .w_mm = w[8], .free_t = p->q[1], .free_m = p->q[2],
        .bound_t = isinf(p->mu) ? INFINITY : p->mu * rn,
        .bound_m = isinf(p->mu_r) ? INFINITY : p->mu_r * rn,
    };
    const rcdBoxSolution b = rcdLocal_SolveBox(&box);
    const double r[3] = {rn, b.impulse_t, b.impulse_m};
    *out = finish(p, r, false);
    return true;
}

/* A 2D block by its four states in closed form, accepting only a state
 * that holds exactly in floating point; anything short of that (a tie
 * within round-off, a singular state) is left to the general search. */
static bool solve_2d(const rcdCoupledProblem *p, rcdCoupledSolution *out) {
    const double a = p->w[0], b = p->w[1], c = p->w[2], e = p->w[3];
    const double qn = p->q[0], qt = p->q[1], mu = p->mu;
    if (qn >= 0.0) {
        const double zero[3] = {0.0, 0.0, 0.0};
        *out = finish(p, zero, true);
        return true;
    }
    if (mu != 0.0) {
        /* A determinant at round-off level is a singular block, for the
         * general search to judge. */
        const double det = a * e - b * c;
        if (det > 1e-14 * (fabs(a * e) + fabs(b * c))) {
            const double rn = (b * qt - e * qn) / det, rt = (c * qn - a * qt) / det;
            if (rn > 0.0 && (isinf(mu) || fabs(rt) < mu * rn)) {
                const double r[3] = {rn, rt, 0.0};
                *out = finish(p, r, false);
                return true;
            }
        }
    }
    if (isinf(mu)) return false;
    for (int sign = 1; sign >= -1; sign -= 2) {
        const double g = a + sign * mu * b;
        if (!(g > 1e-14 * (fabs(a) + mu * fabs(b)))) continue;
        const double rn = -qn / g, rt = sign * mu * rn;
        const double ut = c * rn + e * rt + qt;
        if (rn > 0.0 && (mu == 0.0 || sign * ut < 0.0)) {
            const double r[3] = {rn, rt, 0.0};
            *out = finish(p, r, false);
            return true;
        }
    }
    return false;
}

rcdCoupledSolution rcdLocal_SolveCoupled(const rcdCoupledProblem *p) {
    rcdCoupledSolution s;
    if (solve_decoupled(p, &s)) return s;
    if (p->dimension == 2 && solve_2d(p, &s)) return s;
    return rcdLocal_SolveCoupledByStates(p);
}

rcdCoupledSolution rcdLocal_SolveCoupledByStates(const rcdCoupledProblem *p) {
    const int d = p->dimension;
    rcdCoupledSolution best;
    memset(&best, 0, sizeof best);
    Scales s = {0.0, 0.0};
    for (int k = 0; k < d * d; k++) s.w_max = max2(s.w_max, fabs(p->w[k]));
    for (int k = 0; k < d; k++) s.q_max = max2(s.q_max, fabs(p->q[k]));

    /* Open first: the common case of a separating contact, and the choice
     * when a closed state would also solve the laws. */
    const int none[2] = {0, 0};
    double r[3] = {0.0, 0.0, 0.0}, u[3];
    best.violation = violation(p, &s, none, true, r, u);
    best.open = true;
    best.exact = best.violation <= ACCEPTED_VIOLATION;
    memcpy(best.u, u, sizeof u);
    if (best.exact) return best;

    int st[3], sm[3] = {0};
    const int nt = component_states(p->mu, st);
    const int nm = d == 3 ? component_states(p->mu_r, sm) : 1;
    /* Stuck before sliding before rolling before both: the quasi-static
     * order, which ends the search early most of the time. */
    for (int level = 0; level <= 2; level++) {
        for (int a = 0; a < nt; a++) {
            for (int b = 0; b < nm; b++) {
                const int states[2] = {st[a], d == 3 ? sm[b] : 0};
                const int moving = (st[a] != 0 && nt == 3) + (d == 3 && sm[b] != 0 && nm == 3);
                if (moving != level) continue;
                if (!closed_candidate(p, states, r)) continue;
                const double v = violation(p, &s, states, false, r, u);
                if (v < best.violation) {
                    best.violation = v;
                    best.open = false;
                    memcpy(best.r, r, sizeof r);
                    memcpy(best.u, u, sizeof u);
                    best.state_t = reported_state(states[0], p->mu, u[1]);
                    best.state_m = d == 3 ? reported_state(states[1], p->mu_r, u[2]) : 0;
                    if (v <= ACCEPTED_VIOLATION) {
                        best.exact = true;
                        return best;
                    }
                }
            }
        }
    }
    best.exact = best.violation <= ACCEPTED_VIOLATION;
    return best;
}
