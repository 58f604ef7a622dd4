/* A disk on a rough plane tilted by theta (gravity tilted instead of the
 * plane; wall coefficients finite). Closed-form answers:
 *   at rest               iff tan(theta) <= min(mu_s, mu_r)
 *   slides, no rotation   for mu_s < mu_r and tan(theta) > mu_s: a = g (sin - mu_s cos)
 *   rolls without slip    for mu_r < tan(theta) < 3 mu_s - 2 mu_r: a = 2/3 g (sin - mu_r cos)
 * Moreau-Jean steps with constant impulses reproduce a constant acceleration
 * exactly, so the measured accelerations must match to 1e-6 relative. */
#include "check.h"
#include "rollcd/rollcd.h"

typedef struct Motion {
    double vx, vy, w, y, radius;
    int sweeps_max, nonconverged;
    double time;
} Motion;

static Motion run(double theta_deg, double mu_s, double mu_r) {
    const double g = 1.0, theta = theta_deg * M_PI / 180.0;
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 1000.0;
    def.top_wall_enabled = false;
    def.gravity_x = g * sin(theta);
    def.gravity_y = -g * cos(theta);
    def.wall_mu_s = mu_s;
    def.wall_mu_r = mu_r;
    def.tolerance = 1e-12;
    def.time_step = 0.01;
    rcdWorld *world = NULL;
    Motion m = {0};
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return m;
    rcdDiskDef disk = rcdDefaultDiskDef();
    disk.x = 10.0;
    disk.radius = 0.5;
    disk.y = disk.radius;
    CHECK_OK(rcdWorld_AddDisk(world, &disk, NULL));
    const int steps = 300;
    for (int s = 0; s < steps; s++) {
        rcdStepStats stats;
        CHECK_OK(rcdWorld_Step(world, &stats));
        if (stats.sweeps > m.sweeps_max) m.sweeps_max = stats.sweeps;
        CHECK(stats.contact_count == 1);
        CHECK(stats.residual < 1e-12);
    }
    rcdDiskState st;
    rcdWorld_GetDisks(world, 0, 1, &st);
    m.vx = st.velocity_x;
    m.vy = st.velocity_y;
    m.w = st.angular_velocity;
    m.y = st.y;
    m.radius = st.radius;
    m.time = rcdWorld_GetTime(world);
    m.nonconverged = (int)rcdWorld_GetCounters(world).nonconverged_steps;
    rcdWorld_Destroy(world);
    return m;
}

int main(void) {
    const double g = 1.0;
    /* At rest: tan(theta) below both coefficients, and at several mixes. */
    const double rest_cases[][3] = {{10.0, 0.3, 0.3}, {15.0, 0.5, 0.3}, {16.0, 0.3, 0.9}, {0.0, 0.0, 0.0}};
    for (int k = 0; k < 4; k++) {
        Motion m = run(rest_cases[k][0], rest_cases[k][1], rest_cases[k][2]);
        CHECK(fabs(m.vx) < 1e-13 && fabs(m.vy) < 1e-13 && fabs(m.w) < 1e-13);
        CHECK(fabs(m.y - m.radius) < 1e-13);
        CHECK(m.nonconverged == 0);
    }
    /* Just above min(mu_s, mu_r) it moves. */
    {
        Motion m = run(atan(0.3) * 180.0 / M_PI + 0.5, 0.3, 0.3);
        CHECK(m.vx > 1e-4);
    }
    /* Sliding without rotation: mu_s < mu_r, tan(theta) > mu_s. */
    const double slide_cases[][3] = {{30.0, 0.2, 0.5}, {45.0, 0.6, 0.9}, {20.0, 0.0, 0.2}, {60.0, 0.5, INFINITY}};
    for (int k = 0; k < 4; k++) {
        const double th = slide_cases[k][0] * M_PI / 180.0, mu_s = slide_cases[k][1];
        Motion m = run(slide_cases[k][0], mu_s, slide_cases[k][2]);
        const double a = g * (sin(th) - mu_s * cos(th));
        CHECK_REL(m.vx / m.time, a, 1e-6, 0.0);
        CHECK(fabs(m.w) < 1e-12);
        CHECK(fabs(m.vy) < 1e-13);
    }
    /* Rolling without slipping: mu_r < tan(theta) < 3 mu_s - 2 mu_r. */
    const double roll_cases[][3] = {{20.0, 0.5, 0.1}, {30.0, 0.6, 0.3}, {10.0, 0.2, 0.0}, {40.0, INFINITY, 0.2}};
    for (int k = 0; k < 4; k++) {
        const double th = roll_cases[k][0] * M_PI / 180.0, mu_s = roll_cases[k][1], mu_r = roll_cases[k][2];
        CHECK(tan(th) > mu_r && tan(th) < 3 * mu_s - 2 * mu_r);
        Motion m = run(roll_cases[k][0], mu_s, mu_r);
        const double a = 2.0 / 3.0 * g * (sin(th) - mu_r * cos(th));
        CHECK_REL(m.vx / m.time, a, 1e-6, 0.0);
        /* No slip at the contact point: v = -omega R. */
        CHECK_REL(-m.w * m.radius, m.vx, 1e-9, 0.0);
    }
    /* Beyond both thresholds (tan > 3 mu_s - 2 mu_r and tan > mu_s, mu_s > mu_r):
     * slides and rolls, both impulses at their bounds: a = g (sin - mu_s cos). */
    {
        const double th = 50.0 * M_PI / 180.0, mu_s = 0.3, mu_r = 0.2;
        Motion m = run(50.0, mu_s, mu_r);
        CHECK_REL(m.vx / m.time, g * (sin(th) - mu_s * cos(th)), 1e-6, 0.0);
        CHECK(-m.w * m.radius < m.vx); /* the contact point slips forward */
    }
    return check_report("test_incline");
}
