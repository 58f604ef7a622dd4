/* A column of equal disks between the walls under the confining force: in
 * equilibrium every contact carries the same normal force, sigma L. */
#include "check.h"
#include "rollcd/rollcd.h"

static void run_column(int count, double sigma, double mu_s, double mu_r) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 4.5;
    def.top_wall_y = count * 1.0;
    def.top_wall_mass = 1.0;
    def.top_wall_force_y = -sigma * def.box_width;
    def.mu_s = mu_s;
    def.mu_r = mu_r;
    def.tolerance = 1e-12;
    def.max_sweeps = 100000;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    for (int k = 0; k < count; k++) {
        rcdDiskDef d = rcdDefaultDiskDef();
        d.x = 2.0;
        d.y = 0.5 + k;
        d.radius = 0.5;
        CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    }
    rcdStepStats stats = {0};
    for (int s = 0; s < 20; s++) CHECK_OK(rcdWorld_Step(world, &stats));
    CHECK(stats.converged);
    CHECK(stats.contact_count == count + 1);
    rcdContactData contacts[64];
    const int n = rcdWorld_GetContacts(world, 0, 64, contacts);
    CHECK(n == count + 1);
    int bottom = 0, top = 0;
    for (int c = 0; c < n; c++) {
        CHECK_REL(contacts[c].normal_force, sigma * def.box_width, 1e-6, 0.0);
        CHECK(fabs(contacts[c].tangential_force) < 1e-9 && fabs(contacts[c].rolling_torque) < 1e-9);
        bottom += contacts[c].body_i == RCD_BOTTOM_WALL;
        top += contacts[c].body_j == RCD_TOP_WALL;
    }
    CHECK(bottom == 1 && top == 1);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    CHECK_REL(-walls.bottom_force_y, sigma * def.box_width, 1e-6, 0.0);
    CHECK_REL(walls.top_force_y, sigma * def.box_width, 1e-6, 0.0);
    CHECK(fabs(walls.top_velocity_y) < 1e-9);
    CHECK(stats.max_overlap < 1e-6);
    rcdWorld_Destroy(world);
}

/* A column of count unit disks under a unit pressure, solved to 1e-10. */
static rcdWorldDef tight_column_def(int count) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 4.5;
    def.top_wall_y = count;
    def.top_wall_force_y = -4.5;
    def.tolerance = 1e-10;
    def.max_sweeps = 100000;
    return def;
}

static rcdWorld *tight_column(const rcdWorldDef *def, int count) {
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(def, &world));
    if (!world) return NULL;
    for (int k = 0; k < count; k++) {
        rcdDiskDef d = rcdDefaultDiskDef();
        d.x = 1.0;
        d.y = 0.5 + k;
        CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    }
    return world;
}

/* Warm start: once the column is in equilibrium, the impulses carried over
 * from the last step solve the next one in a single sweep; from zero they
 * take many. A sweep limit that is too small is reported, never hidden. */
static void warm_start_and_nonconvergence(void) {
    const int count = 30;
    const rcdWorldDef def = tight_column_def(count);
    rcdWorld *world = tight_column(&def, count);
    if (!world) return;
    rcdStepStats first, later;
    CHECK_OK(rcdWorld_Step(world, &first));
    for (int s = 0; s < 5; s++) CHECK_OK(rcdWorld_Step(world, &later));
    CHECK(first.sweeps > 10);
    CHECK(later.sweeps <= 2);
    CHECK_OK(rcdWorld_SetSolverSettings(world, 1e-10, 100000, false));
    rcdStepStats cold;
    CHECK_OK(rcdWorld_Step(world, &cold));
    CHECK(cold.sweeps > 10 * later.sweeps);
    printf("column of %d: first step %d sweeps, warm %d, cold %d\n", count, first.sweeps, later.sweeps, cold.sweeps);
    CHECK_OK(rcdWorld_SetSolverSettings(world, 1e-10, 3, false));
    const rcdCounters before = rcdWorld_GetCounters(world);
    rcdStepStats capped;
    CHECK_OK(rcdWorld_Step(world, &capped));
    CHECK(!capped.converged);
    CHECK(capped.sweeps == 3);
    CHECK(capped.residual > 1e-6);
    CHECK(rcdWorld_GetCounters(world).nonconverged_steps == before.nonconverged_steps + 1);
    rcdWorld_Destroy(world);
}

/* A change of time step keeps the warm start: the impulses are rescaled to
 * the same forces, so the column in equilibrium still takes a sweep or two
 * a step, and carries the same forces. Bad steps are refused. */
static void time_step_change(void) {
    const int count = 30;
    const rcdWorldDef def = tight_column_def(count);
    rcdWorld *world = tight_column(&def, count);
    if (!world) return;
    rcdStepStats stats;
    for (int s = 0; s < 6; s++) CHECK_OK(rcdWorld_Step(world, &stats));
    CHECK(stats.sweeps <= 2);
    CHECK_OK(rcdWorld_SetTimeStep(world, 2.5 * def.time_step));
    CHECK(rcdWorld_GetDef(world)->time_step == 2.5 * def.time_step);
    rcdStepStats after;
    CHECK_OK(rcdWorld_Step(world, &after));
    CHECK(after.converged);
    CHECK(after.sweeps <= 2);
    printf("column of %d: %d sweeps a step before the time step changes, %d after\n", count, stats.sweeps,
           after.sweeps);
    rcdContactData contacts[64];
    const int n = rcdWorld_GetContacts(world, 0, 64, contacts);
    CHECK(n == count + 1);
    for (int c = 0; c < n; c++) CHECK_REL(contacts[c].normal_force, 4.5, 1e-6, 0.0);
    CHECK(rcdWorld_SetTimeStep(world, 0.0) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdWorld_SetTimeStep(world, -0.01) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdWorld_SetTimeStep(world, NAN) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdWorld_GetDef(world)->time_step == 2.5 * def.time_step);
    rcdWorld_Destroy(world);
}

int main(void) {
    warm_start_and_nonconvergence();
    time_step_change();
    run_column(1, 1.0, 0.0, 0.0);
    run_column(10, 1.0, 0.4, 0.2);
    run_column(30, 2.5, 0.0, 0.0);
    return check_report("test_column");
}
