/* The engine's contact problem exported in the W-form is the one its step
 * solved: on settled packings (with and without rolling resistance, rough
 * walls with mu = inf and the free top wall), rcdFrictionProblem_Solve on
 * the exported problem, with the engine's order and start, reproduces the
 * engine's NLGS iterates after a fixed number of sweeps and its converged
 * solution; the diagonal blocks are the engine's Delassus blocks; the file
 * round trip keeps the problem; the engine's converged solution solves the
 * exported problem (rollcd's and Siconos's residuals). */
#include "check.h"
#include "engine/world_internal.h"
#include "rollcd/lab.h"
#include "rollcd/problem.h"

#include <string.h>
#include <unistd.h>

/* The change tolerance of the converged comparison. */
#define CONVERGED 1e-7

static rcdWorld *settled_packing(int disks, double mu_s, double mu_r, double wall_mu_r, uint64_t seed) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = disks;
    pdef.seed = seed;
    /* Settled as before the lab's tighter settling default, so that the
     * packings (and the sweep counts they need) stay those this test was
     * written for: on one settled at 1e-5 the serial sweep at 1e-7 from zero
     * went round for 100,000 sweeps on the (0.8, 0.6) sample. */
    pdef.settle_tolerance = 0.0;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    /* The checks below follow the engine's sweep iterate by iterate with the
     * stored-problem solver, which sweeps in row order: the serial variant. */
    wdef.solver_variant = RCD_SOLVER_SERIAL;
    /* One solve per step: a closing round would solve a grown problem again
     * from the last iterate, and the step's sweeps would no longer be those
     * of the exported problem alone. */
    wdef.closing_rounds = 0;
    wdef.mu_s = mu_s;
    wdef.mu_r = mu_r;
    wdef.wall_mu_r = wall_mu_r;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    return world;
}

static double max_difference(const double *a, const double *b, int64_t n, double *scale) {
    double diff = 0.0, s = 0.0;
    for (int64_t i = 0; i < n; i++) {
        diff = fmax(diff, fabs(a[i] - b[i]));
        s = fmax(s, fabs(b[i]));
    }
    *scale = s;
    return diff;
}

/* Exports the last step and checks it against the engine's rows. */
static bool export_step(rcdWorld *world, int dimension, rcdFrictionProblem *p, double **solution) {
    const int nc = rcdWorld_GetContactCount(world);
    *solution = malloc((size_t)(3 * nc + 1) * sizeof **solution);
    rcdProblemExportDef def = rcdDefaultProblemExportDef();
    rcdProblemExportReport rep;
    const rcdStatus s = rcdWorld_GetContactProblem(world, &def, p, *solution, &rep);
    CHECK_OK(s);
    if (s != RCD_OK) return false;
    CHECK(p->dimension == dimension);
    CHECK(p->contact_count == nc && rep.contact_count == nc);
    CHECK(rep.wall_contact_count > 0);
    CHECK(rep.mu_stand_in >= 10.0); /* rough walls */
    CHECK_OK(rcdFrictionProblem_Validate(p));
    const int d = p->dimension;
    int top_couplings = 0, top_contacts = 0;
    for (int c = 0; c < nc; c++) {
        const rcdContactRow *row = &world->rows[c];
        const double *W = rcdBlockMatrix_Find(&p->W, c, c);
        CHECK(W != NULL);
        if (!W) continue;
        const double scale = row->w_tt;
        CHECK(fabs(W[0] - row->w_nn) <= 1e-12 * scale);
        CHECK(fabs(W[d + 1] - row->w_tt) <= 1e-12 * scale);
        CHECK(fabs(W[1]) <= 1e-12 * scale && fabs(W[d]) <= 1e-12 * scale);
        if (d == 3) {
            CHECK(fabs(W[5] - row->w_tm) <= 1e-12 * scale && fabs(W[7] - row->w_tm) <= 1e-12 * scale);
            CHECK(fabs(W[8] - row->w_mm) <= 1e-12 * scale * row->w_mm / row->w_tt + 1e-12 * row->w_mm);
            CHECK(fabs(p->mu_r[c] - (isinf(row->mu_r) ? p->mu_r[c] : row->mu_r * row->lever)) <= 1e-15);
        }
        CHECK(isinf(row->mu_s) ? p->mu[c] == rep.mu_stand_in : p->mu[c] == row->mu_s);
        /* Two contacts on the top wall are coupled through its vertical
         * motion: W_nn between them is the wall's inverse mass. */
        if (row->j == BODY_TOP_WALL) {
            top_contacts++;
            for (int e = c + 1; e < nc; e++) {
                if (world->rows[e].j != BODY_TOP_WALL) continue;
                const double *B = rcdBlockMatrix_Find(&p->W, c, e);
                CHECK(B && fabs(B[0] - world->top_inv_mass) <= 1e-15 * world->top_inv_mass + 1e-300);
                top_couplings++;
                break;
            }
        }
    }
    CHECK(top_contacts > 0);
    if (top_contacts > 1) CHECK(top_couplings > 0);
    return true;
}

