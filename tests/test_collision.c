/* Two disks colliding head on, and obliquely with friction and rolling
 * resistance, under both contact rules. Momentum is conserved to round-off
 * and there is no rebound (the contact laws are inelastic).
 *
 * Plain rule: a contact is enforced once its anticipated gap
 * g' = g + (1 - theta) dt u_n is not positive, so the step before the impact
 * may close the gap by up to theta dt |u_n| too much and the impact step
 * adds (1 - theta) dt |u_n|: less than dt |u_n| of overlap in all, which
 * then stays constant; the impact step ends with u_n = 0.
 *
 * Speculative rule (the default): the step predicted to close the contact
 * enforces u_n >= -g'/dt, so the pair ends that step still approaching at
 * g'/dt and the next step closes it exactly: no overlap beyond round-off
 * head on, and u_n = 0 from the second contact step on. */
#include "check.h"
#include "rollcd/rollcd.h"

static void collide(bool speculative, double r1, double r2, double v1, double v2, double offset_y, double mu_s,
                    double mu_r, double w1) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.contact_rule = speculative ? RCD_CONTACT_RULE_SPECULATIVE : RCD_CONTACT_RULE_PLAIN;
    def.box_width = 40.0;
    def.top_wall_enabled = false;
    def.mu_s = mu_s;
    def.mu_r = mu_r;
    def.tolerance = 1e-12;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    rcdDiskDef a = rcdDefaultDiskDef(), b = rcdDefaultDiskDef();
    a.radius = r1;
    a.x = 10.0;
    a.y = 10.0;
    a.velocity_x = v1;
    a.angular_velocity = w1;
    b.radius = r2;
    b.x = 10.0 + r1 + r2 + 0.3337;
    b.y = 10.0 + offset_y;
    b.velocity_x = v2;
    CHECK_OK(rcdWorld_AddDisk(world, &a, NULL));
    CHECK_OK(rcdWorld_AddDisk(world, &b, NULL));
    rcdDiskState s[2];
    rcdWorld_GetDisks(world, 0, 2, s);
    const double px0 = s[0].mass * s[0].velocity_x + s[1].mass * s[1].velocity_x;
    const double py0 = s[0].mass * s[0].velocity_y + s[1].mass * s[1].velocity_y;
    const double scale = fabs(s[0].mass * v1) + fabs(s[1].mass * v2);
    double impact_un = NAN, overlap_at_impact = NAN, first_un_after = NAN, largest_overlap = 0.0;
    bool in_contact = false;
    int contact_steps = 0;
    for (int step = 0; step < 200; step++) {
        rcdWorld_GetDisks(world, 0, 2, s);
        double nx = s[1].x - s[0].x, ny = s[1].y - s[0].y;
        const double dist = hypot(nx, ny);
        nx /= dist;
        ny /= dist;
        const double un_before = (s[1].velocity_x - s[0].velocity_x) * nx + (s[1].velocity_y - s[0].velocity_y) * ny;
        rcdStepStats st;
        CHECK_OK(rcdWorld_Step(world, &st));
        rcdWorld_GetDisks(world, 0, 2, s);
        const double px = s[0].mass * s[0].velocity_x + s[1].mass * s[1].velocity_x;
        const double py = s[0].mass * s[0].velocity_y + s[1].mass * s[1].velocity_y;
        CHECK(fabs(px - px0) <= 1e-14 * scale && fabs(py - py0) <= 1e-14 * scale);
        const double gap = hypot(s[1].x - s[0].x, s[1].y - s[0].y) - r1 - r2;
        largest_overlap = fmax(largest_overlap, -gap);
        if (in_contact) contact_steps++;
        /* The impact: the first step whose contact carries a force (a
         * speculative contact is enforced before it closes). */
        rcdContactData contact_now = {0};
        const bool loaded = st.contact_count > 0 && rcdWorld_GetContacts(world, 0, 1, &contact_now) == 1 &&
                            contact_now.normal_force > 0.0;
        if (loaded && !in_contact) {
            in_contact = true;
            impact_un = un_before;
            overlap_at_impact = -gap;
            /* In the contact frame the step solved in. */
            rcdContactData contact;
            CHECK(rcdWorld_GetContacts(world, 0, 1, &contact) == 1);
            first_un_after = (s[1].velocity_x - s[0].velocity_x) * contact.normal_x +
                             (s[1].velocity_y - s[0].velocity_y) * contact.normal_y;
            CHECK(-gap < def.time_step * fabs(un_before));
        }
        /* Head on, the pair then moves as one: from the impact step on
         * (plain) or from the step after it (speculative). */
        if (in_contact && offset_y == 0.0 && (!speculative || contact_steps >= 1)) {
            CHECK(st.contact_count == 1);
            double mx = s[1].x - s[0].x, my = s[1].y - s[0].y;
            const double d = hypot(mx, my);
            const double un = ((s[1].velocity_x - s[0].velocity_x) * mx + (s[1].velocity_y - s[0].velocity_y) * my) / d;
            CHECK(fabs(un) <= 1e-12 * fabs(impact_un)); /* no rebound, no approach */
            if (!speculative) CHECK(-gap <= overlap_at_impact + 1e-6 * fabs(overlap_at_impact) + 1e-12);
        }
    }
    CHECK(in_contact);
    if (!speculative) {
        /* Perfectly inelastic in the normal direction: the impact step ends
         * with u_n = 0, whatever the geometry. */
        CHECK(fabs(first_un_after) <= 1e-12 * fabs(impact_un));
    } else {
        /* The impact step leaves a closing speed, never a rebound, and less
         * than the approach; no overlap head on. */
        CHECK(first_un_after <= 1e-12 * fabs(impact_un) && first_un_after > impact_un);
        if (offset_y == 0.0) CHECK(largest_overlap <= 1e-12);
    }
    rcdWorld_Destroy(world);
}

int main(void) {
    for (int rule = 0; rule < 2; rule++) {
        const bool speculative = rule == 1;
        collide(speculative, 0.5, 0.5, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0);
        collide(speculative, 0.5, 1.0, 1.0, -0.5, 0.0, 0.4, 0.2, 0.0);
        collide(speculative, 1.2, 0.3, 0.7, 0.0, 0.0, 0.0, 0.0, 0.0);
        /* Oblique, spinning, with friction: the tangential impulses must not
         * break momentum conservation either. */
        collide(speculative, 0.6, 0.9, 1.0, -0.2, 0.5, 0.4, 0.1, 3.0);
    }
    return check_report("test_collision");
}
