#include "cli/json.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io/atomic_file.h"

void rcdJson_Start(rcdJson *root) {
    root->object = cJSON_CreateObject();
    root->own_failed = root->object == NULL;
    root->failed = &root->own_failed;
}

/* Adds item under key (or to an array when key is NULL), remembering a failure. */
static void add(rcdJson *j, const char *key, cJSON *item) {
    const bool added = j->object && item &&
                       (key ? cJSON_AddItemToObject(j->object, key, item) : cJSON_AddItemToArray(j->object, item));
    if (!added) {
        cJSON_Delete(item);
        *j->failed = true;
    }
}

rcdJson rcdJson_Nested(rcdJson *parent, const char *key) {
    cJSON *child = cJSON_CreateObject();
    add(parent, key, child);
    return (rcdJson){*parent->failed ? NULL : child, parent->failed, false};
}

rcdJson rcdJson_Array(rcdJson *parent, const char *key) {
    cJSON *child = cJSON_CreateArray();
    add(parent, key, child);
    return (rcdJson){*parent->failed ? NULL : child, parent->failed, false};
}

rcdJson rcdJson_Element(rcdJson *array) {
    cJSON *child = cJSON_CreateObject();
    add(array, NULL, child);
    return (rcdJson){*array->failed ? NULL : child, array->failed, false};
}

void rcdJson_ArrayString(rcdJson *array, const char *value) { add(array, NULL, cJSON_CreateString(value)); }

void rcdJson_Number(rcdJson *j, const char *key, double value) {
    add(j, key, isfinite(value) ? cJSON_CreateNumber(value) : cJSON_CreateNull());
}

void rcdJson_Bool(rcdJson *j, const char *key, bool value) { add(j, key, cJSON_CreateBool(value)); }

void rcdJson_String(rcdJson *j, const char *key, const char *value) { add(j, key, cJSON_CreateString(value)); }

double rcdMeasure_Mean(const rcdMeasureAverages *a, rcdMeasureId id) {
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&a->series[id]);
    return e.count > 0 ? e.mean : NAN;
}

void rcdJson_Measure(rcdJson *j, const rcdMeasureAverages *a, rcdMeasureId id, const char *key) {
    const rcdMeanEstimate e = rcdRunningMean_Estimate(&a->series[id]);
    rcdJson_Number(j, key, e.count > 0 ? e.mean : NAN);
    char error_key[96];
    snprintf(error_key, sizeof error_key, "%s_error", key);
    rcdJson_Number(j, error_key, e.error_defined ? e.standard_error : NAN);
}

void rcdJson_Partials(rcdJson *j, const rcdMeasureAverages *a) {
    rcdJson partial = rcdJson_Nested(j, "mu_partial");
    rcdJson_Number(&partial, "s_nr", rcdMeasure_Mean(a, RCD_MEASURE_MU_S_NR));
    rcdJson_Number(&partial, "ns_r", rcdMeasure_Mean(a, RCD_MEASURE_MU_NS_R));
    rcdJson_Number(&partial, "s_r", rcdMeasure_Mean(a, RCD_MEASURE_MU_S_R));
    rcdJson_Number(&partial, "ns_nr", rcdMeasure_Mean(a, RCD_MEASURE_MU_NS_NR));
}

void rcdJson_Averages(rcdJson *j, const rcdMeasureAverages *a) {
    int count = 0;
    const rcdMeasureKey *keys = rcdShearSummary_MeasureKeys(&count);
    for (int k = 0; k < count; k++) rcdJson_Measure(j, a, keys[k].id, keys[k].key);
    rcdJson_Partials(j, a);
}

/* The root's text with a final newline, freed with free(); NULL when any
 * allocation failed. The root is freed. */
static char *finish(rcdJson *root) {
    char *text = *root->failed ? NULL : cJSON_Print(root->object);
    cJSON_Delete(root->object);
    root->object = NULL;
    if (!text) return NULL;
    const size_t length = strlen(text);
    char *line = realloc(text, length + 2);
    if (!line) {
        free(text);
        return NULL;
    }
    line[length] = '\n';
    line[length + 1] = '\0';
    return line;
}

int rcdJson_WriteFile(rcdJson *root, const char *path) {
    char *text = finish(root);
    if (!text) return ENOMEM;
    const int error = rcdFile_WriteAtomic(path, text, strlen(text));
    free(text);
    return error;
}

int rcdJson_Print(rcdJson *root, FILE *stream) {
    char *text = finish(root);
    if (!text) return ENOMEM;
    const int error = fputs(text, stream) < 0 ? EIO : 0;
    free(text);
    return error;
}
