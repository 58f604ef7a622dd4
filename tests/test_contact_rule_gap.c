/* The gap rule against closed forms. Two free disks overlapping by delta
 * at rest: the first step asks u_n >= delta/dt and, with theta = 1/2, ends
 * at -delta/2 moving apart at delta/dt; nothing then stops them (u_n >= 0
 * allows any opening), so they fly apart at that speed, momentum conserved:
 * the rule puts kinetic energy in wherever an overlap is not held by a
 * load. A disk resting on the bottom wall at zero gap stays as under the
 * speculative rule. */
#include "check.h"
#include "rollcd/rollcd.h"

#include <string.h>

static const double DELTA = 1e-3, RADIUS = 0.5, DT = 0.01;

static rcdWorld *world_with(rcdContactRule rule, double gravity_y) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.contact_rule = rule;
    def.box_width = 10.0;
    def.top_wall_enabled = false;
    def.gravity_y = gravity_y;
    def.time_step = DT;
    def.tolerance = 1e-12;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    return world;
}

static rcdDiskState disk(const rcdWorld *world, int k) {
    rcdDiskState d;
    rcdWorld_GetDisks(world, k, 1, &d);
    return d;
}

static void disk_on_wall(rcdContactRule rule, double start_gap) {
    rcdWorld *world = world_with(rule, -1.0);
    if (!world) return;
    rcdDiskDef d = rcdDefaultDiskDef();
    d.radius = RADIUS;
    d.x = 5.0;
    d.y = RADIUS + start_gap;
    CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    const bool gap_rule = rule == RCD_CONTACT_RULE_GAP;
    for (int step = 1; step <= 20; step++) {
        CHECK_OK(rcdWorld_Step(world, NULL));
        const rcdDiskState s = disk(world, 0);
        const double gap = s.y - RADIUS;
        if (start_gap < 0.0 && gap_rule && step == 1) {
            CHECK_REL(gap, 0.5 * start_gap, 1e-9, DELTA);
            CHECK_REL(s.velocity_y, -start_gap / DT, 1e-9, 0.0);
        } else if (start_gap < 0.0 && !gap_rule) {
            CHECK_REL(gap, start_gap, 1e-9, DELTA);
            CHECK(fabs(s.velocity_y) < 1e-12);
        } else {
            CHECK(fabs(gap) < 1e-12);
            CHECK(fabs(s.velocity_y) < 1e-12);
        }
    }
    rcdWorld_Destroy(world);
}

static void two_disks(void) {
    rcdWorld *world = world_with(RCD_CONTACT_RULE_GAP, 0.0);
    if (!world) return;
    rcdDiskDef a = rcdDefaultDiskDef(), b = rcdDefaultDiskDef();
    a.radius = RADIUS;
    b.radius = 0.8;
    a.x = 3.0;
    b.x = a.x + a.radius + b.radius - DELTA;
    a.y = b.y = 5.0;
    CHECK_OK(rcdWorld_AddDisk(world, &a, NULL));
    CHECK_OK(rcdWorld_AddDisk(world, &b, NULL));
    for (int step = 1; step <= 10; step++) {
        CHECK_OK(rcdWorld_Step(world, NULL));
        const rcdDiskState p = disk(world, 0), q = disk(world, 1);
        const double gap = (q.x - p.x) - p.radius - q.radius;
        const double momentum = p.mass * p.velocity_x + q.mass * q.velocity_x;
        CHECK(fabs(momentum) < 1e-14);
        CHECK_REL(gap, (step - 1.5) * DELTA, 1e-9, DELTA);
        CHECK_REL(q.velocity_x - p.velocity_x, DELTA / DT, 1e-9, 0.0);
        CHECK(fabs(p.y - 5.0) < 1e-15 && fabs(q.y - 5.0) < 1e-15);
    }
    rcdWorld_Destroy(world);
}

int main(void) {
    CHECK(strcmp(rcdContactRule_String(RCD_CONTACT_RULE_GAP), "gap") == 0);
    disk_on_wall(RCD_CONTACT_RULE_GAP, 0.0);
    disk_on_wall(RCD_CONTACT_RULE_SPECULATIVE, 0.0);
    two_disks();
    return check_report("test_contact_rule_gap");
}
