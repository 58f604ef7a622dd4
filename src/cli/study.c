/* The study file and its cases: [study] is read here, every other section
 * is the base shear configuration (rcdConfig), and each case is the base
 * with its own mu_s, mu_r and seed. Everything is checked before anything
 * is written, so that bad input never leaves a half-made study folder. */
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/study.h"

/* The config's own range of the coefficients (config.c). */
static const double COEFFICIENT_MAX = 1e6;
static const double SEED_MAX = 1.8e19;

typedef enum StudyKey {
    KEY_NAME,
    KEY_MU_S_FROM,
    KEY_MU_S_TO,
    KEY_MU_S_STEP,
    KEY_MU_S_LIST,
    KEY_MU_R_FROM,
    KEY_MU_R_TO,
    KEY_MU_R_STEP,
    KEY_MU_R_LIST,
    KEY_REPLICAS,
    KEY_SEED_STRIDE,
    KEY_FIGURE_MU_S,
    KEY_FIGURE_MU_R,
    KEY_COUNT
} StudyKey;

static const char *const key_names[KEY_COUNT] = {
    "name",        "mu_s_from",   "mu_s_to",     "mu_s_step",   "mu_s_list",   "mu_r_from", "mu_r_to",
    "mu_r_step",   "mu_r_list",   "replicas",    "seed_stride", "figure_mu_s", "figure_mu_r",
};

typedef struct StudyText {
    const char *path;
    FILE *file;
    int line;
    bool has_section;
    char *value[KEY_COUNT];
    int value_line[KEY_COUNT];
    /* The first unknown or repeated key. */
    char bad_key[128];
    int bad_line;
    bool repeated;
    bool out_of_memory;
} StudyText;

/* Debian's libinih calls handlers without line numbers (config.c): count
 * them in the reader. */
static char *read_line(char *buffer, int size, void *stream) {
    StudyText *t = stream;
    char *line = fgets(buffer, size, t->file);
    if (line) t->line++;
    return line;
}

static int on_entry(void *user, const char *section, const char *name, const char *value) {
    StudyText *t = user;
    if (strcmp(section, "study") != 0) return 1;
    t->has_section = true;
    for (int k = 0; k < KEY_COUNT; k++) {
        if (strcmp(name, key_names[k]) != 0) continue;
        if (t->value[k]) {
            if (!t->bad_line) {
                snprintf(t->bad_key, sizeof t->bad_key, "%s", name);
                t->bad_line = t->line;
                t->repeated = true;
            }
            return 1;
        }
        t->value[k] = strdup(value);
        t->value_line[k] = t->line;
        if (!t->value[k]) t->out_of_memory = true;
        return 1;
    }
    if (!t->bad_line) {
        snprintf(t->bad_key, sizeof t->bad_key, "%s", name);
        t->bad_line = t->line;
    }
    return 1;
}

/* inih reports entries only: an empty [study] section is found by hand. */
static bool has_empty_study_section(StudyText *t) {
    rewind(t->file);
    char buffer[1024];
    while (fgets(buffer, sizeof buffer, t->file)) {
        const char *p = buffer;
        while (*p == ' ' || *p == '\t') p++;
        if (strncmp(p, "[study]", 7) == 0) return true;
    }
    return false;
}

typedef struct Checker {
    const StudyText *text;
    char *message;
    size_t capacity;
} Checker;

static rcdStatus refuse(const Checker *ck, StudyKey key, const char *format, ...)
    __attribute__((format(printf, 3, 4)));

/* "FILE:LINE: key 'study.KEY': ..." */
static rcdStatus refuse(const Checker *ck, StudyKey key, const char *format, ...) {
    char detail[384];
    va_list args;
    va_start(args, format);
    vsnprintf(detail, sizeof detail, format, args);
    va_end(args);
    rcdSweep_Say(ck->message, ck->capacity, "%s:%d: key 'study.%s': %s", ck->text->path, ck->text->value_line[key],
        key_names[key], detail);
    return RCD_ERR_INVALID_ARGUMENT;
}