static void check_packing(int disks, double mu_s, double mu_r, double wall_mu_r, int dimension, uint64_t seed) {
    rcdWorld *world = settled_packing(disks, mu_s, mu_r, wall_mu_r, seed);
    if (!world) return;

    /* 1. A fixed number of sweeps from zero: the same iterate. The
     * tolerance is so small that only an exact fixed point stops early. */
    const int sweeps = 300;
    CHECK_OK(rcdWorld_SetSolverSettings(world, 1e-300, sweeps, false));
    rcdStepStats st;
    CHECK_OK(rcdWorld_Step(world, &st));
    rcdFrictionProblem p;
    double *engine = NULL;
    if (export_step(world, dimension, &p, &engine)) {
        const int64_t n = (int64_t)p.dimension * p.contact_count;
        double *r = calloc((size_t)n + 1, sizeof *r), *u = calloc((size_t)n + 1, sizeof *u);
        rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
        o.stop = RCD_STOP_CHANGE;
        o.tolerance = 1e-300;
        o.max_sweeps = sweeps;
        rcdProblemSolveReport rep;
        CHECK_OK(rcdFrictionProblem_Solve(&p, &o, r, u, &rep));
        CHECK(rep.sweeps == st.sweeps);
        double scale;
        const double diff = max_difference(r, engine, n, &scale);
        printf("%d disks, dimension %d, %d contacts: after %d sweeps |r - r_engine| = %.2e (|r| %.2e)\n", disks,
               p.dimension, p.contact_count, rep.sweeps, diff, scale);
        CHECK(diff <= 1e-10 * scale);

        /* The file keeps the problem exactly. */
        char path[256], message[512];
        snprintf(path, sizeof path, "/tmp/rollcd_export_%ld.dat", (long)getpid());
        CHECK_OK(rcdFrictionProblem_Write(path, &p, RCD_STORAGE_SPARSE_BLOCK, message, sizeof message));
        rcdFrictionProblem back;
        CHECK_OK(rcdFrictionProblem_Read(path, &back, message, sizeof message));
        CHECK(back.contact_count == p.contact_count &&
              rcdBlockMatrix_BlockCount(&back.W) == rcdBlockMatrix_BlockCount(&p.W));
        CHECK(memcmp(back.W.values, p.W.values, (size_t)rcdBlockMatrix_BlockCount(&p.W) * p.dimension * p.dimension *
                                                    sizeof(double)) == 0);
        CHECK(memcmp(back.q, p.q, (size_t)n * sizeof(double)) == 0);
        rcdFrictionProblem_Free(&back);
        unlink(path);
        free(r);
        free(u);
    }
    rcdFrictionProblem_Free(&p);
    free(engine);

    /* 2. Converged: the engine's solution and rollcd's agree, and the
     * engine's solution solves the exported problem in Siconos's measure. */
    CHECK_OK(rcdWorld_SetSolverSettings(world, CONVERGED, 100000, false));
    CHECK_OK(rcdWorld_Step(world, &st));
    CHECK(st.converged);
    if (export_step(world, dimension, &p, &engine)) {
        const int64_t n = (int64_t)p.dimension * p.contact_count;
        double *r = calloc((size_t)n + 1, sizeof *r), *u = calloc((size_t)n + 1, sizeof *u);
        rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
        o.stop = RCD_STOP_CHANGE;
        o.tolerance = CONVERGED;
        o.max_sweeps = 100000;
        rcdProblemSolveReport rep;
        CHECK_OK(rcdFrictionProblem_Solve(&p, &o, r, u, &rep));
        CHECK(rep.converged);
        /* Without torques both change measures are the same sum. */
        if (p.dimension == 2) CHECK(rep.sweeps == st.sweeps);
        double scale;
        const double diff = max_difference(r, engine, n, &scale);
        rcdFrictionProblem_Velocity(&p, engine, u);
        const double engine_error = rcdFrictionProblem_SiconosError(&p, engine, u);
        const double engine_map = rcdFrictionProblem_NaturalMapResidual(&p, engine, u);
        printf("  converged (change %g): engine %d sweeps, rollcd %d; |r - r_engine| = %.2e; engine's solution: "
               "Siconos error %.2e, natural map %.2e (engine's own residual %.2e)\n",
               CONVERGED, st.sweeps, rep.sweeps, diff, engine_error, engine_map, st.residual);
        CHECK(diff <= 1e-6 * scale);
        CHECK(engine_map <= 10 * CONVERGED);
        /* Siconos's error weighs the tangential velocity of wall contacts
         * with the stand-in mu (10 times the largest |r_t| / r_n there), so
         * with rough walls it is far larger than the natural map. */
        CHECK(engine_error <= (p.dimension == 2 ? 10 * CONVERGED : 1e-3));
        free(r);
        free(u);
    }
    rcdFrictionProblem_Free(&p);
    free(engine);
    rcdWorld_Destroy(world);
}

