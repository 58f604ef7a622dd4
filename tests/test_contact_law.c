/* The contact law's module (src/engine/contact_law.h and its formulas):
 * - each formula instantiated for four lanes, as contact_kernel_wide.c does,
 *   gives lane by lane the scalar instantiation's doubles, on random values
 *   with the edge cases mixed in (mu = 0 and inf, r_n = 0, -0 and negative,
 *   NaN, infinite bounds);
 * - the projection is admissible and leaves an admissible impulse as it is;
 * - the natural-map residual is 0 at the local problem's exact solution
 *   and not 0 away from it; an opening contact with mu = inf and a sliding
 *   velocity is no error (its bounds are 0, not inf * 0), in the engine's
 *   residual and in the stored problems' one that shares it;
 * - the lever is R_i + R_j, through the public function too. */
#include <string.h>

#include "check.h"
#include "engine/contact_law.h"
#include "engine/contact_law_lanes.h"
#include "lab/random.h"
#include "rollcd/problem.h"
#include "rollcd/rollcd.h"

static bool same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static double uniform(rcdRandom *rng, double lo, double hi) { return lo + (hi - lo) * rcdRandom_Uniform(rng); }

/* A value with the edge cases mixed in. */
static double edgy(rcdRandom *rng) {
    const double u = rcdRandom_Uniform(rng);
    if (u < 0.05) return 0.0;
    if (u < 0.08) return -0.0;
    if (u < 0.11) return INFINITY;
    if (u < 0.13) return -INFINITY;
    if (u < 0.15) return NAN;
    return uniform(rng, -3.0, 3.0);
}

static double coefficient(rcdRandom *rng) {
    const double u = rcdRandom_Uniform(rng);
    if (u < 0.15) return 0.0;
    if (u < 0.3) return INFINITY;
    return uniform(rng, 0.01, 1.0);
}

/* A random SPD 2x2 block (a, c, d). */
static void spd_block(rcdRandom *rng, double *a, double *c, double *d) {
    *a = uniform(rng, 0.1, 3.0);
    *d = uniform(rng, 0.1, 3.0);
    *c = uniform(rng, -0.9, 0.9) * sqrt(*a * *d);
}

static void lanes_against_scalar(void) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 17);
    int mismatches = 0;
    for (int trial = 0; trial < 20000; trial++) {
        double x[4][12];
        for (int l = 0; l < 4; l++) {
            spd_block(&rng, &x[l][0], &x[l][1], &x[l][2]);
            for (int k = 3; k < 8; k++) x[l][k] = edgy(&rng);
            x[l][8] = coefficient(&rng);
            x[l][9] = coefficient(&rng);
            x[l][10] = uniform(&rng, 0.3, 2.4);
            x[l][11] = rcdRandom_Uniform(&rng) < 0.3 ? INFINITY : fabs(edgy(&rng));
        }
#define LANE(k) ((d4){x[0][k], x[1][k], x[2][k], x[3][k]})
        const d4 a = LANE(0), c = LANE(1), d = LANE(2), bt = LANE(3), bm = LANE(4), y = LANE(5), z = LANE(6),
                 n = LANE(7), mu_s = LANE(8), mu_r = LANE(9), lever = LANE(10), bound = LANE(11);
        const d4 clamp = law4_clamp(y, bound), slide = law4_sliding_threshold(mu_s, n),
                 roll = law4_rolling_threshold(mu_r, lever, n), sig = law4_signorini_impulse(a, bt),
                 norm = law4_impulse_norm2(y, z, n, 1.0 / lever);
        const m4 at = law4_at_threshold(y, bound);
        d4 xt_free, xm_free, pn = n, pt = y, pm = z;
        law4_box_free(a, c, d, bt, bm, &xt_free, &xm_free);
        law4_project(mu_s, mu_r, lever, &pn, &pt, &pm);
        d4 cand_t[2][2], cand_m[2][2], violation[2][2];
        for (int h = 0; h < 2; h++)
            for (int s = 0; s < 2; s++)
                violation[h][s] = law4_box_candidate(h == 0, splat4(s == 0 ? 1.0 : -1.0), a, c, d, bt, bm, slide,
                                                     roll, &cand_t[h][s], &cand_m[h][s]);
        for (int l = 0; l < 4; l++) {
            const double *v = x[l];
            bool same = same_bits(clamp[l], rcdLaw_clamp(v[5], v[11])) &&
                        same_bits(slide[l], rcdLaw_sliding_threshold(v[8], v[7])) &&
                        same_bits(roll[l], rcdLaw_rolling_threshold(v[9], v[10], v[7])) &&
                        same_bits(sig[l], rcdLaw_signorini_impulse(v[0], v[3])) &&
                        same_bits(norm[l], rcdLaw_impulse_norm2(v[5], v[6], v[7], 1.0 / v[10])) &&
                        (at[l] != 0) == rcdLaw_at_threshold(v[5], v[11]);
            double st, sm, qn = v[7], qt = v[5], qm = v[6];
            rcdLaw_box_free(v[0], v[1], v[2], v[3], v[4], &st, &sm);
            same = same && same_bits(xt_free[l], st) && same_bits(xm_free[l], sm);
            rcdLaw_project(v[8], v[9], v[10], &qn, &qt, &qm);
            same = same && same_bits(pn[l], qn) && same_bits(pt[l], qt) && same_bits(pm[l], qm);
            const double Bt = rcdLaw_sliding_threshold(v[8], v[7]), Bm = rcdLaw_rolling_threshold(v[9], v[10], v[7]);
            for (int h = 0; h < 2; h++)
                for (int s = 0; s < 2; s++) {
                    double ct, cm;
                    const double vs = rcdLaw_box_candidate(h == 0, s == 0 ? 1.0 : -1.0, v[0], v[1], v[2], v[3], v[4],
                                                           Bt, Bm, &ct, &cm);
                    same = same && same_bits(violation[h][s][l], vs) && same_bits(cand_t[h][s][l], ct) &&
                           same_bits(cand_m[h][s][l], cm);
                }
            mismatches += !same;
        }
    }
    CHECK(mismatches == 0);
}

