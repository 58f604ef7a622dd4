/* The study's results: study.csv, one row per case with every number of its
 * summary.json, and the figures over the grid, replicas averaged. Both are
 * made from the case folders alone, so that the pool, MPI and --collect
 * after a Slurm array write the same table. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "cli/study.h"
#include "rollcd/study_figures.h"

/* --------------------------------------------------------- summary.json */

typedef struct SummaryValue {
    char key[64];
    char text[48]; /* as written: the table copies numbers verbatim, strings quoted */
    double value;  /* NaN for null */
} SummaryValue;

typedef struct Summary {
    SummaryValue *values;
    int count, capacity;
} Summary;

static bool summary_add(Summary *s, const char *key, const char *text, double value) {
    for (int k = 0; k < s->count; k++)
        if (strcmp(s->values[k].key, key) == 0) return true; /* the first one counts */
    if (s->count == s->capacity) {
        const int capacity = s->capacity ? 2 * s->capacity : 128;
        SummaryValue *grown = realloc(s->values, (size_t)capacity * sizeof *grown);
        if (!grown) return false;
        s->values = grown;
        s->capacity = capacity;
    }
    SummaryValue *v = &s->values[s->count++];
    snprintf(v->key, sizeof v->key, "%s", key);
    snprintf(v->text, sizeof v->text, "%s", text);
    v->value = value;
    return true;
}

/* A short string of plain characters (rollcd_version) as a quoted CSV
 * field; anything else is passed over. */
static bool summary_add_string(Summary *s, const char *key, const char *string) {
    char quoted[sizeof s->values[0].text];
    for (const char *c = string; *c; c++)
        if (!isalnum((unsigned char)*c) && !strchr(" .-_()+", *c)) return true;
    const int length = snprintf(quoted, sizeof quoted, "\"%s\"", string);
    if (length < 0 || (size_t)length >= sizeof quoted) return true;
    return summary_add(s, key, quoted, NAN);
}

/* A number as cJSON writes it: the shortest of 15 or 17 significant digits
 * that reads back as the same double. A summary written with fewer digits
 * (10, before cJSON) gives its own text back, since 15 digits reproduce any
 * decimal of up to 15. */
static void number_text(double value, char *text, size_t capacity) {
    snprintf(text, capacity, "%1.15g", value);
    if (strtod(text, NULL) != value) snprintf(text, capacity, "%1.17g", value);
}

/* The top-level numbers (true, false, null) of a JSON object and its short
 * plain strings (cJSON); nested values are passed over. */
static bool summary_read(const char *path, Summary *s, char *message, size_t capacity) {
    memset(s, 0, sizeof *s);
    char *text = rcdSweep_ReadFile(path, NULL);
    if (!text) {
        rcdSweep_Say(message, capacity, "cannot read %s: %s", path, strerror(errno));
        return false;
    }
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithOpts(text, &end, true);
    if (!cJSON_IsObject(root)) {
        rcdSweep_Say(message, capacity, "%s: malformed JSON near byte %ld", path,
                     (long)(end && end >= text ? end - text : 0));
        cJSON_Delete(root);
        free(text);
        return false;
    }
    bool ok = true;
    for (const cJSON *item = root->child; item && ok; item = item->next) {
        const char *key = item->string ? item->string : "";
        if (strlen(key) >= sizeof s->values[0].key) continue;
        if (cJSON_IsNumber(item)) {
            char number[sizeof s->values[0].text];
            number_text(item->valuedouble, number, sizeof number);
            ok = summary_add(s, key, number, item->valuedouble);
        } else if (cJSON_IsBool(item)) {
            const bool yes = cJSON_IsTrue(item);
            ok = summary_add(s, key, yes ? "1" : "0", yes ? 1.0 : 0.0);
        } else if (cJSON_IsNull(item)) {
            ok = summary_add(s, key, "", NAN);
        } else if (cJSON_IsString(item)) {
            ok = summary_add_string(s, key, item->valuestring);
        }
    }
    if (!ok) rcdSweep_Say(message, capacity, "%s: out of memory", path);
    cJSON_Delete(root);
    free(text);
    return ok;
}

static const SummaryValue *summary_find(const Summary *s, const char *key) {
    for (int k = 0; k < s->count; k++)
        if (strcmp(s->values[k].key, key) == 0) return &s->values[k];
    return NULL;
}

/* ------------------------------------------------------------- the cases */

typedef struct CaseResult {
    rcdCaseState state;
    Summary summary;
    char error[RCD_STUDY_MESSAGE_CAPACITY];
} CaseResult;

