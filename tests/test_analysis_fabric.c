/* Fabric anisotropy and its sign against the stress, force-level classes,
 * xi0, and the polar distributions of strong and weak contacts. */
#include <stdbool.h>
#include <stdint.h>

#include "check.h"
#include "lab/random.h"
#include "rollcd/analysis.h"

/* The project's generator, one stream per test program. */
static double uniform(void) {
    static rcdRandom rng;
    static bool seeded = false;
    if (!seeded) {
        rcdRandom_Seed(&rng, 77);
        seeded = true;
    }
    return rcdRandom_Uniform(&rng);
}

static rcdDiskState disks[2] = {{.x = 4.0, .y = 4.0, .radius = 0.5}, {.x = 5.0, .y = 4.0, .radius = 0.5}};

static rcdContactData at_angle(double angle, double fn) {
    return (rcdContactData){.body_i = 0, .body_j = 1, .normal_x = cos(angle), .normal_y = sin(angle),
                            .normal_force = fn};
}

static rcdFrame frame_of(const rcdContactData *c, int nc) {
    return (rcdFrame){.disks = disks, .disk_count = 2, .contacts = c, .contact_count = nc,
                      .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 10.0};
}

static void anisotropy_limits(void) {
    enum { N = 20000 };
    static rcdContactData c[N];
    rcdFabric fabric;
    /* Evenly spaced directions over [0, 2 pi): exactly isotropic. */
    for (int k = 0; k < 360; k++) c[k] = at_angle(2 * M_PI * k / 360.0, 1.0);
    rcdFrame frame = frame_of(c, 360);
    CHECK_OK(rcdAnalysis_Fabric(&frame, NULL, &fabric));
    CHECK(fabric.contact_count == 360);
    CHECK_REL(fabric.xx + fabric.yy, 1.0, 1e-14, 0.0);
    CHECK(fabric.anisotropy < 1e-12);
    /* Random directions: a = 2 |<exp(2 i theta)>| ~ 2 / sqrt(N) = 0.014. */
    for (int k = 0; k < N; k++) c[k] = at_angle(2 * M_PI * uniform(), 0.5 + uniform());
    frame = frame_of(c, N);
    CHECK_OK(rcdAnalysis_Fabric(&frame, NULL, &fabric));
    CHECK(fabric.anisotropy < 0.05);
    /* All horizontal, both senses (n and -n are one direction): a = 2 at 0. */
    for (int k = 0; k < 10; k++) c[k] = at_angle(k % 2 ? M_PI : 0.0, 1.0);
    frame = frame_of(c, 10);
    CHECK_OK(rcdAnalysis_Fabric(&frame, NULL, &fabric));
    CHECK_REL(fabric.anisotropy, 2.0, 1e-14, 0.0);
    CHECK(fabric.direction == 0.0);
    CHECK_REL(fabric.major, 1.0, 1e-14, 0.0);
    /* All along 3 pi / 4: direction 3 pi / 4, in [0, pi). */
    for (int k = 0; k < 10; k++) c[k] = at_angle(k % 2 ? 3 * M_PI / 4 : -M_PI / 4, 1.0);
    CHECK_OK(rcdAnalysis_Fabric(&frame, NULL, &fabric));
    CHECK_REL(fabric.direction, 3 * M_PI / 4, 1e-14, 0.0);
    CHECK_REL(rcdFabric_SignedAnisotropy(&fabric, 3 * M_PI / 4), 2.0, 1e-14, 0.0);
    CHECK_REL(rcdFabric_SignedAnisotropy(&fabric, M_PI / 4), -2.0, 1e-14, 0.0);
    /* Wall contacts (n = (0, 1) always) stay out of the fabric. */
    c[10] = (rcdContactData){.body_i = RCD_BOTTOM_WALL, .body_j = 0, .normal_y = 1.0, .normal_force = 5.0};
    frame = frame_of(c, 11);
    CHECK_OK(rcdAnalysis_Fabric(&frame, NULL, &fabric));
    CHECK(fabric.contact_count == 10);
    CHECK_REL(fabric.direction, 3 * M_PI / 4, 1e-14, 0.0);
}

