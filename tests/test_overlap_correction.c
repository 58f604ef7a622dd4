/* The overlap correction (rcdWorldDef.overlap_correction) against its
 * closed form. Under the plain rule an impact at speed v leaves an overlap
 * of about dt v / 2; the same step with the correction on must end with the
 * overlap at exactly the allowed one (the fraction times R_i + R_j, R at a
 * wall), the excess taken from the two bodies in proportion to their inverse
 * masses, and the velocities, angles and impulses bit for bit those of the
 * step without it. Off, it changes nothing; out of range, a world is
 * refused; a saved world keeps the setting, and the setter checks it. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "rollcd/rollcd.h"

static const double ALLOWED = 1e-3;

#define CHECK_NEAR(a, b, tol) CHECK(fabs((a) - (b)) <= (tol))

typedef struct Scene {
    rcdWorld *world;
    rcdDiskState disks[2];
    rcdWallState walls;
} Scene;

/* which: 0 two disks of radii 0.5 and 1 meeting head on, 1 a disk falling
 * onto the bottom wall, 2 a disk rising into a top wall of mass 0.7. */
static Scene impact(int which, double correction) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 40.0;
    def.contact_rule = RCD_CONTACT_RULE_PLAIN;
    def.tolerance = 1e-12;
    def.top_wall_enabled = which == 2;
    def.top_wall_y = 10.0;
    def.top_wall_mass = 0.7;
    def.overlap_correction = correction;
    Scene scene = {0};
    CHECK_OK(rcdWorld_Create(&def, &scene.world));
    if (!scene.world) return scene;
    rcdDiskDef a = rcdDefaultDiskDef(), b = rcdDefaultDiskDef();
    a.radius = 0.5;
    a.x = 10.0;
    a.y = 5.0;
    a.angle = 0.3;
    a.angular_velocity = 0.2;
    if (which == 0) {
        a.velocity_x = 1.0;
        b.radius = 1.0;
        b.x = a.x + 1.5 + 0.001;
        b.y = 5.0;
        b.velocity_x = -1.0;
        CHECK_OK(rcdWorld_AddDisk(scene.world, &a, NULL));
        CHECK_OK(rcdWorld_AddDisk(scene.world, &b, NULL));
    } else {
        a.y = which == 1 ? 0.5 + 0.001 : 10.0 - 0.5 - 0.001;
        a.velocity_y = which == 1 ? -1.0 : 1.0;
        CHECK_OK(rcdWorld_AddDisk(scene.world, &a, NULL));
    }
    CHECK_OK(rcdWorld_Step(scene.world, NULL));
    rcdWorld_GetDisks(scene.world, 0, 2, scene.disks);
    scene.walls = rcdWorld_GetWallState(scene.world);
    return scene;
}

static double overlap(int which, const Scene *s) {
    const rcdDiskState *a = &s->disks[0], *b = &s->disks[1];
    switch (which) {
    case 0: return a->radius + b->radius - hypot(b->x - a->x, b->y - a->y);
    case 1: return a->radius - (a->y - s->walls.bottom_y);
    default: return a->y + a->radius - s->walls.top_y;
    }
}

static void same_motion(const rcdDiskState *plain, const rcdDiskState *corrected) {
    CHECK(plain->velocity_x == corrected->velocity_x);
    CHECK(plain->velocity_y == corrected->velocity_y);
    CHECK(plain->angular_velocity == corrected->angular_velocity);
    CHECK(plain->angle == corrected->angle);
}