static void check_refusals(void) {
    rcdWorldDef def = rcdDefaultWorldDef();
    def.mu_r = 0.1;
    rcdWorld *world;
    CHECK_OK(rcdWorld_Create(&def, &world));
    rcdFrictionProblem p;
    /* Before the first step there is no problem to export. */
    CHECK(rcdWorld_GetContactProblem(world, NULL, &p, NULL, NULL) == RCD_ERR_STATE);
    rcdDiskDef disk = rcdDefaultDiskDef();
    disk.x = 5.0;
    disk.y = 0.5;
    CHECK_OK(rcdWorld_AddDisk(world, &disk, NULL));
    CHECK_OK(rcdWorld_Step(world, NULL));
    /* Rolling resistance present: a 2D export would not be the same problem. */
    rcdProblemExportDef d2 = rcdDefaultProblemExportDef();
    d2.dimension = 2;
    CHECK(rcdWorld_GetContactProblem(world, &d2, &p, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
    d2.dimension = 4;
    CHECK(rcdWorld_GetContactProblem(world, &d2, &p, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
    d2.dimension = 3;
    d2.infinite_mu = -1.0;
    CHECK(rcdWorld_GetContactProblem(world, &d2, &p, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
    /* A disk on the floor under zero gravity: one enforced contact. */
    d2.infinite_mu = 7.0;
    CHECK_OK(rcdWorld_GetContactProblem(world, &d2, &p, NULL, NULL));
    CHECK(p.dimension == 3 && p.contact_count == rcdWorld_GetContactCount(world));
    if (p.contact_count > 0) CHECK(p.mu[0] == 7.0);
    rcdFrictionProblem_Free(&p);
    rcdWorld_Destroy(world);
}

int main(void) {
    check_refusals();
    /* No rolling resistance anywhere (walls too): the 2D problem. */
    check_packing(60, 0.4, 0.0, 0.0, 2, 3);
    /* Rolling resistance and rough walls: the rolling problem. */
    check_packing(60, 0.4, 0.1, INFINITY, 3, 5);
    check_packing(100, 0.8, 0.6, INFINITY, 3, 7);
    return check_report("test_problem_export");
}