/* Weak W: 5 contacts f_n = 0.2 along pi/4 (two with n reversed);
 * medium M: 4 with f_n = 0.6, three along 3 pi / 4, one along pi / 4;
 * strong S: 2 with f_n = 3 along 3 pi / 4. <f_n> = 9.4 / 11.
 * Stress (central forces, l = 1): V sigma = sum f_n n n; along 3 pi / 4
 * the weights sum to 7.8, along pi / 4 to 1.6, so sigma_xx = sigma_yy and
 * sigma_xy < 0: theta_sigma = 3 pi / 4 exactly. V sigma_yy = 9.4 / 2. */
static int propping_network(rcdContactData *c) {
    int n = 0;
    for (int k = 0; k < 5; k++) c[n++] = at_angle(k < 2 ? M_PI / 4 + M_PI : M_PI / 4, 0.2);
    for (int k = 0; k < 3; k++) c[n++] = at_angle(3 * M_PI / 4, 0.6);
    c[n++] = at_angle(M_PI / 4, 0.6);
    for (int k = 0; k < 2; k++) c[n++] = at_angle(3 * M_PI / 4, 3.0);
    return n;
}

static void force_levels(void) {
    rcdContactData c[16];
    const int nc = propping_network(c);
    const rcdFrame frame = frame_of(c, nc);
    const double mean = 9.4 / 11.0;
    rcdSnapshotMeasures m;
    const rcdAnalysisDef def = rcdDefaultAnalysisDef();
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &def, &m));
    CHECK_REL(m.mean_normal_force, mean, 1e-14, 0.0);
    const double theta_sigma = m.principal.major_direction;
    CHECK_REL(theta_sigma, 3 * M_PI / 4, 1e-12, 0.0);
    /* All 11: 6 along pi / 4, 5 along 3 pi / 4: a = 2/11, in the minor
     * direction, so a' = -2/11. */
    CHECK_REL(m.fabric.anisotropy, 2.0 / 11.0, 1e-12, 0.0);
    CHECK_REL(m.signed_anisotropy, -2.0 / 11.0, 1e-12, 0.0);

    /* The article's disjoint bands. W in [0, .5): a' = -2; M in [.5, 1):
     * F1 = 3/4 along 3 pi / 4, a = 1, a' = +1; [1, 2) empty; S in [2, inf):
     * a' = 2. xi0 between the band means 0.2 / <f_n> and 0.6 / <f_n>,
     * two thirds of the way: (0.2 + 0.4 * 2/3) / <f_n>. */
    const double thresholds[4] = {0.0, 0.5, 1.0, 2.0};
    rcdForceLevel levels[4];
    double xi0 = -1.0;
    CHECK_OK(rcdAnalysis_ForceLevels(&frame, thresholds, 4, RCD_FORCE_LEVEL_BANDS, theta_sigma, levels, &xi0));
    CHECK(levels[0].contact_count == 5 && levels[1].contact_count == 4 && levels[2].contact_count == 0 &&
          levels[3].contact_count == 2);
    CHECK_REL(levels[0].signed_anisotropy, -2.0, 1e-12, 0.0);
    CHECK_REL(levels[1].signed_anisotropy, 1.0, 1e-12, 0.0);
    CHECK_REL(levels[3].signed_anisotropy, 2.0, 1e-12, 0.0);
    CHECK_REL(levels[0].xi, 0.2 / mean, 1e-14, 0.0);
    CHECK_REL(levels[1].xi, 0.6 / mean, 1e-14, 0.0);
    CHECK(levels[1].xi_lower == 0.5 && levels[1].xi_upper == 1.0 && isinf(levels[3].xi_upper));
    CHECK_REL(xi0, (0.2 + 0.4 * 2.0 / 3.0) / mean, 1e-12, 0.0);
    /* mu*(xi), Eq. (22): V sigma_xy per band = sum f_n n_x n_y = 0.5 (W),
     * -0.6 (M), -3 (S); over V sigma_yy = 4.7. The propping band resists
     * (mu < 0); the bands add up to mu*. */
    CHECK_REL(levels[0].mu_star, -0.5 / 4.7, 1e-12, 0.0);
    CHECK_REL(levels[1].mu_star, 0.6 / 4.7, 1e-12, 0.0);
    CHECK(levels[2].mu_star == 0.0);
    CHECK_REL(levels[3].mu_star, 3.0 / 4.7, 1e-12, 0.0);
    CHECK_REL(levels[0].mu_star + levels[1].mu_star + levels[2].mu_star + levels[3].mu_star, m.mu_star, 1e-12, 0.0);
    CHECK_REL(m.mu_star, 3.1 / 4.7, 1e-12, 0.0);

    /* Cumulative sets f_n > xi <f_n>: xi > 0 is all (a' = -2/11); xi > .5
     * is M + S: 5 along 3 pi / 4, 1 along pi / 4, a' = 2 (5 - 1) / 6 = 4/3.
     * xi0 = 0.5 (2/11) / (4/3 + 2/11) = 0.06. */
    CHECK_OK(rcdAnalysis_ForceLevels(&frame, thresholds, 4, RCD_FORCE_LEVEL_ABOVE, theta_sigma, levels, &xi0));
    CHECK(levels[0].contact_count == 11 && levels[1].contact_count == 6 && levels[2].contact_count == 2);
    CHECK_REL(levels[0].signed_anisotropy, -2.0 / 11.0, 1e-12, 0.0);
    CHECK_REL(levels[1].signed_anisotropy, 4.0 / 3.0, 1e-12, 0.0);
    CHECK(levels[1].xi == 0.5 && isinf(levels[1].xi_upper));
    CHECK_REL(xi0, 0.06, 1e-12, 0.0);
    CHECK_REL(levels[0].mu_star, m.mu_star, 1e-12, 0.0);

    /* Strong contacts only along the major direction, weak ones too (the
     * article's packing S2): a' never negative, xi0 = 0. */
    for (int k = 0; k < nc; k++) c[k] = at_angle(3 * M_PI / 4 + 0.01 * k, c[k].normal_force);
    CHECK_OK(rcdAnalysis_ForceLevels(&frame, thresholds, 4, RCD_FORCE_LEVEL_BANDS, 3 * M_PI / 4, levels, &xi0));
    CHECK(xi0 == 0.0);

    /* A contact exactly at a threshold: in the band it opens, not above. */
    rcdContactData two[2] = {at_angle(0.0, 1.0), at_angle(M_PI / 2, 3.0)}; /* xi = 0.5, 1.5 */
    const rcdFrame pair = frame_of(two, 2);
    const double half[1] = {0.5};
    CHECK_OK(rcdAnalysis_ForceLevels(&pair, half, 1, RCD_FORCE_LEVEL_ABOVE, 0.0, levels, NULL));
    CHECK(levels[0].contact_count == 1);
    CHECK_OK(rcdAnalysis_ForceLevels(&pair, half, 1, RCD_FORCE_LEVEL_BANDS, 0.0, levels, NULL));
    CHECK(levels[0].contact_count == 2);

    const double bad[3] = {0.0, 1.0, 1.0};
    CHECK(rcdAnalysis_ForceLevels(&frame, bad, 3, RCD_FORCE_LEVEL_BANDS, 0.0, levels, NULL) ==
          RCD_ERR_INVALID_ARGUMENT);
    const rcdFrame no_contacts = frame_of(c, 0);
    CHECK(rcdAnalysis_ForceLevels(&no_contacts, thresholds, 4, RCD_FORCE_LEVEL_BANDS, 0.0, levels, NULL) ==
          RCD_ERR_STATE);
}

