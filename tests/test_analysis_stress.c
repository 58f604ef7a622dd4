/* The stress tensor, mu* and the wall ratio on hand-built configurations
 * whose forces are known, against hand computations and against an
 * independent per-particle sum over contact points. */
#include <stdbool.h>
#include <stdint.h>

#include "check.h"
#include "lab/random.h"
#include "rollcd/analysis.h"

static double wrap(double dx, double L) { return dx - L * floor(dx / L + 0.5); }

static rcdDiskState disk_at(double x, double y, double radius) {
    return (rcdDiskState){.x = x, .y = y, .radius = radius, .mass = 1.0, .inertia = 1.0};
}

/* A disk-disk contact as the engine reports it: minimum-image normal, gap,
 * point x_i + (R_i + g/2) n. */
static rcdContactData pair_contact(const rcdDiskState *disks, int i, int j, double L, double fn, double ft,
                                   double torque) {
    const double dx = wrap(disks[j].x - disks[i].x, L), dy = disks[j].y - disks[i].y;
    const double distance = sqrt(dx * dx + dy * dy);
    const double nx = dx / distance, ny = dy / distance;
    const double gap = distance - disks[i].radius - disks[j].radius;
    const double reach = disks[i].radius + 0.5 * gap;
    return (rcdContactData){.body_i = i, .body_j = j, .normal_x = nx, .normal_y = ny,
                            .point_x = disks[i].x + reach * nx, .point_y = disks[i].y + reach * ny,
                            .gap = gap, .normal_force = fn, .tangential_force = ft, .rolling_torque = torque};
}

static rcdContactData bottom_contact(const rcdDiskState *disks, int j, double y_bottom, double fn, double ft,
                                     double torque) {
    return (rcdContactData){.body_i = RCD_BOTTOM_WALL, .body_j = j, .normal_x = 0.0, .normal_y = 1.0,
                            .point_x = disks[j].x, .point_y = y_bottom,
                            .gap = disks[j].y - disks[j].radius - y_bottom, .normal_force = fn,
                            .tangential_force = ft, .rolling_torque = torque};
}

static rcdContactData top_contact(const rcdDiskState *disks, int i, double y_top, double fn, double ft,
                                  double torque) {
    return (rcdContactData){.body_i = i, .body_j = RCD_TOP_WALL, .normal_x = 0.0, .normal_y = 1.0,
                            .point_x = disks[i].x, .point_y = y_top,
                            .gap = y_top - disks[i].y - disks[i].radius, .normal_force = fn,
                            .tangential_force = ft, .rolling_torque = torque};
}

static rcdFrame make_frame(const rcdDiskState *disks, int n, const rcdContactData *contacts, int nc, double L,
                           double y_bottom, double y_top) {
    return (rcdFrame){.disks = disks, .disk_count = n, .contacts = contacts, .contact_count = nc,
                      .box_width = L, .bottom_wall_y = y_bottom, .top_wall_y = y_top};
}

/* Three disks R = 0.5 stacked at x = 1 between walls at y = 0 and 3, L = 2,
 * every contact carrying f_n = F = 2 along y. Compression-positive sigma_yy
 * = (1/V) sum over contacts of (branch) f_n: two disk-disk contacts of
 * branch 1 and two wall contacts of branch R = 0.5, so V sigma_yy = F (1 + 1
 * + 0.5 + 0.5) = 3 F = 6, V = L H = 6: sigma_yy = 1 = F / L, the wall load
 * per unit width. No force has an x component: the rest is 0. */
