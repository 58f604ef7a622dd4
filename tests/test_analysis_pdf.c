/* Pooled force PDFs: normalisation, binning, and recovery of alpha and beta
 * from samples of a known piecewise density. */
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "rollcd/analysis.h"

static uint64_t rng_state = 2008;
static double uniform_open(void) { /* (0, 1] */
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 1.0) * 0x1.0p-53;
}

/* P(x) = A x^-alpha on (0, 1), A e^(beta (1 - x)) above: continuous at 1,
 * with mass 1/(1 - alpha) below and 1/beta above (over A). Its mean is 1
 * exactly when beta^2 = (1 - alpha)(2 - alpha), so that the pooled mean
 * puts the kink at x = 1 as in Eq. (14). Sampled by inverting each part. */
static double beta_for_unit_mean(double alpha) { return sqrt((1.0 - alpha) * (2.0 - alpha)); }

static double sample_piecewise(double alpha, double beta) {
    const double below = 1.0 / (1.0 - alpha), above = 1.0 / beta;
    if (uniform_open() * (below + above) < below) return pow(uniform_open(), 1.0 / (1.0 - alpha));
    return 1.0 - log(uniform_open()) / beta;
}

static rcdDiskState disks[2] = {{.x = 1.0, .y = 1.0, .radius = 0.5}, {.x = 2.0, .y = 1.0, .radius = 0.5}};

/* Frames of many contacts between the same two disks: only the force
 * values matter to the pool. Scales show the normalisation by the mean. */
static void fill_pool(rcdForcePool *pool, const double alpha[3], int frames, int per_frame) {
    rcdContactData *c = calloc((size_t)per_frame + 1, sizeof *c);
    if (!c) return;
    for (int f = 0; f < frames; f++) {
        for (int k = 0; k < per_frame; k++) {
            c[k] = (rcdContactData){.body_i = 0, .body_j = 1, .normal_x = 1.0, .normal_y = 0.0};
            c[k].normal_force = 3.7 * sample_piecewise(alpha[0], beta_for_unit_mean(alpha[0]));
            c[k].tangential_force = (k % 2 ? -0.4 : 0.4) * sample_piecewise(alpha[1], beta_for_unit_mean(alpha[1]));
            c[k].rolling_torque = (k % 3 ? 0.05 : -0.05) * sample_piecewise(alpha[2], beta_for_unit_mean(alpha[2]));
        }
        /* One wall contact per frame, left out of the pool by default. */
        c[per_frame] = (rcdContactData){.body_i = RCD_BOTTOM_WALL, .body_j = 0, .normal_y = 1.0,
                                        .normal_force = 1e6, .tangential_force = 1e6};
        const rcdFrame frame = {.disks = disks, .disk_count = 2, .contacts = c, .contact_count = per_frame + 1,
                                .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 3.0};
        CHECK_OK(rcdForcePool_AddFrame(pool, &frame));
    }
    free(c);
}

static void recovers_alpha_and_beta(void) {
    /* The article's S1 normal forces (alpha ~ -0.17), S2 tangential forces
     * (0.52) and S2 torques (0.66). */
    const double alpha[3] = {-0.17, 0.52, 0.66};
    rcdForcePool pool;
    rcdForcePool_Init(&pool, NULL);
    fill_pool(&pool, alpha, 10, 30000);
    CHECK(pool.count == 300000);

    const rcdPdfDef def = rcdDefaultPdfDef();
    const int bins = rcdPdfDef_BinCount(&def);
    CHECK(bins == 41);
    double edges[64], density[64];
    int64_t counts[64];
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++) {
        rcdPdf pdf;
        CHECK_OK(rcdForcePool_Pdf(&pool, (rcdForceQuantity)q, &def, edges, density, counts, &pdf));
        CHECK(pdf.bin_count == bins && pdf.sample_count == 300000 && pdf.overflow_count == 0);
        double integral = 0.0;
        int64_t total = 0;
        for (int b = 0; b < bins; b++) {
            CHECK(edges[b + 1] > edges[b]);
            integral += density[b] * (edges[b + 1] - edges[b]);
            total += counts[b];
        }
        CHECK_REL(integral, 1.0, 1e-12, 0.0);
        CHECK(total == pdf.sample_count);
        CHECK(edges[0] == 0.0 && edges[1] == def.x_min && edges[1 + def.low_bin_count] == 1.0);
        CHECK(edges[bins] == pdf.x_max);
        CHECK(pdf.alpha_defined && pdf.beta_defined);
        const double beta = beta_for_unit_mean(alpha[q]);
        printf("quantity %d: alpha %.4f (%.4f), beta %.4f (%.4f)\n", q, pdf.alpha, alpha[q], pdf.beta, beta);
        CHECK(fabs(pdf.alpha - alpha[q]) < 0.01);
        CHECK_REL(pdf.beta, beta, 0.02, 0.0);
    }

    /* A fixed upper edge below the largest sample: the overflow is
     * counted, and the densities integrate to the rest. */
    rcdPdfDef capped = def;
    capped.x_max = 3.0;
    rcdPdf pdf;
    CHECK_OK(rcdForcePool_Pdf(&pool, RCD_QUANTITY_NORMAL, &capped, edges, density, NULL, &pdf));
    CHECK(pdf.overflow_count > 0 && pdf.x_max == 3.0);
    double integral = 0.0;
    for (int b = 0; b < bins; b++) integral += density[b] * (edges[b + 1] - edges[b]);
    CHECK_REL(integral, 1.0 - (double)pdf.overflow_count / pdf.sample_count, 1e-12, 0.0);
    rcdForcePool_Destroy(&pool);
    CHECK(pool.count == 0 && pool.values[0] == NULL);
}