static void sign_change_rule(void) {
    const double xi[5] = {0.0, 0.5, 1.0, 1.5, 2.0};
    double xi0;
    bool crossed;
    const double all_positive[5] = {0.1, 0.2, 0.3, 0.4, 0.5};
    CHECK_OK(rcdForceLevels_SignChange(xi, all_positive, 5, &xi0, &crossed));
    CHECK(xi0 == 0.0 && crossed);
    const double turns[5] = {-0.4, -0.2, 0.2, 0.3, 0.4}; /* zero halfway between 0.5 and 1 */
    CHECK_OK(rcdForceLevels_SignChange(xi, turns, 5, &xi0, &crossed));
    CHECK_REL(xi0, 0.75, 1e-15, 0.0);
    CHECK(crossed);
    const double blip[5] = {0.1, -0.3, -0.1, 0.1, 0.2}; /* the first upward crossing after a negative */
    CHECK_OK(rcdForceLevels_SignChange(xi, blip, 5, &xi0, &crossed));
    CHECK_REL(xi0, 1.25, 1e-15, 0.0);
    const double never[5] = {-0.4, -0.3, -0.2, -0.1, -0.05};
    CHECK_OK(rcdForceLevels_SignChange(xi, never, 5, &xi0, &crossed));
    CHECK(xi0 == 2.0 && !crossed);
    const double at_zero[5] = {-0.4, 0.0, 0.2, 0.3, 0.4}; /* reaching 0 counts as turned */
    CHECK_OK(rcdForceLevels_SignChange(xi, at_zero, 5, &xi0, &crossed));
    CHECK_REL(xi0, 0.5, 1e-15, 0.0);
    const double ends_at_zero[3] = {-0.4, -0.2, 0.0};
    CHECK_OK(rcdForceLevels_SignChange(xi, ends_at_zero, 3, &xi0, &crossed));
    CHECK(xi0 == 1.0 && crossed);
    const double unsorted[5] = {0.0, 0.5, 0.4, 1.5, 2.0};
    CHECK(rcdForceLevels_SignChange(unsorted, turns, 5, &xi0, &crossed) == RCD_ERR_INVALID_ARGUMENT);
}