static void column_of_three(void) {
    const double L = 2.0, F = 2.0;
    rcdDiskState disks[3] = {disk_at(1.0, 0.5, 0.5), disk_at(1.0, 1.5, 0.5), disk_at(1.0, 2.5, 0.5)};
    rcdContactData contacts[4] = {
        bottom_contact(disks, 0, 0.0, F, 0.0, 0.0),
        pair_contact(disks, 0, 1, L, F, 0.0, 0.0),
        pair_contact(disks, 1, 2, L, F, 0.0, 0.0),
        top_contact(disks, 2, 3.0, F, 0.0, 0.0),
    };
    const rcdFrame frame = make_frame(disks, 3, contacts, 4, L, 0.0, 3.0);
    CHECK_OK(rcdFrame_Validate(&frame));
    rcdStress s;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &s));
    CHECK_REL(s.yy, 1.0, 1e-14, 0.0);
    CHECK(s.yy > 0.0); /* compression positive */
    CHECK(fabs(s.xx) < 1e-15 && fabs(s.xy) < 1e-15 && fabs(s.yx) < 1e-15);

    /* Selections of disjoint contacts add up: the two wall contacts give
     * 0.5 F * 2 / V = 1/3, the two inner ones 2/3. */
    bool walls_only[4] = {true, false, false, true};
    CHECK_OK(rcdAnalysis_Stress(&frame, walls_only, &s));
    CHECK_REL(s.yy, 1.0 / 3.0, 1e-14, 0.0);

    /* A contact without force is in no sum. */
    contacts[1].normal_force = 0.0;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &s));
    CHECK_REL(s.yy, (3.0 * F - F) / 6.0, 1e-14, 0.0);
}

/* Disks R = 0.5 at (2, 1) and (3, 1), n = (1, 0), t = (0, 1), f_n = 2,
 * f_t = 0.5: the force on j is (2, 0.5), on i (-2, -0.5). Per particle,
 * sum f_a r_b with r_j = (-0.5, 0), r_i = (0.5, 0): xx = 2 * (2 * -0.5) = -2,
 * yx = 2 * (0.5 * -0.5) = -0.5, xy = yy = 0. Compression positive with
 * V = 10 * 4 = 40: xx = 0.05, yx = 0.0125. (This lone pair is not in
 * equilibrium, so the tensor is not symmetric.) */
static void pair_with_tangential_force(void) {
    const double L = 10.0;
    rcdDiskState disks[2] = {disk_at(2.0, 1.0, 0.5), disk_at(3.0, 1.0, 0.5)};
    rcdContactData contact = pair_contact(disks, 0, 1, L, 2.0, 0.5, 0.0);
    rcdFrame frame = make_frame(disks, 2, &contact, 1, L, 0.0, 4.0);
    rcdStress s;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &s));
    CHECK_REL(s.xx, 0.05, 1e-14, 0.0);
    CHECK_REL(s.yx, 0.0125, 1e-14, 0.0);
    CHECK(fabs(s.xy) < 1e-16 && fabs(s.yy) < 1e-16);

    /* The same pair across x = L (i at L - 0.3, j's image at L + 0.7): the
     * minimum-image normal is again (1, 0), and so is the stress. */
    rcdDiskState wrapped[2] = {disk_at(L - 0.3, 1.0, 0.5), disk_at(0.7, 1.0, 0.5)};
    rcdContactData across = pair_contact(wrapped, 0, 1, L, 2.0, 0.5, 0.0);
    CHECK_REL(across.normal_x, 1.0, 1e-12, 0.0);
    frame = make_frame(wrapped, 2, &across, 1, L, 0.0, 4.0);
    rcdStress w;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &w));
    CHECK_REL(w.xx, s.xx, 1e-12, 0.0);
    CHECK_REL(w.yx, s.yx, 1e-12, 0.0);

    /* A gap lengthens the branch to the centre distance: 1.1 here. */
    rcdDiskState apart[2] = {disk_at(2.0, 1.0, 0.5), disk_at(3.1, 1.0, 0.5)};
    contact = pair_contact(apart, 0, 1, L, 2.0, 0.5, 0.0);
    frame = make_frame(apart, 2, &contact, 1, L, 0.0, 4.0);
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &s));
    CHECK_REL(s.xx, 1.1 * 2.0 / 40.0, 1e-12, 0.0);
}

/* One disk R = 0.5 between walls at 0 and 1, L = 2, under F = 1 with the top
 * wall dragging it towards +x with tau = 0.3: the top wall's force on the
 * disk is (tau, -F), i.e. f_n = F and f_t = tau (t = (-1, 0) there); the
 * bottom wall's is (-tau, F), again f_n = F, f_t = tau (t = (-1, 0) with
 * n = (0, 1) from the wall). Rolling torques R tau from each wall balance
 * the moment -2 R tau of the two tangential forces. By hand (V = 2):
 * sigma_yy = (F R + F R) / V = 0.5; -sigma_xy V = f_x r_y summed = tau R +
 * (-tau)(-R) = 0.3, so tau_stress = 0.15 = tau / L and mu* = 0.3 > 0:
 * the sign the lab needs for a top wall moving in +x. sigma_yx = 0 (both
 * branches vertical), so sigma_xy - sigma_yx = -0.15 = -(wall torques on the
 * disk, 0.3) / V. The major principal direction lies between pi/2 and
 * 3 pi/4, towards the 3 pi/4 of simple shear in +x. */
