/* Solid fractions, coordination and the iterative removal that leaves the
 * load-carrying network, on a hand-built configuration. */
#include "check.h"
#include "rollcd/analysis.h"

static rcdDiskState disk_at(double x, double y) {
    return (rcdDiskState){.x = x, .y = y, .radius = 0.5, .mass = 1.0, .inertia = 1.0};
}

/* Normals do not matter for the network; only who touches whom, and f_n. */
static rcdContactData touch(int i, int j, double fn) {
    return (rcdContactData){.body_i = i, .body_j = j, .normal_x = 0.0, .normal_y = 1.0, .normal_force = fn};
}

/* Box L = 10, walls at 0 and 4, eight disks R = 0.5:
 *   0-1-2-3  a chain from the bottom wall to the top wall: stays;
 *   4        hangs on disk 1 by one contact: removed;
 *   5        touches nothing (rattler): removed;
 *   6-7      a dangling chain on disk 2: 7 has one contact, and once it is
 *            gone 6 has one too (its contact with 3 carries no force, so
 *            does not count): both removed, in two rounds.
 * Disk 1 keeps 2 contacts (wall side 0, and 2) after 4 goes, disk 2 keeps 1
 * and 3 after 6 goes. */
static void removal(void) {
    rcdDiskState disks[8] = {disk_at(2, 0.5), disk_at(2, 1.5), disk_at(2, 2.5), disk_at(2, 3.5),
                             disk_at(3, 1.5), disk_at(7, 2.0), disk_at(3, 2.5), disk_at(4, 2.5)};
    rcdContactData contacts[] = {
        touch(RCD_BOTTOM_WALL, 0, 1.0), touch(0, 1, 1.0), touch(1, 2, 1.0), touch(2, 3, 1.0),
        touch(3, RCD_TOP_WALL, 1.0),    touch(1, 4, 0.3), touch(6, 7, 0.2), touch(2, 6, 0.4),
        touch(6, 3, 0.0),
    };
    const int nc = (int)(sizeof contacts / sizeof contacts[0]);
    const rcdFrame frame = {.disks = disks, .disk_count = 8, .contacts = contacts, .contact_count = nc,
                            .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 4.0};
    bool load[8];
    rcdNetwork net;
    CHECK_OK(rcdAnalysis_Network(&frame, load, &net));
    const bool expected[8] = {true, true, true, true, false, false, false, false};
    for (int p = 0; p < 8; p++) CHECK(load[p] == expected[p]);
    CHECK(net.disk_count == 8);
    CHECK(net.load_carrying_count == 4);
    CHECK(net.rattler_count == 1);
    /* Force-carrying disk-disk contacts: 0-1, 1-2, 2-3, 1-4, 6-7, 2-6. */
    CHECK(net.contact_count == 6);
    CHECK(net.wall_contact_count == 2);
    CHECK(net.load_contact_count == 3);
    CHECK_REL(net.coordination, 2.0 * 6 / 8, 1e-15, 0.0);
    CHECK_REL(net.load_coordination, 2.0 * 3 / 4, 1e-15, 0.0);
    const double disk_area = M_PI * 0.25, volume = 40.0;
    CHECK_REL(net.solid_fraction, 8 * disk_area / volume, 1e-14, 0.0);
    CHECK_REL(net.load_solid_fraction, 4 * disk_area / volume, 1e-14, 0.0);

    /* With force on 6-3, disk 6 keeps two contacts (2 and 3) and stays, but
     * 7 still goes. */
    contacts[nc - 1].normal_force = 0.1;
    CHECK_OK(rcdAnalysis_Network(&frame, load, &net));
    CHECK(load[6] && !load[7] && !load[4] && !load[5]);
    CHECK(net.load_carrying_count == 5);
    CHECK(net.load_contact_count == 5); /* 0-1, 1-2, 2-3, 2-6, 6-3 */

    /* Cut the chain's top wall contact: the whole chain unravels from the
     * top, disk 3 first (the 6-3 contact is back to no force). */
    contacts[nc - 1].normal_force = 0.0;
    contacts[4].normal_force = 0.0;
    CHECK_OK(rcdAnalysis_Network(&frame, load, &net));
    CHECK(net.load_carrying_count == 0 && net.load_coordination == 0.0 && net.load_solid_fraction == 0.0);
    for (int p = 0; p < 8; p++) CHECK(!load[p]);
}

/* A triangle of three disks touching each other but nothing else stays:
 * the rule counts contacts, it does not ask for a path to the walls. */
static void floating_loop(void) {
    rcdDiskState disks[3] = {disk_at(5, 2), disk_at(6, 2), disk_at(5.5, 2.866)};
    rcdContactData contacts[3] = {touch(0, 1, 1.0), touch(1, 2, 1.0), touch(2, 0, 1.0)};
    const rcdFrame frame = {.disks = disks, .disk_count = 3, .contacts = contacts, .contact_count = 3,
                            .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 4.0};
    rcdNetwork net;
    CHECK_OK(rcdAnalysis_Network(&frame, NULL, &net));
    CHECK(net.load_carrying_count == 3 && net.load_contact_count == 3);
    CHECK_REL(net.coordination, 2.0, 1e-15, 0.0);
}

static void empty_frame(void) {
    const rcdFrame frame = {.box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 4.0};
    rcdNetwork net;
    CHECK_OK(rcdAnalysis_Network(&frame, NULL, &net));
    CHECK(net.disk_count == 0 && net.coordination == 0.0 && net.solid_fraction == 0.0);
}

int main(void) {
    removal();
    floating_loop();
    empty_frame();
    return check_report("test_analysis_network");
}