static bool parse_double(const char *text, double *value) {
    char *end = NULL;
    errno = 0;
    *value = strtod(text, &end);
    if (end == text || errno == ERANGE || !isfinite(*value)) return false;
    while (*end == ' ' || *end == '\t') end++;
    return *end == '\0';
}

static rcdStatus read_coefficient(const Checker *ck, StudyKey key, const char *text, double *value) {
    if (!parse_double(text, value)) return refuse(ck, key, "'%s' is not a finite number", text);
    if (*value < 0.0 || *value > COEFFICIENT_MAX)
        return refuse(ck, key, "%s is out of range (must be >= 0, at most %g)", text, COEFFICIENT_MAX);
    return RCD_OK;
}

static rcdStatus read_integer(const Checker *ck, StudyKey key, double min, double max, double *value) {
    const char *text = ck->text->value[key];
    if (!parse_double(text, value) || *value != floor(*value))
        return refuse(ck, key, "'%s' is not an integer", text);
    if (*value < min || *value > max)
        return refuse(ck, key, "%s is out of range (must be >= %g, at most %g)", text, min, max);
    return RCD_OK;
}

/* One axis from its from/to/step or list keys; with none of them, the base
 * configuration's single value. */
static rcdStatus read_axis(const Checker *ck, StudyKey from_key, double base_value, rcdStudyAxis *axis) {
    const StudyKey to_key = from_key + 1, step_key = from_key + 2, list_key = from_key + 3;
    char *const *v = ck->text->value;
    const bool ranged = v[from_key] || v[to_key] || v[step_key];
    if (ranged && v[list_key])
        return refuse(ck, list_key, "give either %s or %s, %s and %s", key_names[list_key], key_names[from_key],
                      key_names[to_key], key_names[step_key]);
    if (ranged) {
        for (StudyKey k = from_key; k <= step_key; k++) {
            if (v[k]) continue;
            const StudyKey given = v[from_key] ? from_key : v[to_key] ? to_key : step_key;
            return refuse(ck, given, "needs %s, %s and %s together (%s is missing)", key_names[from_key],
                          key_names[to_key], key_names[step_key], key_names[k]);
        }
        double from, to, step;
        rcdStatus status = read_coefficient(ck, from_key, v[from_key], &from);
        if (status == RCD_OK) status = read_coefficient(ck, to_key, v[to_key], &to);
        if (status != RCD_OK) return status;
        if (!parse_double(v[step_key], &step)) return refuse(ck, step_key, "'%s' is not a finite number", v[step_key]);
        if (!(step > 0.0)) return refuse(ck, step_key, "%s is out of range (must be > 0)", v[step_key]);
        if (to < from)
            return refuse(ck, to_key, "%s is below %s = %s: the grid is empty", v[to_key], key_names[from_key],
                          v[from_key]);
        const double span = (to - from) / step;
        if (span > RCD_STUDY_VALUE_LIMIT)
            return refuse(ck, step_key, "%s makes more than %d values", v[step_key], RCD_STUDY_VALUE_LIMIT);
        return rcdStudyAxis_FromRange(from, to, step, axis);
    } else if (v[list_key]) {
        const char *text = v[list_key];
        double *values = malloc((strlen(text) / 2 + 2) * sizeof *values);
        char *copy = strdup(text);
        if (!values || !copy) {
            free(values);
            free(copy);
            return RCD_ERR_OUT_OF_MEMORY;
        }
        int count = 0;
        char *save = NULL;
        rcdStatus status = RCD_OK;
        for (char *item = strtok_r(copy, ", \t", &save); item && status == RCD_OK; item = strtok_r(NULL, ", \t", &save)) {
            double value;
            if (!parse_double(item, &value)) status = refuse(ck, list_key, "'%s' is not a finite number", item);
            else if (value < 0.0 || value > COEFFICIENT_MAX)
                status = refuse(ck, list_key, "%s is out of range (must be >= 0, at most %g)", item, COEFFICIENT_MAX);
            else values[count++] = value;
        }
        free(copy);
        if (status == RCD_OK && count == 0) status = refuse(ck, list_key, "the list is empty: the grid is empty");
        if (status == RCD_OK && count > RCD_STUDY_VALUE_LIMIT)
            status = refuse(ck, list_key, "more than %d values", RCD_STUDY_VALUE_LIMIT);
        double repeated = 0.0;
        if (status == RCD_OK && rcdStudyAxis_FromList(values, count, axis, &repeated) != RCD_OK)
            status = refuse(ck, list_key, "%.15g is given twice", repeated);
        free(values);
        return status;
    }
    return rcdStudyAxis_FromList(&base_value, 1, axis, NULL);
}

