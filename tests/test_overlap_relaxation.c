/* The overlap relaxation (solver.overlap_relaxation = beta, overlap_slop =
 * s) against its closed form. A unit disk pressed by gravity onto another
 * that rests on the bottom wall, starting with an overlap delta_0 > s (the
 * pair's size R_i + R_j is 1), must open at u_n = beta (delta - s)/dt each
 * step. With
 * theta = 1 the position moves by dt u_n, so the excess delta - s shrinks
 * by exactly 1 - beta a step; with the default theta = 1/2 the step maps
 * (excess, dt v) linearly with eigenvalues 0 and 1 - beta: the first step
 * from rest takes 1 - beta/2, and every later one 1 - beta as well. An overlap within the
 * slop, or any overlap with the relaxation off, stays as it is. */
#include "check.h"
#include "rollcd/rollcd.h"

enum { STEPS = 40 };

/* Runs the upper disk from overlap delta_0 with the lower one and returns
 * the overlap after each step (overlap[0] = delta_0) and the pair's opening
 * velocity after each (velocity[k] after step k + 1). */
static void run(double theta, double beta, double delta_0, double overlap[STEPS + 1], double velocity[STEPS]) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 4.0;
    def.top_wall_enabled = false;
    def.gravity_y = -10.0; /* g dt = 0.1: the disk presses on the wall, the contact stays enforced */
    def.theta = theta;
    def.mu_s = 0.5;
    def.tolerance = 1e-13;
    def.max_sweeps = 1000;
    def.overlap_relaxation = beta;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    rcdDiskDef d = rcdDefaultDiskDef();
    d.x = 2.0;
    d.y = d.radius;
    CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    d.y = 3.0 * d.radius - delta_0;
    CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    overlap[0] = delta_0;
    for (int k = 0; k < STEPS; k++) {
        rcdStepStats stats;
        CHECK_OK(rcdWorld_Step(world, &stats));
        CHECK(stats.converged && stats.contact_count == 2);
        rcdDiskState s[2];
        CHECK(rcdWorld_GetDisks(world, 0, 2, s) == 2);
        overlap[k + 1] = s[0].radius + s[1].radius - (s[1].y - s[0].y);
        velocity[k] = s[1].velocity_y - s[0].velocity_y;
        CHECK(fabs(s[0].y - s[0].radius) < 1e-12); /* the lower disk stays on the wall */
        for (int b = 0; b < 2; b++) CHECK(fabs(s[b].velocity_x) < 1e-12 && fabs(s[b].angular_velocity) < 1e-12);
    }
    rcdWorld_Destroy(world);
}

static void decays_at_the_closed_rate(void) {
    const double beta = 0.1, delta_0 = 0.01, dt = rcdDefaultWorldDef().time_step;
    const double slop = rcdDefaultWorldDef().overlap_slop;
    double overlap[STEPS + 1], velocity[STEPS];
    run(1.0, beta, delta_0, overlap, velocity);
    for (int k = 0; k < STEPS; k++) {
        const double excess = overlap[k] - slop;
        CHECK_REL(velocity[k], beta * excess / dt, 1e-9, 1e-12);
        CHECK_REL(overlap[k + 1] - slop, (1.0 - beta) * excess, 1e-9, 1e-15);
    }
    printf("theta = 1: excess %.3e -> %.3e in %d steps, (1 - beta)^%d = %.3e\n", delta_0 - slop,
           overlap[STEPS] - slop, STEPS, STEPS, pow(1.0 - beta, STEPS));

    run(0.5, beta, delta_0, overlap, velocity);
    for (int k = 1; k < STEPS; k++) CHECK_REL(overlap[k + 1] - slop, (1.0 - beta) * (overlap[k] - slop), 1e-8, 1e-15);
    /* From rest the first step moves by half its opening velocity. */
    CHECK_REL(overlap[1] - slop, (1.0 - 0.5 * beta) * (delta_0 - slop), 1e-9, 1e-15);
    printf("theta = 1/2: excess ratio %.12f a step, 1 - beta = %.12f\n",
           (overlap[STEPS] - slop) / (overlap[STEPS - 1] - slop), 1.0 - beta);
}

static void leaves_the_slop_alone_and_is_off_at_zero(void) {
    const double slop = rcdDefaultWorldDef().overlap_slop;
    double overlap[STEPS + 1], velocity[STEPS];
    run(0.5, 0.1, 0.5 * slop, overlap, velocity);
    for (int k = 0; k < STEPS; k++) {
        CHECK(fabs(velocity[k]) < 1e-12);
        CHECK_REL(overlap[k + 1], 0.5 * slop, 1e-9, 0.0);
    }
    run(0.5, 0.0, 0.01, overlap, velocity);
    for (int k = 0; k < STEPS; k++) {
        CHECK(fabs(velocity[k]) < 1e-12);
        CHECK_REL(overlap[k + 1], 0.01, 1e-9, 0.0);
    }
}

static void refuses_bad_settings(void) {
    const double bad_beta[] = {-0.1, 1.5, NAN}, bad_slop[] = {-1e-4, 1.0, NAN};
    for (int k = 0; k < 3; k++) {
        rcdWorldDef def = rcdDefaultWorldDef();
        def.overlap_relaxation = bad_beta[k];
        rcdWorld *world = NULL;
        CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT && world == NULL);
        def = rcdDefaultWorldDef();
        def.overlap_slop = bad_slop[k];
        CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT && world == NULL);
    }
}

int main(void) {
    decays_at_the_closed_rate();
    leaves_the_slop_alone_and_is_off_at_zero();
    refuses_bad_settings();
    return check_report("test_overlap_relaxation");
}
