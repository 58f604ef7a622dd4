/* The study file and its cases: the configuration's key table reads the
 * file, [study] included (src/io/config.c), the lab makes the plan of cases
 * (src/lab/study_plan.c), and each case is the base configuration with its
 * own mu_s, mu_r and seed. Everything is checked before anything is
 * written, so that bad input never leaves a half-made study folder. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/study.h"

static char *base_name(const char *path) {
    const char *slash = strrchr(path, '/');
    return strdup(slash ? slash + 1 : path);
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
    if (capacity > 0) message[0] = '\0';
    study->base = rcdDefaultConfig();
    /* The [study] keys are read, typed and ranged by the configuration's
     * one key table (src/io/config.c), with the other sections. */
    rcdStatus status = rcdConfig_LoadStudyFile(&study->base, path, message, capacity);
    if (status != RCD_OK) return status;
    if (!study->base.study.present) {
        rcdSweep_Say(message, capacity,
                     "%s: no [study] section (a study file is a shear configuration plus a [study] section: "
                     "docs/STUDY.md)",
                     path);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    study->path = strdup(path);
    if (study->base.study.name[0]) {
        study->title = strdup(study->base.study.name);
    } else {
        study->title = base_name(path);
        if (study->title) {
            char *dot = strrchr(study->title, '.');
            if (dot && strcmp(dot, ".ini") == 0) *dot = '\0';
        }
    }
    study->figure_mu_s = study->base.study.figure_mu_s;
    study->figure_mu_r = study->base.study.figure_mu_r;
    if (!study->path || !study->title) status = RCD_ERR_OUT_OF_MEMORY;
    rcdStudyAxis mu_s = {0}, mu_r = {0};
    if (status == RCD_OK) status = rcdConfig_StudyAxes(&study->base, &mu_s, &mu_r, message, capacity);
    if (status == RCD_OK) {
        char detail[RCD_STUDY_MESSAGE_CAPACITY];
        if (rcdConfig_Validate(&study->base, detail, sizeof detail) != RCD_OK) {
            rcdSweep_Say(message, capacity, "%s%s%s", named_here(detail, path) ? "" : path,
                         named_here(detail, path) ? "" : ": ", detail);
            status = RCD_ERR_INVALID_ARGUMENT;
        }
    }
    double *pairs = malloc(RCD_STUDY_PAIR_CAPACITY * sizeof *pairs);
    int pair_count = 0;
    if (status == RCD_OK && !pairs) status = RCD_ERR_OUT_OF_MEMORY;
    if (status == RCD_OK) status = rcdConfig_StudyPairs(&study->base, pairs, &pair_count, message, capacity);
    if (status == RCD_OK) {
        rcdStudyClash clash;
        int repeated = -1;
        if (pair_count > 0) {
            rcdStudyAxis_Free(&mu_s);
            rcdStudyAxis_Free(&mu_r);
            status = rcdStudyPlan_BuildPairs(&study->plan, pairs, pair_count, study->base.study.replicas,
                                             study->base.packing.seed, study->base.study.seed_stride, &clash, &repeated);
        } else {
            status = rcdStudyPlan_Build(&study->plan, mu_s, mu_r, study->base.study.replicas, study->base.packing.seed,
                                        study->base.study.seed_stride, &clash);
        }
        /* rcdConfig_StudyPairs has refused repeated pairs and too many
         * cases, each with its line. */
        if (status == RCD_ERR_INVALID_ARGUMENT && clash.axis)
            rcdSweep_Say(message, capacity, "%s: %s values %.15g and %.15g are too close to name apart", path,
                         clash.axis, clash.first, clash.second);
        else if (status == RCD_ERR_INVALID_ARGUMENT)
            rcdSweep_Say(message, capacity, "%s: the study's plan is refused (repeated pair %d)", path, repeated);
        else if (status == RCD_ERR_OUT_OF_MEMORY)
            rcdSweep_Say(message, capacity, "%s: out of memory for the study's plan", path);
    } else {
        rcdStudyAxis_Free(&mu_s);
        rcdStudyAxis_Free(&mu_r);
    }
    free(pairs);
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
