/* A program of one's own on the installed library: a packing of 200 disks
 * settled under the pressure sigma = 1, twenty steps at rest, and its
 * force balance: the walls carry sigma L, and every disk's contact forces
 * add up to nothing. Exit status 0 when the balance holds.
 *
 *   cc settled_packing.c $(pkg-config --cflags --libs rollcd) -o settled_packing
 *   (or CMake: find_package(rollcd) and target_link_libraries(... rollcd::rollcd))
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <rollcd/all.h>

int main(void) {
    /* A program built against other headers than the library it runs with. */
    if (strcmp(rcdVersion_String(), ROLLCD_VERSION_STRING) != 0) {
        fprintf(stderr, "rollcd headers %s, library %s\n", ROLLCD_VERSION_STRING, rcdVersion_String());
        return 1;
    }
    rcdPackingDef packing = rcdDefaultPackingDef();
    packing.disk_count = 200;
    packing.seed = 1;
    rcdWorldDef world_def = rcdDefaultWorldDef();
    world_def.mu_s = 0.4;
    world_def.mu_r = 0.1;
    world_def.tolerance = 1e-6;
    rcdWorld *world = NULL;
    rcdPackingReport report;
    rcdStatus status = rcdPacking_Create(&packing, world_def, &world, &report);
    if (status != RCD_OK) {
        fprintf(stderr, "packing: %s\n", rcdStatus_String(status));
        return 1;
    }
    printf("rollcd %s (%s): %d disks settled in %d steps, solid fraction %.4f\n", rcdVersion_String(),
           rcdVersion_SourceRevision(), report.disk_count, report.settle_steps, report.solid_fraction);
    rcdStepStats stats;
    for (int step = 0; step < 20 && status == RCD_OK; step++) status = rcdWorld_Step(world, &stats);
    if (status != RCD_OK) {
        fprintf(stderr, "step: %s\n", rcdStatus_String(status));
        rcdWorld_Destroy(world);
        return 1;
    }
    const double applied = packing.pressure * report.box_width;
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const double top_misfit = fabs(walls.top_force_y - applied) / applied;
    const double bottom_misfit = fabs(-walls.bottom_force_y - applied) / applied;

    /* The contacts into a buffer of the caller's; each disk's net force. */
    const int n = rcdWorld_GetDiskCount(world);
    const int contact_count = rcdWorld_GetContactCount(world);
    rcdContactData *contacts = malloc((size_t)contact_count * sizeof *contacts);
    double *net = calloc(2 * (size_t)n, sizeof *net);
    if (!contacts || !net) return 1;
    rcdWorld_GetContacts(world, 0, contact_count, contacts);
    double mean_normal_force = 0.0;
    for (int c = 0; c < contact_count; c++) {
        const rcdContactData *k = &contacts[c];
        /* The force on j is f_n n + f_t t, with t = (-n_y, n_x); i gets its opposite. */
        const double fx = k->normal_force * k->normal_x - k->tangential_force * k->normal_y;
        const double fy = k->normal_force * k->normal_y + k->tangential_force * k->normal_x;
        if (k->body_j >= 0) net[2 * k->body_j] += fx, net[2 * k->body_j + 1] += fy;
        if (k->body_i >= 0) net[2 * k->body_i] -= fx, net[2 * k->body_i + 1] -= fy;
        mean_normal_force += k->normal_force / contact_count;
    }
    double largest_net = 0.0;
    for (int d = 0; d < n; d++) largest_net = fmax(largest_net, hypot(net[2 * d], net[2 * d + 1]));
    printf("walls carry %.6f and %.6f of sigma L = %.6f (misfits %.1e, %.1e); %d contacts, the largest net "
           "force on a disk %.1e of the mean normal force\n",
           walls.top_force_y, -walls.bottom_force_y, applied, top_misfit, bottom_misfit, contact_count,
           largest_net / mean_normal_force);
    const bool balanced = top_misfit < 1e-3 && bottom_misfit < 1e-3 && largest_net < 1e-3 * mean_normal_force;
    free(contacts);
    free(net);
    rcdWorld_Destroy(world);
    printf("%s\n", balanced ? "force balance: ok" : "force balance: FAILED");
    return balanced ? 0 : 1;
}
