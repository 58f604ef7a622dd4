/* The displacement profile across the cell. */
#include "check.h"
#include "rollcd/analysis.h"

enum { DISKS = 400, BINS = 10 };

/* Walls at y = 1 and 21: eta = (y - 1) / 20. Disks at eta = (k + 0.5) /
 * DISKS, so each of the 10 slabs holds 40 of them, symmetric about its
 * centre. */
static rcdDiskState disks[DISKS];
static double displacement[DISKS];

static rcdFrame setup(void) {
    for (int k = 0; k < DISKS; k++)
        disks[k] = (rcdDiskState){.x = 0.37 * k, .y = 1.0 + 20.0 * (k + 0.5) / DISKS, .radius = 0.3};
    return (rcdFrame){.disks = disks, .disk_count = DISKS, .box_width = 12.0, .bottom_wall_y = 1.0,
                      .top_wall_y = 21.0};
}

static void linear_field(void) {
    const rcdFrame frame = setup();
    const double wall = 7.5; /* the top wall's displacement; the bottom's is 0 */
    for (int k = 0; k < DISKS; k++) displacement[k] = wall * (disks[k].y - 1.0) / 20.0;
    rcdProfileBin bins[BINS];
    CHECK_OK(rcdAnalysis_DisplacementProfile(&frame, displacement, wall, BINS, bins));
    for (int b = 0; b < BINS; b++) {
        CHECK(bins[b].count == DISKS / BINS);
        CHECK_REL(bins[b].position_lower, (double)b / BINS, 1e-15, 1e-15);
        CHECK_REL(bins[b].mean_position, (b + 0.5) / BINS, 1e-12, 0.0);
        /* Linear: <x>/x_wall equals eta, the slab centre. */
        CHECK_REL(bins[b].displacement_ratio, (b + 0.5) / BINS, 1e-12, 0.0);
        if (b > 0)
            CHECK_REL(bins[b].displacement_ratio - bins[b - 1].displacement_ratio, 1.0 / BINS, 1e-10, 0.0);
    }
}

/* A plug (all disks moved with the wall) is flat at 1; a sheared band in
 * the lower half only shows as a kink; empty slabs report count 0. */
static void other_fields(void) {
    const rcdFrame frame = setup();
    rcdProfileBin bins[BINS];
    for (int k = 0; k < DISKS; k++) displacement[k] = -2.0;
    CHECK_OK(rcdAnalysis_DisplacementProfile(&frame, displacement, -2.0, BINS, bins));
    for (int b = 0; b < BINS; b++) CHECK_REL(bins[b].displacement_ratio, 1.0, 1e-15, 0.0);
    for (int k = 0; k < DISKS; k++) {
        const double eta = (disks[k].y - 1.0) / 20.0;
        displacement[k] = eta < 0.5 ? 2.0 * eta : 1.0;
    }
    CHECK_OK(rcdAnalysis_DisplacementProfile(&frame, displacement, 1.0, BINS, bins));
    CHECK_REL(bins[2].displacement_ratio, 0.5, 1e-12, 0.0);
    CHECK_REL(bins[7].displacement_ratio, 1.0, 1e-15, 0.0);

    /* The lowest 20 disks only (eta < 0.05) in 40 slabs of 0.025: two
     * slabs of 10, the rest empty. */
    rcdFrame low = frame;
    low.disk_count = 20;
    rcdProfileBin fine[40];
    CHECK_OK(rcdAnalysis_DisplacementProfile(&low, displacement, 1.0, 40, fine));
    CHECK(fine[0].count == 10 && fine[1].count == 10);
    for (int b = 2; b < 40; b++) CHECK(fine[b].count == 0 && fine[b].displacement_ratio == 0.0);
    CHECK(rcdAnalysis_DisplacementProfile(&frame, displacement, 0.0, BINS, bins) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdAnalysis_DisplacementProfile(&frame, NULL, 1.0, BINS, bins) == RCD_ERR_INVALID_ARGUMENT);
}

int main(void) {
    linear_field();
    other_fields();
    return check_report("test_analysis_profile");
}
