/* A dense polydisperse packing settled under sigma: the contact laws are
 * solved (residual below the tolerance, every step converged), the walls'
 * reactions balance the applied sigma L, and the largest overlap stays below
 * 1e-3 d.
 *
 * The balance is checked twice. Momentum of disks and wall changes by exactly
 * dt (F_bottom - sigma L) per step whatever the solver does, since every
 * contact impulse acts equally and oppositely, so the mean misfit over a
 * window equals the momentum gained: that identity must hold to round-off.
 * The misfit itself measures how far the solver is from a static solution;
 * it must be within the tolerance once the tolerance is tightened. */
#include <string.h>

#include "check.h"
#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

static double vertical_momentum(const rcdWorld *world, rcdDiskState *states, int n, double wall_mass) {
    rcdWorld_GetDisks(world, 0, n, states);
    double p = wall_mass * rcdWorld_GetWallState(world).top_velocity_y;
    for (int k = 0; k < n; k++) p += states[k].mass * states[k].velocity_y;
    return p;
}

static void settle(int disks, double mu_s, double mu_r, uint64_t seed) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = disks;
    pdef.seed = seed;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = mu_s;
    wdef.mu_r = mu_r;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    if (!world) return;
    CHECK(rep.settled);
    rcdDiskState *states = malloc((size_t)disks * sizeof *states);
    const double applied = pdef.pressure * rep.box_width;
    const double wall_mass = pdef.top_wall_mass_per_width * rep.box_width;
    const double dt = wdef.time_step;
    double overlap_max = 0.0;
    for (int phase = 0; phase < 2; phase++) {
        double residual_max = 0.0;
        const double tolerance = phase == 0 ? wdef.tolerance : 1e-7;
        /* The sweep limit is far above need: from rest the first step is
         * solved again with the pairs the zeroed velocities left out of the
         * speculative set (a closing round), and at 1e-7 that second solve
         * took about 400,000 sweeps on the (0.4, 0.1) sample. */
        CHECK_OK(rcdWorld_SetSolverSettings(world, tolerance, 2000000, true));
        /* From rest: a static solution, if the packing has one, keeps it there. */
        CHECK_OK(rcdWorld_ScaleVelocities(world, 0.0));
        const int steps = phase == 0 ? 20 : 3;
        const rcdCounters before = rcdWorld_GetCounters(world);
        const double p0 = vertical_momentum(world, states, disks, wall_mass);
        double bottom = 0.0, top = 0.0;
        for (int s = 0; s < steps; s++) {
            rcdStepStats st;
            CHECK_OK(rcdWorld_Step(world, &st));
            CHECK(st.converged);
            CHECK(st.residual < tolerance);
            residual_max = fmax(residual_max, st.residual);
            overlap_max = fmax(overlap_max, st.max_overlap);
            const rcdWallState walls = rcdWorld_GetWallState(world);
            bottom += -walls.bottom_force_y / steps;
            top += walls.top_force_y / steps;
        }
        const double p1 = vertical_momentum(world, states, disks, wall_mass);
        const rcdCounters after = rcdWorld_GetCounters(world);
        printf("N=%d mu_s=%g mu_r=%g tol %.0e: settled in %d steps, nu=%.4f, bottom/applied-1 = %.2e, "
               "top/applied-1 = %.2e, residual %.2e, overlap %.2e, sweeps/step %.1f\n",
               disks, mu_s, mu_r, tolerance, rep.settle_steps, rep.solid_fraction, bottom / applied - 1,
               top / applied - 1, residual_max, overlap_max, (double)(after.sweeps - before.sweeps) / steps);
        CHECK(after.nonconverged_steps == before.nonconverged_steps);
        /* Newton on the whole system: momentum gained = impulse of the net force. */
        CHECK_REL((p1 - p0) / (steps * dt), bottom - applied, 1e-9, applied);
        if (phase == 1) {
            /* Solved tightly from rest, the reactions balance sigma L to
             * within the default stopping tolerance. */
            CHECK_REL(bottom, applied, wdef.tolerance, 0.0);
            CHECK_REL(top, applied, wdef.tolerance, 0.0);
        }
    }
    CHECK(overlap_max < 1e-3);
    CHECK(rep.solid_fraction > 0.75 && rep.solid_fraction < 0.9);
    free(states);
    rcdWorld_Destroy(world);
}

/* sample.settle_max_sweeps and settle_time_step: settling with its own
 * sweep limit or time step lands on the very packing that settling under a
 * world with that limit or step does, and leaves the world with its own
 * settings; a limit or step that matters changes the packing (so the
 * comparison means something). Not settled: 600 steps of 60 disks. */
typedef struct ShortSettling {
    int world_max_sweeps, settle_max_sweeps;
    double world_time_step, settle_time_step;
} ShortSettling;

