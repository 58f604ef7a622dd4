/* The exact local solver for general (coupled) blocks against brute force.
 *
 * The brute force is independent of the solver's state enumeration: the
 * 2D contact laws as a linear complementarity problem, r_t = b+ - b- with
 *     lambda + u_t >= 0 _|_ b+ >= 0,  lambda - u_t >= 0 _|_ b- >= 0,
 *     mu r_n - b+ - b- >= 0 _|_ lambda >= 0,   u_n >= 0 _|_ r_n >= 0
 * (and the same for m with mu_r), solved by trying every complementary
 * index set with a dense linear solve. Blocks: random positive definite ones
 * with normal-tangential coupling, near-singular and rank-deficient
 * positive semi-definite ones, badly scaled ones, and the engine's own
 * decoupled blocks (also compared with rcdLocal_Solve). Coefficients 0,
 * random and inf. */
#include "check.h"
#include "engine/local_coupled.h"
#include "engine/contact_law.h"
#include "lab/random.h"

#include <stdbool.h>
#include <string.h>

enum { MAX_VARS = 8, MAX_SOLUTIONS = 64 };

static double uniform(rcdRandom *rng, double a, double b) { return a + (b - a) * rcdRandom_Uniform(rng); }

/* Gaussian elimination with full pivoting on an n x n system (n <= 8);
 * false when singular relative to the largest entry. */
static bool solve_dense(int n, double A[MAX_VARS][MAX_VARS], double *b, double *x) {
    int col_of[MAX_VARS];
    for (int k = 0; k < n; k++) col_of[k] = k;
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) scale = fmax(scale, fabs(A[i][j]));
    if (scale == 0.0) return n == 0;
    for (int k = 0; k < n; k++) {
        int pi = k, pj = k;
        for (int i = k; i < n; i++)
            for (int j = k; j < n; j++)
                if (fabs(A[i][j]) > fabs(A[pi][pj])) pi = i, pj = j;
        if (fabs(A[pi][pj]) <= 1e-13 * scale) return false;
        for (int j = 0; j < n; j++) {
            const double t = A[k][j];
            A[k][j] = A[pi][j];
            A[pi][j] = t;
        }
        const double tb = b[k];
        b[k] = b[pi];
        b[pi] = tb;
        for (int i = 0; i < n; i++) {
            const double t = A[i][k];
            A[i][k] = A[i][pj];
            A[i][pj] = t;
        }
        const int tc = col_of[k];
        col_of[k] = col_of[pj];
        col_of[pj] = tc;
        for (int i = k + 1; i < n; i++) {
            const double f = A[i][k] / A[k][k];
            for (int j = k; j < n; j++) A[i][j] -= f * A[k][j];
            b[i] -= f * b[k];
        }
    }
    double y[MAX_VARS];
    for (int k = n - 1; k >= 0; k--) {
        double s = b[k];
        for (int j = k + 1; j < n; j++) s -= A[k][j] * y[j];
        y[k] = s / A[k][k];
    }
    for (int k = 0; k < n; k++) x[col_of[k]] = y[k];
    return true;
}

typedef struct Scales {
    double R, U;
} Scales;

static Scales scales_of(const rcdCoupledProblem *p, const double *r) {
    const int d = p->dimension;
    double w = 0.0, q = 0.0, rm = 0.0;
    for (int k = 0; k < d * d; k++) w = fmax(w, fabs(p->w[k]));
    for (int k = 0; k < d; k++) q = fmax(q, fabs(p->q[k]));
    for (int k = 0; k < d; k++) rm = fmax(rm, fabs(r[k]));
    Scales s = {fmax(rm, w > 0.0 ? q / w : 0.0), fmax(q, w * rm)};
    if (!(s.R > 0.0)) s.R = 1.0;
    if (!(s.U > 0.0)) s.U = 1.0;
    return s;
}

