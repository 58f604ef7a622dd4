/* The exact local solver against brute force on random contact blocks built
 * from real disk pairs (radius ratios up to 4), disk-wall contacts with finite
 * and inhibited ("inf") coefficients, mu = 0 and mu = inf. */
#include "check.h"
#include "engine/contact_law.h"
#include "lab/random.h"

#include <stdbool.h>

typedef struct Body {
    double inv_mass_n, inv_mass_t, inv_inertia, radius;
} Body;

static Body random_disk(rcdRandom *rng) {
    const double radius = 0.3 + 0.9 * rcdRandom_Uniform(rng); /* ratio up to 4 */
    const double mass = M_PI * radius * radius;
    return (Body){1.0 / mass, 1.0 / mass, 2.0 / (mass * radius * radius), radius};
}

/* Brute force: every one of the 9 active sets (lower, free, upper for each of
 * the two components) solved as a linear system, kept when it satisfies the
 * bounds and the sign conditions, the lowest objective winning. */
static void brute_force_box(const rcdBoxBlock *b, double *xt_out, double *xm_out) {
    const double a = b->w_tt, c = b->w_tm, d = b->w_mm;
    double best = INFINITY;
    *xt_out = *xm_out = NAN;
    for (int st = -1; st <= 1; st++) {
        for (int sm = -1; sm <= 1; sm++) {
            if (st != 0 && !isfinite(b->bound_t)) continue;
            if (sm != 0 && !isfinite(b->bound_m)) continue;
            double xt, xm;
            if (st == 0 && sm == 0) {
                const double det = a * d - c * c;
                xt = (c * b->free_m - d * b->free_t) / det;
                xm = (c * b->free_t - a * b->free_m) / det;
            } else if (st == 0) {
                xm = sm * b->bound_m;
                xt = -(b->free_t + c * xm) / a;
            } else if (sm == 0) {
                xt = st * b->bound_t;
                xm = -(b->free_m + c * xt) / d;
            } else {
                xt = st * b->bound_t;
                xm = sm * b->bound_m;
            }
            const double yt = a * xt + c * xm + b->free_t;
            const double ym = c * xt + d * xm + b->free_m;
            const double scale_t = fmax(fabs(b->free_t), 1e-300) * 1e-9;
            const double scale_m = fmax(fabs(b->free_m), 1e-300) * 1e-9;
            const double slack = 1e-9;
            bool ok = true;
            if (isfinite(b->bound_t)) ok = ok && fabs(xt) <= b->bound_t * (1 + slack) + 1e-300;
            if (isfinite(b->bound_m)) ok = ok && fabs(xm) <= b->bound_m * (1 + slack) + 1e-300;
            if (st > 0) ok = ok && yt <= scale_t;
            if (st < 0) ok = ok && yt >= -scale_t;
            if (sm > 0) ok = ok && ym <= scale_m;
            if (sm < 0) ok = ok && ym >= -scale_m;
            if (!ok) continue;
            const double objective = 0.5 * (a * xt * xt + 2 * c * xt * xm + d * xm * xm) + b->free_t * xt + b->free_m * xm;
            if (objective < best) {
                best = objective;
                *xt_out = xt;
                *xm_out = xm;
            }
        }
    }
}

static double pick_coefficient(rcdRandom *rng, int kind) {
    switch (kind) {
    case 0: return 0.0;
    case 1: return INFINITY;
    default: return rcdRandom_Uniform(rng);
    }
}