static void top_wall_drags_in_plus_x(void) {
    const double L = 2.0, F = 1.0, tau = 0.3, R = 0.5;
    rcdDiskState disk = disk_at(1.0, 0.5, R);
    rcdContactData contacts[2] = {
        bottom_contact(&disk, 0, 0.0, F, tau, -R * tau), /* -M acts on j, the disk */
        top_contact(&disk, 0, 1.0, F, tau, R * tau),     /* M acts on i, the disk */
    };
    const rcdFrame frame = make_frame(&disk, 1, contacts, 2, L, 0.0, 1.0);
    rcdAnalysisDef def = rcdDefaultAnalysisDef();
    def.mu_s = 0.3;
    rcdSnapshotMeasures m;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &def, &m));
    CHECK(m.stress_defined);
    CHECK_REL(m.pressure, 0.5, 1e-14, 0.0);
    CHECK_REL(m.stress.xy, -0.15, 1e-14, 0.0);
    CHECK(fabs(m.stress.yx) < 1e-16);
    CHECK_REL(m.shear_stress, 0.15, 1e-14, 0.0);
    CHECK_REL(m.mu_star, 0.3, 1e-14, 0.0);
    CHECK(m.mu_star > 0.0);
    CHECK(m.wall_ratio_defined);
    CHECK_REL(m.wall_ratio, 0.3, 1e-14, 0.0);
    const double wall_torques_on_disk = R * tau + R * tau;
    CHECK_REL(m.stress.xy - m.stress.yx, -wall_torques_on_disk / m.volume, 1e-14, 0.0);
    CHECK(m.principal.major_direction > M_PI / 2 && m.principal.major_direction < 3 * M_PI / 4);
    /* Infinite wall coefficients: both contacts interlocked, all of mu* in
     * ns-nr, and k has a zero denominator. */
    CHECK_REL(m.partial_mu[RCD_CLASS_NS_NR], m.mu_star, 1e-14, 0.0);
    CHECK(m.wall_class_counts[RCD_CLASS_NS_NR] == 2);
    CHECK(!m.k_defined && m.k == 0.0);
    /* A disk touching both walls is a column of one: load-carrying. */
    CHECK(m.network.load_carrying_count == 1 && m.network.wall_contact_count == 2);
    CHECK(m.network.contact_count == 0 && m.network.coordination == 0.0);

    /* The opposite drag flips the sign. */
    rcdContactData reversed[2] = {contacts[0], contacts[1]};
    for (int c = 0; c < 2; c++) {
        reversed[c].tangential_force = -reversed[c].tangential_force;
        reversed[c].rolling_torque = -reversed[c].rolling_torque;
    }
    const rcdFrame back = make_frame(&disk, 1, reversed, 2, L, 0.0, 1.0);
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&back, &def, &m));
    CHECK_REL(m.mu_star, -0.3, 1e-14, 0.0);
    CHECK_REL(m.wall_ratio, -0.3, 1e-14, 0.0);
}

/* Two disks in a tilted chain from the bottom wall to the top wall, across
 * the periodic boundary, in force equilibrium under a top-wall load
 * (tau, -F) on the upper disk: disk 0 pushes disk 1 with (-tau, F), the
 * bottom wall pushes disk 0 with (-tau, F). For any force-balanced sample,
 * sum_p sum_c f (x) r reduces to the wall forces times the height, so
 * sigma_yy = F / L and -sigma_xy = tau / L exactly: mu* = tau / F = the wall
 * ratio. By hand: V sigma_yy = F (R0 + d n_y + R1) = F H. */