/* The contact laws, checked on r with u = W r + q computed here. */
static bool laws_hold(const rcdCoupledProblem *p, const double *r, double tol) {
    const int d = p->dimension;
    double u[3];
    for (int i = 0; i < d; i++) {
        u[i] = p->q[i];
        for (int j = 0; j < d; j++) u[i] += p->w[i * d + j] * r[j];
    }
    const Scales s = scales_of(p, r);
    const double tr = tol * s.R, tu = tol * s.U;
    if (r[0] < -tr || u[0] < -tu) return false;
    if (r[0] <= tr) {
        for (int k = 1; k < d; k++)
            if (fabs(r[k]) > tr) return false;
        return true;
    }
    if (fabs(u[0]) > tu) return false;
    const double mus[2] = {p->mu, p->mu_r};
    for (int k = 1; k < d; k++) {
        const double mu = mus[k - 1];
        if (isinf(mu)) {
            if (fabs(u[k]) > tu) return false;
        } else if (mu == 0.0) {
            if (fabs(r[k]) > tr) return false;
        } else {
            const double bound = mu * r[0];
            if (fabs(r[k]) > bound + tr) return false;
            if (fabs(r[k]) < bound - tr) {
                if (fabs(u[k]) > tu) return false;
            } else if ((r[k] > 0.0 ? u[k] : -u[k]) > tu) {
                return false; /* at the bound, r opposes u */
            }
        }
    }
    return true;
}

/* Every solution of the laws found by complementary index sets. Variables:
 * r_n, then per tangential component with finite mu > 0: b+, b-, lambda;
 * with mu = inf: r_k itself, free, with the equation u_k = 0. */
static int brute_force(const rcdCoupledProblem *p, double solutions[MAX_SOLUTIONS][3]) {
    const int d = p->dimension;
    const double mus[2] = {p->mu, p->mu_r};
    /* Each variable's contribution to r and the rows of w = M z + b. */
    double rmap[MAX_VARS][3] = {{0}};
    bool free_var[MAX_VARS] = {false};
    int nv = 0;
    rmap[nv++][0] = 1.0;
    int kind[3] = {0}, first[3] = {0};
    for (int k = 1; k < d; k++) {
        const double mu = mus[k - 1];
        first[k] = nv;
        if (isinf(mu)) {
            kind[k] = 2;
            rmap[nv][k] = 1.0;
            free_var[nv++] = true;
        } else if (mu > 0.0) {
            kind[k] = 1;
            rmap[nv++][k] = 1.0;
            rmap[nv++][k] = -1.0;
            nv++; /* lambda: no impulse */
        }
    }
    /* w_v(z) as affine functions: M[v][.] z + b[v]. */
    double M[MAX_VARS][MAX_VARS] = {{0}}, b[MAX_VARS] = {0};
    /* u = W r + q with r = rmap^T z. */
    double Wz[3][MAX_VARS] = {{0}};
    for (int i = 0; i < d; i++)
        for (int v = 0; v < nv; v++)
            for (int j = 0; j < d; j++) Wz[i][v] += p->w[i * d + j] * rmap[v][j];
    for (int v = 0; v < nv; v++) M[0][v] = Wz[0][v];
    b[0] = p->q[0];
    for (int k = 1; k < d; k++) {
        const int f = first[k];
        if (kind[k] == 1) {
            for (int v = 0; v < nv; v++) {
                M[f][v] = Wz[k][v];
                M[f + 1][v] = -Wz[k][v];
            }
            M[f][f + 2] += 1.0;
            M[f + 1][f + 2] += 1.0;
            b[f] = p->q[k];
            b[f + 1] = -p->q[k];
            M[f + 2][0] = mus[k - 1];
            M[f + 2][f] = -1.0;
            M[f + 2][f + 1] = -1.0;
        } else if (kind[k] == 2) {
            for (int v = 0; v < nv; v++) M[f][v] = Wz[k][v];
            b[f] = p->q[k];
        }
    }
    int count = 0;
    if (p->q[0] >= 0.0) {
        memset(solutions[count], 0, sizeof solutions[count]);
        count++;
    }
    int comp[MAX_VARS], nc = 0;
    for (int v = 0; v < nv; v++)
        if (!free_var[v]) comp[nc++] = v;
    for (unsigned set = 0; set < (1u << nc); set++) {
        int active[MAX_VARS], na = 0;
        bool in[MAX_VARS] = {false};
        for (int v = 0; v < nv; v++)
            if (free_var[v]) in[v] = true;
        for (int a = 0; a < nc; a++)
            if (set & (1u << a)) in[comp[a]] = true;
        for (int v = 0; v < nv; v++)
            if (in[v]) active[na++] = v;
        double A[MAX_VARS][MAX_VARS], rhs[MAX_VARS], zs[MAX_VARS];
        for (int i = 0; i < na; i++) {
            for (int j = 0; j < na; j++) A[i][j] = M[active[i]][active[j]];
            rhs[i] = -b[active[i]];
        }
        if (!solve_dense(na, A, rhs, zs)) continue;
        double z[MAX_VARS] = {0};
        for (int i = 0; i < na; i++) z[active[i]] = zs[i];
        double r[3] = {0, 0, 0};
        for (int v = 0; v < nv; v++)
            for (int k = 0; k < d; k++) r[k] += rmap[v][k] * z[v];
        if (!(z[0] > 0.0)) continue; /* open is the explicit candidate above */
        if (!laws_hold(p, r, 1e-9)) continue;
        if (count < MAX_SOLUTIONS) memcpy(solutions[count++], r, sizeof r);
    }
    return count;
}

