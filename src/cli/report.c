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

