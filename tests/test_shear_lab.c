/* The in-memory shear test (rcdShearLab): a row per measurement with the
 * series' columns, rows that follow the protocol (strain growing by the
 * sample strain, the same steps as the world's counters), a summary whose
 * measures are the measurement's averages, one run per lab, a callback
 * that stops it, and definitions refused. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "rollcd/experiment.h"

typedef struct Rows {
    int count, stop_after;
    double strain[256], mu_star[256], sweeps[256];
} Rows;

static int collect(const rcdWorld *world, const double *row, void *user) {
    Rows *rows = user;
    CHECK(world != NULL);
    if (rows->count < 256) {
        rows->strain[rows->count] = row[0];
        rows->mu_star[rows->count] = row[2];
        rows->sweeps[rows->count] = row[8];
    }
    rows->count++;
    return rows->stop_after > 0 && rows->count >= rows->stop_after;
}

static rcdShearLabDef small_def(void) {
    rcdShearLabDef def = rcdDefaultShearLabDef();
    def.packing.disk_count = 80;
    def.packing.seed = 3;
    def.world.mu_s = 0.4;
    def.world.mu_r = 0.1;
    def.shear.inertial_number = 5e-3;
    def.shear.strain = 0.06;
    def.sample_strain = 0.005;
    def.pdf_strain = 0.01;
    return def;
}

static double summary_value(const rcdSummaryValue *values, int count, const char *name) {
    for (int k = 0; k < count; k++)
        if (strcmp(values[k].name, name) == 0) return values[k].value;
    return NAN;
}

static void test_run_and_summary(void) {
    const rcdShearLabDef def = small_def();
    rcdShearLab *lab = NULL;
    CHECK_OK(rcdShearLab_Create(&def, &lab));
    if (!lab) return;
    CHECK(rcdShearLab_GetSummary(lab, NULL, 0) == 0);
    CHECK(rcdShearLab_GetResults(lab) == NULL);
    Rows rows = {0};
    CHECK_OK(rcdShearLab_Run(lab, collect, &rows));
    /* A row every sample strain, and the last step's. */
    CHECK(rows.count >= 11 && rows.count <= 14);
    for (int k = 1; k < rows.count && k < 256; k++) {
        CHECK(rows.strain[k] > rows.strain[k - 1]);
        CHECK(rows.sweeps[k] >= 1.0);
        CHECK(isfinite(rows.mu_star[k]));
    }
    CHECK(fabs(rows.strain[rows.count - 1] - def.shear.strain) < def.sample_strain);
    rcdSummaryValue values[RCD_SUMMARY_VALUE_CAPACITY];
    const int count = rcdShearLab_GetSummary(lab, values, RCD_SUMMARY_VALUE_CAPACITY);
    CHECK(count > 60 && count <= RCD_SUMMARY_VALUE_CAPACITY);
    CHECK(rcdShearLab_GetSummary(lab, values, 3) == count); /* the count, whatever the room */
    const rcdShearTest *test = rcdShearLab_GetTest(lab);
    const rcdMeanEstimate mu = rcdRunningMean_Estimate(&test->measurement.averages.series[RCD_MEASURE_MU_STAR]);
    CHECK(summary_value(values, count, "mu_star") == mu.mean);
    CHECK(summary_value(values, count, "mu_s") == 0.4);
    CHECK(summary_value(values, count, "n_particles") == 80.0);
    CHECK(summary_value(values, count, "steps") == (double)test->state.steps);
    CHECK(summary_value(values, count, "steps") ==
          (double)(rcdWorld_GetCounters(rcdShearLab_GetWorld(lab)).steps - test->packing.settle_steps));
    /* The mean of the steady rows is the summary's mu*: the last 60 % of the strain. */
    double sum = 0.0;
    int steady = 0;
    for (int k = 0; k < rows.count && k < 256; k++)
        if (rows.strain[k] >= 0.4 * def.shear.strain) sum += rows.mu_star[k], steady++;
    CHECK(steady == (int)mu.count);
    CHECK_REL(sum / steady, mu.mean, 1e-12, 1e-12);
    CHECK(rcdShearLab_GetResults(lab) != NULL);
    CHECK(rcdShearLab_Run(lab, NULL, NULL) == RCD_ERR_STATE);
    CHECK(strcmp(rcdShearLab_GetMessage(lab), "") == 0);
    rcdShearLab_Destroy(lab);
}

static void test_callback_stops_the_run(void) {
    const rcdShearLabDef def = small_def();
    rcdShearLab *lab = NULL;
    CHECK_OK(rcdShearLab_Create(&def, &lab));
    if (!lab) return;
    Rows rows = {.stop_after = 3};
    CHECK(rcdShearLab_Run(lab, collect, &rows) == RCD_ERR_STATE);
    CHECK(rows.count == 3);
    CHECK(strstr(rcdShearLab_GetMessage(lab), "stopped by the sample callback") != NULL);
    CHECK(rcdShearLab_GetSummary(lab, NULL, 0) == 0);
    rcdShearLab_Destroy(lab);
}

static void test_refused_definitions(void) {
    rcdShearLab *lab = (rcdShearLab *)&lab;
    rcdShearLabDef def = small_def();
    def.sample_strain = 0.0;
    CHECK(rcdShearLab_Create(&def, &lab) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(lab == NULL);
    def = small_def();
    def.packing.disk_count = 0;
    CHECK(rcdShearLab_Create(&def, &lab) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(lab == NULL);
    CHECK(rcdShearLab_Create(NULL, &lab) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdShearLab_Run(NULL, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
    rcdShearLab_Destroy(NULL);
}

static void test_series_columns(void) {
    CHECK(rcdShearSeries_Column(-1) == NULL);
    CHECK(rcdShearSeries_Column(RCD_SERIES_COLUMN_COUNT) == NULL);
    CHECK(strcmp(rcdShearSeries_Column(0)->name, "strain") == 0);
    CHECK(strcmp(rcdShearSeries_Column(RCD_SERIES_COLUMN_COUNT - 1)->name, "load_carrying_fraction") == 0);
    for (int k = 0; k < RCD_SERIES_COLUMN_COUNT; k++) {
        const rcdSeriesColumn *c = rcdShearSeries_Column(k);
        CHECK(c->name[0] && c->unit[0] && c->format[0] == '%');
        for (int j = 0; j < k; j++) CHECK(strcmp(rcdShearSeries_Column(j)->name, c->name) != 0);
    }
}

int main(void) {
    test_series_columns();
    test_refused_definitions();
    test_run_and_summary();
    test_callback_stops_the_run();
    return check_report("test_shear_lab");
}
