/* Closing rounds: a pair at rest, left open by a gap far below what one
 * step of gravity closes, is not in the speculative set (every speed is 0,
 * so its margin is 0). Without a closing round the step overlaps it by
 * about theta dt^2 g; with one it is enforced as a speculative contact and
 * ends the step at zero gap. Both a disk above the bottom wall and a disk
 * resting on another disk (held by the wall) are checked, and the test
 * shows the overlap without the rounds, so that it can fail. */
#include "check.h"
#include "rollcd/rollcd.h"

static double drop(int closing_rounds, bool on_disk, int *rounds) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 20.0;
    def.top_wall_enabled = false;
    def.gravity_y = -1.0;
    def.tolerance = 1e-12;
    def.max_sweeps = 100000;
    def.closing_rounds = closing_rounds;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return 0.0;
    const double gap = 1e-7, radius = 0.5;
    rcdDiskDef d = rcdDefaultDiskDef();
    d.radius = radius;
    d.x = 10.0;
    d.y = radius + (on_disk ? 0.0 : gap);
    CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    if (on_disk) {
        d.y = 3.0 * radius + gap;
        CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    }
    rcdStepStats st;
    CHECK_OK(rcdWorld_Step(world, &st));
    CHECK(st.converged);
    *rounds = st.contact_rounds;
    rcdWorld_Destroy(world);
    return st.max_overlap;
}

int main(void) {
    for (int on_disk = 0; on_disk < 2; on_disk++) {
        int rounds = -1;
        /* theta dt^2 g = 5e-5 of fall in the step, against a gap of 1e-7. */
        const double without = drop(0, on_disk, &rounds);
        CHECK(rounds == 0);
        CHECK(without > 4e-5);
        const double with = drop(8, on_disk, &rounds);
        CHECK(rounds >= 1);
        CHECK(with < 1e-12);
        printf("%s: overlap %.2e without closing rounds, %.2e with %d\n", on_disk ? "disk on disk" : "disk on wall",
               without, with, rounds);
    }
    return check_report("test_closing_rounds");
}