int main(void) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 20081);
    const Body bottom_wall = {0.0, 0.0, 0.0, 0.0};
    const Body top_wall = {1.0 / 50.0, 0.0, 0.0, 0.0};
    int mismatches = 0, law_failures = 0, blocks = 0;
    int sliding_seen = 0, rolling_seen = 0, both_seen = 0, stuck_seen = 0;
    for (int trial = 0; trial < 60000; trial++) {
        Body bi, bj;
        const int geometry = trial % 3;
        if (geometry == 0) {
            bi = random_disk(&rng);
            bj = random_disk(&rng);
        } else if (geometry == 1) {
            bi = bottom_wall;
            bj = random_disk(&rng);
        } else {
            bi = random_disk(&rng);
            bj = top_wall;
        }
        rcdLocalProblem p;
        p.w_nn = bi.inv_mass_n + bj.inv_mass_n;
        p.w_tt = bi.inv_mass_t + bj.inv_mass_t + bi.radius * bi.radius * bi.inv_inertia +
                 bj.radius * bj.radius * bj.inv_inertia;
        p.w_tm = bj.radius * bj.inv_inertia - bi.radius * bi.inv_inertia;
        p.w_mm = bi.inv_inertia + bj.inv_inertia;
        p.lever = bi.radius + bj.radius;
        p.free_n = 2.0 * rcdRandom_Uniform(&rng) - 1.2;
        p.free_t = 2.0 * rcdRandom_Uniform(&rng) - 1.0;
        p.free_m = (2.0 * rcdRandom_Uniform(&rng) - 1.0) / p.lever;
        p.mu_s = pick_coefficient(&rng, (trial / 3) % 3);
        p.mu_r = pick_coefficient(&rng, (trial / 9) % 3);
        const rcdLocalSolution s = rcdLocal_Solve(&p);
        blocks++;

        /* Normal part: Signorini. */
        const double rn = fmax(0.0, -p.free_n / p.w_nn);
        CHECK_REL(s.impulse_n, rn, 1e-14, 1e-300);
        /* An open contact transmits nothing, even with an "inf" coefficient:
         * the bounds are unbounded only while r_n > 0. */
        rcdBoxBlock box = {p.w_tt, p.w_tm, p.w_mm, p.free_t, p.free_m,
                           rn == 0.0 ? 0.0 : isinf(p.mu_s) ? INFINITY : p.mu_s * rn,
                           rn == 0.0 ? 0.0 : isinf(p.mu_r) ? INFINITY : p.mu_r * p.lever * rn};
        double xt, xm;
        brute_force_box(&box, &xt, &xm);
        const double scale = fmax(fabs(xt) + fabs(xm) * (1.0 / p.lever), 1e-12);
        if (!(fabs(s.impulse_t - xt) <= 1e-9 * scale && fabs(s.impulse_m - xm) <= 1e-9 * scale * p.lever)) {
            if (mismatches < 10)
                fprintf(stderr, "mismatch trial %d: solver (%.17g, %.17g) brute (%.17g, %.17g)\n", trial,
                        s.impulse_t, s.impulse_m, xt, xm);
            mismatches++;
        }

        /* The contact laws themselves on the final local velocities. */
        const double un = p.free_n + p.w_nn * s.impulse_n;
        const double ut = p.free_t + p.w_tt * s.impulse_t + p.w_tm * s.impulse_m;
        const double wr = p.free_m + p.w_tm * s.impulse_t + p.w_mm * s.impulse_m;
        const double vtol = 1e-12;
        bool laws = s.impulse_n >= 0.0 && un >= -vtol && fabs(s.impulse_n * un) <= vtol;
        if (rn > 0.0) {
            const double bt = box.bound_t, bm = box.bound_m;
            laws = laws && (isinf(bt) || fabs(s.impulse_t) <= bt * (1 + 1e-12));
            laws = laws && (isinf(bm) || fabs(s.impulse_m) <= bm * (1 + 1e-12));
            if (s.sliding) laws = laws && s.impulse_t * ut <= vtol; /* r_t opposes u_t */
            else laws = laws && fabs(ut) <= vtol;
            if (s.rolling) laws = laws && s.impulse_m * wr <= vtol; /* m opposes omega_r */
            else laws = laws && fabs(wr) <= vtol;
            if (isfinite(bt) && bt > 0 && s.sliding && !s.rolling) sliding_seen++;
            if (isfinite(bm) && bm > 0 && s.rolling && !s.sliding) rolling_seen++;
            if (isfinite(bt) && isfinite(bm) && bt > 0 && bm > 0 && s.sliding && s.rolling) both_seen++;
            if (!s.sliding && !s.rolling) stuck_seen++;
        } else {
            laws = laws && s.impulse_t == 0.0 && s.impulse_m == 0.0;
        }
        if (!laws) {
            if (law_failures < 10)
                fprintf(stderr, "law violated trial %d: r = (%g, %g, %g) u = (%g, %g, %g) flags %d %d\n", trial,
                        s.impulse_n, s.impulse_t, s.impulse_m, un, ut, wr, s.sliding, s.rolling);
            law_failures++;
        }
    }
    printf("%d blocks: %d mismatches, %d law failures; states seen: slide %d roll %d both %d stick %d\n", blocks,
           mismatches, law_failures, sliding_seen, rolling_seen, both_seen, stuck_seen);
    CHECK(blocks >= 10000);
    CHECK(mismatches == 0);
    CHECK(law_failures == 0);
    /* The random set must exercise every active set, or the test proves little. */
    CHECK(sliding_seen > 100 && rolling_seen > 100 && both_seen > 100 && stuck_seen > 100);
    return check_report("test_local_solver");
}
