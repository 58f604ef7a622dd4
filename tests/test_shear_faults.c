/* The shear protocol's fault checks: a runaway disk, a solver stuck at its
 * sweep limit, a state that is no longer finite and a top wall that lost
 * the sample each stop the run with
 * RCD_ERR_NUMERICAL, naming the fault, the step and the quantity; a healthy
 * run with the default limits trips none of them. */
#include "check.h"
#include "rollcd/lab.h"

static rcdWorld *packing(rcdPackingReport *rep) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 60;
    pdef.seed = 2;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    rcdWorld *world = NULL;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, rep));
    return world;
}

static rcdShearDef shear_def(const rcdPackingReport *rep) {
    rcdShearDef def = rcdDefaultShearDef();
    def.inertial_number = 1e-2;
    def.strain = 0.02;
    def.mean_diameter = rep->mean_diameter;
    return def;
}

/* Five disks resting on the bottom and a sixth in the air above them, the
 * top wall far above: the sixth moves freely along the periodic x. */
static rcdWorld *loose_world(void) {
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.box_width = 10.0;
    wdef.top_wall_y = 6.0;
    wdef.top_wall_mass = 1e9; /* stays up there while the checks run */
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&wdef, &world));
    for (int k = 0; world && k < 6; k++) {
        rcdDiskDef disk = rcdDefaultDiskDef();
        disk.radius = 0.5;
        disk.x = 0.5 + 2.0 * (k % 5);
        disk.y = k < 5 ? 0.5 : 3.0;
        CHECK_OK(rcdWorld_AddDisk(world, &disk, NULL));
    }
    return world;
}

/* The runaway rule on the pressure's scale: a quasi-static rattler is no
 * runaway, a thrown disk is. */
static void runaway_checks(void) {
    rcdWorld *world = loose_world();
    if (!world) return;
    rcdShearDef def = rcdDefaultShearDef();
    def.mean_diameter = 1.0;
    def.max_detached_steps = 0;
    def.inertial_number = 1e-5;
    def.strain = 5e-6;
    rcdShearState state;
    /* At I = 1e-5 the wall moves at 6e-5 sqrt(sigma/rho); a rattler at 0.2
     * (what a 300-disk run at I = 1e-4 reaches) is over 3,000 times as fast
     * and must not stop the run. */
    CHECK_OK(rcdShear_Start(world, &def, &state));
    CHECK_REL(state.wall_velocity, 6e-5, 1e-12, 0.0);
    CHECK_OK(rcdWorld_SetDiskVelocity(world, 5, 0.2, 0.0, 0.0));
    CHECK_OK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL));
    CHECK(state.fault == RCD_SHEAR_FAULT_NONE);
    CHECK(state.steps >= 40);
    CHECK_REL(rcdWorld_GetMaxDiskSpeed(world), 0.2, 1e-12, 0.0);

    /* Thrown at 20 sqrt(sigma/rho): caught on the next step, against the
     * wall's speed plus 10 sqrt(sigma/rho). */
    CHECK_OK(rcdWorld_SetDiskVelocity(world, 5, 20.0, 0.0, 0.0));
    def.strain = 1.0;
    const int64_t thrown_at = state.steps;
    CHECK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL) == RCD_ERR_NUMERICAL);
    CHECK(state.fault == RCD_SHEAR_FAULT_RUNAWAY);
    CHECK(state.steps == thrown_at + 1);
    CHECK_REL(state.fault_value, 20.0, 1e-12, 0.0);
    CHECK_REL(state.fault_limit, 10.0 + 6e-5, 1e-12, 0.0);
    printf("runaway at step %lld: speed %.4g > %.4g\n", (long long)state.steps, state.fault_value,
           state.fault_limit);

    /* The limit scales with sqrt(sigma): 15 sqrt(sigma/rho) at sigma = 1 is
     * 7.5 sqrt(sigma/rho) at sigma = 4, below the limit. */
    CHECK_OK(rcdWorld_SetDiskVelocity(world, 5, 15.0, 0.0, 0.0));
    def.pressure = 4.0;
    def.strain = 5e-6;
    state.fault = RCD_SHEAR_FAULT_NONE;
    CHECK_OK(rcdShear_Start(world, &def, &state));
    CHECK_OK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL));
    CHECK(state.fault == RCD_SHEAR_FAULT_NONE);
    def.pressure = 1.0;
    def.strain = 1.0;
    CHECK_OK(rcdShear_Start(world, &def, &state));
    CHECK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL) == RCD_ERR_NUMERICAL);
    CHECK(state.fault == RCD_SHEAR_FAULT_RUNAWAY);
    CHECK(state.steps == 1);
    rcdWorld_Destroy(world);
}

int main(void) {
    runaway_checks();
    rcdPackingReport rep;
    rcdWorld *world = packing(&rep);
    if (!world) return check_report("test_shear_faults");
    rcdShearDef def = shear_def(&rep);
    rcdShearState state;

    /* Healthy: the default limits let a normal run through. */
    CHECK_OK(rcdShear_Start(world, &def, &state));
    CHECK_OK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL));
    CHECK(state.fault == RCD_SHEAR_FAULT_NONE);

    /* Not converging: one sweep per step cannot reach the tolerance. */
    def.max_speed = 0.0;
    def.strain = 0.04;
    def.max_nonconverged_streak = 7;
    state.fault = RCD_SHEAR_FAULT_NONE;
    CHECK_OK(rcdWorld_SetSolverSettings(world, 1e-12, 1, true));
    const int64_t before = state.steps;
    CHECK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL) == RCD_ERR_NUMERICAL);
    CHECK(state.fault == RCD_SHEAR_FAULT_NOT_CONVERGING);
    CHECK(state.fault_value == 7.0);
    CHECK(state.steps - before <= 7);

    /* Not finite: a disk thrown at 1e308 overflows within a few steps (the
     * runaway check is off, so that this one trips). */
    def.max_nonconverged_streak = 0;
    state.fault = RCD_SHEAR_FAULT_NONE;
    CHECK_OK(rcdWorld_SetSolverSettings(world, 1e-4, 1000, true));
    CHECK_OK(rcdWorld_SetDiskVelocity(world, 0, 1e308, 1e308, 0.0));
    def.strain = 10.0;
    CHECK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL) == RCD_ERR_NUMERICAL);
    CHECK(state.fault == RCD_SHEAR_FAULT_NOT_FINITE);
    printf("not finite at step %lld\n", (long long)state.steps);
    rcdWorld_Destroy(world);

    /* Detached: a top wall that starts well above a few disks resting on
     * the bottom falls freely for many steps before it touches them. */
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.box_width = 10.0;
    wdef.top_wall_y = 6.0;
    CHECK_OK(rcdWorld_Create(&wdef, &world));
    if (world) {
        for (int k = 0; k < 5; k++) {
            rcdDiskDef disk = rcdDefaultDiskDef();
            disk.radius = 0.5;
            disk.x = 0.5 + 2.0 * k;
            disk.y = 0.5;
            CHECK_OK(rcdWorld_AddDisk(world, &disk, NULL));
        }
        rcdShearDef loose = rcdDefaultShearDef();
        loose.mean_diameter = 1.0;
        loose.max_detached_steps = 25;
        CHECK_OK(rcdShear_Start(world, &loose, &state));
        CHECK(rcdShear_Continue(world, &loose, &state, NULL, NULL, NULL) == RCD_ERR_NUMERICAL);
        CHECK(state.fault == RCD_SHEAR_FAULT_DETACHED);
        CHECK(state.steps == 25);
        rcdWorld_Destroy(world);
    }
    return check_report("test_shear_faults");
}
