/* The JSON files and outputs of the commands (summary.json, analysis.json,
 * rollcd solve --json), built with cJSON: escaping, nesting and numbers
 * (shortest text that reads back as the same double; null where not
 * finite) are the library's. A failed allocation anywhere is remembered
 * and reported when the object is written. */
#ifndef ROLLCD_CLI_JSON_H
#define ROLLCD_CLI_JSON_H

#include <stdbool.h>
#include <stdio.h>

#include <cJSON.h>

#include "rollcd/analysis.h"
#include "rollcd/experiment.h"

typedef struct rcdJson {
    cJSON *object;
    bool *failed;    /* shared with the objects nested in it */
    bool own_failed; /* the root's flag: a root must stay where it was started */
} rcdJson;

void rcdJson_Start(rcdJson *root);
/* An object nested in parent under key, written with the parent. */
rcdJson rcdJson_Nested(rcdJson *parent, const char *key);
void rcdJson_Number(rcdJson *j, const char *key, double value); /* null when not finite */
void rcdJson_Bool(rcdJson *j, const char *key, bool value);
void rcdJson_String(rcdJson *j, const char *key, const char *value);
/* An array of objects under key; rcdJson_Element adds one to it. */
rcdJson rcdJson_Array(rcdJson *parent, const char *key);
rcdJson rcdJson_Element(rcdJson *array);
/* A string added to an array. */
void rcdJson_ArrayString(rcdJson *array, const char *value);
/* "key" (mean) and "key_error" (standard error) of a running average. */
void rcdJson_Measure(rcdJson *j, const rcdMeasureAverages *a, rcdMeasureId id, const char *key);
/* The steady-state averages both summary.json and analysis.json carry:
 * mu*, the wall ratio, partial coefficients, stresses, k, nu, nu*, z, z*,
 * fractions and anisotropies, each with its error. */
void rcdJson_Averages(rcdJson *j, const rcdMeasureAverages *a);
/* The partial coefficients' means as one object, "mu_partial". */
void rcdJson_Partials(rcdJson *j, const rcdMeasureAverages *a);

/* Writes the root, indented, to path atomically (io/atomic_file.h) or to a
 * stream, and frees it. Returns 0, or an errno (ENOMEM for a failed
 * allocation while it was built). */
int rcdJson_WriteFile(rcdJson *root, const char *path);
int rcdJson_Print(rcdJson *root, FILE *stream);

/* The mean of a running average, NaN when it has no value. */
double rcdMeasure_Mean(const rcdMeasureAverages *a, rcdMeasureId id);

#endif