/* Bins of width pi / 6: pi / 4 falls in bin 1, 3 pi / 4 in bin 4, and both
 * senses of a direction fall together. Strong (f_n > <f_n>): S, 2 in bin 4.
 * Weak: W and M, 6 in bin 1 and 3 in bin 4. */
static void polar_distributions(void) {
    rcdContactData c[16];
    const int nc = propping_network(c);
    const rcdFrame frame = frame_of(c, nc);
    double strong[6], weak[6];
    int n_strong, n_weak;
    CHECK_OK(rcdAnalysis_OrientationDistribution(&frame, 6, strong, weak, &n_strong, &n_weak));
    CHECK(n_strong == 2 && n_weak == 9);
    const double width = M_PI / 6;
    CHECK_REL(strong[4], 1.0 / width, 1e-14, 0.0);
    CHECK_REL(weak[1], 6.0 / (9 * width), 1e-14, 0.0);
    CHECK_REL(weak[4], 3.0 / (9 * width), 1e-14, 0.0);
    double sum_strong = 0.0, sum_weak = 0.0;
    for (int b = 0; b < 6; b++) {
        sum_strong += strong[b] * width;
        sum_weak += weak[b] * width;
    }
    CHECK_REL(sum_strong, 1.0, 1e-14, 0.0);
    CHECK_REL(sum_weak, 1.0, 1e-14, 0.0);

    /* n = (-1, 0) is the direction 0, not pi: first bin. An isotropic set
     * gives P = 1 / pi in every bin. */
    rcdContactData h[2] = {at_angle(M_PI, 1.0), at_angle(0.0, 1.0)};
    const rcdFrame horizontal = frame_of(h, 2);
    CHECK_OK(rcdAnalysis_OrientationDistribution(&horizontal, 6, NULL, weak, NULL, &n_weak));
    CHECK(n_weak == 2);
    CHECK_REL(weak[0], 1.0 / width, 1e-14, 0.0);
    static rcdContactData ring[600];
    for (int k = 0; k < 600; k++) ring[k] = at_angle(2 * M_PI * (k + 0.5) / 600, 1.0);
    const rcdFrame iso = frame_of(ring, 600);
    CHECK_OK(rcdAnalysis_OrientationDistribution(&iso, 6, strong, weak, &n_strong, &n_weak));
    CHECK(n_strong == 0);
    for (int b = 0; b < 6; b++) {
        CHECK_REL(weak[b], 1.0 / M_PI, 1e-12, 0.0);
        CHECK(strong[b] == 0.0);
    }
}

int main(void) {
    anisotropy_limits();
    force_levels();
    sign_change_rule();
    polar_distributions();
    return check_report("test_analysis_fabric");
}