static void tilted_chain_across_the_boundary(double x0) {
    const double L = 6.0, F = 2.0, tau = 0.5;
    const double r0 = 0.5, r1 = 0.8, angle = 1.2; /* direction of the branch 0 -> 1 */
    const double d = r0 + r1;
    rcdDiskState disks[2];
    disks[0] = disk_at(x0, r0, r0);
    double x1 = x0 + d * cos(angle);
    x1 -= L * floor(x1 / L);
    disks[1] = disk_at(x1, r0 + d * sin(angle), r1);
    const double y_top = disks[1].y + r1;
    /* f on j = (-tau, F) = f_n n + f_t t. */
    const double nx = cos(angle), ny = sin(angle);
    const double fn = -tau * nx + F * ny, ft = -tau * (-ny) + F * nx;
    rcdContactData contacts[3] = {
        bottom_contact(disks, 0, 0.0, F, tau, 0.0),
        pair_contact(disks, 0, 1, L, fn, ft, 0.0),
        top_contact(disks, 1, y_top, F, tau, 0.0),
    };
    CHECK_REL(contacts[1].normal_x, nx, 1e-12, 1.0);
    const rcdFrame frame = make_frame(disks, 2, contacts, 3, L, 0.0, y_top);
    rcdSnapshotMeasures m;
    const rcdAnalysisDef def = rcdDefaultAnalysisDef();
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&frame, &def, &m));
    CHECK_REL(m.pressure, F / L, 1e-13, 0.0);
    CHECK_REL(m.shear_stress, tau / L, 1e-13, 0.0);
    CHECK_REL(m.mu_star, tau / F, 1e-13, 0.0);
    CHECK_REL(m.mu_star, m.wall_ratio, 1e-13, 0.0);
}

/* An independent implementation: per particle, r = (contact point - centre)
 * by minimum image, with the contact point the engine reports, summed as in
 * Eq. (7)-(8) of the article and negated. Random disks, gaps, forces,
 * walls, and pairs placed across x = L. */
/* The project's generator, one stream per test program. */
static double uniform(void) {
    static rcdRandom rng;
    static bool seeded = false;
    if (!seeded) {
        rcdRandom_Seed(&rng, 0x9e3779b97f4a7c15ull);
        seeded = true;
    }
    return rcdRandom_Uniform(&rng);
}

static void against_per_particle_sum(void) {
    enum { PAIRS = 40 };
    const double L = 7.0, y_bottom = -1.0, y_top = 9.0;
    rcdDiskState disks[2 * PAIRS];
    rcdContactData contacts[4 * PAIRS];
    int nc = 0;
    for (int p = 0; p < PAIRS; p++) {
        const double ri = 0.3 + 0.9 * uniform(), rj = 0.3 + 0.9 * uniform();
        const double xi = L * uniform(), yi = y_bottom + ri + 6.0 * uniform();
        const double angle = 2.0 * M_PI * uniform(), gap = 0.02 * (uniform() - 0.5);
        double xj = xi + (ri + rj + gap) * cos(angle);
        xj -= L * floor(xj / L);
        disks[2 * p] = disk_at(xi, yi, ri);
        disks[2 * p + 1] = disk_at(xj, yi + (ri + rj + gap) * sin(angle), rj);
        contacts[nc++] = pair_contact(disks, 2 * p, 2 * p + 1, L, 0.1 + uniform(), uniform() - 0.5,
                                      uniform() - 0.5);
        if (uniform() < 0.5)
            contacts[nc++] = bottom_contact(disks, 2 * p, y_bottom, uniform(), uniform() - 0.5, 0.1);
        if (uniform() < 0.5)
            contacts[nc++] = top_contact(disks, 2 * p + 1, y_top, uniform(), uniform() - 0.5, 0.1);
    }
    const rcdFrame frame = make_frame(disks, 2 * PAIRS, contacts, nc, L, y_bottom, y_top);
    rcdStress s;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &s));

    double sum[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    for (int k = 0; k < nc; k++) {
        const rcdContactData *c = &contacts[k];
        const double tx = -c->normal_y, ty = c->normal_x;
        const double f[2] = {c->normal_force * c->normal_x + c->tangential_force * tx,
                             c->normal_force * c->normal_y + c->tangential_force * ty};
        const int bodies[2] = {c->body_i, c->body_j};
        for (int side = 0; side < 2; side++) {
            const int p = bodies[side];
            if (p < 0) continue;
            const double sign = side == 1 ? 1.0 : -1.0; /* the force acts on j, its opposite on i */
            const double r[2] = {wrap(c->point_x - disks[p].x, L), c->point_y - disks[p].y};
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) sum[a][b] += sign * f[a] * r[b];
        }
    }
    const double V = L * (y_top - y_bottom);
    CHECK_REL(s.xx, -sum[0][0] / V, 1e-12, 1e-3);
    CHECK_REL(s.xy, -sum[0][1] / V, 1e-12, 1e-3);
    CHECK_REL(s.yx, -sum[1][0] / V, 1e-12, 1e-3);
    CHECK_REL(s.yy, -sum[1][1] / V, 1e-12, 1e-3);
}

