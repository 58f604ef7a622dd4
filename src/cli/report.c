/* JSON fields shared by the commands that write results. */
#include <math.h>
#include <stdio.h>

#include "cli/commands.h"

void rcdJson_Number(FILE *f, const char *key, double value, bool comma) {
    if (isfinite(value)) fprintf(f, "  \"%s\": %.10g%s\n", key, value, comma ? "," : "");
    else fprintf(f, "  \"%s\": null%s\n", key, comma ? "," : "");
}

void rcdJson_Measure(FILE *f, const rcdMeasureAverages *a, rcdMeasureId id, const char *key) {
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&a->series[id]);
    rcdJson_Number(f, key, e.count > 0 ? e.mean : NAN, true);
    char error_key[96];
    snprintf(error_key, sizeof error_key, "%s_error", key);
    rcdJson_Number(f, error_key, e.error_defined ? e.standard_error : NAN, true);
}

double rcdMeasure_Mean(const rcdMeasureAverages *a, rcdMeasureId id) {
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&a->series[id]);
    return e.count > 0 ? e.mean : NAN;
}


void rcdJson_Averages(FILE *f, const rcdMeasureAverages *a) {
    rcdJson_Measure(f, a, RCD_MEASURE_MU_STAR, "mu_star");
    rcdJson_Measure(f, a, RCD_MEASURE_WALL_RATIO, "mu_star_wall");
    fprintf(f, "  \"mu_partial\": {\"s_nr\": %.10g, \"ns_r\": %.10g, \"s_r\": %.10g, \"ns_nr\": %.10g},\n",
            rcdMeasure_Mean(a, RCD_MEASURE_MU_S_NR), rcdMeasure_Mean(a, RCD_MEASURE_MU_NS_R),
            rcdMeasure_Mean(a, RCD_MEASURE_MU_S_R), rcdMeasure_Mean(a, RCD_MEASURE_MU_NS_NR));
    static const struct {
        rcdMeasureId id;
        const char *key;
    } fields[] = {
        {RCD_MEASURE_MU_S_NR, "mu_s_nr"}, {RCD_MEASURE_MU_NS_R, "mu_ns_r"}, {RCD_MEASURE_MU_S_R, "mu_s_r"},
        {RCD_MEASURE_MU_NS_NR, "mu_ns_nr"}, {RCD_MEASURE_PRESSURE, "sigma_yy"}, {RCD_MEASURE_SHEAR_STRESS, "tau"},
        {RCD_MEASURE_K, "k"}, {RCD_MEASURE_SOLID_FRACTION, "nu"}, {RCD_MEASURE_LOAD_SOLID_FRACTION, "nu_star"},
        {RCD_MEASURE_COORDINATION, "z"}, {RCD_MEASURE_LOAD_COORDINATION, "z_load"},
        {RCD_MEASURE_SLIDING_FRACTION, "sliding_fraction"}, {RCD_MEASURE_ROLLING_FRACTION, "rolling_fraction"},
        {RCD_MEASURE_ANISOTROPY, "anisotropy"}, {RCD_MEASURE_SIGNED_ANISOTROPY, "signed_anisotropy"},
        {RCD_MEASURE_WALL_SLIDING_FRACTION, "wall_sliding_fraction"},
        {RCD_MEASURE_WALL_ROLLING_FRACTION, "wall_rolling_fraction"},
    };
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) rcdJson_Measure(f, a, fields[k].id, fields[k].key);
}