static double distance(const rcdCoupledProblem *p, const double *a, const double *b) {
    const Scales s = scales_of(p, a);
    double m = 0.0;
    for (int k = 0; k < p->dimension; k++) m = fmax(m, fabs(a[k] - b[k]));
    return m / s.R;
}

/* The condition number of W in the max norm (INFINITY when singular): the
 * solution of an ill-conditioned block is only defined to cond x round-off. */
static double condition(const rcdCoupledProblem *p) {
    const int d = p->dimension;
    double inv_max = 0.0, w_max = 0.0;
    for (int k = 0; k < d * d; k++) w_max = fmax(w_max, fabs(p->w[k]));
    for (int col = 0; col < d; col++) {
        double A[MAX_VARS][MAX_VARS], b[MAX_VARS] = {0}, x[MAX_VARS];
        for (int i = 0; i < d; i++)
            for (int j = 0; j < d; j++) A[i][j] = p->w[i * d + j];
        b[col] = 1.0;
        if (!solve_dense(d, A, b, x)) return INFINITY;
        for (int i = 0; i < d; i++) inv_max = fmax(inv_max, fabs(x[i]));
    }
    return d * w_max * inv_max;
}

static double pick_mu(rcdRandom *rng, int kind) {
    switch (kind) {
    case 0: return 0.0;
    case 1: return INFINITY;
    default: return uniform(rng, 0.0, 1.5);
    }
}

/* W = B B^T + eps I with B d x rank, in one of several shapes. */
static void random_block(rcdRandom *rng, int d, int shape, double *w) {
    double B[3][3] = {{0}};
    int rank = d;
    double eps = 1e-3;
    switch (shape) {
    case 0: break;                          /* positive definite */
    case 1: rank = d - 1; eps = 0.0; break; /* rank-deficient */
    case 2: rank = d - 1; eps = 1e-10; break; /* near-singular */
    case 3: rank = 1; eps = 1e-7; break;
    default: break;
    }
    for (int i = 0; i < d; i++)
        for (int k = 0; k < rank; k++) B[i][k] = uniform(rng, -1.0, 1.0);
    const double scale = pow(10.0, uniform(rng, -3.0, 3.0));
    for (int i = 0; i < d; i++)
        for (int j = 0; j < d; j++) {
            double s = i == j ? eps : 0.0;
            for (int k = 0; k < rank; k++) s += B[i][k] * B[j][k];
            w[i * d + j] = s * scale;
        }
}

