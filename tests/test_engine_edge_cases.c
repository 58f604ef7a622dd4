/* Inputs at the edges of what the engine accepts: a box too narrow for the
 * minimum image, a gas spread over a huge height, non-finite states, the
 * statuses of contacts that carry no force, and steps with no contact. */
#include "check.h"
#include "rollcd/rollcd.h"

static rcdWorld *make_pulled(double width, bool top, double gravity_y) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.gravity_y = gravity_y;
    def.box_width = width;
    def.top_wall_enabled = top;
    def.top_wall_y = 10.0;
    rcdWorld *w = NULL;
    CHECK_OK(rcdWorld_Create(&def, &w));
    return w;
}

static rcdWorld *make(double width, bool top) { return make_pulled(width, top, 0.0); }

int main(void) {
    /* A disk that could touch both images of another is refused. */
    {
        rcdWorld *w = make(2.0, false);
        rcdDiskDef d = rcdDefaultDiskDef();
        d.radius = 0.6;
        d.y = 0.6;
        CHECK(rcdWorld_AddDisk(w, &d, NULL) == RCD_ERR_INVALID_ARGUMENT);
        d.radius = 0.2;
        CHECK_OK(rcdWorld_AddDisk(w, &d, NULL)); /* 2 (2 x 0.2 + 0.1) = 1.0 <= 2 */
        d.radius = 0.5;                          /* 2 (2 x 0.5 + 0.1) = 2.2 > 2 */
        CHECK(rcdWorld_AddDisk(w, &d, NULL) == RCD_ERR_INVALID_ARGUMENT);
        rcdWorld_Destroy(w);
    }
    /* Disks must lie between the walls, radius included. */
    {
        rcdWorld *w = make(20.0, true);
        rcdDiskDef d = rcdDefaultDiskDef();
        d.y = 0.4;
        CHECK(rcdWorld_AddDisk(w, &d, NULL) == RCD_ERR_INVALID_ARGUMENT);
        d.y = 9.7;
        CHECK(rcdWorld_AddDisk(w, &d, NULL) == RCD_ERR_INVALID_ARGUMENT);
        d.y = 0.5;
        CHECK_OK(rcdWorld_AddDisk(w, &d, NULL));
        rcdWorld_Destroy(w);
    }
    /* Two disks 1e9 apart in height: the grid stays small. */
    {
        rcdWorld *w = make(20.0, false);
        rcdDiskDef d = rcdDefaultDiskDef();
        d.y = 1.0;
        CHECK_OK(rcdWorld_AddDisk(w, &d, NULL));
        d.y = 1e9;
        CHECK_OK(rcdWorld_AddDisk(w, &d, NULL));
        rcdStepStats st;
        CHECK_OK(rcdWorld_Step(w, &st));
        CHECK(rcdWorld_GetMemoryBytes(w) < (size_t)1 << 22);
        rcdWorld_Destroy(w);
    }
    /* A runaway velocity that overflows the positions is a numerical error,
     * not a crash, and the next step says so again. */
    {
        rcdWorld *w = make(20.0, false);
        rcdDiskDef d = rcdDefaultDiskDef();
        d.y = 1.0;
        CHECK_OK(rcdWorld_AddDisk(w, &d, NULL));
        CHECK_OK(rcdWorld_SetDiskVelocity(w, 0, 1e308, 1e308, 0.0));
        rcdStepStats st;
        CHECK(rcdWorld_Step(w, &st) == RCD_OK); /* 1e308 * dt is still finite */
        CHECK_OK(rcdWorld_SetDiskVelocity(w, 0, 1e308, 1e308, 0.0));
        for (int k = 0; k < 200 && rcdWorld_Step(w, &st) == RCD_OK; k++) {
        }
        CHECK(rcdWorld_Step(w, &st) == RCD_ERR_NUMERICAL);
        rcdWorld_Destroy(w);
    }
    /* A contact enforced by its anticipated gap (touching, at rest) but
     * pulled open carries no force and has neither status, even against an
     * inhibited wall. */
    {
        rcdWorld *w = make_pulled(20.0, false, 5.0);
        rcdDiskDef d = rcdDefaultDiskDef();
        d.y = 0.5;
        CHECK_OK(rcdWorld_AddDisk(w, &d, NULL));
        rcdStepStats st;
        CHECK_OK(rcdWorld_Step(w, &st));
        CHECK(st.contact_count == 1);
        rcdContactData c;
        CHECK(rcdWorld_GetContacts(w, 0, 1, &c) == 1);
        CHECK(c.normal_force == 0.0 && !c.sliding && !c.rolling);
        rcdWorld_Destroy(w);
    }
    /* Every variant steps a world whose first steps have no contact at all,
     * and then one that gets its first contacts. */
    {
        const rcdSolverVariant variants[] = {RCD_SOLVER_SERIAL, RCD_SOLVER_COLOURED, RCD_SOLVER_ACCELERATED,
                                             RCD_SOLVER_COLOURED_ACCELERATED};
        for (int v = 0; v < 4; v++) {
            rcdWorld *w = make(20.0, false);
            CHECK_OK(rcdWorld_SetSolverVariant(w, variants[v], 1));
            rcdDiskDef d = rcdDefaultDiskDef();
            d.y = 5.0;
            CHECK_OK(rcdWorld_AddDisk(w, &d, NULL));
            CHECK_OK(rcdWorld_SetDiskVelocity(w, 0, 0.0, -50.0, 0.0));
            rcdStepStats st;
            CHECK_OK(rcdWorld_Step(w, &st));
            CHECK(st.contact_count == 0);
            int most_contacts = 0;
            for (int k = 0; k < 30; k++) {
                CHECK_OK(rcdWorld_Step(w, &st));
                if (st.contact_count > most_contacts) most_contacts = st.contact_count;
            }
            CHECK(most_contacts == 1);
            rcdWorld_Destroy(w);
        }
    }
    return check_report("test_engine_edge_cases");
}