static bool admissible(double mu_s, double mu_r, double lever, double n, double t, double m) {
    return n >= 0.0 && (isinf(mu_s) || fabs(t) <= mu_s * n) && (isinf(mu_r) || fabs(m) <= mu_r * lever * n);
}

static void projection(void) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 5);
    for (int trial = 0; trial < 5000; trial++) {
        const double mu_s = coefficient(&rng), mu_r = coefficient(&rng), lever = uniform(&rng, 0.3, 2.4);
        double n = uniform(&rng, -2.0, 2.0), t = uniform(&rng, -2.0, 2.0), m = uniform(&rng, -2.0, 2.0);
        rcdLaw_project(mu_s, mu_r, lever, &n, &t, &m);
        CHECK(admissible(mu_s, mu_r, lever, n, t, m));
        const double n1 = n, t1 = t, m1 = m;
        rcdLaw_project(mu_s, mu_r, lever, &n, &t, &m);
        CHECK(same_bits(n, n1) && same_bits(t, t1) && same_bits(m, m1));
    }
    double n = NAN, t = 1.0, m = 1.0;
    rcdLaw_project(0.5, 0.5, 1.0, &n, &t, &m);
    CHECK(n == 0.0 && t == 0.0 && m == 0.0);
}

/* The residual of a local problem at an impulse: its velocity u = W r + free. */
static double local_residual(const rcdLocalProblem *p, double rn, double rt, double rm) {
    const double impulse[3] = {rn, rt, rm};
    const double velocity[3] = {p->w_nn * rn + p->free_n, p->w_tt * rt + p->w_tm * rm + p->free_t,
                                p->w_tm * rt + p->w_mm * rm + p->free_m};
    const double diagonal[3] = {p->w_nn, p->w_tt, p->w_mm};
    const rcdLawResidualTerms terms =
        rcdLaw_ResidualTerms(impulse, velocity, diagonal, p->mu_s, p->mu_r, p->lever, p->lever);
    return terms.impulse2 > 0.0 ? sqrt(terms.error2 / terms.impulse2) : sqrt(terms.error2);
}