static CaseResult *read_results(const rcdStudy *study) {
    CaseResult *results = calloc((size_t)study->plan.case_count, sizeof *results);
    if (!results) return NULL;
    for (int k = 0; k < study->plan.case_count; k++) {
        const rcdStudyCase *c = &study->plan.cases[k];
        CaseResult *r = &results[k];
        r->state = rcdStudy_CaseState(study, c, r->error, sizeof r->error);
        if (r->state != RCD_CASE_DONE) continue;
        char path[4200];
        rcdStudy_CasePath(study, c, "summary.json", path, sizeof path);
        if (!summary_read(path, &r->summary, r->error, sizeof r->error)) {
            free(r->summary.values);
            memset(&r->summary, 0, sizeof r->summary);
            r->state = RCD_CASE_FAILED;
        }
    }
    return results;
}

static void free_results(CaseResult *results, int count) {
    if (!results) return;
    for (int k = 0; k < count; k++) free(results[k].summary.values);
    free(results);
}

/* ----------------------------------------------------------- study.csv */

static void csv_text(FILE *f, const char *text) {
    fputc('"', f);
    for (const char *p = text; *p; p++) {
        if (*p == '"') fputs("\"\"", f);
        else fputc((unsigned char)*p < 0x20 ? ' ' : *p, f);
    }
    fputc('"', f);
}

