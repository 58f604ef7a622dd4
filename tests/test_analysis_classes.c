/* Sliding / rolling classes, partial friction coefficients and k. */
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
        rcdRandom_Seed(&rng, 12345);
        seeded = true;
    }
    return rcdRandom_Uniform(&rng);
}

static rcdDiskState disk_at(double x, double y, double radius) {
    return (rcdDiskState){.x = x, .y = y, .radius = radius, .mass = 1.0, .inertia = 1.0};
}

static rcdContactData with_normal(int i, int j, double angle, double fn, double ft, double torque) {
    return (rcdContactData){.body_i = i, .body_j = j, .normal_x = cos(angle), .normal_y = sin(angle),
                            .normal_force = fn, .tangential_force = ft, .rolling_torque = torque};
}

/* mu_s = 0.4, mu_r = 0.1, disks R = 0.5 so l = 1 (0.5 at a wall). */
static void thresholds(void) {
    rcdDiskState disks[2] = {disk_at(1.0, 1.0, 0.5), disk_at(2.0, 1.0, 0.5)};
    rcdContactData c[9] = {
        with_normal(0, 1, 0.0, 1.0, 0.4, 0.0),                    /* |f_t| = mu_s f_n: s-nr */
        with_normal(0, 1, 0.0, 1.0, -0.4 * (1 - 1e-7), 0.1 * (1 - 1e-7)), /* within eps of both: s-r */
        with_normal(0, 1, 0.0, 2.0, 0.1, -0.2),                   /* |M| = mu_r l f_n: ns-r */
        with_normal(0, 1, 0.0, 1.0, 0.39, 0.099),                 /* inside both: ns-nr */
        with_normal(0, 1, 0.0, 0.0, 0.0, 0.0),                    /* no force */
        with_normal(RCD_BOTTOM_WALL, 0, M_PI / 2, 1.0, 5.0, 3.0), /* wall: never mobilised */
        with_normal(0, 1, 0.0, 1.0, 0.4 * (1 - 1e-5), 0.0),       /* 1e-5 below: not sliding */
        with_normal(0, RCD_TOP_WALL, M_PI / 2, 1.0, 0.5, 0.1),
        with_normal(0, 1, 0.0, 1.0, 0.0, 0.0),                    /* nothing mobilised: ns-nr */
    };
    const rcdFrame frame = {.disks = disks, .disk_count = 2, .contacts = c, .contact_count = 9,
                            .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 2.0};
    rcdAnalysisDef def = rcdDefaultAnalysisDef();
    def.mu_s = 0.4;
    def.mu_r = 0.1;
    rcdContactClass classes[9];
    CHECK_OK(rcdAnalysis_ClassifyContacts(&frame, &def, classes));
    CHECK(classes[0] == RCD_CLASS_S_NR);
    CHECK(classes[1] == RCD_CLASS_S_R);
    CHECK(classes[2] == RCD_CLASS_NS_R);
    CHECK(classes[3] == RCD_CLASS_NS_NR);
    CHECK(classes[4] == RCD_CLASS_NO_FORCE);
    CHECK(classes[5] == RCD_CLASS_NS_NR);
    CHECK(classes[6] == RCD_CLASS_NS_NR);
    CHECK(classes[7] == RCD_CLASS_NS_NR);
    CHECK(classes[8] == RCD_CLASS_NS_NR);

    /* Finite wall coefficients, with the lever R = 0.5 for a wall: f_t =
     * 0.5 = mu_s f_n, M = 0.1 = 0.2 * 0.5 * 1. */
    def.wall_mu_s = 0.5;
    def.wall_mu_r = 0.2;
    CHECK_OK(rcdAnalysis_ClassifyContacts(&frame, &def, classes));
    CHECK(classes[7] == RCD_CLASS_S_R);

    /* mu = 0: every force-carrying contact is at its bound 0 <= 0, even
     * one without tangential force or torque (contact 8). */
    def = rcdDefaultAnalysisDef();
    CHECK_OK(rcdAnalysis_ClassifyContacts(&frame, &def, classes));
    for (int k = 0; k < 9; k++)
        if (k != 4 && k != 5 && k != 7) CHECK(classes[k] == RCD_CLASS_S_R);
    CHECK(classes[4] == RCD_CLASS_NO_FORCE);
    CHECK(classes[5] == RCD_CLASS_NS_NR);

    def.mobilization_tolerance = 1.0; /* would classify everything as mobilised */
    CHECK(rcdAnalysis_ClassifyContacts(&frame, &def, classes) == RCD_ERR_INVALID_ARGUMENT);
}

/* Random contacts with random statuses, forces set on or strictly inside
 * their bounds, random radii and normals, wall contacts included. */