static void residual(void) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 9);
    int checked_away = 0;
    for (int trial = 0; trial < 5000; trial++) {
        rcdLocalProblem p;
        p.w_nn = uniform(&rng, 0.1, 3.0);
        spd_block(&rng, &p.w_tt, &p.w_tm, &p.w_mm);
        p.free_n = uniform(&rng, -2.0, 1.0);
        p.free_t = uniform(&rng, -2.0, 2.0);
        p.free_m = uniform(&rng, -2.0, 2.0);
        p.mu_s = coefficient(&rng);
        p.mu_r = coefficient(&rng);
        p.lever = uniform(&rng, 0.3, 2.4);
        const rcdLocalSolution s = rcdLocal_Solve(&p);
        CHECK(local_residual(&p, s.impulse_n, s.impulse_t, s.impulse_m) <= 1e-12);
        if (s.impulse_n > 0.1) {
            checked_away++;
            CHECK(local_residual(&p, 1.5 * s.impulse_n, s.impulse_t, s.impulse_m) > 1e-3);
        }
    }
    CHECK(checked_away > 100);

    /* Opening, mu = inf, sliding velocity: no error. */
    const double impulse[3] = {0.0, 0.0, 0.0}, velocity[3] = {0.5, 0.7, -0.3}, diagonal[3] = {1.0, 1.0, 1.0};
    CHECK(rcdLaw_ResidualTerms(impulse, velocity, diagonal, INFINITY, INFINITY, 1.0, 1.0).error2 == 0.0);

    /* The same contact as a stored problem (dimension 3, one contact). */
    const int rows[3] = {0, 1, 2}, columns[3] = {0, 1, 2};
    const double values[3] = {1.0, 1.0, 1.0};
    rcdFrictionProblem problem;
    memset(&problem, 0, sizeof problem);
    problem.dimension = 3;
    problem.contact_count = 1;
    CHECK_OK(rcdBlockMatrix_FromEntries(3, 1, 3, rows, columns, values, &problem.W));
    double q[3] = {0.5, 0.7, -0.3}, mu = INFINITY, mu_r = INFINITY, r[3] = {0.0, 0.0, 0.0}, u[3];
    problem.q = q;
    problem.mu = &mu;
    problem.mu_r = &mu_r;
    rcdFrictionProblem_Velocity(&problem, r, u);
    CHECK(rcdFrictionProblem_NaturalMapResidual(&problem, r, u) == 0.0);
    rcdBlockMatrix_Free(&problem.W);
}

static void lever(void) {
    CHECK(rcdLaw_lever(RCD_LEVER_SUM, 0.5, 0.75) == 1.25);
    /* Each kind's formula between two disks; against a wall (radius 0)
     * every kind is the disk's radius. */
    CHECK(rcdContactLaw_RollingLever(RCD_LEVER_SUM, 0.3, 0.4) == 0.3 + 0.4);
    CHECK(rcdContactLaw_RollingLever(RCD_LEVER_MEAN, 0.3, 0.4) == 0.5 * (0.3 + 0.4));
    CHECK(rcdContactLaw_RollingLever(RCD_LEVER_HARMONIC_MEAN, 0.3, 0.4) == 2.0 * 0.3 * 0.4 / (0.3 + 0.4));
    CHECK(rcdContactLaw_RollingLever(RCD_LEVER_HARMONIC_MEAN, 0.5, 0.5) == 0.5);
    for (int kind = RCD_LEVER_SUM; kind <= RCD_LEVER_HARMONIC_MEAN; kind++) {
        CHECK(rcdContactLaw_RollingLever((rcdRollingLever)kind, 0.5, 0.0) == 0.5);
        CHECK(rcdContactLaw_RollingLever((rcdRollingLever)kind, 0.0, 0.7) == 0.7);
        CHECK(rcdContactLaw_RollingLever((rcdRollingLever)kind, 0.3, 0.4) == rcdLaw_lever((rcdRollingLever)kind, 0.3, 0.4));
    }
    CHECK(strcmp(rcdRollingLever_String(RCD_LEVER_SUM), "sum") == 0);
    CHECK(strcmp(rcdRollingLever_String(RCD_LEVER_MEAN), "mean") == 0);
    CHECK(strcmp(rcdRollingLever_String(RCD_LEVER_HARMONIC_MEAN), "harmonic_mean") == 0);
    CHECK(rcdRollingLever_String((rcdRollingLever)3) == NULL);
}

int main(void) {
    lanes_against_scalar();
    projection();
    residual();
    lever();
    return check_report("test_contact_law");
}
