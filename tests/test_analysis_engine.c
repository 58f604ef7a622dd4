/* The analysis on states the engine produced, to pin its reading of the
 * engine's conventions (body ids, normals, gaps, the sign of f_t). */
#include "check.h"
#include "rollcd/analysis.h"

enum { MAX_CONTACTS = 64 };

typedef struct Captured {
    rcdDiskState disks[16];
    rcdContactData contacts[MAX_CONTACTS];
    rcdFrame frame;
} Captured;

static void capture(const rcdWorld *world, Captured *out) {
    const rcdWorldDef *def = rcdWorld_GetDef(world);
    const int n = rcdWorld_GetDisks(world, 0, 16, out->disks);
    const int nc = rcdWorld_GetContacts(world, 0, MAX_CONTACTS, out->contacts);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    out->frame = (rcdFrame){.disks = out->disks, .disk_count = n, .contacts = out->contacts, .contact_count = nc,
                            .box_width = def->box_width, .bottom_wall_y = walls.bottom_y,
                            .top_wall_y = def->top_wall_enabled ? walls.top_y : def->top_wall_y};
}

/* Four disks d = 1 in a column under sigma = 1.5, L = 3: every contact
 * carries sigma L, and sigma_yy = sigma whatever the height. */
static void column(void) {
    const double sigma = 1.5;
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 3.0; /* wide enough for one periodic image per pair */
    def.top_wall_y = 4.0;
    def.top_wall_force_y = -sigma * def.box_width;
    def.mu_s = 0.3;
    def.tolerance = 1e-12;
    def.max_sweeps = 100000;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    for (int k = 0; k < 4; k++) {
        rcdDiskDef d = rcdDefaultDiskDef();
        d.x = 1.0;
        d.y = 0.5 + k;
        d.radius = 0.5;
        CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    }
    for (int s = 0; s < 20; s++) CHECK_OK(rcdWorld_Step(world, NULL));
    Captured cap;
    capture(world, &cap);
    CHECK(cap.frame.contact_count == 5);
    CHECK_OK(rcdFrame_Validate(&cap.frame));
    const rcdAnalysisDef adef = rcdAnalysisDef_FromWorldDef(rcdWorld_GetDef(world));
    CHECK(adef.mu_s == 0.3 && isinf(adef.wall_mu_s));
    rcdSnapshotMeasures m;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&cap.frame, &adef, &m));
    CHECK_REL(m.pressure, sigma, 1e-6, 0.0);
    CHECK(fabs(m.mu_star) < 1e-9 && fabs(m.stress.xx) < 1e-9);
    CHECK(m.network.load_carrying_count == 4 && m.network.contact_count == 3);
    CHECK_REL(m.network.coordination, 1.5, 1e-15, 0.0);
    /* mu_r = 0: |M| = 0 sits on its bound, so the inner contacts roll;
     * f_t = 0 < mu_s f_n, they do not slide. The walls inhibit both. */
    CHECK(m.class_counts[RCD_CLASS_NS_R] == 3 && m.wall_class_counts[RCD_CLASS_NS_NR] == 2);
    CHECK(m.rolling_fraction == 1.0 && m.sliding_fraction == 0.0);
    CHECK(m.wall_contacts_defined && m.wall_sliding_fraction == 0.0 && m.wall_rolling_fraction == 0.0);
    CHECK_REL(m.fabric.direction, M_PI / 2, 1e-12, 0.0);
    CHECK_REL(m.fabric.anisotropy, 2.0, 1e-12, 0.0);
    rcdWorld_Destroy(world);
}

/* A disk on the bottom wall under gravity tilted towards +x (no top wall):
 * the wall holds it (or brakes its sliding) with a force -m g_x along x.
 * V sigma_xy = (R + g) f_x n_y with f the force on the disk: so
 * sigma_xy V / (R + g) must read -m g_x at rest, -mu_s m |g_y| sliding. The
 * class must agree with the engine's own sliding flag. */
static void disk_on_a_rough_wall(double tilt_deg, double wall_mu_s, double wall_mu_r, bool slides) {
    const double tilt = tilt_deg * M_PI / 180.0;
    rcdWorldDef def = rcdDefaultWorldDef();
    def.box_width = 100.0;
    def.top_wall_enabled = false;
    def.gravity_x = sin(tilt);
    def.gravity_y = -cos(tilt);
    def.wall_mu_s = wall_mu_s;
    def.wall_mu_r = wall_mu_r;
    def.tolerance = 1e-12;
    rcdWorld *world = NULL;
    CHECK_OK(rcdWorld_Create(&def, &world));
    if (!world) return;
    rcdDiskDef d = rcdDefaultDiskDef();
    d.x = 10.0;
    d.radius = 0.5;
    d.y = 0.5;
    CHECK_OK(rcdWorld_AddDisk(world, &d, NULL));
    for (int s = 0; s < 10; s++) CHECK_OK(rcdWorld_Step(world, NULL));
    Captured cap;
    capture(world, &cap);
    CHECK(cap.frame.contact_count == 1);
    const rcdContactData *c = &cap.contacts[0];
    CHECK(c->body_i == RCD_BOTTOM_WALL && c->body_j == 0);
    rcdStress s;
    CHECK_OK(rcdAnalysis_Stress(&cap.frame, NULL, &s));
    const double volume = cap.frame.box_width * (cap.frame.top_wall_y - cap.frame.bottom_wall_y);
    const double force_x = s.xy * volume / (cap.disks[0].radius + c->gap);
    const double mass = cap.disks[0].mass;
    const double expected = slides ? -wall_mu_s * mass * cos(tilt) : -mass * sin(tilt);
    CHECK_REL(force_x, expected, 1e-6, 0.0);
    rcdAnalysisDef adef = rcdAnalysisDef_FromWorldDef(rcdWorld_GetDef(world));
    rcdContactClass cls;
    CHECK_OK(rcdAnalysis_ClassifyContacts(&cap.frame, &adef, &cls));
    const bool sliding = cls == RCD_CLASS_S_NR || cls == RCD_CLASS_S_R;
    CHECK(sliding == slides);
    CHECK(sliding == c->sliding);
    rcdSnapshotMeasures m;
    CHECK_OK(rcdAnalysis_MeasureSnapshot(&cap.frame, &adef, &m));
    bool defined = false;
    CHECK(rcdSnapshotMeasures_Get(&m, RCD_MEASURE_WALL_SLIDING_FRACTION, &defined) == (slides ? 1.0 : 0.0));
    CHECK(defined);
    CHECK(rcdSnapshotMeasures_Get(&m, RCD_MEASURE_WALL_ROLLING_FRACTION, &defined) == 0.0);
    CHECK(m.sliding_fraction == 0.0); /* no disk-disk contact */
    rcdWorld_Destroy(world);
}

int main(void) {
    column();
    disk_on_a_rough_wall(10.0, 0.5, 0.5, false);
    disk_on_a_rough_wall(30.0, 0.2, 0.5, true);
    return check_report("test_analysis_engine");
}