int main(void) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 5);
    int trials = 0, with_solution = 0, unique = 0, mismatches = 0, law_failures = 0, no_solution = 0, solver_only = 0;
    int open_seen = 0, stick_seen = 0, slide_seen = 0, roll_seen = 0, both_seen = 0;
    for (int trial = 0; trial < 120000; trial++) {
        rcdCoupledProblem p;
        memset(&p, 0, sizeof p);
        p.dimension = trial % 2 ? 3 : 2;
        const int d = p.dimension;
        const int shape = (trial / 2) % 5;
        if (shape == 4) {
            /* The engine's own decoupled disk-disk block. */
            const double ri = uniform(&rng, 0.3, 1.2), rj = uniform(&rng, 0.3, 1.2);
            const double mi = M_PI * ri * ri, mj = M_PI * rj * rj;
            const double bi = 2.0 / (mi * ri * ri), bj = 2.0 / (mj * rj * rj);
            double block[9] = {1 / mi + 1 / mj, 0, 0, 0, 1 / mi + 1 / mj + ri * ri * bi + rj * rj * bj, rj * bj - ri * bi,
                               0, rj * bj - ri * bi, bi + bj};
            if (d == 2) {
                p.w[0] = block[0];
                p.w[3] = block[4];
            } else {
                memcpy(p.w, block, sizeof block);
            }
        } else {
            random_block(&rng, d, shape, p.w);
        }
        const double qscale = pow(10.0, uniform(&rng, -2.0, 2.0));
        for (int k = 0; k < d; k++) p.q[k] = qscale * uniform(&rng, -1.0, 1.0);
        if (trial % 7 == 0) p.q[0] = -fabs(p.q[0]); /* approaching more often */
        p.mu = pick_mu(&rng, (trial / 10) % 3);
        p.mu_r = d == 3 ? pick_mu(&rng, (trial / 30) % 3) : 0.0;
        trials++;

        /* Both entry points: the shortcuts (even trials) and the general
         * search alone (odd ones by pairs), each against the brute force. */
        const bool general = (trial / 2) % 2 == 1 && shape != 4;
        const rcdCoupledSolution s = general ? rcdLocal_SolveCoupledByStates(&p) : rcdLocal_SolveCoupled(&p);
        bool finite = true;
        for (int k = 0; k < 3; k++) finite = finite && isfinite(s.r[k]);
        CHECK(finite);
        if (!finite) continue;

        double bf[MAX_SOLUTIONS][3];
        const int found = brute_force(&p, bf);
        if (found == 0) {
            /* Infeasible or degenerate blocks (e.g. W_nn = 0 with q_n < 0).
             * Whatever the solver returns must then not claim exactness
             * unless it really satisfies the laws. */
            no_solution++;
            if (s.exact) {
                CHECK(laws_hold(&p, s.r, 1e-8));
                solver_only++;
            }
            continue;
        }
        with_solution++;
        if (!s.exact || !laws_hold(&p, s.r, 1e-8)) {
            if (law_failures < 10)
                fprintf(stderr, "trial %d (d=%d shape %d mu %g mu_r %g): solver r = (%.17g, %.17g, %.17g) exact %d viol %g, brute %d solutions, first (%.17g, %.17g, %.17g)\n",
                        trial, d, shape, p.mu, p.mu_r, s.r[0], s.r[1], s.r[2], s.exact, s.violation, found, bf[0][0],
                        bf[0][1], bf[0][2]);
            if (law_failures < 3)
                fprintf(stderr, "  w = {%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g} q = {%.17g, %.17g, %.17g}\n",
                        p.w[0], p.w[1], p.w[2], p.w[3], p.w[4], p.w[5], p.w[6], p.w[7], p.w[8], p.q[0], p.q[1], p.q[2]);
            law_failures++;
            continue;
        }
        bool all_equal = true;
        for (int k = 1; k < found; k++) all_equal = all_equal && distance(&p, bf[0], bf[k]) <= 1e-7;
        const double tolerance = fmax(1e-9, 1e-13 * condition(&p));
        if (all_equal && isfinite(tolerance)) {
            unique++;
            if (distance(&p, s.r, bf[0]) > tolerance) {
                if (mismatches < 10)
                    fprintf(stderr, "trial %d: solver (%.17g, %.17g, %.17g) brute (%.17g, %.17g, %.17g)\n", trial,
                            s.r[0], s.r[1], s.r[2], bf[0][0], bf[0][1], bf[0][2]);
                mismatches++;
            }
        }
        if (s.open) open_seen++;
        else if (s.state_t == 0 && s.state_m == 0) stick_seen++;
        else if (s.state_t != 0 && s.state_m == 0) slide_seen++;
        else if (s.state_t == 0) roll_seen++;
        else both_seen++;

        /* The engine's blocks have one solution, the box solver's. */
        if (shape == 4) {
            rcdLocalProblem lp = {.w_nn = p.w[0], .w_tt = p.w[d + 1], .w_tm = d == 3 ? p.w[5] : 0.0,
                                  .w_mm = d == 3 ? p.w[8] : 1.0, .free_n = p.q[0], .free_t = p.q[1],
                                  .free_m = d == 3 ? p.q[2] : 0.0, .mu_s = p.mu, .mu_r = d == 3 ? p.mu_r : 0.0,
                                  .lever = 1.0};
            const rcdLocalSolution e = rcdLocal_Solve(&lp);
            const double er[3] = {e.impulse_n, e.impulse_t, d == 3 ? e.impulse_m : 0.0};
            CHECK(distance(&p, s.r, er) <= 1e-9);
        }
    }
    printf("%d blocks: %d with a solution (%d unique and compared), %d without (%d solved by the states only); "
           "open %d, stuck %d, sliding %d, rolling %d, both %d\n",
           trials, with_solution, unique, no_solution, solver_only, open_seen, stick_seen, slide_seen, roll_seen,
           both_seen);
    CHECK(law_failures == 0);
    CHECK(mismatches == 0);
    CHECK(open_seen > 1000 && stick_seen > 1000 && slide_seen > 1000 && roll_seen > 500 && both_seen > 500);
    CHECK(unique > trials / 2);
    return check_report("test_local_coupled");
}
