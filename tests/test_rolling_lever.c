/* The rolling law's lever as a choice (rcdWorldDef.rolling_lever), against
 * its closed form: a spinning disk driven into a second one of another
 * size, without sliding friction, carries at the impact a rolling torque at
 * its bound, |M| = mu_r l f_n, with l the chosen lever: R_i + R_j,
 * (R_i + R_j) / 2 or 2 R_i R_j / (R_i + R_j). A disk spinning on the bottom
 * wall carries |M| = mu_r R f_n whatever the choice. The analysis classifies
 * a contact as rolling with the run's lever and not with a longer one. */
#include "check.h"
#include "rollcd/analysis.h"
#include "rollcd/rollcd.h"

static const double R1 = 0.5, R2 = 1.0, MU_R = 0.2;

static double expected_lever(rcdRollingLever kind) {
    switch (kind) {
    case RCD_LEVER_SUM: return R1 + R2;
    case RCD_LEVER_MEAN: return 0.5 * (R1 + R2);
    case RCD_LEVER_HARMONIC_MEAN: return 2.0 * R1 * R2 / (R1 + R2);
    }
    return NAN;
}

/* The first loaded contact of a spinning disk pushed into another. */
static rcdContactData disk_disk_impact(rcdRollingLever kind, rcdWorld **world_out) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 40.0;
    def.top_wall_enabled = false;
    def.mu_s = 0.0;
    def.mu_r = MU_R;
    def.tolerance = 1e-12;
    def.rolling_lever = kind;
    rcdWorld *world = NULL;
    rcdContactData contact = {0};
    CHECK_OK(rcdWorld_Create(&def, &world));
    *world_out = world;
    if (!world) return contact;
    rcdDiskDef a = rcdDefaultDiskDef(), b = rcdDefaultDiskDef();
    a.radius = R1;
    a.x = 10.0;
    a.y = 10.0;
    a.velocity_x = 0.1;
    a.angular_velocity = 5.0;
    b.radius = R2;
    b.x = 10.0 + R1 + R2 + 0.0123;
    b.y = 10.0;
    b.velocity_x = -0.1;
    CHECK_OK(rcdWorld_AddDisk(world, &a, NULL));
    CHECK_OK(rcdWorld_AddDisk(world, &b, NULL));
    for (int step = 0; step < 50; step++) {
        CHECK_OK(rcdWorld_Step(world, NULL));
        if (rcdWorld_GetContacts(world, 0, 1, &contact) == 1 && contact.normal_force > 0.0) break;
    }
    CHECK(contact.normal_force > 0.0);
    return contact;
}

static void disk_disk(void) {
    for (int kind = RCD_LEVER_SUM; kind <= RCD_LEVER_HARMONIC_MEAN; kind++) {
        rcdWorld *world = NULL;
        const rcdContactData c = disk_disk_impact((rcdRollingLever)kind, &world);
        const double lever = expected_lever((rcdRollingLever)kind);
        const double ratio = fabs(c.rolling_torque) / (MU_R * c.normal_force);
        printf("%-13s |M| / (mu_r f_n) = %.15f, lever %.15f\n", rcdRollingLever_String((rcdRollingLever)kind), ratio,
               lever);
        CHECK(c.rolling && c.tangential_force == 0.0);
        CHECK(fabs(ratio - lever) <= 1e-12 * lever);
        if (!world) continue;
        /* Classified with each lever: rolling with the run's, or a shorter
         * one, not with a longer one. */
        rcdFrameBuffer buffer = {0};
        rcdFrame frame;
        CHECK_OK(rcdFrame_FromWorld(world, &buffer, &frame));
        /* No top wall in this world (at infinity): a frame needs a finite one. */
        frame.top_wall_y = 40.0;
        for (int other = RCD_LEVER_SUM; other <= RCD_LEVER_HARMONIC_MEAN; other++) {
            rcdAnalysisDef adef = rcdAnalysisDef_FromWorldDef(rcdWorld_GetDef(world));
            CHECK(adef.rolling_lever == (rcdRollingLever)kind);
            adef.rolling_lever = (rcdRollingLever)other;
            rcdContactClass classes[4];
            CHECK(frame.contact_count == 1);
            CHECK_OK(rcdAnalysis_ClassifyContacts(&frame, &adef, classes));
            const bool rolling = classes[0] == RCD_CLASS_S_R || classes[0] == RCD_CLASS_NS_R;
            CHECK(rolling == (expected_lever((rcdRollingLever)other) <= lever));
        }
        rcdFrameBuffer_Free(&buffer);
        rcdWorld_Destroy(world);
    }
}

/* A disk at rest on the bottom wall under gravity, spinning. */
static void disk_wall(void) {
    for (int kind = RCD_LEVER_SUM; kind <= RCD_LEVER_HARMONIC_MEAN; kind++) {
        rcdWorldDef def = rcdDefaultWorldDef();
        def.top_wall_enabled = false;
        def.gravity_y = -1.0;
        def.wall_mu_s = 0.0;
        def.wall_mu_r = MU_R;
        def.tolerance = 1e-12;
        def.rolling_lever = (rcdRollingLever)kind;
        rcdWorld *world = NULL;
        CHECK_OK(rcdWorld_Create(&def, &world));
        if (!world) continue;
        rcdDiskDef a = rcdDefaultDiskDef();
        a.radius = R1;
        a.x = 5.0;
        a.y = R1;
        a.angular_velocity = 5.0;
        CHECK_OK(rcdWorld_AddDisk(world, &a, NULL));
        rcdContactData c = {0};
        for (int step = 0; step < 3; step++) CHECK_OK(rcdWorld_Step(world, NULL));
        CHECK(rcdWorld_GetContacts(world, 0, 1, &c) == 1 && c.body_i == RCD_BOTTOM_WALL);
        const double ratio = fabs(c.rolling_torque) / (MU_R * c.normal_force);
        CHECK(c.normal_force > 0.0 && c.rolling);
        CHECK(fabs(ratio - R1) <= 1e-12 * R1);
        rcdWorld_Destroy(world);
    }
}

/* A lever out of range is refused. */
static void invalid(void) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.rolling_lever = (rcdRollingLever)3;
    rcdWorld *world = NULL;
    CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT && world == NULL);
    CHECK(rcdDefaultWorldDef().rolling_lever == RCD_LEVER_SUM);
}

int main(void) {
    disk_disk();
    disk_wall();
    invalid();
    return check_report("test_rolling_lever");
}