static void create_short(ShortSettling how, rcdDiskState *out, int n, int64_t *limited) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = n;
    pdef.seed = 2;
    pdef.settle_max_steps = 600;
    pdef.settle_max_sweeps = how.settle_max_sweeps;
    pdef.settle_time_step = how.settle_time_step;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.max_sweeps = how.world_max_sweeps;
    wdef.time_step = how.world_time_step;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    if (!world) return;
    CHECK(rcdWorld_GetDef(world)->max_sweeps == how.world_max_sweeps);
    CHECK(rcdWorld_GetDef(world)->tolerance == wdef.tolerance);
    CHECK(rcdWorld_GetDef(world)->time_step == how.world_time_step);
    CHECK(rcdWorld_GetDisks(world, 0, n, out) == n);
    *limited = rcdWorld_GetCounters(world).nonconverged_steps;
    rcdWorld_Destroy(world);
}

static void check_refused(const rcdPackingDef *pdef) {
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK(rcdPacking_Create(pdef, rcdDefaultWorldDef(), &world, &rep) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(world == NULL);
}

static void test_settle_sweep_limit(void) {
    enum { N = 60 };
    rcdDiskState limited_world[N], limited_settling[N], unlimited[N];
    int64_t limited_a = 0, limited_b = 0, limited_c = 0;
    create_short((ShortSettling){15, 0, 0.01, 0}, limited_world, N, &limited_a);
    create_short((ShortSettling){1000, 15, 0.01, 0}, limited_settling, N, &limited_b);
    create_short((ShortSettling){1000, 0, 0.01, 0}, unlimited, N, &limited_c);
    CHECK(limited_a > 0);
    CHECK(limited_b == limited_a);
    CHECK(memcmp(limited_world, limited_settling, sizeof limited_world) == 0);
    CHECK(memcmp(limited_world, unlimited, sizeof limited_world) != 0);
    printf("settling with 15 sweeps: %lld steps at the limit, the same packing from either setting\n",
           (long long)limited_a);

    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = N;
    pdef.settle_max_sweeps = -1;
    check_refused(&pdef);
}

static void test_settle_time_step(void) {
    enum { N = 60 };
    rcdDiskState small_step[N], small_settling[N], large_step[N];
    int64_t limited = 0;
    create_short((ShortSettling){1000, 0, 0.01, 0}, small_step, N, &limited);
    create_short((ShortSettling){1000, 0, 0.02, 0.01}, small_settling, N, &limited);
    create_short((ShortSettling){1000, 0, 0.02, 0}, large_step, N, &limited);
    CHECK(memcmp(small_step, small_settling, sizeof small_step) == 0);
    CHECK(memcmp(small_step, large_step, sizeof small_step) != 0);
    printf("settling at dt 0.01 under a world of dt 0.02: the packing of a world of dt 0.01\n");

    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = N;
    pdef.settle_time_step = -0.01;
    check_refused(&pdef);
}

/* sample.settle_variant: settling with the coloured-accelerated variant
 * under a world of the accelerated variant lands on the packing that a
 * world of the coloured-accelerated variant settles to, and leaves the
 * world with its own variant; the two variants settle to different
 * packings, so the comparison means something. */
static void create_with_variant(rcdSolverVariant world_variant, int settle_variant, rcdDiskState *out, int n) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = n;
    pdef.seed = 2;
    pdef.settle_max_steps = 600;
    pdef.settle_variant = settle_variant;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.solver_variant = world_variant;
    wdef.solver_threads = 1;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    if (!world) return;
    CHECK(rcdWorld_GetDef(world)->solver_variant == world_variant);
    CHECK(rcdWorld_GetDisks(world, 0, n, out) == n);
    rcdWorld_Destroy(world);
}

static void test_settle_variant(void) {
    enum { N = 60 };
    rcdDiskState coloured_world[N], coloured_settling[N], accelerated_world[N];
    create_with_variant(RCD_SOLVER_COLOURED_ACCELERATED, -1, coloured_world, N);
    create_with_variant(RCD_SOLVER_ACCELERATED, RCD_SOLVER_COLOURED_ACCELERATED, coloured_settling, N);
    create_with_variant(RCD_SOLVER_ACCELERATED, -1, accelerated_world, N);
    CHECK(memcmp(coloured_world, coloured_settling, sizeof coloured_world) == 0);
    CHECK(memcmp(coloured_world, accelerated_world, sizeof coloured_world) != 0);
    printf("settling with coloured-accelerated under an accelerated world: that variant's packing\n");

    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = N;
    pdef.settle_variant = -2;
    check_refused(&pdef);
    pdef.settle_variant = RCD_SOLVER_VARIANT_COUNT;
    check_refused(&pdef);
}

int main(void) {
    test_settle_sweep_limit();
    test_settle_time_step();
    test_settle_variant();
    /* Frictionless packings are left out: at this size they keep creeping
     * long after the settling criterion is met (see the issue notes). */
    settle(300, 0.4, 0.1, 1);
    settle(300, 0.8, 0.6, 3);
    return check_report("test_settled_packing");
}
