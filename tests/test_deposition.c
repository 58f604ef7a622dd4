/* Geometric deposition: hand-checkable cases, the lowest-position rule
 * against a brute-force search, and the validity (no overlap, every disk
 * supported) of a large polydisperse packing. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "rollcd/lab.h"

static const double PI = 3.14159265358979323846;

static double minimum_image(double delta, double width) {
    return delta - width * floor(delta / width + 0.5);
}

static double seconds_now(void) {
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct Packing {
    int count;
    double width;
    double *radii, *x, *y;
} Packing;

static bool packing_alloc(Packing *p, int count, double width) {
    p->count = count;
    p->width = width;
    p->radii = malloc((size_t)count * sizeof(double));
    p->x = malloc((size_t)count * sizeof(double));
    p->y = malloc((size_t)count * sizeof(double));
    return p->radii && p->x && p->y;
}

static void packing_free(Packing *p) {
    free(p->radii);
    free(p->x);
    free(p->y);
}

/* Radii drawn from the article's distribution, diameters in [0.6, 2.4]. */
static bool polydisperse_packing(Packing *p, uint64_t seed, int count, double width) {
    if (!packing_alloc(p, count, width)) {
        return false;
    }
    if (rcdSample_Diameters(seed, count, 0.6, 2.4, p->radii) != RCD_OK) {
        return false;
    }
    for (int k = 0; k < count; k++) {
        p->radii[k] *= 0.5;
    }
    return true;
}

static double mean_diameter(const Packing *p) {
    double sum = 0.0;
    for (int k = 0; k < p->count; k++) {
        sum += 2.0 * p->radii[k];
    }
    return sum / p->count;
}

static double solid_fraction(const Packing *p) {
    double area = 0.0, top = 0.0;
    for (int k = 0; k < p->count; k++) {
        area += PI * p->radii[k] * p->radii[k];
        top = fmax(top, p->y[k] + p->radii[k]);
    }
    return area / (p->width * top);
}

/* ---- brute-force reference for the lowest-position rule ------------------- */

static bool brute_is_free(const Packing *p, int placed, double px, double py, double radius) {
    for (int k = 0; k < placed; k++) {
        const double contact = (p->radii[k] + radius) * (1.0 - 1e-12);
        const double dy = p->y[k] - py;
        const double base = minimum_image(p->x[k] - px, p->width);
        for (int image = -1; image <= 1; image++) {
            const double dx = base + image * p->width;
            if (dx * dx + dy * dy < contact * contact) {
                return false;
            }
        }
    }
    return true;
}

/* The smallest centre height at which disk `placed` can rest on the bottom
 * or stably on two of the disks before it, found by trying every
 * candidate. */
static double brute_lowest_height(const Packing *p, int placed) {
    const double radius = p->radii[placed];
    if (placed == 0) {
        return radius;
    }
    double best = INFINITY;
    for (int k = 0; k < placed && best > radius; k++) {
        const double reach = p->radii[k] + radius;
        const double lift = p->y[k] - radius;
        const double q = reach * reach - lift * lift;
        if (q < 0.0) {
            continue;
        }
        for (int side = -1; side <= 1; side += 2) {
            if (brute_is_free(p, placed, p->x[k] + side * sqrt(q), radius, radius)) {
                best = radius;
            }
        }
    }
    for (int i = 0; i < placed; i++) {
        for (int j = 0; j < placed; j++) {
            const double dy = p->y[j] - p->y[i];
            const double base = minimum_image(p->x[j] - p->x[i], p->width);
            for (int image = -1; image <= 1; image++) {
                const double dx = base + image * p->width;
                if (!(dx > 0.0)) {
                    continue; /* each pair once, oriented left to right */
                }
                const double a = p->radii[i] + radius, b = p->radii[j] + radius;
                const double d = hypot(dx, dy);
                if (d > a + b) {
                    continue;
                }
                const double along = (d * d + a * a - b * b) / (2.0 * d);
                const double h2 = a * a - along * along;
                if (h2 < 0.0) {
                    continue;
                }
                const double across = sqrt(h2);
                const double px = (along * dx - across * dy) / d;
                const double py = p->y[i] + (along * dy + across * dx) / d;
                const double slack = 1e-12 * (a + b);
                if (px < -slack || px > dx + slack || py < radius * (1.0 - 1e-12) || py >= best) {
                    continue;
                }
                if (brute_is_free(p, placed, p->x[i] + px, py, radius)) {
                    best = py;
                }
            }
        }
    }
    return best;
}

static void check_lowest_positions(const Packing *p, const char *label) {
    int mismatches = 0;
    double worst = 0.0;
    for (int k = 0; k < p->count; k++) {
        const double expected = brute_lowest_height(p, k);
        const double error = fabs(p->y[k] - expected);
        worst = fmax(worst, error);
        if (!(error < 1e-9)) {
            if (mismatches < 5) {
                fprintf(stderr, "%s: disk %d at height %.15g, lowest valid %.15g\n", label, k,
                        p->y[k], expected);
            }
            mismatches++;
        }
    }
    CHECK(mismatches == 0);
    printf("%s: %d disks at the brute-force lowest height (worst difference %.2g)\n", label,
           p->count, worst);
}

