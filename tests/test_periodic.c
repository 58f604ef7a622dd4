/* A disk crossing x = L interacts with a disk near x = 0 exactly as the same
 * pair does away from the boundary, with every solver variant. */
#include "check.h"
#include "rollcd/rollcd.h"

typedef struct Pair {
    rcdDiskState a, b;
} Pair;

static rcdWorld *make_world(rcdSolverVariant variant, double xa, double xb) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.solver_variant = variant;
    def.box_width = 12.0;
    def.top_wall_enabled = false;
    def.gravity_y = -1.0;
    def.mu_s = 0.3;
    def.mu_r = 0.1;
    def.wall_mu_s = 0.5;
    def.wall_mu_r = 0.05;
    def.tolerance = 1e-13;
    def.max_sweeps = 10000;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    rcdDiskDef a = rcdDefaultDiskDef(), b = rcdDefaultDiskDef();
    a.radius = 0.4;
    a.x = xa;
    a.y = 0.4;
    a.velocity_x = 2.5;
    a.angular_velocity = -1.0;
    b.radius = 0.9;
    b.x = xb;
    b.y = 0.9;
    b.velocity_x = 1.0;
    CHECK_OK(rcdWorld_AddDisk(world, &a, NULL));
    CHECK_OK(rcdWorld_AddDisk(world, &b, NULL));
    return world;
}

static void check_shift(rcdSolverVariant variant) {
    const double L = 12.0;
    /* The same configuration twice, shifted by 6.5: in the first the pair
     * straddles x = L and the left disk crosses it while they interact. */
    rcdWorld *crossing = make_world(variant, L - 0.35, 1.0);
    rcdWorld *away = make_world(variant, L - 0.35 - 6.5, 1.0 + L - 6.5);
    if (!crossing || !away) return;
    /* Only the accelerated variant orders its rows by height; the others
     * follow the contact list, whose order is the cells' in x, so a shift
     * may reorder the sweep and change its count, not its answer. */
    const bool order_by_height = variant == RCD_SOLVER_ACCELERATED;
    int contact_steps = 0;
    bool wrapped = false;
    for (int s = 0; s < 150; s++) {
        rcdStepStats sc, sa;
        CHECK_OK(rcdWorld_Step(crossing, &sc));
        CHECK_OK(rcdWorld_Step(away, &sa));
        CHECK(sc.contact_count == sa.contact_count);
        if (order_by_height) CHECK(sc.sweeps == sa.sweeps);
        rcdDiskState c[2], a[2];
        rcdWorld_GetDisks(crossing, 0, 2, c);
        rcdWorld_GetDisks(away, 0, 2, a);
        for (int k = 0; k < 2; k++) {
            double dx = c[k].x - (a[k].x + 6.5);
            dx -= L * nearbyint(dx / L);
            CHECK(fabs(dx) < 1e-9);
            CHECK(c[k].x >= 0.0 && c[k].x < L);
            CHECK(fabs(c[k].y - a[k].y) < 1e-9);
            CHECK(fabs(c[k].velocity_x - a[k].velocity_x) < 1e-9);
            CHECK(fabs(c[k].velocity_y - a[k].velocity_y) < 1e-9);
            CHECK(fabs(c[k].angular_velocity - a[k].angular_velocity) < 1e-9);
        }
        if (c[0].x < 6.0) wrapped = true;
        /* Disk-disk contact counts: the walls add one contact per disk. */
        if (sc.contact_count > 2) contact_steps++;
    }
    CHECK(wrapped);
    CHECK(contact_steps > 10);
    rcdWorld_Destroy(crossing);
    rcdWorld_Destroy(away);
}

int main(void) {
    for (int v = 0; v < RCD_SOLVER_VARIANT_COUNT; v++) check_shift((rcdSolverVariant)v);
    return check_report("test_periodic");
}
