/* The diameter sampler: bounds, equal solid area per diameter interval
 * (number density proportional to d^-2), determinism and argument checks. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rollcd/lab.h"

enum { SAMPLE_COUNT = 200000, BIN_COUNT = 10 };

static const double D_MIN = 0.6;
static const double D_MAX = 2.4;

/* Moments of d^2 and d^4 restricted to [lo, hi) under the density
 * d^-2 / norm: the per-sample mean and variance of that bin's area. */
static void bin_area_moments(double lo, double hi, double norm, double *mean, double *variance) {
    *mean = (hi - lo) / norm;
    *variance = (hi * hi * hi - lo * lo * lo) / (3.0 * norm) - *mean * *mean;
}

static void test_area_is_uniform_over_diameter_bins(void) {
    double *d = malloc(SAMPLE_COUNT * sizeof(double));
    CHECK(d != NULL);
    if (d == NULL) {
        return;
    }
    CHECK_OK(rcdSample_Diameters(12345, SAMPLE_COUNT, D_MIN, D_MAX, d));

    int out_of_bounds = 0;
    double area[BIN_COUNT] = {0};
    long number[BIN_COUNT] = {0};
    double sum_d = 0.0;
    const double width = (D_MAX - D_MIN) / BIN_COUNT;
    for (int k = 0; k < SAMPLE_COUNT; k++) {
        if (!(d[k] >= D_MIN && d[k] <= D_MAX)) {
            out_of_bounds++;
            continue;
        }
        int bin = (int)((d[k] - D_MIN) / width);
        if (bin >= BIN_COUNT) {
            bin = BIN_COUNT - 1;
        }
        area[bin] += d[k] * d[k];
        number[bin]++;
        sum_d += d[k];
    }
    CHECK(out_of_bounds == 0);

    const double norm = 1.0 / D_MIN - 1.0 / D_MAX;
    double worst_area_z = 0.0, worst_number_z = 0.0;
    for (int b = 0; b < BIN_COUNT; b++) {
        const double lo = D_MIN + b * width;
        const double hi = lo + width;
        double mean, variance;
        bin_area_moments(lo, hi, norm, &mean, &variance);
        const double area_z = (area[b] - SAMPLE_COUNT * mean) / sqrt(SAMPLE_COUNT * variance);
        const double p = (1.0 / lo - 1.0 / hi) / norm;
        const double number_z =
            (number[b] - SAMPLE_COUNT * p) / sqrt(SAMPLE_COUNT * p * (1.0 - p));
        worst_area_z = fmax(worst_area_z, fabs(area_z));
        worst_number_z = fmax(worst_number_z, fabs(number_z));
        CHECK(fabs(area_z) < 4.0);
        CHECK(fabs(number_z) < 4.0);
    }
    /* Every bin holds the same expected area, so the shares are all 1/10. */
    double total_area = 0.0;
    for (int b = 0; b < BIN_COUNT; b++) {
        total_area += area[b];
    }
    for (int b = 0; b < BIN_COUNT; b++) {
        CHECK_REL(area[b] / total_area, 1.0 / BIN_COUNT, 0.05, 0.0);
    }

    const double mean_d = log(D_MAX / D_MIN) / norm;
    const double mean_d2 = (D_MAX - D_MIN) / norm;
    const double sd_mean = sqrt((mean_d2 - mean_d * mean_d) / SAMPLE_COUNT);
    const double measured_mean = sum_d / SAMPLE_COUNT;
    CHECK(fabs(measured_mean - mean_d) < 4.0 * sd_mean);
    printf("mean diameter %.5f (expected %.5f); worst |z| area %.2f, number %.2f\n",
           measured_mean, mean_d, worst_area_z, worst_number_z);
    free(d);
}

static void test_deterministic_for_a_seed(void) {
    enum { N = 1000 };
    double a[N], b[N], c[N];
    CHECK_OK(rcdSample_Diameters(7, N, D_MIN, D_MAX, a));
    CHECK_OK(rcdSample_Diameters(7, N, D_MIN, D_MAX, b));
    CHECK_OK(rcdSample_Diameters(8, N, D_MIN, D_MAX, c));
    CHECK(memcmp(a, b, sizeof a) == 0);
    int differing = 0;
    for (int k = 0; k < N; k++) {
        differing += a[k] != c[k];
    }
    CHECK(differing > N - 5);
}

static void test_monodisperse(void) {
    double d[16];
    CHECK_OK(rcdSample_Diameters(3, 16, 1.0, 1.0, d));
    for (int k = 0; k < 16; k++) {
        CHECK(d[k] == 1.0);
    }
}

static void test_invalid_arguments(void) {
    double d[4];
    CHECK(rcdSample_Diameters(1, 0, D_MIN, D_MAX, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, -3, D_MIN, D_MAX, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, 0.0, D_MAX, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, -1.0, D_MAX, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, D_MAX, D_MIN, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, NAN, D_MAX, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, D_MIN, NAN, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, D_MIN, INFINITY, d) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSample_Diameters(1, 4, D_MIN, D_MAX, NULL) == RCD_ERR_INVALID_ARGUMENT);
}

int main(void) {
    test_area_is_uniform_over_diameter_bins();
    test_deterministic_for_a_seed();
    test_monodisperse();
    test_invalid_arguments();
    return check_report("test_size_distribution");
}