static char *base_name(const char *path) {
    const char *slash = strrchr(path, '/');
    return strdup(slash ? slash + 1 : path);
}

static rcdStatus read_study_section(rcdStudy *study, StudyText *text, rcdStudyAxis *mu_s, rcdStudyAxis *mu_r,
                                    int *replicas, uint64_t *seed_stride, char *message, size_t capacity) {
    Checker ck = {text, message, capacity};
    if (text->out_of_memory) return RCD_ERR_OUT_OF_MEMORY;
    if (!text->has_section) {
        rcdSweep_Say(message, capacity,
            "%s: no [study] section (a study file is a shear configuration plus a [study] section: "
            "docs/STUDY.md)",
            text->path);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (text->bad_line) {
        rcdSweep_Say(message, capacity, "%s:%d: %s key 'study.%s'", text->path, text->bad_line,
            text->repeated ? "repeated" : "unknown", text->bad_key);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdStatus status = read_axis(&ck, KEY_MU_S_FROM, study->base.world.mu_s, mu_s);
    if (status == RCD_OK) status = read_axis(&ck, KEY_MU_R_FROM, study->base.world.mu_r, mu_r);
    if (status != RCD_OK) return status;
    double number = 1;
    if (text->value[KEY_REPLICAS] && (status = read_integer(&ck, KEY_REPLICAS, 1, 10000, &number)) != RCD_OK)
        return status;
    *replicas = (int)number;
    number = 1;
    if (text->value[KEY_SEED_STRIDE] &&
        (status = read_integer(&ck, KEY_SEED_STRIDE, 1, 1e12, &number)) != RCD_OK)
        return status;
    *seed_stride = (uint64_t)number;
    if ((double)study->base.packing.seed + (double)(*replicas - 1) * number > SEED_MAX)
        return refuse(&ck, text->value[KEY_SEED_STRIDE] ? KEY_SEED_STRIDE : KEY_REPLICAS,
                      "the replicas' seeds would pass %g", SEED_MAX);
    study->figure_mu_s = 0.4;
    study->figure_mu_r = 0.1;
    if (text->value[KEY_FIGURE_MU_S] &&
        (status = read_coefficient(&ck, KEY_FIGURE_MU_S, text->value[KEY_FIGURE_MU_S], &study->figure_mu_s)) != RCD_OK)
        return status;
    if (text->value[KEY_FIGURE_MU_R] &&
        (status = read_coefficient(&ck, KEY_FIGURE_MU_R, text->value[KEY_FIGURE_MU_R], &study->figure_mu_r)) != RCD_OK)
        return status;
    if (text->value[KEY_NAME] && text->value[KEY_NAME][0]) {
        for (const char *p = text->value[KEY_NAME]; *p; p++)
            if ((unsigned char)*p < 0x20 || *p == '\'' || *p == '"' || *p == '\\')
                return refuse(&ck, KEY_NAME, "quotes, backslashes and control characters are not allowed");
        study->title = strdup(text->value[KEY_NAME]);
    } else {
        study->title = base_name(text->path);
        if (study->title) {
            char *dot = strrchr(study->title, '.');
            if (dot && strcmp(dot, ".ini") == 0) *dot = '\0';
        }
    }
    if (!study->title) return RCD_ERR_OUT_OF_MEMORY;
    const double cases = (double)mu_s->count * mu_r->count * *replicas;
    if (cases > RCD_STUDY_CASE_LIMIT) {
        const StudyKey key = text->value[KEY_REPLICAS] ? KEY_REPLICAS
                             : text->value[KEY_MU_R_STEP] ? KEY_MU_R_STEP
                             : text->value[KEY_MU_R_LIST] ? KEY_MU_R_LIST
                                                          : KEY_MU_S_STEP;
        return refuse(&ck, key, "the study would have %.0f cases (at most %d)", cases, RCD_STUDY_CASE_LIMIT);
    }
    return RCD_OK;
}

static rcdConfig case_config(const rcdStudy *study, const rcdStudyCase *c) {
    rcdConfig config = study->base;
    config.world.mu_s = c->mu_s;
    config.world.mu_r = c->mu_r;
    config.packing.seed = c->seed;
    /* case.ini holds every value: a preset would be applied twice. */
    config.preset[0] = '\0';
    return config;
}

/* The config's messages name the origin of a value when it is a file line
 * ("FILE:LINE: key ..."); only a value without one needs the file added. */
static bool named_here(const char *detail, const char *path) {
    const size_t length = strlen(path);
    return strncmp(detail, path, length) == 0 && detail[length] == ':';
}

rcdStatus rcdStudy_Load(rcdStudy *study, const char *path, const char *out_dir, char *message, size_t capacity) {
    memset(study, 0, sizeof *study);
    study->base = rcdDefaultConfig();
    rcdStatus status = rcdConfig_LoadFileExcept(&study->base, path, "study", message, capacity);
    if (status != RCD_OK) return status;
    StudyText text;
    memset(&text, 0, sizeof text);
    text.path = path;
    text.file = fopen(path, "r");
    if (!text.file) {
        rcdSweep_Say(message, capacity, "%s: cannot open: %s", path, strerror(errno));
        return RCD_ERR_INVALID_ARGUMENT;
    }
    ini_parse_stream(read_line, &text, on_entry, &text);
    if (!text.has_section) text.has_section = has_empty_study_section(&text);
    fclose(text.file);
    study->path = strdup(path);
    if (!study->path) status = RCD_ERR_OUT_OF_MEMORY;
    rcdStudyAxis mu_s = {0}, mu_r = {0};
    int replicas = 1;
    uint64_t seed_stride = 1;
    if (status == RCD_OK) status = read_study_section(study, &text, &mu_s, &mu_r, &replicas, &seed_stride, message, capacity);
    for (int k = 0; k < KEY_COUNT; k++) free(text.value[k]);
    if (status == RCD_OK) {
        char detail[RCD_STUDY_MESSAGE_CAPACITY];
        if (rcdConfig_Validate(&study->base, detail, sizeof detail) != RCD_OK) {
            rcdSweep_Say(message, capacity, "%s%s%s", named_here(detail, path) ? "" : path,
                         named_here(detail, path) ? "" : ": ", detail);
            status = RCD_ERR_INVALID_ARGUMENT;
        }
    }
    if (status == RCD_OK) {
        rcdStudyClash clash;
        status = rcdStudyPlan_Build(&study->plan, mu_s, mu_r, replicas, study->base.packing.seed, seed_stride, &clash);
        if (status == RCD_ERR_INVALID_ARGUMENT && clash.axis)
            rcdSweep_Say(message, capacity, "%s: %s values %.15g and %.15g are too close to name apart", path,
                         clash.axis, clash.first, clash.second);
    } else {
        rcdStudyAxis_Free(&mu_s);
        rcdStudyAxis_Free(&mu_r);
    }
    /* Each case is a complete configuration of its own: check them all now
     * rather than have cases fail one by one later. */
    for (int k = 0; k < study->plan.case_count && status == RCD_OK; k++) {
        const rcdConfig config = case_config(study, &study->plan.cases[k]);
        char detail[RCD_STUDY_MESSAGE_CAPACITY];
        if (rcdConfig_Validate(&config, detail, sizeof detail) != RCD_OK) {
            rcdSweep_Say(message, capacity, "%s%scase %s: %s", named_here(detail, path) ? "" : path,
                         named_here(detail, path) ? "" : ": ", study->plan.cases[k].name, detail);
            status = RCD_ERR_INVALID_ARGUMENT;
        }
    }
    if (status == RCD_OK) {
        if (out_dir) {
            study->out_dir = strdup(out_dir);
        } else {
            char *name = base_name(path);
            if (name) {
                char *dot = strrchr(name, '.');
                const bool ini = dot && dot != name && strcmp(dot, ".ini") == 0;
                if (ini) *dot = '\0';
                const size_t length = strlen(name) + 8;
                study->out_dir = malloc(length);
                /* Without the suffix the default would be the study file itself. */
                if (study->out_dir) snprintf(study->out_dir, length, "%s%s", name, ini ? "" : "_study");
                free(name);
            }
        }
        if (study->out_dir) {
            const size_t length = strlen(study->out_dir) + 8;
            study->cases_dir = malloc(length);
            if (study->cases_dir) snprintf(study->cases_dir, length, "%s/cases", study->out_dir);
        }
        if (!study->out_dir || !study->cases_dir) status = RCD_ERR_OUT_OF_MEMORY;
    }
    if (status == RCD_ERR_OUT_OF_MEMORY) rcdSweep_Say(message, capacity, "%s: out of memory", path);
    if (status != RCD_OK) rcdStudy_Destroy(study);
    return status;
}

void rcdStudy_Destroy(rcdStudy *study) {
    free(study->path);
    free(study->title);
    free(study->out_dir);
    free(study->cases_dir);
    rcdStudyPlan_Free(&study->plan);
    memset(study, 0, sizeof *study);
}

const rcdStudyCase *rcdStudy_FindCase(const rcdStudy *study, const char *name_or_index) {
    char *end = NULL;
    errno = 0;
    const long index = strtol(name_or_index, &end, 10);
    if (end != name_or_index && *end == '\0' && errno == 0)
        return index >= 0 && index < study->plan.case_count ? &study->plan.cases[index] : NULL;
    /* A folder path (cases/NAME/) names its case too. */
    const char *name = name_or_index;
    size_t length = strlen(name);
    while (length > 0 && name[length - 1] == '/') length--;
    size_t start = length;
    while (start > 0 && name[start - 1] != '/') start--;
    name += start;
    length -= start;
    for (int k = 0; k < study->plan.case_count; k++)
        if (strlen(study->plan.cases[k].name) == length && strncmp(study->plan.cases[k].name, name, length) == 0)
            return &study->plan.cases[k];
    return NULL;
}

void rcdStudy_CasePath(const rcdStudy *study, const rcdStudyCase *c, const char *file, char *path,
                       size_t capacity) {
    snprintf(path, capacity, "%s/%s%s%s", study->cases_dir, c->name, file && file[0] ? "/" : "", file ? file : "");
}

/* The resolved configuration as text, without the case's header lines. */
static char *print_config(const rcdConfig *config) {
    char *text = NULL;
    size_t length = 0;
    FILE *f = open_memstream(&text, &length);
    if (!f) return NULL;
    const rcdStatus status = rcdConfig_Print(config, f);
    if (fclose(f) != 0 || status != RCD_OK) {
        free(text);
        return NULL;
    }
    return text;
}

static bool file_exists(const char *path) {
    struct stat info;
    return stat(path, &info) == 0;
}

/* True when an existing case.ini describes the same run; compared after
 * reading it back, so that a rollcd that prints new keys with their
 * defaults does not count as a change. */
static bool same_case(const char *path, const char *wanted) {
    rcdConfig existing = rcdDefaultConfig();
    char ignored[RCD_STUDY_MESSAGE_CAPACITY];
    if (rcdConfig_LoadFile(&existing, path, ignored, sizeof ignored) != RCD_OK) return false;
    char *text = print_config(&existing);
    const bool same = text && strcmp(text, wanted) == 0;
    free(text);
    return same;
}

static rcdStatus prepare_case(const rcdStudy *study, const rcdStudyCase *c, char *message, size_t capacity) {
    char path[4096];
    rcdStudy_CasePath(study, c, NULL, path, sizeof path);
    int error = rcdCli_MakeDirectories(path);
    if (error != 0) {
        rcdSweep_Say(message, capacity, "cannot create the case folder '%s': %s", path, strerror(error));
        return RCD_ERR_STATE;
    }
    const rcdConfig config = case_config(study, c);
    char *body = print_config(&config);
    if (!body) {
        rcdSweep_Say(message, capacity, "out of memory");
        return RCD_ERR_OUT_OF_MEMORY;
    }
    rcdStudy_CasePath(study, c, "case.ini", path, sizeof path);
    rcdStatus status = RCD_OK;
    if (file_exists(path) && same_case(path, body)) {
        free(body);
        return RCD_OK;
    }
    char results[4096];
    rcdStudy_CasePath(study, c, "summary.json", results, sizeof results);
    bool has_results = file_exists(results);
    rcdStudy_CasePath(study, c, "checkpoint.h5", results, sizeof results);
    has_results = has_results || file_exists(results);
    if (file_exists(path) && has_results) {
        rcdSweep_Say(message, capacity,
            "case %s in %s was run with another configuration (was the study file changed?): move "
            "the folder away or choose another output folder with -o",
            c->name, study->cases_dir);
        free(body);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char *text = NULL;
    size_t length = 0;
    FILE *f = open_memstream(&text, &length);
    if (f) {
        fprintf(f, "# rollcd sweep: case %s of the study %s (%s)\n", c->name, study->title, study->path);
        fprintf(f, "# mu_s = %.15g, mu_r = %.15g, replica %d, seed %llu%s%s\n", c->mu_s, c->mu_r, c->replica,
                (unsigned long long)c->seed, study->base.preset[0] ? "; base preset " : "", study->base.preset);
        fputs(body, f);
    }
    if (!f || fclose(f) != 0) {
        rcdSweep_Say(message, capacity, "out of memory");
        status = RCD_ERR_OUT_OF_MEMORY;
    } else {
        status = rcdSweep_WriteAtomic(path, text, length, message, capacity);
    }
    free(text);
    free(body);
    return status;
}

rcdStatus rcdStudy_Prepare(const rcdStudy *study, int case_index, char *message, size_t capacity) {
    int error = rcdCli_MakeDirectories(study->cases_dir);
    if (error != 0) {
        rcdSweep_Say(message, capacity, "cannot create the study folder '%s': %s", study->cases_dir, strerror(error));
        return RCD_ERR_STATE;
    }
    for (int k = 0; k < study->plan.case_count; k++) {
        if (case_index >= 0 && k != case_index) continue;
        const rcdStatus status = prepare_case(study, &study->plan.cases[k], message, capacity);
        if (status != RCD_OK) return status;
    }
    return RCD_OK;
}

rcdCaseState rcdStudy_CaseState(const rcdStudy *study, const rcdStudyCase *c, char *message, size_t capacity) {
    char path[4096];
    if (message && capacity) message[0] = '\0';
    rcdStudy_CasePath(study, c, "summary.json", path, sizeof path);
    if (file_exists(path)) return RCD_CASE_DONE;
    rcdStudy_CasePath(study, c, "error.txt", path, sizeof path);
    size_t length = 0;
    char *text = rcdSweep_ReadFile(path, &length);
    if (!text) return RCD_CASE_PENDING;
    char *newline = strchr(text, '\n');
    if (newline) *newline = '\0';
    rcdSweep_Say(message, capacity, "%s", text[0] ? text : "failed (no message)");
    free(text);
    return RCD_CASE_FAILED;
}