/* Values at bin edges land in the bin they open; mu_r = 0 torques (all 0)
 * have no PDF; wall contacts join only when asked. */
static void edges_and_degenerate_pools(void) {
    rcdContactData c[4] = {
        {.body_i = 0, .body_j = 1, .normal_x = 1.0, .normal_force = 0.5},
        {.body_i = 0, .body_j = 1, .normal_x = 1.0, .normal_force = 1.0},
        {.body_i = 0, .body_j = 1, .normal_x = 1.0, .normal_force = 1.5},
        {.body_i = 0, .body_j = RCD_TOP_WALL, .normal_y = 1.0, .normal_force = 0.0, .tangential_force = 9.0},
    };
    const rcdFrame frame = {.disks = disks, .disk_count = 2, .contacts = c, .contact_count = 4,
                            .box_width = 10.0, .bottom_wall_y = 0.0, .top_wall_y = 3.0};
    rcdForcePool pool;
    rcdForcePoolDef pool_def = rcdDefaultForcePoolDef();
    pool_def.include_wall_contacts = true;
    rcdForcePool_Init(&pool, &pool_def);
    CHECK_OK(rcdForcePool_AddFrame(&pool, &frame));
    CHECK(pool.count == 3); /* the wall contact carries no normal force */
    rcdPdfDef def = {.low_bin_count = 1, .high_bin_count = 2, .x_min = 0.5, .x_max = 0.0};
    double edges[5], density[4];
    int64_t counts[4];
    rcdPdf pdf;
    CHECK_OK(rcdForcePool_Pdf(&pool, RCD_QUANTITY_NORMAL, &def, edges, density, counts, &pdf));
    /* Mean 1: x = 0.5, 1, 1.5; bins [0, .5) [.5, 1) [1, 1.25) [1.25, 1.5]. */
    CHECK(pdf.mean == 1.0 && pdf.x_max == 1.5);
    CHECK(counts[0] == 0 && counts[1] == 1 && counts[2] == 1 && counts[3] == 1);
    CHECK(!pdf.alpha_defined); /* a single log bin */
    CHECK(pdf.beta_defined);
    CHECK(rcdForcePool_Pdf(&pool, RCD_QUANTITY_TORQUE, &def, edges, density, counts, &pdf) == RCD_ERR_STATE);
    def.x_min = 1.0;
    CHECK(rcdPdfDef_BinCount(&def) == 0);
    CHECK(rcdForcePool_Pdf(&pool, RCD_QUANTITY_NORMAL, &def, edges, density, counts, &pdf) ==
          RCD_ERR_INVALID_ARGUMENT);
    rcdForcePool_Destroy(&pool);
    CHECK(rcdForcePool_Pdf(&pool, RCD_QUANTITY_NORMAL, &def, edges, density, counts, &pdf) != RCD_OK);
}

int main(void) {
    recovers_alpha_and_beta();
    edges_and_degenerate_pools();
    return check_report("test_analysis_pdf");
}