/* ---- validity of a packing ------------------------------------------------ */

/* No overlap beyond 1e-6, inside the box, and every disk resting on the
 * bottom or touching two earlier disks with its centre between theirs. */
static void check_packing_is_valid(const Packing *p, const char *label) {
    const int n = p->count;
    double worst_overlap = 0.0;
    int outside = 0, unsupported = 0;
    for (int k = 0; k < n; k++) {
        if (!(p->x[k] >= 0.0 && p->x[k] < p->width) ||
            !(p->y[k] >= p->radii[k] * (1.0 - 1e-12))) {
            outside++;
        }
        bool left = false, right = false;
        bool on_floor = fabs(p->y[k] - p->radii[k]) < 1e-9;
        for (int m = 0; m < n; m++) {
            if (m == k) {
                continue;
            }
            const double dx = minimum_image(p->x[m] - p->x[k], p->width);
            const double dy = p->y[m] - p->y[k];
            const double gap = hypot(dx, dy) - p->radii[m] - p->radii[k];
            worst_overlap = fmax(worst_overlap, -gap);
            if (m < k && fabs(gap) < 1e-9) {
                left = left || dx <= 1e-9;
                right = right || dx >= -1e-9;
            }
        }
        /* Two distinct touching supports, one on each side; a single support
         * straight below would count on both sides, so require two. */
        int touching = 0;
        for (int m = 0; m < k && !on_floor; m++) {
            const double dx = minimum_image(p->x[m] - p->x[k], p->width);
            const double gap = hypot(dx, p->y[m] - p->y[k]) - p->radii[m] - p->radii[k];
            touching += fabs(gap) < 1e-9;
        }
        if (!on_floor && !(left && right && touching >= 2)) {
            if (unsupported < 5) {
                fprintf(stderr, "%s: disk %d at (%.6f, %.6f) is not supported\n", label, k,
                        p->x[k], p->y[k]);
            }
            unsupported++;
        }
    }
    CHECK(outside == 0);
    CHECK(unsupported == 0);
    CHECK(worst_overlap < 1e-6);
    printf("%s: worst overlap %.3g\n", label, worst_overlap);
}

/* ---- tests ---------------------------------------------------------------- */