rcdStatus rcdStudy_WriteTable(const rcdStudy *study, int counts[3], char *message, size_t capacity) {
    CaseResult *results = read_results(study);
    if (!results) {
        rcdSweep_Say(message, capacity, "out of memory reading the cases");
        return RCD_ERR_OUT_OF_MEMORY;
    }
    /* Columns: every key of the finished cases, in the order of the first
     * case that has it; mu_s and mu_r are the case's own columns. */
    Summary columns = {0};
    bool ok = true;
    for (int k = 0; k < study->plan.case_count && ok; k++)
        for (int v = 0; v < results[k].summary.count && ok; v++) {
            const char *key = results[k].summary.values[v].key;
            if (strcmp(key, "mu_s") == 0 || strcmp(key, "mu_r") == 0) continue;
            ok = summary_add(&columns, key, "", NAN);
        }
    char *text = NULL;
    size_t length = 0;
    FILE *f = ok ? open_memstream(&text, &length) : NULL;
    int tally[3] = {0, 0, 0};
    if (f) {
        fprintf(f, "case,mu_s,mu_r,replica,seed,status");
        for (int c = 0; c < columns.count; c++) fprintf(f, ",%s", columns.values[c].key);
        fprintf(f, ",error\n");
        for (int k = 0; k < study->plan.case_count; k++) {
            const rcdStudyCase *c = &study->plan.cases[k];
            const CaseResult *r = &results[k];
            static const char *const names[3] = {"pending", "done", "failed"};
            tally[r->state == RCD_CASE_DONE ? 0 : r->state == RCD_CASE_FAILED ? 1 : 2]++;
            fprintf(f, "%s,%.15g,%.15g,%d,%llu,%s", c->name, c->mu_s, c->mu_r, c->replica,
                    (unsigned long long)c->seed, names[r->state]);
            for (int col = 0; col < columns.count; col++) {
                const SummaryValue *v = summary_find(&r->summary, columns.values[col].key);
                fprintf(f, ",%s", v ? v->text : "");
            }
            fputc(',', f);
            if (r->state == RCD_CASE_FAILED) csv_text(f, r->error);
            fputc('\n', f);
        }
        ok = fclose(f) == 0;
    }
    free(columns.values);
    free_results(results, study->plan.case_count);
    if (!f || !ok) {
        free(text);
        rcdSweep_Say(message, capacity, "out of memory writing the table");
        return RCD_ERR_OUT_OF_MEMORY;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/study.csv", study->out_dir);
    const rcdStatus status = rcdSweep_WriteAtomic(path, text, length, message, capacity);
    free(text);
    if (counts) memcpy(counts, tally, sizeof tally);
    return status;
}

/* ------------------------------------------------------------- figures */

typedef struct FigureField {
    const char *key, *label;
    double *value, *error;
} FigureField;

/* Replicas averaged at each grid point (mu_s major): with two or more, the
 * error is the standard error across them; with one, the case's own error.
 * A point without a finished case (one a study of pairs leaves out, or not
 * run yet) is NaN. sums holds 3 doubles and a count a point. */
static void average(const rcdStudy *study, const CaseResult *results, FigureField *field, double *sums) {
    const int points = study->plan.mu_s.count * study->plan.mu_r.count;
    char error_key[96];
    snprintf(error_key, sizeof error_key, "%s_error", field->key);
    for (int p = 0; p < 4 * points; p++) sums[p] = p % 4 == 2 ? NAN : 0.0;
    for (int k = 0; k < study->plan.case_count; k++) {
        const CaseResult *r = &results[k];
        if (r->state != RCD_CASE_DONE) continue;
        const SummaryValue *v = summary_find(&r->summary, field->key);
        if (!v || !isfinite(v->value)) continue;
        const SummaryValue *e = summary_find(&r->summary, error_key);
        const rcdStudyCase *c = &study->plan.cases[k];
        double *s = &sums[4 * (c->mu_s_index * study->plan.mu_r.count + c->mu_r_index)];
        s[0] += v->value;
        s[1] += v->value * v->value;
        s[2] = e ? e->value : NAN;
        s[3] += 1.0;
    }
    for (int p = 0; p < points; p++) {
        const double sum = sums[4 * p], squares = sums[4 * p + 1], own_error = sums[4 * p + 2];
        const int n = (int)sums[4 * p + 3];
        field->value[p] = n > 0 ? sum / n : NAN;
        if (n >= 2) {
            const double mean = sum / n, variance = fmax(0.0, (squares - n * mean * mean) / (n - 1));
            field->error[p] = sqrt(variance / n);
        } else {
            field->error[p] = n == 1 ? own_error : NAN;
        }
    }
}

rcdStatus rcdStudy_WriteFigures(const rcdStudy *study, int *figure_count, char *message, size_t capacity) {
    if (figure_count) *figure_count = 0;
    FigureField fields[] = {
        {"mu_star", "μ^*", NULL, NULL},
        {"k", "k", NULL, NULL},
        {"nu", "ν", NULL, NULL},
        {"nu_star", "ν^*", NULL, NULL},
        {"xi0", "ξ_0", NULL, NULL},
        {"mu_s_nr", "sliding, not rolling", NULL, NULL},
        {"mu_ns_r", "rolling, not sliding", NULL, NULL},
        {"mu_s_r", "sliding and rolling", NULL, NULL},
        {"mu_ns_nr", "neither", NULL, NULL},
    };
    enum { FIELD_COUNT = sizeof fields / sizeof fields[0], PARTS = 5 };
    const int points = study->plan.mu_s.count * study->plan.mu_r.count;
    CaseResult *results = read_results(study);
    double *sums = malloc(4 * (size_t)points * sizeof *sums);
    bool ok = results != NULL && sums != NULL;
    for (int k = 0; k < FIELD_COUNT && ok; k++) {
        fields[k].value = malloc((size_t)points * sizeof(double));
        fields[k].error = malloc((size_t)points * sizeof(double));
        ok = fields[k].value && fields[k].error;
        if (ok) average(study, results, &fields[k], sums);
    }
    free(sums);
    rcdStatus status = RCD_ERR_OUT_OF_MEMORY;
    if (!ok) {
        rcdSweep_Say(message, capacity, "out of memory");
    } else {
        rcdStudyQuantity q[FIELD_COUNT];
        for (int k = 0; k < FIELD_COUNT; k++)
            q[k] = (rcdStudyQuantity){fields[k].key, fields[k].label, fields[k].value, fields[k].error};
        rcdStudyFigureSet set;
        memset(&set, 0, sizeof set);
        set.grid = (rcdStudyGrid){study->title, study->plan.mu_s.count, study->plan.mu_r.count, study->plan.mu_s.values,
                                  study->plan.mu_r.values};
        set.mu_star = &q[0];
        set.k = &q[1];
        set.nu = &q[2];
        set.nu_star = &q[3];
        set.xi0 = &q[4];
        set.partial = &q[PARTS];
        set.partial_count = 4;
        set.partial_mu_s = study->figure_mu_s;
        set.partial_mu_r = study->figure_mu_r;
        char directory[4200];
        snprintf(directory, sizeof directory, "%s/figures", study->out_dir);
        rcdFigureDef def = rcdDefaultFigureDef();
        def.directory = directory;
        status = rcdStudyFigure_RenderAll(&def, &set, figure_count, message, capacity);
    }
    for (int k = 0; k < FIELD_COUNT; k++) {
        free(fields[k].value);
        free(fields[k].error);
    }
    free_results(results, study->plan.case_count);
    return status;
}
