/* rollcd run configuration: INI files (libinih) with command-line
 * overrides, every key typed, ranged and documented (docs/CONFIG.md). */
#ifndef ROLLCD_CONFIG_H
#define ROLLCD_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "rollcd/experiment.h"
#include "rollcd/study.h"
#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* More than the keys there are (a static assertion in config.c says so). */
enum { RCD_CONFIG_KEY_CAPACITY = 64 };

/* A list of values as a study file gives it ("0, 0.1, 0.3"). */
enum { RCD_STUDY_LIST_CAPACITY = 1000 };
typedef struct rcdStudyList {
    int count;
    double values[RCD_STUDY_LIST_CAPACITY];
} rcdStudyList;

/* A study file's [study] section (docs/STUDY.md), read with the other keys
 * by rcdConfig_LoadStudyFile; a key's origin_line says whether it was
 * given. Each axis is a range (from, to, step), a list, or neither (the
 * base configuration's coefficient alone). */
typedef struct rcdStudyConfig {
    bool present;  /* the file has a [study] section, empty or not */
    char name[64]; /* the study's title; "" for the file's base name */
    double mu_s_from, mu_s_to, mu_s_step, mu_r_from, mu_r_to, mu_r_step;
    rcdStudyList mu_s_list, mu_r_list;
    rcdStudyList pairs;   /* mu_s, mu_r, mu_s, mu_r, ...: chosen points instead of the axes */
    int mirror;           /* 1: each pair (a, b), a != b, also as (b, a) */
    int replicas;         /* runs of each (mu_s, mu_r), seeds seed + k seed_stride (default 1) */
    uint64_t seed_stride; /* default 1 */
    double figure_mu_s, figure_mu_r; /* the partial-coefficient figure's cuts (default 0.4, 0.1) */
} rcdStudyConfig;

typedef struct rcdConfig {
    rcdPackingDef packing;
    rcdWorldDef world;  /* solver settings and coefficients */
    rcdShearDef shear;
    double sample_strain;     /* strain between measurements (time series, averages) */
    double snapshot_strain;   /* strain between stored snapshots; 0: only the last */
    double pdf_strain;        /* strain between frames pooled into the force PDFs */
    double checkpoint_strain;  /* strain between checkpoints; 0: none by strain */
    double checkpoint_seconds; /* wall-clock seconds between checkpoints; 0: none by time */
    double progress_seconds;   /* wall-clock seconds between progress lines off a terminal; 0: none */
    char preset[32];          /* the preset applied first, "" for none */
    rcdStudyConfig study;     /* [study]: only from rcdConfig_LoadStudyFile; not printed by rcdConfig_Print */
    /* Where each key got its value, so that a cross-key check (Validate)
     * names the line a user has to edit: indexed like the key table, a line
     * of origin_file (> 0), the n-th --set (-n), or 0 (default or preset). */
    int origin_line[RCD_CONFIG_KEY_CAPACITY];
    char origin_file[256];
} rcdConfig;

rcdConfig rcdDefaultConfig(void);

/* Messages are one line, naming the file, line and key where there is one.
 * All these return RCD_ERR_INVALID_ARGUMENT on bad input. */
rcdStatus rcdConfig_ApplyPreset(rcdConfig *config, const char *name, char *message, size_t capacity);
rcdStatus rcdConfig_LoadFile(rcdConfig *config, const char *path, char *message, size_t capacity);
/* The same, leaving the keys of one section (e.g. "study", which rollcd
 * sweep reads itself) unread instead of refusing them. */
rcdStatus rcdConfig_LoadFileExcept(rcdConfig *config, const char *path, const char *skipped_section,
                                   char *message, size_t capacity);
/* Parses length bytes of INI text (NUL bytes included: they are refused) as
 * if read from a file called name; LoadFile reads the file and calls this,
 * and the fuzzer (fuzz/fuzz_config.c) calls it directly. skipped_section as
 * in LoadFileExcept, or NULL. */
rcdStatus rcdConfig_LoadString(rcdConfig *config, const char *text, size_t length, const char *name,
                               const char *skipped_section, char *message, size_t capacity);
/* A study file: every section of a shear configuration and [study]
 * (which LoadFile refuses as an unknown section). */
rcdStatus rcdConfig_LoadStudyFile(rcdConfig *config, const char *path, char *message, size_t capacity);
/* "section.key=value", as given to --set (not a [study] key). */
rcdStatus rcdConfig_Set(rcdConfig *config, const char *assignment, char *message, size_t capacity);
/* Cross-key checks (d_min <= d_max, the box fits the disks, a measurement
 * fits in the step counter, ...). The message names the key a user would
 * change, after its origin: "FILE:LINE: key ...", "--set: key ..." or, for a
 * default or preset value, "key ..." alone. */
rcdStatus rcdConfig_Validate(const rcdConfig *config, char *message, size_t capacity);
/* study.pairs, when given, into pairs: the (mu_s, mu_r) values in order,
 * with study.mirror each pair's mirror right after it (none for a pair on
 * the diagonal or one whose mirror is given too), 2 *pair_count values;
 * *pair_count 0 when not given. Refused with a message naming the key:
 * pairs and axis keys together, or an odd count of values. */
enum { RCD_STUDY_PAIR_CAPACITY = 2 * RCD_STUDY_LIST_CAPACITY };
rcdStatus rcdConfig_StudyPairs(const rcdConfig *config, double pairs[RCD_STUDY_PAIR_CAPACITY], int *pair_count,
                               char *message, size_t capacity);
/* The [study] keys' cross-checks (an axis as a range or a list, the range's
 * three keys together and not empty, no value twice, at most
 * RCD_STUDY_CASE_LIMIT cases, the replicas' seeds in range), with messages
 * that name the file, line and key; then the study's axes (the base
 * configuration's coefficient for an axis not given), which the caller
 * frees. */
rcdStatus rcdConfig_StudyAxes(const rcdConfig *config, rcdStudyAxis *mu_s, rcdStudyAxis *mu_r, char *message,
                              size_t capacity);
/* The fully resolved configuration as INI, every key with its value. */
rcdStatus rcdConfig_Print(const rcdConfig *config, FILE *out);
/* The in-memory shear test (rcdShearLab) this configuration describes:
 * its packing, solver, shear, sample strain and PDF strain. */
rcdShearLabDef rcdConfig_ShearLabDef(const rcdConfig *config);
/* Markdown table of every key: section, key, default, unit, meaning. */
void rcdConfig_PrintReference(FILE *out);

#ifdef __cplusplus
}
#endif

#endif