static void test_invalid_arguments(void) {
    double r[2] = {0.5, 0.5}, x[2], y[2];
    CHECK(rcdDeposit_Disks(4.0, 0, r, x, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(0.0, 2, r, x, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(-4.0, 2, r, x, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(NAN, 2, r, x, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(INFINITY, 2, r, x, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(4.0, 2, NULL, x, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(4.0, 2, r, NULL, y) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(4.0, 2, r, x, NULL) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdDeposit_Disks(1.0, 2, r, x, y) == RCD_ERR_INVALID_ARGUMENT); /* 2R = L */
    double bad[2] = {0.5, 0.0};
    CHECK(rcdDeposit_Disks(4.0, 2, bad, x, y) == RCD_ERR_INVALID_ARGUMENT);
    bad[1] = NAN;
    CHECK(rcdDeposit_Disks(4.0, 2, bad, x, y) == RCD_ERR_INVALID_ARGUMENT);
    bad[1] = -0.5;
    CHECK(rcdDeposit_Disks(4.0, 2, bad, x, y) == RCD_ERR_INVALID_ARGUMENT);
}

/* Four unit disks fill the bottom of a box of width 4 exactly; the fifth
 * sits in a hollow of that row, at 1/2 + sqrt(3)/2. */
static void test_row_then_hollow(void) {
    double r[5] = {0.5, 0.5, 0.5, 0.5, 0.5}, x[5], y[5];
    CHECK_OK(rcdDeposit_Disks(4.0, 5, r, x, y));
    CHECK(x[0] == 0.0 && y[0] == 0.5);
    bool column_taken[4] = {false, false, false, false};
    for (int k = 0; k < 4; k++) {
        CHECK_REL(y[k], 0.5, 1e-12, 1.0);
        const double column = round(x[k]);
        CHECK(fabs(x[k] - column) < 1e-9);
        const int c = (int)column % 4;
        CHECK(!column_taken[c]);
        column_taken[c] = true;
    }
    CHECK_REL(y[4], 0.5 + sqrt(3.0) / 2.0, 1e-12, 1.0);
    CHECK(fabs(x[4] - floor(x[4]) - 0.5) < 1e-9);
}

/* A disk goes to the bottom as long as there is room there, small or not. */
static void test_bottom_fills_first(void) {
    double r[4] = {1.0, 1.0, 1.0, 0.3}, x[4], y[4];
    CHECK_OK(rcdDeposit_Disks(10.0, 4, r, x, y));
    for (int k = 0; k < 4; k++) {
        CHECK_REL(y[k], r[k], 1e-12, 1.0);
    }
    /* Width 6.1: three disks of diameter 2 leave a gap of 0.1, too narrow
     * for the fourth (diameter 0.6) on the bottom: it sits in a hollow. */
    CHECK_OK(rcdDeposit_Disks(6.1, 4, r, x, y));
    for (int k = 0; k < 3; k++) {
        CHECK_REL(y[k], 1.0, 1e-12, 1.0);
    }
    CHECK(y[3] > 0.3 + 1e-6);
}

/* Small disks that come after a large one bridging a gap go into the holes
 * left under and beside it: lower than the bridge, not on top. */
static void test_small_disks_fill_holes(void) {
    Packing p;
    CHECK(packing_alloc(&p, 6, 4.2));
    const double radii[6] = {1.0, 1.0, 1.0, 0.12, 0.12, 0.12};
    memcpy(p.radii, radii, sizeof radii);
    CHECK_OK(rcdDeposit_Disks(p.width, p.count, p.radii, p.x, p.y));
    /* The bridge takes the wider hollow, across the periodic boundary. */
    CHECK_REL(p.y[2], 1.0 + sqrt(4.0 - 2.2 * 2.2 / 4.0), 1e-12, 1.0);
    for (int k = 3; k < 6; k++) {
        CHECK(p.y[k] < p.y[2]);
    }
    check_lowest_positions(&p, "holes");
    check_packing_is_valid(&p, "holes");
    packing_free(&p);
}

static void test_lowest_position_matches_brute_force(void) {
    Packing p;
    CHECK(polydisperse_packing(&p, 11, 220, 12.0));
    CHECK_OK(rcdDeposit_Disks(p.width, p.count, p.radii, p.x, p.y));
    check_lowest_positions(&p, "polydisperse");
    check_packing_is_valid(&p, "polydisperse");
    packing_free(&p);

    /* Two sizes: exact fits and exactly touching third disks are common. */
    CHECK(packing_alloc(&p, 200, 9.3));
    for (int k = 0; k < p.count; k++) {
        p.radii[k] = (k * 7919 % 5 < 2) ? 0.35 : 0.5;
    }
    CHECK_OK(rcdDeposit_Disks(p.width, p.count, p.radii, p.x, p.y));
    check_lowest_positions(&p, "bidisperse");
    check_packing_is_valid(&p, "bidisperse");
    packing_free(&p);

    /* One size in a box that is not a multiple of it: a faulted crystal. */
    CHECK(packing_alloc(&p, 150, 7.3));
    for (int k = 0; k < p.count; k++) {
        p.radii[k] = 0.5;
    }
    CHECK_OK(rcdDeposit_Disks(p.width, p.count, p.radii, p.x, p.y));
    check_lowest_positions(&p, "monodisperse");
    check_packing_is_valid(&p, "monodisperse");
    packing_free(&p);
}

static void test_polydisperse_packing(void) {
    Packing p;
    CHECK(polydisperse_packing(&p, 2008, 2000, 40.0));
    CHECK_OK(rcdDeposit_Disks(p.width, p.count, p.radii, p.x, p.y));
    check_packing_is_valid(&p, "2000 disks");
    const double fraction = solid_fraction(&p);
    printf("2000 disks, L = 40: solid fraction %.4f\n", fraction);
    CHECK(fraction > 0.7 && fraction < 0.9);

    /* The same input gives the same packing. */
    Packing q;
    CHECK(packing_alloc(&q, p.count, p.width));
    memcpy(q.radii, p.radii, (size_t)p.count * sizeof(double));
    CHECK_OK(rcdDeposit_Disks(q.width, q.count, q.radii, q.x, q.y));
    CHECK(memcmp(p.x, q.x, (size_t)p.count * sizeof(double)) == 0);
    CHECK(memcmp(p.y, q.y, (size_t)p.count * sizeof(double)) == 0);
    packing_free(&q);
    packing_free(&p);
}

static void time_deposition(int count, double width_in_mean_diameters) {
    Packing p;
    CHECK(polydisperse_packing(&p, 7, count, 1.0));
    p.width = width_in_mean_diameters * mean_diameter(&p);
    const double start = seconds_now();
    CHECK_OK(rcdDeposit_Disks(p.width, p.count, p.radii, p.x, p.y));
    const double elapsed = seconds_now() - start;
    printf("%d disks, L = %.1f: %.3f s, solid fraction %.4f\n", count, p.width, elapsed,
           solid_fraction(&p));
    packing_free(&p);
}

int main(void) {
    test_invalid_arguments();
    test_row_then_hollow();
    test_bottom_fills_first();
    test_small_disks_fill_holes();
    test_lowest_position_matches_brute_force();
    test_polydisperse_packing();
    time_deposition(7500, 100.0);
    time_deposition(50000, 180.0);
    return check_report("test_deposition");
}
