/* The broad phase against brute force: in a polydisperse gas of disks with
 * diameters 0.6..2.4 (ratio 4), periodic in x, every pair whose anticipated
 * gap closes in a step must be among the contacts the step enforced, whatever
 * the sizes, across Verlet-list rebuilds and the periodic boundary; and the
 * largest overlap reported must be the true one. Under the speculative rule
 * the enforced set is wider (the predicted closings and the margin of
 * docs/MODEL.md), and the list must cover it as well; it does while
 * (2 (1 - theta) + 4) dt v_max stays below the alert distance (broad_phase.c),
 * so that gas moves slower. */
#include "check.h"
#include "lab/random.h"
#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

enum { N = 400 };

static void run_gas(rcdContactRule rule, double speed_scale) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 7);
    double diameters[N];
    CHECK_OK(rcdSample_Diameters(11, N, 0.6, 2.4, diameters));
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 30.0;
    def.top_wall_y = 90.0;
    def.top_wall_force_y = -30.0;
    def.mu_s = 0.3;
    def.mu_r = 0.1;
    def.alert_distance = 0.05;
    def.contact_rule = rule;
    /* A heavy wall that comes down slowly: the speculative set is checked
     * where it is covered, so the disks must not be smashed by it. */
    if (rule == RCD_CONTACT_RULE_SPECULATIVE) def.top_wall_mass = 100.0;
    const bool speculative = rule == RCD_CONTACT_RULE_SPECULATIVE;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    /* Disks on a loose lattice with random velocities: a dense gas. */
    for (int k = 0; k < N; k++) {
        rcdDiskDef d = rcdDefaultDiskDef();
        d.radius = 0.5 * diameters[k];
        d.x = 2.5 * (k % 12) + 1.25;
        d.y = 2.5 * (k / 12) + 1.3;
        d.velocity_x = speed_scale * (2.0 * rcdRandom_Uniform(&rng) - 1.0);
        d.velocity_y = speed_scale * (2.0 * rcdRandom_Uniform(&rng) - 1.0);
        d.angular_velocity = 2.0 * rcdRandom_Uniform(&rng) - 1.0;
        if (rcdWorld_AddDisk(world, &d, NULL) != RCD_OK) {
            fprintf(stderr, "test_broad_phase: could not add disk %d\n", k);
            CHECK(false);
            rcdWorld_Destroy(world);
            return;
        }
    }
    static rcdDiskState before[N], after[N];
    static rcdContactData contacts[8 * N];
    int rebuilds = 0, closing_pairs = 0, large_small = 0, uncovered_steps = 0;
    const double L = def.box_width, theta = def.theta, dt = def.time_step;
    for (int step = 0; step < 400; step++) {
        rcdWorld_GetDisks(world, 0, N, before);
        /* The speculative margin of disk pairs: 2 dt times the largest
         * disk speed. */
        double speed = 0.0;
        for (int i = 0; i < N; i++) speed = fmax(speed, hypot(before[i].velocity_x, before[i].velocity_y));
        const double margin = speculative ? 2.0 * dt * speed : 0.0;
        const bool covered = (2.0 * (1.0 - theta) + 4.0) * dt * speed < def.alert_distance;
        uncovered_steps += speculative && !covered;
        rcdStepStats st;
        CHECK_OK(rcdWorld_Step(world, &st));
        rebuilds += st.broad_phase_rebuilt;
        const int n = rcdWorld_GetContacts(world, 0, 8 * N, contacts);
        CHECK(n == st.contact_count);
        /* Brute force over all pairs, from the state the step started in. */
        for (int i = 0; i < N; i++) {
            for (int j = i + 1; j < N; j++) {
                double dx = before[j].x - before[i].x;
                dx -= L * nearbyint(dx / L);
                const double dy = before[j].y - before[i].y;
                const double dist = hypot(dx, dy);
                const double gap = dist - before[i].radius - before[j].radius;
                const double un = ((before[j].velocity_x - before[i].velocity_x) * dx +
                                   (before[j].velocity_y - before[i].velocity_y) * dy) / dist;
                /* The plain rule's set is always covered, the speculative
                 * one while its reach is below the alert distance. */
                const double anticipated = gap + (1.0 - theta) * dt * un;
                const bool plain_closing = anticipated <= 0.0;
                const bool speculative_closing = speculative && covered &&
                                                 anticipated + dt * fmin(un, 0.0) - margin <= 0.0;
                if (!plain_closing && !speculative_closing) continue;
                closing_pairs++;
                const double ratio = before[i].radius / before[j].radius;
                if (ratio > 2.5 || ratio < 0.4) large_small++;
                bool found = false;
                for (int c = 0; c < n && !found; c++)
                    found = (contacts[c].body_i == i && contacts[c].body_j == j);
                CHECK(found);
            }
        }
        /* The overlap reported after the step, against all pairs and walls. */
        rcdWorld_GetDisks(world, 0, N, after);
        const rcdWallState walls = rcdWorld_GetWallState(world);
        double overlap = 0.0;
        for (int i = 0; i < N; i++) {
            overlap = fmax(overlap, -(after[i].y - after[i].radius - walls.bottom_y));
            overlap = fmax(overlap, -(walls.top_y - after[i].y - after[i].radius));
            for (int j = i + 1; j < N; j++) {
                double dx = after[j].x - after[i].x;
                dx -= L * nearbyint(dx / L);
                const double gap = hypot(dx, after[j].y - after[i].y) - after[i].radius - after[j].radius;
                overlap = fmax(overlap, -gap);
            }
        }
        CHECK(fabs(overlap - st.max_overlap) <= 1e-12);
    }
    printf("%s rule, 400 steps (%d too fast for the speculative set): %d rebuilds, %d closing pairs checked "
           "(%d with radius ratio > 2.5)\n",
           rcdContactRule_String(rule), uncovered_steps, rebuilds, closing_pairs, large_small);
    CHECK(rebuilds > 5);
    CHECK(closing_pairs > 1000);
    CHECK(large_small > 50);
    rcdWorld_Destroy(world);
}

int main(void) {
    run_gas(RCD_CONTACT_RULE_PLAIN, 1.0);
    run_gas(RCD_CONTACT_RULE_SPECULATIVE, 0.3);
    return check_report("test_broad_phase");
}