static void partial_coefficients_add_up(bool sheared) {
    enum { DISKS = 30, CONTACTS = 400 };
    const double mu_s = 0.3, mu_r = 0.15;
    rcdDiskState disks[DISKS];
    for (int p = 0; p < DISKS; p++) disks[p] = disk_at(10.0 * uniform(), 1.0 + 8.0 * uniform(), 0.3 + uniform());
    rcdContactData c[CONTACTS];
    int expected[RCD_CLASS_COUNT] = {0};
    for (int k = 0; k < CONTACTS; k++) {
        int i = (int)(DISKS * uniform()), j = (int)(DISKS * uniform());
        if (j == i) j = (i + 1) % DISKS;
        const bool wall = !sheared && uniform() < 0.15;
        if (wall) {
            if (uniform() < 0.5) i = RCD_BOTTOM_WALL;
            else j = RCD_TOP_WALL;
        }
        /* Sheared: normals near 3 pi / 4, so that every contact adds to
         * tau > 0 (|f_t| <= 0.3 f_n keeps f_x n_y < 0 there). */
        const double angle = wall ? M_PI / 2
                           : sheared ? 3 * M_PI / 4 + 0.6 * (uniform() - 0.5)
                                     : 2 * M_PI * uniform();
        const double fn = 0.01 + 3.0 * uniform();
        const double lever = (i >= 0 ? disks[i].radius : 0.0) + (j >= 0 ? disks[j].radius : 0.0);
        const bool sliding = !wall && uniform() < 0.4, rolling = !wall && uniform() < 0.4;
        const double sign_t = uniform() < 0.5 ? -1.0 : 1.0, sign_m = uniform() < 0.5 ? -1.0 : 1.0;
        const double ft = sign_t * (wall ? 2.0 * uniform() : (sliding ? 1.0 : 0.95 * uniform()) * mu_s * fn);
        const double torque = sign_m * (wall ? uniform() : (rolling ? 1.0 : 0.95 * uniform()) * mu_r * lever * fn);
        c[k] = with_normal(i, j, angle, fn, ft, torque);
        if (wall) {
            expected[RCD_CLASS_NS_NR]++;
            continue;
        }
        expected[sliding ? (rolling ? RCD_CLASS_S_R : RCD_CLASS_S_NR)
                         : (rolling ? RCD_CLASS_NS_R : RCD_CLASS_NS_NR)]++;
    }
    const rcdFrame frame = {.disks = disks, .disk_count = DISKS, .contacts = c, .contact_count = CONTACTS,
                            .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 10.0};
    rcdAnalysisDef def = rcdDefaultAnalysisDef();
    def.mu_s = mu_s;
    def.mu_r = mu_r;
    rcdSnapshotMeasures m;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &def, &m));
    for (int cls = 0; cls < RCD_CLASS_COUNT; cls++)
        CHECK(m.class_counts[cls] + m.wall_class_counts[cls] == expected[cls]);
    CHECK(m.stress_defined);
    double sum = 0.0;
    for (int cls = 0; cls < RCD_CLASS_COUNT; cls++) sum += m.partial_mu[cls];
    CHECK_REL(sum, m.mu_star, 1e-13, 1e-3);

    /* mu* itself from the unselected stress sum, not from the classes. */
    rcdStress all;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &all));
    CHECK_REL(m.mu_star, -all.xy / all.yy, 1e-12, 1e-3);

    const double s_nr = m.partial_mu[RCD_CLASS_S_NR], ns_r = m.partial_mu[RCD_CLASS_NS_R];
    CHECK(m.k_defined);
    CHECK_REL(m.k, (s_nr - ns_r) / (s_nr + ns_r), 1e-12, 1e-12);
    if (sheared) {
        CHECK(s_nr > 0.0 && ns_r > 0.0 && m.mu_star > 0.0);
        CHECK(m.k >= -1.0 && m.k <= 1.0);
    }
    const int disk_contacts = m.network.contact_count;
    CHECK_REL(m.sliding_fraction,
              (double)(m.class_counts[RCD_CLASS_S_NR] + m.class_counts[RCD_CLASS_S_R]) / disk_contacts, 1e-15, 0.0);
    CHECK_REL(m.rolling_fraction,
              (double)(m.class_counts[RCD_CLASS_NS_R] + m.class_counts[RCD_CLASS_S_R]) / disk_contacts, 1e-15, 0.0);
}

/* Only sliding contacts: k = 1; no mobilised contact at all: k flagged. */
static void k_limits(void) {
    rcdDiskState disks[2] = {disk_at(1.0, 1.0, 0.5), disk_at(1.7, 1.7, 0.5)};
    rcdContactData c = with_normal(0, 1, 3 * M_PI / 4, 1.0, 0.2, 0.0);
    const rcdFrame frame = {.disks = disks, .disk_count = 2, .contacts = &c, .contact_count = 1,
                            .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 3.0};
    rcdAnalysisDef def = rcdDefaultAnalysisDef();
    def.mu_s = 0.2;
    def.mu_r = 0.5;
    rcdSnapshotMeasures m;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &def, &m));
    CHECK(m.k_defined && m.k == 1.0);
    CHECK(m.sliding_fraction == 1.0 && m.rolling_fraction == 0.0);
    def.mu_s = 0.5;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &def, &m));
    CHECK(!m.k_defined && m.k == 0.0);
    CHECK(!isnan(m.k));
}

int main(void) {
    thresholds();
    partial_coefficients_add_up(false);
    partial_coefficients_add_up(true);
    k_limits();
    return check_report("test_analysis_classes");
}
