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

int main(void) {
    rcdPackingReport rep;
    rcdWorld *world = packing(&rep);
    if (!world) return check_report("test_shear_faults");
    rcdShearDef def = shear_def(&rep);
    rcdShearState state;

    /* Healthy: the default limits let a normal run through. */
    CHECK_OK(rcdShear_Start(world, &def, &state));
    CHECK_OK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL));
    CHECK(state.fault == RCD_SHEAR_FAULT_NONE);

    /* Runaway: the disks next to the wall move with it, so a limit below
     * the wall velocity trips on the first step. */
    def.max_speed_factor = 0.5;
    def.strain = 0.04;
    CHECK(rcdShear_Continue(world, &def, &state, NULL, NULL, NULL) == RCD_ERR_NUMERICAL);
    CHECK(state.fault == RCD_SHEAR_FAULT_RUNAWAY);
    CHECK(state.fault_value > state.fault_limit);
    CHECK_REL(state.fault_limit, 0.5 * state.wall_velocity, 1e-12, 0.0);
    printf("runaway at step %lld: speed %.4g > %.4g\n", (long long)state.steps, state.fault_value,
           state.fault_limit);

    /* Not converging: one sweep per step cannot reach the tolerance. */
    def.max_speed_factor = 0.0;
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
