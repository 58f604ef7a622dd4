/* Running means with batch-means standard errors, and the averaging of
 * snapshot measures. */
#include <stdbool.h>
#include <stdint.h>

#include "check.h"
#include "lab/random.h"
#include "rollcd/analysis.h"

/* The project's generator, one stream per test program. */
static double uniform(void) {
    static rcdRandom rng;
    static bool seeded = false;
    if (!seeded) {
        rcdRandom_Seed(&rng, 4242);
        seeded = true;
    }
    return rcdRandom_Uniform(&rng);
}

/* Fewer values than the batch capacity: every batch is one value and the
 * estimate is the textbook s / sqrt(n). */
static void independent_estimator(void) {
    rcdRunningMean r;
    rcdRunningMean_Init(&r);
    rcdMeanEstimate e = rcdRunningMean_Estimate(&r);
    CHECK(e.count == 0 && e.mean == 0.0 && !e.error_defined);
    const double v[5] = {1.0, 2.0, 4.0, 8.0, 5.0};
    for (int k = 0; k < 5; k++) CHECK_OK(rcdRunningMean_Add(&r, v[k]));
    e = rcdRunningMean_Estimate(&r);
    CHECK(e.count == 5 && e.batch_size == 1 && e.batch_count == 5 && e.error_defined);
    CHECK_REL(e.mean, 4.0, 1e-15, 0.0);
    /* Squares about 4: 9 + 4 + 0 + 16 + 1 = 30; s^2 = 30 / 4. */
    CHECK_REL(e.standard_error, sqrt(30.0 / 4.0 / 5.0), 1e-14, 0.0);
    CHECK(rcdRunningMean_Add(&r, NAN) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdRunningMean_Add(&r, INFINITY) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdRunningMean_Estimate(&r).count == 5);
    rcdRunningMean one;
    rcdRunningMean_Init(&one);
    CHECK_OK(rcdRunningMean_Add(&one, 3.0));
    e = rcdRunningMean_Estimate(&one);
    CHECK(e.mean == 3.0 && !e.error_defined && e.standard_error == 0.0);
}

/* After merging, the batches are the consecutive blocks of batch_size
 * values from the start; recompute them directly. */
static void batches_match_blocks(int n) {
    static double v[5000];
    rcdRunningMean r;
    rcdRunningMean_Init(&r);
    double sum = 0.0;
    for (int k = 0; k < n; k++) {
        v[k] = uniform() + 0.001 * k;
        sum += v[k];
        CHECK_OK(rcdRunningMean_Add(&r, v[k]));
    }
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&r);
    CHECK_REL(e.mean, sum / n, 1e-13, 0.0);
    const int64_t b = e.batch_size;
    CHECK((b & (b - 1)) == 0);
    CHECK(e.batch_count == (int)(n / b));
    if (n > RCD_BATCH_CAPACITY) CHECK(e.batch_count >= RCD_BATCH_CAPACITY / 2 && e.batch_count <= RCD_BATCH_CAPACITY);
    double means[RCD_BATCH_CAPACITY], grand = 0.0;
    for (int m = 0; m < e.batch_count; m++) {
        means[m] = 0.0;
        for (int64_t k = m * b; k < (m + 1) * b; k++) means[m] += v[k];
        means[m] /= (double)b;
        grand += means[m];
    }
    grand /= e.batch_count;
    double squares = 0.0;
    for (int m = 0; m < e.batch_count; m++) squares += (means[m] - grand) * (means[m] - grand);
    CHECK_REL(e.standard_error, sqrt(squares / (e.batch_count - 1) / e.batch_count), 1e-10, 0.0);
}

/* A strongly correlated AR(1) series (phi = 0.9): the naive error
 * underestimates by sqrt((1 + phi) / (1 - phi)) = 4.4; batches of several
 * hundred values see the true one. */
static void correlated_series(void) {
    rcdRunningMean r;
    rcdRunningMean_Init(&r);
    const int n = 40000;
    double x = 0.0, sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < n; k++) {
        x = 0.9 * x + (uniform() - 0.5);
        sum += x, sum2 += x * x;
        CHECK_OK(rcdRunningMean_Add(&r, x));
    }
    const double variance = (sum2 - sum * sum / n) / (n - 1);
    const double naive = sqrt(variance / n);
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&r);
    CHECK(e.batch_size >= 1024);
    printf("AR(1): naive %.4g, batch means %.4g (ratio %.2f)\n", naive, e.standard_error, e.standard_error / naive);
    CHECK(e.standard_error > 2.0 * naive);
}

static void measure_averages(void) {
    rcdMeasureAverages avg;
    rcdMeasureAverages_Init(&avg);
    rcdSnapshotMeasures m = {0};
    m.stress_defined = true;
    m.mu_star = 0.2;
    m.network.disk_count = 10;
    m.network.contact_count = 12;
    m.network.load_carrying_count = 5;
    m.k_defined = false;
    CHECK_OK(rcdMeasureAverages_Add(&avg, &m));
    m.mu_star = 0.4;
    m.k_defined = true;
    m.k = 0.5;
    CHECK_OK(rcdMeasureAverages_Add(&avg, &m));
    rcdMeanEstimate e = rcdMeasureAverages_Get(&avg, RCD_MEASURE_MU_STAR);
    CHECK(e.count == 2);
    CHECK_REL(e.mean, 0.3, 1e-15, 0.0);
    e = rcdMeasureAverages_Get(&avg, RCD_MEASURE_K);
    CHECK(e.count == 1 && e.mean == 0.5); /* the undefined k was skipped */
    e = rcdMeasureAverages_Get(&avg, RCD_MEASURE_WALL_RATIO);
    CHECK(e.count == 0);
    e = rcdMeasureAverages_Get(&avg, RCD_MEASURE_LOAD_CARRYING_FRACTION);
    CHECK(e.count == 2 && e.mean == 0.5);
    CHECK(avg.snapshot_count == 2);
    m.mu_star = NAN; /* a corrupt snapshot changes nothing */
    CHECK(rcdMeasureAverages_Add(&avg, &m) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(avg.snapshot_count == 2 && rcdMeasureAverages_Get(&avg, RCD_MEASURE_K).count == 1);
    for (int id = 0; id < RCD_MEASURE_COUNT; id++) CHECK(rcdMeasure_Name((rcdMeasureId)id) != NULL);
    CHECK(rcdMeasure_Name(RCD_MEASURE_COUNT) == NULL);
}

int main(void) {
    independent_estimator();
    batches_match_blocks(7);
    batches_match_blocks(33);
    batches_match_blocks(64);
    batches_match_blocks(1000);
    batches_match_blocks(4999);
    correlated_series();
    measure_averages();
    return check_report("test_analysis_average");
}