/* The principal direction of the compression-positive tensor: simple shear
 * in +x has sigma_xy < 0 and its major axis at 3 pi / 4. */
static void principal_directions(void) {
    rcdPrincipalStress p = rcdStress_Principal((rcdStress){1.0, -0.5, -0.5, 1.0});
    CHECK_REL(p.major, 1.5, 1e-14, 0.0);
    CHECK_REL(p.minor, 0.5, 1e-14, 0.0);
    CHECK_REL(p.major_direction, 3.0 * M_PI / 4.0, 1e-14, 0.0);
    p = rcdStress_Principal((rcdStress){1.0, 0.5, 0.5, 1.0});
    CHECK_REL(p.major_direction, M_PI / 4.0, 1e-14, 0.0);
    p = rcdStress_Principal((rcdStress){2.0, 0.0, 0.0, 1.0});
    CHECK(p.major_direction == 0.0 && p.major == 2.0 && p.minor == 1.0);
    p = rcdStress_Principal((rcdStress){1.0, 0.0, 0.0, 2.0});
    CHECK_REL(p.major_direction, M_PI / 2.0, 1e-14, 0.0);
    p = rcdStress_Principal((rcdStress){1.0, 0.0, 0.0, 1.0});
    CHECK(p.major_direction == 0.0);
    /* Only the symmetric part counts. */
    p = rcdStress_Principal((rcdStress){1.0, -1.0, 0.0, 1.0});
    CHECK_REL(p.major_direction, 3.0 * M_PI / 4.0, 1e-14, 0.0);
}

static void malformed_frames(void) {
    rcdDiskState disks[2] = {disk_at(2.0, 1.0, 0.5), disk_at(3.0, 1.0, 0.5)};
    rcdContactData c = pair_contact(disks, 0, 1, 10.0, 1.0, 0.0, 0.0);
    rcdFrame frame = make_frame(disks, 2, &c, 1, 10.0, 0.0, 4.0);
    rcdStress s;
    CHECK_OK(rcdAnalysis_Stress(&frame, NULL, &s));
    c.body_j = 2; /* out of range */
    CHECK(rcdAnalysis_Stress(&frame, NULL, &s) == RCD_ERR_INVALID_ARGUMENT);
    c = pair_contact(disks, 0, 1, 10.0, 1.0, 0.0, 0.0);
    c.normal_x = 0.9; /* not a unit vector */
    CHECK(rcdFrame_Validate(&frame) == RCD_ERR_INVALID_ARGUMENT);
    c = top_contact(disks, 0, 4.0, 1.0, 0.0, 0.0);
    c.body_i = RCD_TOP_WALL, c.body_j = 0; /* the top wall is always j */
    CHECK(rcdFrame_Validate(&frame) == RCD_ERR_INVALID_ARGUMENT);
    c = pair_contact(disks, 0, 1, 10.0, NAN, 0.0, 0.0);
    CHECK(rcdFrame_Validate(&frame) == RCD_ERR_INVALID_ARGUMENT);
    c = pair_contact(disks, 0, 1, 10.0, 1.0, 0.0, 0.0);
    frame.top_wall_y = frame.bottom_wall_y;
    CHECK(rcdFrame_Validate(&frame) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdFrame_Validate(NULL) == RCD_ERR_INVALID_ARGUMENT);
    frame = make_frame(disks, 2, &c, 1, 10.0, 0.0, 4.0);
    CHECK(rcdAnalysis_Stress(&frame, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
}

int main(void) {
    column_of_three();
    pair_with_tangential_force();
    top_wall_drags_in_plus_x();
    tilted_chain_across_the_boundary(3.0);
    tilted_chain_across_the_boundary(5.8); /* disk 1 lands across x = L */
    against_per_particle_sum();
    principal_directions();
    malformed_frames();
    return check_report("test_analysis_stress");
}