static void corrects(int which) {
    Scene plain = impact(which, 0.0), corrected = impact(which, ALLOWED);
    if (!plain.world || !corrected.world) goto done;
    const rcdDiskState *a0 = &plain.disks[0], *a1 = &corrected.disks[0];
    const double size = which == 0 ? 1.5 : 0.5;
    const double excess = overlap(which, &plain) - ALLOWED * size;
    /* The impact overlaps by about dt v / 2 = 0.005 minus the gap 0.001
     * (twice as much for the two disks' closing speed 2). */
    CHECK(excess > 3e-3);
    CHECK_NEAR(overlap(which, &corrected), ALLOWED * size, 1e-13);
    same_motion(a0, a1);
    rcdContactData c0, c1;
    const int n0 = rcdWorld_GetContacts(plain.world, 0, 1, &c0), n1 = rcdWorld_GetContacts(corrected.world, 0, 1, &c1);
    CHECK(n0 == 1 && n1 == 1);
    if (n0 == 1 && n1 == 1) CHECK(c0.normal_force == c1.normal_force && c0.normal_force > 0.0);
    if (which == 0) {
        const rcdDiskState *b0 = &plain.disks[1], *b1 = &corrected.disks[1];
        same_motion(b0, b1);
        /* Disk b is four times as heavy: it takes a fifth of the excess,
         * along the line of centres (x), and the centre of mass stays. */
        CHECK_NEAR(a0->x - a1->x, 0.8 * excess, 1e-13);
        CHECK_NEAR(b1->x - b0->x, 0.2 * excess, 1e-13);
        CHECK_NEAR(a1->y - a0->y, 0.0, 1e-15);
        CHECK_NEAR(a0->mass * a0->x + b0->mass * b0->x, a1->mass * a1->x + b1->mass * b1->x, 1e-12);
    } else if (which == 1) {
        CHECK_NEAR(a1->y - a0->y, excess, 1e-13);
        CHECK(plain.walls.bottom_y == corrected.walls.bottom_y);
    } else {
        const double inv_disk = 1.0 / a0->mass, inv_wall = 1.0 / 0.7;
        CHECK_NEAR(a0->y - a1->y, excess * inv_disk / (inv_disk + inv_wall), 1e-13);
        CHECK_NEAR(corrected.walls.top_y - plain.walls.top_y, excess * inv_wall / (inv_disk + inv_wall), 1e-13);
        CHECK(plain.walls.top_velocity_y == corrected.walls.top_velocity_y);
    }
done:
    rcdWorld_Destroy(plain.world);
    rcdWorld_Destroy(corrected.world);
}

/* An overlap already below the allowed one is left alone. */
static void leaves_small_overlaps(void) {
    Scene plain = impact(1, 0.0), loose = impact(1, 0.09);
    if (plain.world && loose.world) {
        CHECK(overlap(1, &plain) < 0.09 * 0.5);
        CHECK(plain.disks[0].y == loose.disks[0].y);
    }
    rcdWorld_Destroy(plain.world);
    rcdWorld_Destroy(loose.world);
}

static void refuses_and_keeps(void) {
    const double bad[] = {-1e-3, 1.0, 2.0, NAN, INFINITY};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rcdWorldDef def = rcdDefaultWorldDef();
        def.overlap_correction = bad[k];
        rcdWorld *world = (rcdWorld *)&def;
        CHECK(rcdWorld_Create(&def, &world) == RCD_ERR_INVALID_ARGUMENT);
        CHECK(world == NULL);
    }
    CHECK(rcdDefaultWorldDef().overlap_correction == 0.0);
    Scene s = impact(0, ALLOWED);
    uint8_t *image = NULL;
    size_t size = 0;
    rcdWorld *copy = NULL;
    if (s.world) CHECK_OK(rcdWorld_SaveState(s.world, &image, &size));
    if (image) CHECK_OK(rcdWorld_CreateFromState(image, size, &copy));
    if (copy) CHECK(rcdWorld_GetDef(copy)->overlap_correction == ALLOWED);
    if (copy) {
        CHECK(rcdWorld_SetOverlapCorrection(copy, -1.0) == RCD_ERR_INVALID_ARGUMENT);
        CHECK(rcdWorld_SetOverlapCorrection(copy, NAN) == RCD_ERR_INVALID_ARGUMENT);
        CHECK(rcdWorld_GetDef(copy)->overlap_correction == ALLOWED);
        CHECK_OK(rcdWorld_SetOverlapCorrection(copy, 0.0));
        CHECK(rcdWorld_GetDef(copy)->overlap_correction == 0.0);
    }
    free(image);
    rcdWorld_Destroy(copy);
    rcdWorld_Destroy(s.world);
}

int main(void) {
    for (int which = 0; which < 3; which++) corrects(which);
    leaves_small_overlaps();
    refuses_and_keeps();
    return check_report("test_overlap_correction");
}
