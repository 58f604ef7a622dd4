/* The configuration registry: one table row per key, so parsing, printing,
 * validation and the reference documentation cannot drift apart. */
#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/message.h"
#include "rollcd/config.h"
#include "util/nearest.h"

/* KEY_SOLVER_VARIANT, KEY_CONTACT_RULE, KEY_ROLLING_LEVER: enums of the engine, written as one
 * of their names (choice_name). KEY_SETTLE_VARIANT: a variant, or "solver"
 * (stored as -1) for solver.variant's. */
typedef enum KeyType {
    KEY_DOUBLE,
    KEY_COEFFICIENT,
    KEY_INT,
    KEY_SEED,
    KEY_SOLVER_VARIANT,
    KEY_CONTACT_RULE,
    KEY_ROLLING_LEVER,
    KEY_SETTLE_VARIANT,
    KEY_NAME, /* text of up to 63 characters, no quotes, backslashes or control characters */
    KEY_LIST  /* rcdStudyList: numbers in [min, max], separated by commas or blanks */
} KeyType;

typedef struct KeySpec {
    const char *section, *name;
    KeyType type;
    size_t offset;
    double min, max;     /* inclusive range */
    bool min_exclusive;
    const char *unit, *doc;
} KeySpec;

/* An enum key is stored through an int: gcc gives an enum without negative
 * values the type unsigned int, which an int lvalue may access. */
_Static_assert(sizeof(rcdSolverVariant) == sizeof(int), "enum keys are stored as int");
_Static_assert(sizeof(rcdContactRule) == sizeof(int), "enum keys are stored as int");
_Static_assert(sizeof(rcdRollingLever) == sizeof(int), "enum keys are stored as int");

/* The name of an enum key's choice, from 0 up, NULL past the last: the
 * engine's own names are the only spelling. */
static const char *choice_name(KeyType type, int value) {
    if (type == KEY_SOLVER_VARIANT && value >= 0) return rcdSolverVariant_String((rcdSolverVariant)value);
    if (type == KEY_CONTACT_RULE && value >= 0) return rcdContactRule_String((rcdContactRule)value);
    if (type == KEY_ROLLING_LEVER && value >= 0) return rcdRollingLever_String((rcdRollingLever)value);
    if (type == KEY_SETTLE_VARIANT && value == 0) return "solver";
    if (type == KEY_SETTLE_VARIANT && value > 0) return rcdSolverVariant_String((rcdSolverVariant)(value - 1));
    return NULL;
}

/* The value stored for choice 0: "solver" is -1. */
static int first_choice_value(KeyType type) { return type == KEY_SETTLE_VARIANT ? -1 : 0; }

#define AT(field) offsetof(rcdConfig, field)
static const KeySpec keys[] = {
    {"sample", "n_particles", KEY_INT, AT(packing.disk_count), 1, 1e8, false, "-", "number of disks N (at least 20)"},
    {"sample", "seed", KEY_SEED, AT(packing.seed), 0, 1.8e19, false, "-", "random seed of sizes and deposition"},
    {"sample", "d_min", KEY_DOUBLE, AT(packing.d_min), 0, 1e6, true, "d", "smallest diameter"},
    {"sample", "d_max", KEY_DOUBLE, AT(packing.d_max), 0, 1e6, true, "d", "largest diameter"},
    {"sample", "box_width", KEY_DOUBLE, AT(packing.box_width), 0, 1e9, false, "d",
     "box width L, at least 4 d_max; 0: 100 <d> sqrt(N / 7500), the article's aspect, or 4 d_max if wider"},
    {"sample", "top_wall_mass_per_width", KEY_DOUBLE, AT(packing.top_wall_mass_per_width), 0, 1e9, true,
     "rho d", "top wall mass divided by L"},
    {"sample", "settle_max_steps", KEY_INT, AT(packing.settle_max_steps), 0, 1e9, false, "steps",
     "step limit of settling under the pressure"},
    {"sample", "settle_displacement", KEY_DOUBLE, AT(packing.settle_displacement), 0, 1e3, true, "d",
     "settled when the top wall moves less than this per quench interval"},
    {"sample", "settle_quench_interval", KEY_INT, AT(packing.settle_quench_interval), 1, 1e9, false, "steps",
     "kinetic energy removed every this many steps while settling"},
    {"sample", "settle_tolerance", KEY_DOUBLE, AT(packing.settle_tolerance), 0, 1, false, "-",
     "NLGS tolerance while settling; 0: solver.tolerance"},
    {"sample", "settle_max_sweeps", KEY_INT, AT(packing.settle_max_sweeps), 0, 1e9, false, "-",
     "NLGS sweep limit while settling; 0: solver.max_sweeps"},
    {"sample", "settle_time_step", KEY_DOUBLE, AT(packing.settle_time_step), 0, 1e3, false, "d sqrt(rho/sigma)",
     "time step while settling; 0: solver.time_step"},
    {"sample", "settle_variant", KEY_SETTLE_VARIANT, AT(packing.settle_variant), 0, 0, false, "-",
     "NLGS variant while settling (so that runs of other variants shear the same packing); solver: "
     "solver.variant"},
    {"sample", "settle_speed_cap", KEY_DOUBLE, AT(packing.settle_speed_cap), 0, 1e3, true, "sqrt(sigma/rho)",
     "speed limit while settling (impact overlaps are below dt times the speed)"},
    {"material", "mu_s", KEY_DOUBLE, AT(world.mu_s), 0, 1e6, false, "-", "sliding friction coefficient"},
    {"material", "mu_r", KEY_DOUBLE, AT(world.mu_r), 0, 1e6, false, "-",
     "rolling friction coefficient (threshold mu_r l f_n, l the material.rolling_lever)"},
    {"material", "rolling_lever", KEY_ROLLING_LEVER, AT(world.rolling_lever), 0, 0, false, "-",
     "lever l of the disk-disk rolling law: sum (R_i + R_j, the article's), mean ((R_i + R_j) / 2) or "
     "harmonic_mean (2 R_i R_j / (R_i + R_j)); a wall contact's lever is R; docs/MODEL.md"},
    {"material", "wall_mu_s", KEY_COEFFICIENT, AT(world.wall_mu_s), 0, INFINITY, false, "-",
     "sliding friction at the walls; inf: sliding inhibited (docs/MODEL.md, rough walls)"},
    {"material", "wall_mu_r", KEY_COEFFICIENT, AT(world.wall_mu_r), 0, INFINITY, false, "-",
     "rolling friction at the walls (lever R); inf: rolling inhibited"},
    {"shear", "pressure", KEY_DOUBLE, AT(shear.pressure), 0, 1e9, true, "sigma", "confining pressure"},
    {"shear", "inertial_number", KEY_DOUBLE, AT(shear.inertial_number), 0, 1, true, "-",
     "target inertial number I = gamma_dot <d> / sqrt(sigma / rho)"},
    {"shear", "strain", KEY_DOUBLE, AT(shear.strain), 0, 1e6, true, "-", "cumulative shear strain to reach"},
    {"shear", "steady_fraction", KEY_DOUBLE, AT(shear.steady_fraction), 0, 1, true, "-",
     "averages over this last fraction of the strain"},
    {"faults", "max_speed", KEY_DOUBLE, AT(shear.max_speed), 0, 1e12, false, "sqrt(sigma/rho)",
     "runaway: stop when a disk moves faster than the top wall's speed plus this; 0: off"},
    {"faults", "max_nonconverged_streak", KEY_INT, AT(shear.max_nonconverged_streak), 0, 1e9, false, "steps",
     "stop after this many steps in a row at the sweep limit; 0: off"},
    {"faults", "max_detached_steps", KEY_INT, AT(shear.max_detached_steps), 0, 1e9, false, "steps",
     "stop after this many steps in a row without a force on the top wall; 0: off"},
    {"solver", "time_step", KEY_DOUBLE, AT(world.time_step), 0, 1e3, true, "d sqrt(rho/sigma)", "time step dt"},
    {"solver", "theta", KEY_DOUBLE, AT(world.theta), 0, 1, true, "-", "Moreau-Jean theta"},
    {"solver", "tolerance", KEY_DOUBLE, AT(world.tolerance), 0, 1, true, "-",
     "NLGS stop: relative change of impulses over a sweep"},
    {"solver", "max_sweeps", KEY_INT, AT(world.max_sweeps), 1, 1e9, false, "-", "NLGS sweep limit per step"},
    {"solver", "alert_distance", KEY_DOUBLE, AT(world.alert_distance), 0, 1e6, true, "d",
     "broad-phase margin on the gap"},
    {"solver", "variant", KEY_SOLVER_VARIANT, AT(world.solver_variant), 0, 0, false, "-",
     "NLGS variant: serial (contacts in order, the reference), coloured (contacts sharing no disk solved "
     "in parallel; another Gauss-Seidel order), accelerated (contacts by height, Nesterov momentum between "
     "sweeps, also stopped on the natural-map residual) or coloured-accelerated (the coloured sweeps with the "
     "accelerated variant's momentum and stop; the default, the fastest on the shear benchmarks: "
     "docs/PERFORMANCE.md)"},
    {"solver", "contacts", KEY_CONTACT_RULE, AT(world.contact_rule), 0, 0, false, "-",
     "contact rule: speculative (predicted closings enforced with u_n >= -g'/dt: no impact overlaps) or plain "
     "(enforced once the anticipated gap g' <= 0, with u_n >= 0); docs/MODEL.md"},
    {"solver", "closing_rounds", KEY_INT, AT(world.closing_rounds), 0, 1000, false, "-",
     "speculative rule: times a step is solved again with the contacts it closed without enforcing them "
     "(0: never, the step as first solved); docs/MODEL.md"},
    {"solver", "overlap_relaxation", KEY_DOUBLE, AT(world.overlap_relaxation), 0, 1, false, "-",
     "speculative rule: an enforced contact overlapping by more than solver.overlap_slop times its size "
     "R_i + R_j (R at a wall) must open at this fraction of the excess a step, against the overlap creep of "
     "long-lived contacts; 0: off; docs/MODEL.md"},
    {"solver", "overlap_slop", KEY_DOUBLE, AT(world.overlap_slop), 0, 0.1, false, "-",
     "the overlap, in units of the contact's size, that solver.overlap_relaxation leaves alone"},
    {"solver", "threads", KEY_INT, AT(world.solver_threads), 0, RCD_SOLVER_MAX_THREADS, false, "-",
     "threads of the coloured variants (same results for any count; 1 by default: two threads pay off only "
     "from about 10^4 disks, docs/PERFORMANCE.md); 0: OpenMP's default (OMP_NUM_THREADS, else every core)"},
    {"output", "sample_strain", KEY_DOUBLE, AT(sample_strain), 0, 1e6, true, "-",
     "strain between measurements (time series and averages), each at the step that crosses a multiple"},
    {"output", "snapshot_strain", KEY_DOUBLE, AT(snapshot_strain), 0, 1e6, false, "-",
     "strain between stored snapshots, each at the step that crosses a multiple; 0: the last one only"},
    {"output", "pdf_strain", KEY_DOUBLE, AT(pdf_strain), 0, 1e6, true, "-",
     "strain between frames pooled into the force PDFs: at the steady state's start, then at the step "
     "that crosses each multiple"},
    {"output", "checkpoint_strain", KEY_DOUBLE, AT(checkpoint_strain), 0, 1e6, false, "-",
     "strain between checkpoints (rollcd resume); 0: none by strain"},
    {"output", "progress_seconds", KEY_DOUBLE, AT(progress_seconds), 0, 1e9, false, "s",
     "off a terminal (pipe, nohup, batch job): a progress line on stderr this often, and at the first "
     "measurement; while settling, a line this often (step, the top wall's move against the criterion), on a "
     "terminal too; 0: none (rollcd shear --quiet: none anywhere)"},
    {"output", "checkpoint_seconds", KEY_DOUBLE, AT(checkpoint_seconds), 0, 1e9, false, "s",
     "wall-clock time between checkpoints; 0: none by time"},
    /* A study file's own keys (rollcd sweep, docs/STUDY.md). */
    {"study", "name", KEY_NAME, AT(study.name), 0, 0, false, "-",
     "rollcd sweep: the study's title in its figures; empty: the file's base name"},
    {"study", "mu_s_from", KEY_DOUBLE, AT(study.mu_s_from), 0, 1e6, false, "-",
     "rollcd sweep: the first mu_s of a range (with mu_s_to and mu_s_step; or mu_s_list; neither: material.mu_s)"},
    {"study", "mu_s_to", KEY_DOUBLE, AT(study.mu_s_to), 0, 1e6, false, "-", "rollcd sweep: the last mu_s of the range"},
    {"study", "mu_s_step", KEY_DOUBLE, AT(study.mu_s_step), 0, 1e6, true, "-", "rollcd sweep: the range's step"},
    {"study", "mu_s_list", KEY_LIST, AT(study.mu_s_list), 0, 1e6, false, "-",
     "rollcd sweep: the values of mu_s, separated by commas or blanks (instead of a range)"},
    {"study", "mu_r_from", KEY_DOUBLE, AT(study.mu_r_from), 0, 1e6, false, "-",
     "rollcd sweep: the first mu_r of a range (with mu_r_to and mu_r_step; or mu_r_list; neither: material.mu_r)"},
    {"study", "mu_r_to", KEY_DOUBLE, AT(study.mu_r_to), 0, 1e6, false, "-", "rollcd sweep: the last mu_r of the range"},
    {"study", "mu_r_step", KEY_DOUBLE, AT(study.mu_r_step), 0, 1e6, true, "-", "rollcd sweep: the range's step"},
    {"study", "mu_r_list", KEY_LIST, AT(study.mu_r_list), 0, 1e6, false, "-",
     "rollcd sweep: the values of mu_r (instead of a range)"},
    {"study", "pairs", KEY_LIST, AT(study.pairs), 0, 1e6, false, "-",
     "rollcd sweep: chosen points instead of the mu_s and mu_r axes, as mu_s mu_r pairs (\"0.1 0.15, 0.15 0.1\"), "
     "run in the order given"},
    {"study", "mirror", KEY_INT, AT(study.mirror), 0, 1, false, "-",
     "rollcd sweep: 1: each of study.pairs' (a, b) with a != b also as (b, a), right after it"},
    {"study", "replicas", KEY_INT, AT(study.replicas), 1, 10000, false, "-",
     "rollcd sweep: runs of each (mu_s, mu_r), with seeds sample.seed + k seed_stride"},
    {"study", "seed_stride", KEY_SEED, AT(study.seed_stride), 1, 1e12, false, "-",
     "rollcd sweep: the step between the replicas' seeds"},
    {"study", "figure_mu_s", KEY_DOUBLE, AT(study.figure_mu_s), 0, 1e6, false, "-",
     "rollcd sweep: the mu_s of the partial coefficients' cut against mu_r"},
    {"study", "figure_mu_r", KEY_DOUBLE, AT(study.figure_mu_r), 0, 1e6, false, "-",
     "rollcd sweep: the mu_r of the partial coefficients' cut against mu_s"},
};
#undef AT

/* Keys of earlier releases, still printed in the config.ini and case.ini
 * of finished runs and studies. A retired key is read only at the value
 * every such file holds unless a user changed it (its old default), and then
 * stands for the replacement's default: finished cases stay finished and
 * resumable, since a fault rule that never tripped left the run as it was.
 * Any other value is refused, naming the replacement. */
typedef struct RetiredKey {
    const char *section, *name;
    double old_default;
    const char *replacement;
} RetiredKey;
static const RetiredKey retired_keys[] = {
    {"faults", "max_speed_factor", 100.0,
     "faults.max_speed (the runaway limit is now the wall's speed plus this many sqrt(sigma/rho))"},
};

static const RetiredKey *find_retired(const char *section, const char *name) {
    for (size_t k = 0; k < sizeof retired_keys / sizeof retired_keys[0]; k++)
        if (strcmp(retired_keys[k].section, section) == 0 && strcmp(retired_keys[k].name, name) == 0)
            return &retired_keys[k];
    return NULL;
}

enum { KEY_COUNT = sizeof keys / sizeof keys[0] };
_Static_assert((int)KEY_COUNT <= (int)RCD_CONFIG_KEY_CAPACITY, "rcdConfig.origin_line is too short for the key table");

rcdConfig rcdDefaultConfig(void) {
    rcdConfig c;
    memset(&c, 0, sizeof c);
    c.packing = rcdDefaultPackingDef();
    c.world = rcdDefaultWorldDef();
    c.world.mu_s = 0.4;
    c.world.mu_r = 0.1;
    c.shear = rcdDefaultShearDef();
    c.sample_strain = 0.01;
    c.snapshot_strain = 0.0;
    c.pdf_strain = 0.05;
    c.checkpoint_strain = 0.1;
    c.checkpoint_seconds = 600.0;
    c.progress_seconds = 60.0;
    c.study.replicas = 1;
    c.study.seed_stride = 1;
    c.study.figure_mu_s = 0.4;
    c.study.figure_mu_r = 0.1;
    return c;
}


/* Values are echoed in messages cut to this many characters, so that a line
 * stays readable whatever was written. */
enum { SHOWN_CHARACTERS = 40 };

static void shown(char *out, size_t capacity, const char *text) {
    if (strlen(text) <= SHOWN_CHARACTERS) snprintf(out, capacity, "%s", text);
    else snprintf(out, capacity, "%.*s...", (int)SHOWN_CHARACTERS, text);
}

static const KeySpec *find_key(const char *section, const char *name) {
    for (int k = 0; k < KEY_COUNT; k++)
        if (strcmp(keys[k].section, section) == 0 && strcmp(keys[k].name, name) == 0) return &keys[k];
    return NULL;
}

/* The [study] keys exist only in a study file (rcdConfig_LoadStudyFile). */
static bool visible(const KeySpec *key, bool study) { return study || strcmp(key->section, "study") != 0; }

/* A key of that name in another section, for "did you mean" hints. */
static const KeySpec *find_name(const char *name, bool study) {
    for (int k = 0; k < KEY_COUNT; k++)
        if (visible(&keys[k], study) && strcmp(keys[k].name, name) == 0) return &keys[k];
    return NULL;
}

/* The key nearest to section.name by edit distance, within reach; NULL
 * when none is near enough (a typo, not another key). */
static const KeySpec *find_near(const char *section, const char *name, bool study) {
    char wanted[160], candidate[160];
    snprintf(wanted, sizeof wanted, "%s.%s", section, name);
    const KeySpec *best = NULL;
    int best_distance = rcdNearest_Reach(wanted) + 1;
    for (int k = 0; k < KEY_COUNT; k++) {
        if (!visible(&keys[k], study)) continue;
        snprintf(candidate, sizeof candidate, "%s.%s", keys[k].section, keys[k].name);
        const int d = rcdNearest_Distance(wanted, candidate);
        if (d < best_distance) {
            best = &keys[k];
            best_distance = d;
        }
    }
    return best;
}

static bool is_section(const char *name, bool study) {
    for (int k = 0; k < KEY_COUNT; k++)
        if (visible(&keys[k], study) && strcmp(keys[k].section, name) == 0) return true;
    return false;
}

static size_t value_size(KeyType type) {
    switch (type) {
    case KEY_DOUBLE:
    case KEY_COEFFICIENT: return sizeof(double);
    case KEY_INT:
    case KEY_SOLVER_VARIANT:
    case KEY_CONTACT_RULE:
    case KEY_ROLLING_LEVER:
    case KEY_SETTLE_VARIANT: return sizeof(int);
    case KEY_SEED: return sizeof(uint64_t);
    case KEY_NAME: return sizeof ((rcdStudyConfig *)0)->name;
    case KEY_LIST: return sizeof(rcdStudyList);
    }
    return 0;
}

static double key_value(const rcdConfig *c, const KeySpec *key) {
    const char *field = (const char *)c + key->offset;
    switch (key->type) {
    case KEY_DOUBLE:
    case KEY_COEFFICIENT: return *(const double *)field;
    case KEY_INT:
    case KEY_SOLVER_VARIANT:
    case KEY_CONTACT_RULE:
    case KEY_ROLLING_LEVER:
    case KEY_SETTLE_VARIANT: return *(const int *)field;
    case KEY_SEED: return (double)*(const uint64_t *)field;
    case KEY_NAME:
    case KEY_LIST: return NAN; /* not numbers: no cross-key check reads them */
    }
    return 0.0;
}

/* Digits only (an optional '+', surrounding blanks): the one spelling that
 * carries every bit of a 64-bit seed. */
static bool is_plain_integer(const char *text) {
    while (*text == ' ' || *text == '\t') text++;
    if (*text == '+') text++;
    if (!isdigit((unsigned char)*text)) return false;
    while (isdigit((unsigned char)*text)) text++;
    while (*text == ' ' || *text == '\t') text++;
    return *text == '\0';
}

/* "serial, coloured": the names an enum key accepts. */
static void list_choices(const KeySpec *key, char *out, size_t capacity) {
    size_t used = 0;
    out[0] = '\0';
    for (int v = 0; choice_name(key->type, v) && used < capacity; v++)
        used += (size_t)snprintf(out + used, capacity - used, "%s%s", v ? ", " : "", choice_name(key->type, v));
}

static rcdStatus set_choice(rcdConfig *c, const KeySpec *key, const char *text, const char *where, int origin,
                            char *message, size_t capacity) {
    char choices[200];
    list_choices(key, choices, sizeof choices);
    /* Blanks around a name, as around a number, are not part of it. */
    while (*text == ' ' || *text == '\t') text++;
    size_t length = strlen(text);
    while (length > 0 && (text[length - 1] == ' ' || text[length - 1] == '\t')) length--;
    if (length == 0) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': empty value (expected one of: %s)", where, key->section,
            key->name, choices);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int v = 0; choice_name(key->type, v); v++) {
        const char *name = choice_name(key->type, v);
        if (strlen(name) == length && strncmp(name, text, length) == 0) {
            *(int *)((char *)c + key->offset) = v + first_choice_value(key->type);
            c->origin_line[key - keys] = origin;
            return RCD_OK;
        }
    }
    char quoted[SHOWN_CHARACTERS + 8];
    shown(quoted, sizeof quoted, text);
    rcdMessage_Say(message, capacity, "%s: key '%s.%s': '%s' is not one of: %s", where, key->section, key->name, quoted,
        choices);
    return RCD_ERR_INVALID_ARGUMENT;
}

/* Parses and range-checks one value; where names the origin ("FILE:LINE"
 * or "--set"), recorded as origin (rcdConfig.origin_line) when accepted. */
static rcdStatus set_name(rcdConfig *c, const KeySpec *key, const char *text, const char *where, int origin,
                          char *message, size_t capacity) {
    char *field = (char *)c + key->offset;
    const size_t room = value_size(key->type);
    for (const char *p = text; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == '\'' || *p == '"' || *p == '\\') {
            rcdMessage_Say(message, capacity, "%s: key '%s.%s': quotes, backslashes and control characters are not "
                           "allowed", where, key->section, key->name);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    if (strlen(text) >= room) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': longer than %zu characters", where, key->section, key->name,
                       room - 1);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    snprintf(field, room, "%s", text);
    c->origin_line[key - keys] = origin;
    return RCD_OK;
}

/* study.pairs is a list of pairs: two numbers between commas, each group
 * "mu_s mu_r". */
static bool is_pairs_key(const KeySpec *key) { return strcmp(key->section, "study") == 0 && strcmp(key->name, "pairs") == 0; }

static rcdStatus set_list(rcdConfig *c, const KeySpec *key, const char *text, const char *where, int origin,
                          char *message, size_t capacity) {
    rcdStudyList list = {0};
    const char *p = text;
    int in_group = 0, group = 1;
    for (;;) {
        while (*p == ' ' || *p == '\t') p++;
        if (*p == ',' || !*p) {
            if (is_pairs_key(key) && (in_group != 0 || *p == ',') && in_group != 2) {
                rcdMessage_Say(message, capacity,
                               "%s: key '%s.%s': pair %d has %d values (each pair is mu_s mu_r, pairs separated "
                               "by commas)",
                               where, key->section, key->name, group, in_group);
                return RCD_ERR_INVALID_ARGUMENT;
            }
            if (!*p) break;
            p++;
            in_group = 0;
            group++;
            continue;
        }
        in_group++;
        size_t length = strcspn(p, ", \t");
        char item[64], quoted[SHOWN_CHARACTERS + 8];
        snprintf(item, sizeof item, "%.*s", (int)(length < sizeof item ? length : sizeof item - 1), p);
        shown(quoted, sizeof quoted, item);
        char *end = NULL;
        errno = 0;
        const double value = strtod(item, &end);
        if (end == item || *end != '\0' || errno == ERANGE || !isfinite(value) || strpbrk(item, "xX")) {
            rcdMessage_Say(message, capacity, "%s: key '%s.%s': '%s' is not a finite number", where, key->section,
                           key->name, quoted);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (value < key->min || value > key->max) {
            rcdMessage_Say(message, capacity, "%s: key '%s.%s': %s is out of range (must be >= %g, at most %g)", where,
                           key->section, key->name, quoted, key->min, key->max);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (list.count == RCD_STUDY_LIST_CAPACITY) {
            rcdMessage_Say(message, capacity, "%s: key '%s.%s': more than %d values", where, key->section, key->name,
                           RCD_STUDY_LIST_CAPACITY);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        list.values[list.count++] = value;
        p += length;
    }
    if (list.count == 0) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': the list is empty: the grid is empty", where, key->section,
                       key->name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    memcpy((char *)c + key->offset, &list, sizeof list);
    c->origin_line[key - keys] = origin;
    return RCD_OK;
}

static rcdStatus set_value(rcdConfig *c, const KeySpec *key, const char *text, const char *where, int origin,
                           char *message, size_t capacity) {
    if (key->type == KEY_SOLVER_VARIANT || key->type == KEY_CONTACT_RULE || key->type == KEY_ROLLING_LEVER ||
        key->type == KEY_SETTLE_VARIANT)
        return set_choice(c, key, text, where, origin, message, capacity);
    if (key->type == KEY_NAME) return set_name(c, key, text, where, origin, message, capacity);
    if (key->type == KEY_LIST) return set_list(c, key, text, where, origin, message, capacity);
    char quoted[SHOWN_CHARACTERS + 8];
    shown(quoted, sizeof quoted, text);
    const char *kind = key->type == KEY_COEFFICIENT ? "a number or inf"
                       : key->type == KEY_DOUBLE    ? "a finite number"
                                                    : "an integer";
    if (text[0] == '\0') {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': empty value (expected %s)", where, key->section, key->name,
            kind);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char *end = NULL;
    errno = 0;
    const double value = strtod(text, &end);
    const bool overflow = errno == ERANGE;
    while (*end == ' ' || *end == '\t') end++;
    /* strtod also reads hexadecimal ("0x1p3"), which nobody writes in a
     * configuration on purpose. */
    if (end == text || *end != '\0' || strpbrk(text, "xX") || isnan(value) ||
        (isinf(value) && !overflow && key->type != KEY_COEFFICIENT)) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': '%s' is not %s", where, key->section, key->name, quoted, kind);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (overflow) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': %s is out of range (not representable as a double)", where, key->section,
            key->name, quoted);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if ((key->type == KEY_INT || key->type == KEY_SEED) && value != floor(value)) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': '%s' is not an integer", where, key->section, key->name, quoted);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char *field = (char *)c + key->offset;
    if (key->type == KEY_SEED && value >= 0.0) {
        /* A double holds integers exactly only up to 2^53. */
        uint64_t seed = 0;
        if (is_plain_integer(text)) {
            errno = 0;
            seed = strtoull(text, NULL, 10);
            if (errno == ERANGE) {
                rcdMessage_Say(message, capacity, "%s: key '%s.%s': %s is out of range (at most %llu)", where, key->section,
                    key->name, quoted, (unsigned long long)UINT64_MAX);
                return RCD_ERR_INVALID_ARGUMENT;
            }
        } else if (value > 9007199254740992.0) {
            rcdMessage_Say(message, capacity, "%s: key '%s.%s': '%s' is not exact: write a seed above 2^53 in digits", where,
                key->section, key->name, quoted);
            return RCD_ERR_INVALID_ARGUMENT;
        } else {
            seed = (uint64_t)value;
        }
        *(uint64_t *)field = seed;
        c->origin_line[key - keys] = origin;
        return RCD_OK;
    }
    const bool below = key->min_exclusive ? !(value > key->min) : !(value >= key->min);
    if (below || value > key->max) {
        rcdMessage_Say(message, capacity, "%s: key '%s.%s': %s is out of range (%s %g, at most %g)", where, key->section,
            key->name, quoted, key->min_exclusive ? "must be >" : "must be >=", key->min, key->max);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    switch (key->type) {
    case KEY_DOUBLE:
    case KEY_COEFFICIENT:
        *(double *)field = value;
        /* The lab's packing and shear definitions each carry the pressure,
         * so that each stands alone; the file has one key for both. */
        if ((void *)field == (void *)&c->shear.pressure) c->packing.pressure = value;
        break;
    case KEY_INT: *(int *)field = (int)value; break;
    case KEY_SEED: *(uint64_t *)field = (uint64_t)value; break;
    case KEY_SOLVER_VARIANT:
    case KEY_CONTACT_RULE:
    case KEY_ROLLING_LEVER:
    case KEY_SETTLE_VARIANT: /* set_choice */
    case KEY_NAME:           /* set_name */
    case KEY_LIST: break;    /* set_list */
    }
    c->origin_line[key - keys] = origin;
    return RCD_OK;
}

rcdStatus rcdConfig_ApplyPreset(rcdConfig *c, const char *name, char *message, size_t capacity) {
    if (strcmp(name, "estrada2008") == 0) {
        /* Estrada, Taboada & Radjai (2008), sec. II C: 7500 disks, width
         * 100 <d>, dt = 0.01, I = 1e-4, gamma = 5. */
        c->packing.disk_count = 7500;
        c->packing.box_width = 0.0;
        c->world.time_step = 0.01;
        c->shear.inertial_number = 1e-4;
        c->shear.strain = 5.0;
        snprintf(c->preset, sizeof c->preset, "%s", name);
        return RCD_OK;
    }
    if (strcmp(name, "default") == 0 || name[0] == '\0') {
        *c = rcdDefaultConfig();
        return RCD_OK;
    }
    rcdMessage_Say(message, capacity, "unknown preset '%s' (known: default, estrada2008)", name);
    return RCD_ERR_INVALID_ARGUMENT;
}

/* Larger than any configuration anyone writes, small enough to read whole. */
#define MAX_FILE_BYTES (1 << 20)

typedef struct LoadState {
    rcdConfig *config;
    const char *path;
    char *message;
    size_t capacity;
    rcdStatus status;
    const char *text;   /* the whole file */
    size_t length, position;
    int line;       /* of the line read last */
    int error_line; /* of the first entry refused by the handler or the reader */
    const char *skipped_section; /* entries of this section are left to the caller; NULL: none */
    bool study;          /* a study file: [study] and its keys exist */
    int seen[KEY_COUNT]; /* line of each key's entry, 0 before it */
    int preset_line;
} LoadState;

static void refuse(LoadState *s, const char *format, ...) {
    char text[512];
    va_list args;
    va_start(args, format);
    vsnprintf(text, sizeof text, format, args);
    va_end(args);
    rcdMessage_Say(s->message, s->capacity, "%s:%d: %s", s->path, s->line, text);
    s->status = RCD_ERR_INVALID_ARGUMENT;
    s->error_line = s->line;
}

/* A "[name]" line: only the table's sections (and the skipped one) exist,
 * and nothing but a comment may follow the bracket. */
static void check_section(LoadState *s, char *line) {
    char *close = strchr(line, ']');
    if (!close) return; /* inih reports the unclosed header */
    const char *after = close + 1;
    while (*after && *after != '\n' && isspace((unsigned char)*after)) after++;
    if (*after != '\0' && *after != '\n' && *after != ';' && *after != '#') {
        refuse(s, "text after the section header (expected '[section]')");
        return;
    }
    *close = '\0';
    const char *name = line + 1;
    const bool known = is_section(name, s->study) || (s->skipped_section && strcmp(name, s->skipped_section) == 0);
    if (s->study && strcmp(name, "study") == 0) s->config->study.present = true;
    char quoted[SHOWN_CHARACTERS + 8];
    shown(quoted, sizeof quoted, name);
    *close = ']';
    if (!known) refuse(s, "unknown section '[%s]'", quoted);
}

/* Debian's libinih calls handlers without line numbers, so the reader counts
 * them: inih reads one line per call and handles it before the next. The
 * reader also refuses what inih would silently get wrong: NUL bytes (the
 * rest of the line would vanish), lines longer than its buffer (it would
 * split them into several lines) and unknown sections (their keys would
 * only be reported one by one). Returning NULL ends the parse: the first
 * error is the one reported. */
static char *read_line(char *buffer, int size, void *stream) {
    LoadState *s = stream;
    if (s->status != RCD_OK || s->position >= s->length || size < 3) return NULL;
    const char *start = s->text + s->position;
    const char *newline = memchr(start, '\n', s->length - s->position);
    const size_t length = newline ? (size_t)(newline - start) + 1 : s->length - s->position;
    s->position += length;
    s->line++;
    if (memchr(start, '\0', length)) {
        refuse(s, "NUL byte (not a text file?)");
        return NULL;
    }
    const char *p = start, *end = start + length;
    if (s->line == 1 && length >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
    /* Indentation is dropped: inih would take an indented "mu_r = 0.1" for
     * more of the previous key's value (a continuation line). */
    while (p < end && *p != '\n' && isspace((unsigned char)*p)) p++;
    const size_t kept = (size_t)(end - p);
    if (kept + 1 > (size_t)size) {
        refuse(s, "line longer than %d characters", size - 2);
        return NULL;
    }
    memcpy(buffer, p, kept);
    buffer[kept] = '\0';
    if (buffer[0] == '[') check_section(s, buffer);
    return s->status == RCD_OK ? buffer : NULL;
}

/* A preset line sets many keys at once: those it changed now come from it. */
static void apply_preset(LoadState *s, const char *value) {
    rcdConfig *c = s->config;
    const rcdConfig before = *c;
    char inner[256];
    if (rcdConfig_ApplyPreset(c, value, inner, sizeof inner) != RCD_OK) {
        refuse(s, "key 'preset': %s", inner);
        return;
    }
    memcpy(c->origin_line, before.origin_line, sizeof c->origin_line);
    memcpy(c->origin_file, before.origin_file, sizeof c->origin_file);
    for (int k = 0; k < KEY_COUNT; k++)
        if (memcmp((const char *)c + keys[k].offset, (const char *)&before + keys[k].offset,
                   value_size(keys[k].type)) != 0)
            c->origin_line[k] = s->line;
}

static int on_entry(void *user, const char *section, const char *name, const char *value) {
    LoadState *s = user;
    if (s->status != RCD_OK) return 0;
    if (s->skipped_section && strcmp(section, s->skipped_section) == 0) return 1;
    char quoted[SHOWN_CHARACTERS + 8];
    shown(quoted, sizeof quoted, name);
    if (strcmp(section, "") == 0 && strcmp(name, "preset") == 0) {
        if (s->preset_line) refuse(s, "key 'preset': set again (first at line %d)", s->preset_line);
        else apply_preset(s, value);
        s->preset_line = s->line;
        return s->status == RCD_OK;
    }
    const KeySpec *key = find_key(section, name);
    if (key && !visible(key, s->study)) key = NULL;
    const RetiredKey *retired = key ? NULL : find_retired(section, name);
    if (retired) {
        char *end = NULL;
        const double old = strtod(value, &end);
        if (end != value && *end == '\0' && old == retired->old_default) return 1;
        refuse(s, "key '%s.%s' was retired: use %s", section, quoted, retired->replacement);
        return 0;
    }
    if (!key) {
        const KeySpec *other = find_name(name, s->study);
        if (section[0] == '\0' && other)
            refuse(s, "key '%s' is outside any section (it belongs under [%s])", quoted, other->section);
        else if (section[0] == '\0')
            refuse(s, "unknown key '%s' (outside any section)", quoted);
        else if (other)
            refuse(s, "unknown key '%s.%s' (did you mean %s.%s?)", section, quoted, other->section, other->name);
        else if (strcmp(name, "preset") == 0)
            refuse(s, "unknown key '%s.preset' (preset goes before any section)", section);
        else if ((other = find_near(section, name, s->study)) != NULL)
            refuse(s, "unknown key '%s.%s' (did you mean %s.%s?)", section, quoted, other->section, other->name);
        else
            refuse(s, "unknown key '%s.%s'", section, quoted);
        return 0;
    }
    const int k = (int)(key - keys);
    if (s->seen[k]) {
        refuse(s, "key '%s.%s': set again (first at line %d)", key->section, key->name, s->seen[k]);
        return 0;
    }
    s->seen[k] = s->line;
    char where[4200];
    snprintf(where, sizeof where, "%s:%d", s->path, s->line);
    s->status = set_value(s->config, key, value, where, s->line, s->message, s->capacity);
    if (s->status != RCD_OK) s->error_line = s->line;
    return s->status == RCD_OK;
}

static rcdStatus load_string(rcdConfig *c, const char *text, size_t length, const char *name,
                             const char *skipped_section, bool study, char *message, size_t capacity) {
    if (!c || !name || (!text && length > 0)) {
        rcdMessage_Say(message, capacity, "rcdConfig_LoadString: no configuration or text");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    /* Lines of an earlier file would now be read as lines of this one. */
    for (int k = 0; k < KEY_COUNT; k++)
        if (c->origin_line[k] > 0) c->origin_line[k] = 0;
    snprintf(c->origin_file, sizeof c->origin_file, "%s", name);
    LoadState state;
    memset(&state, 0, sizeof state);
    state.config = c;
    state.path = name;
    state.message = message;
    state.capacity = capacity;
    state.status = RCD_OK;
    state.text = text ? text : "";
    state.length = length;
    state.skipped_section = skipped_section;
    state.study = study;
    const int result = ini_parse_stream(read_line, &state, on_entry, &state);
    /* inih goes on after its own syntax errors; whichever error came first
     * wins. */
    if (state.status != RCD_OK && (result <= 0 || state.error_line <= result)) return state.status;
    if (result != 0) {
        /* A syntax error (no '=' or an unclosed section) at that line. */
        rcdMessage_Say(message, capacity, "%s:%d: malformed line (expected 'key = value' or '[section]')", name, result);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    return RCD_OK;
}

rcdStatus rcdConfig_LoadString(rcdConfig *c, const char *text, size_t length, const char *name,
                               const char *skipped_section, char *message, size_t capacity) {
    return load_string(c, text, length, name, skipped_section, false, message, capacity);
}

static rcdStatus load_file(rcdConfig *c, const char *path, const char *skipped_section, bool study, char *message,
                           size_t capacity) {
    FILE *file = fopen(path, "r");
    if (!file) {
        rcdMessage_Say(message, capacity, "%s: cannot open: %s", path, strerror(errno));
        return RCD_ERR_INVALID_ARGUMENT;
    }
    /* fopen accepts a directory; reading it would give an empty
     * configuration, i.e. a default run the user never asked for. */
    struct stat info;
    if (fstat(fileno(file), &info) == 0 && S_ISDIR(info.st_mode)) {
        fclose(file);
        rcdMessage_Say(message, capacity, "%s: is a directory, not a configuration file", path);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char *text = malloc(MAX_FILE_BYTES + 1);
    if (!text) {
        fclose(file);
        rcdMessage_Say(message, capacity, "%s: out of memory reading it", path);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    const size_t length = fread(text, 1, MAX_FILE_BYTES + 1, file);
    const int read_error = ferror(file) ? errno : 0;
    fclose(file);
    rcdStatus status = RCD_ERR_INVALID_ARGUMENT;
    if (read_error != 0)
        rcdMessage_Say(message, capacity, "%s: cannot read: %s", path, strerror(read_error));
    else if (length > MAX_FILE_BYTES)
        rcdMessage_Say(message, capacity, "%s: larger than %d bytes: not a configuration file", path, MAX_FILE_BYTES);
    else
        status = load_string(c, text, length, path, skipped_section, study, message, capacity);
    free(text);
    return status;
}

rcdStatus rcdConfig_LoadFile(rcdConfig *c, const char *path, char *message, size_t capacity) {
    return load_file(c, path, NULL, false, message, capacity);
}

rcdStatus rcdConfig_LoadFileExcept(rcdConfig *c, const char *path, const char *skipped_section, char *message,
                                   size_t capacity) {
    return load_file(c, path, skipped_section, false, message, capacity);
}

rcdStatus rcdConfig_LoadStudyFile(rcdConfig *c, const char *path, char *message, size_t capacity) {
    return load_file(c, path, NULL, true, message, capacity);
}

rcdStatus rcdConfig_Set(rcdConfig *c, const char *assignment, char *message, size_t capacity) {
    char quoted[SHOWN_CHARACTERS + 8];
    shown(quoted, sizeof quoted, assignment);
    const char *eq = strchr(assignment, '=');
    const char *dot = strchr(assignment, '.');
    if (!eq || !dot || dot > eq || dot == assignment || eq == dot + 1) {
        rcdMessage_Say(message, capacity, "--set '%s': expected section.key=value", quoted);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char section[64], name[64];
    const size_t section_length = (size_t)(dot - assignment), name_length = (size_t)(eq - dot - 1);
    if (section_length >= sizeof section || name_length >= sizeof name) {
        rcdMessage_Say(message, capacity, "--set '%s': unknown key", quoted);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    memcpy(section, assignment, section_length);
    section[section_length] = '\0';
    memcpy(name, dot + 1, name_length);
    name[name_length] = '\0';
    const KeySpec *key = find_key(section, name);
    if (key && !visible(key, false)) key = NULL;
    const RetiredKey *retired = key ? NULL : find_retired(section, name);
    if (retired) {
        rcdMessage_Say(message, capacity, "--set: key '%s.%s' was retired: use %s", section, name, retired->replacement);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!key) {
        const KeySpec *other = find_name(name, false);
        if (!other) other = find_near(section, name, false);
        if (other)
            rcdMessage_Say(message, capacity, "--set: unknown key '%s.%s' (did you mean %s.%s?)", section, name,
                other->section, other->name);
        else
            rcdMessage_Say(message, capacity, "--set: unknown key '%s.%s'", section, name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    /* The n-th --set is origin -n, so that a later one counts as later. */
    int order = 0;
    for (int k = 0; k < KEY_COUNT; k++)
        if (c->origin_line[k] < order) order = c->origin_line[k];
    return set_value(c, key, eq + 1, "--set", order - 1, message, capacity);
}

/* ------------------------------------------------------ cross-key checks */

static int origin_of(const rcdConfig *c, const KeySpec *key) { return c->origin_line[key - keys]; }

/* Later means a later --set, else a later line; defaults come first. */
static long origin_rank(int origin) { return origin < 0 ? (long)INT_MAX - (long)origin : (long)origin; }

/* The key a conflict names: the first of keys (the one its message is
 * about) when it was set, else the last one set of the others, so that the
 * message points at a line the user wrote. */
static const KeySpec *blame(const rcdConfig *c, const KeySpec *const *involved, int count) {
    if (origin_of(c, involved[0]) != 0) return involved[0];
    const KeySpec *latest = involved[0];
    for (int k = 1; k < count; k++)
        if (origin_rank(origin_of(c, involved[k])) > origin_rank(origin_of(c, latest))) latest = involved[k];
    return latest;
}

/* "FILE:LINE: key 'S.K': text", "--set: key 'S.K': text" or "key 'S.K': text". */
static void say_key(const rcdConfig *c, char *message, size_t capacity, const KeySpec *key, const char *format,
                    ...) {
    char text[512];
    va_list args;
    va_start(args, format);
    vsnprintf(text, sizeof text, format, args);
    va_end(args);
    const int origin = origin_of(c, key);
    if (origin > 0)
        rcdMessage_Say(message, capacity, "%s:%d: key '%s.%s': %s", c->origin_file, origin, key->section, key->name, text);
    else if (origin < 0)
        rcdMessage_Say(message, capacity, "--set: key '%s.%s': %s", key->section, key->name, text);
    else
        rcdMessage_Say(message, capacity, "key '%s.%s': %s", key->section, key->name, text);
}

/* Measurements further apart than this many steps are a mistake: a run
 * that would go for days without a row of its series. */
#define MAX_STEPS_PER_MEASUREMENT 1e9

rcdStatus rcdConfig_Validate(const rcdConfig *c, char *message, size_t capacity) {
    const KeySpec *d_min = find_key("sample", "d_min"), *d_max = find_key("sample", "d_max");
    const KeySpec *box_width = find_key("sample", "box_width"), *alert = find_key("solver", "alert_distance");
    const KeySpec *strain = find_key("shear", "strain"), *sample_strain = find_key("output", "sample_strain");
    const KeySpec *inertial = find_key("shear", "inertial_number"), *pressure = find_key("shear", "pressure");
    const KeySpec *time_step = find_key("solver", "time_step");
    if (c->packing.d_max < c->packing.d_min) {
        const KeySpec *involved[] = {d_max, d_min};
        if (blame(c, involved, 2) == d_max)
            say_key(c, message, capacity, d_max, "%g is smaller than sample.d_min = %g", c->packing.d_max,
                    c->packing.d_min);
        else
            say_key(c, message, capacity, d_min, "%g is larger than sample.d_max = %g", c->packing.d_min,
                    c->packing.d_max);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    /* The engine's rule (rcdWorld_AddDisk): no pair of disks within reach
     * through two periodic images, L >= 2 (2 R_max + alert distance). */
    const double narrowest = 2.0 * (c->packing.d_max + c->world.alert_distance);
    if (c->packing.box_width != 0.0 && c->packing.box_width < narrowest) {
        const KeySpec *involved[] = {box_width, d_max, alert};
        const KeySpec *key = blame(c, involved, 3);
        if (key == box_width)
            say_key(c, message, capacity, key,
                    "%g is too narrow for disks of diameter %g (needs at least 2 (d_max + alert_distance) = %g)",
                    c->packing.box_width, c->packing.d_max, narrowest);
        else
            say_key(c, message, capacity, key,
                    "%g is too large for sample.box_width = %g (needs box_width >= 2 (d_max + alert_distance) = "
                    "%g)",
                    key_value(c, key), c->packing.box_width, narrowest);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (c->packing.disk_count < RCD_SAMPLE_MIN_DISKS) {
        say_key(c, message, capacity, find_key("sample", "n_particles"),
                "%d disks cannot make a sheared sample: at least %d, for a few layers between the walls",
                c->packing.disk_count, RCD_SAMPLE_MIN_DISKS);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    const double fewest_across = RCD_SAMPLE_MIN_WIDTH_IN_D_MAX * c->packing.d_max;
    if (c->packing.box_width != 0.0 && c->packing.box_width < fewest_across) {
        const KeySpec *involved[] = {box_width, d_max};
        const KeySpec *key = blame(c, involved, 2);
        if (key == box_width)
            say_key(c, message, capacity, key,
                    "%g holds fewer than %g of the largest disks side by side (needs at least %g d_max = %g)",
                    c->packing.box_width, RCD_SAMPLE_MIN_WIDTH_IN_D_MAX, RCD_SAMPLE_MIN_WIDTH_IN_D_MAX, fewest_across);
        else
            say_key(c, message, capacity, key,
                    "%g is too large for sample.box_width = %g, which must hold %g of the largest disks side by side",
                    c->packing.d_max, c->packing.box_width, RCD_SAMPLE_MIN_WIDTH_IN_D_MAX);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (c->sample_strain > c->shear.strain) {
        const KeySpec *involved[] = {sample_strain, strain};
        if (blame(c, involved, 2) == sample_strain)
            say_key(c, message, capacity, sample_strain, "%g exceeds shear.strain = %g", c->sample_strain,
                    c->shear.strain);
        else
            say_key(c, message, capacity, strain, "%g is below output.sample_strain = %g", c->shear.strain,
                    c->sample_strain);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    /* The mean diameter is at most d_max, hence an upper bound. */
    const double steps = c->sample_strain * c->packing.d_max /
                         (c->shear.inertial_number * sqrt(c->shear.pressure) * c->world.time_step);
    if (!(steps <= MAX_STEPS_PER_MEASUREMENT)) {
        const KeySpec *involved[] = {sample_strain, inertial, time_step, pressure, d_max};
        const KeySpec *key = blame(c, involved, 5);
        say_key(c, message, capacity, key,
                "%g gives up to %.3g time steps between measurements, more than %g (output.sample_strain "
                "sample.d_max / (shear.inertial_number sqrt(shear.pressure) solver.time_step))",
                key_value(c, key), steps, MAX_STEPS_PER_MEASUREMENT);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (c->packing.pressure != c->shear.pressure) {
        rcdMessage_Say(message, capacity, "internal: settling and shear pressures differ");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    return RCD_OK;
}

static bool given(const rcdConfig *c, const KeySpec *key) { return c->origin_line[key - keys] != 0; }

/* One axis of the study from its range or list keys, or the base
 * coefficient alone. */
static rcdStatus study_axis(const rcdConfig *c, const char *axis, double base, rcdStudyAxis *out, char *message,
                            size_t capacity) {
    char name[4][16];
    static const char *const parts[4] = {"from", "to", "step", "list"};
    const KeySpec *key[4];
    for (int k = 0; k < 4; k++) {
        snprintf(name[k], sizeof name[k], "%s_%s", axis, parts[k]);
        key[k] = find_key("study", name[k]);
    }
    const bool ranged = given(c, key[0]) || given(c, key[1]) || given(c, key[2]);
    if (ranged && given(c, key[3])) {
        say_key(c, message, capacity, key[3], "give either %s or %s, %s and %s", name[3], name[0], name[1], name[2]);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (ranged) {
        for (int k = 0; k < 3; k++) {
            if (given(c, key[k])) continue;
            const KeySpec *first = given(c, key[0]) ? key[0] : given(c, key[1]) ? key[1] : key[2];
            say_key(c, message, capacity, first, "needs %s, %s and %s together (%s is missing)", name[0], name[1],
                    name[2], name[k]);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        const double from = key_value(c, key[0]), to = key_value(c, key[1]), step = key_value(c, key[2]);
        if (to < from) {
            say_key(c, message, capacity, key[1], "%g is below %s = %g: the grid is empty", to, name[0], from);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if ((to - from) / step > RCD_STUDY_VALUE_LIMIT) {
            say_key(c, message, capacity, key[2], "%g makes more than %d values", step, RCD_STUDY_VALUE_LIMIT);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        return rcdStudyAxis_FromRange(from, to, step, out);
    }
    if (given(c, key[3])) {
        const rcdStudyList *list = (const rcdStudyList *)(const void *)((const char *)c + key[3]->offset);
        double repeated = 0.0;
        const rcdStatus status = rcdStudyAxis_FromList(list->values, list->count, out, &repeated);
        if (status == RCD_ERR_INVALID_ARGUMENT)
            say_key(c, message, capacity, key[3], "%.15g is given twice", repeated);
        return status;
    }
    return rcdStudyAxis_FromList(&base, 1, out, NULL);
}

rcdStatus rcdConfig_StudyPairs(const rcdConfig *c, double pairs[RCD_STUDY_PAIR_CAPACITY], int *pair_count,
                               char *message, size_t capacity) {
    *pair_count = 0;
    const KeySpec *key = find_key("study", "pairs"), *mirror = find_key("study", "mirror");
    if (!given(c, key)) {
        if (!given(c, mirror)) return RCD_OK;
        say_key(c, message, capacity, mirror, "needs study.pairs (it mirrors the pairs given there)");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    static const char *const axis_keys[] = {"mu_s_from", "mu_s_to", "mu_s_step", "mu_s_list",
                                            "mu_r_from", "mu_r_to", "mu_r_step", "mu_r_list"};
    for (size_t k = 0; k < sizeof axis_keys / sizeof *axis_keys; k++) {
        if (!given(c, find_key("study", axis_keys[k]))) continue;
        say_key(c, message, capacity, key, "give either study.pairs or the mu_s and mu_r axes (study.%s is given too)",
                axis_keys[k]);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (c->study.pairs.count % 2 != 0) {
        say_key(c, message, capacity, key, "%d values are no list of pairs (mu_s mu_r, mu_s mu_r, ...)",
                c->study.pairs.count);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    /* Each pair, then its mirror unless it is on the diagonal or given. */
    const double *given_pairs = c->study.pairs.values;
    const int given_count = c->study.pairs.count / 2;
    int count = 0;
    for (int k = 0; k < given_count; k++) {
        const double a = given_pairs[2 * k], b = given_pairs[2 * k + 1];
        pairs[2 * count] = a;
        pairs[2 * count + 1] = b;
        count++;
        bool mirrored = c->study.mirror && a != b;
        for (int j = 0; j < given_count && mirrored; j++)
            mirrored = !(given_pairs[2 * j] == b && given_pairs[2 * j + 1] == a);
        if (mirrored) {
            pairs[2 * count] = b;
            pairs[2 * count + 1] = a;
            count++;
        }
    }
    /* A point twice (0.4 0 and 0.40 0.00 alike: compared as the plan
     * rounds them, to 12 decimals) would share a case folder. */
    for (int k = 1; k < count; k++)
        for (int j = 0; j < k; j++) {
            if (nearbyint(pairs[2 * j] * 1e12) != nearbyint(pairs[2 * k] * 1e12) ||
                nearbyint(pairs[2 * j + 1] * 1e12) != nearbyint(pairs[2 * k + 1] * 1e12))
                continue;
            say_key(c, message, capacity, key, "the pair %.15g %.15g is given twice", pairs[2 * k], pairs[2 * k + 1]);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    const double cases = (double)count * c->study.replicas;
    if (cases > RCD_STUDY_CASE_LIMIT) {
        const KeySpec *replicas = find_key("study", "replicas");
        say_key(c, message, capacity, given(c, replicas) ? replicas : key,
                "the study would have %.0f cases (at most %d)", cases, RCD_STUDY_CASE_LIMIT);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    *pair_count = count;
    return RCD_OK;
}

rcdStatus rcdConfig_StudyAxes(const rcdConfig *c, rcdStudyAxis *mu_s, rcdStudyAxis *mu_r, char *message,
                              size_t capacity) {
    *mu_s = (rcdStudyAxis){0};
    *mu_r = (rcdStudyAxis){0};
    const KeySpec *replicas = find_key("study", "replicas"), *stride = find_key("study", "seed_stride");
    rcdStatus status = study_axis(c, "mu_s", c->world.mu_s, mu_s, message, capacity);
    if (status == RCD_OK) status = study_axis(c, "mu_r", c->world.mu_r, mu_r, message, capacity);
    if (status == RCD_OK && (double)c->packing.seed + (double)(c->study.replicas - 1) * (double)c->study.seed_stride >
                                1.8e19) {
        say_key(c, message, capacity, given(c, stride) ? stride : replicas, "the replicas' seeds would pass %g", 1.8e19);
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    const double cases = status == RCD_OK ? (double)mu_s->count * mu_r->count * c->study.replicas : 0.0;
    if (cases > RCD_STUDY_CASE_LIMIT) {
        const KeySpec *step = find_key("study", "mu_r_step"), *list = find_key("study", "mu_r_list");
        const KeySpec *key = given(c, replicas) ? replicas
                             : given(c, step)   ? step
                             : given(c, list)   ? list
                                                : find_key("study", "mu_s_step");
        say_key(c, message, capacity, key, "the study would have %.0f cases (at most %d)", cases, RCD_STUDY_CASE_LIMIT);
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    if (status != RCD_OK) {
        rcdStudyAxis_Free(mu_s);
        rcdStudyAxis_Free(mu_r);
    }
    return status;
}

/* The shortest of %.15g and %.17g that reads back to the same double. */
static void print_double(double v, FILE *out) {
    char text[40];
    snprintf(text, sizeof text, "%.15g", v);
    if (strtod(text, NULL) != v) snprintf(text, sizeof text, "%.17g", v);
    fputs(text, out);
}

static void print_value(const rcdConfig *c, const KeySpec *key, FILE *out) {
    const char *field = (const char *)c + key->offset;
    switch (key->type) {
    case KEY_DOUBLE: print_double(*(const double *)field, out); break;
    case KEY_COEFFICIENT: {
        const double v = *(const double *)field;
        if (isinf(v)) fprintf(out, "inf");
        else print_double(v, out);
        break;
    }
    case KEY_INT: fprintf(out, "%d", *(const int *)field); break;
    case KEY_SEED: fprintf(out, "%llu", (unsigned long long)*(const uint64_t *)field); break;
    case KEY_SOLVER_VARIANT:
    case KEY_CONTACT_RULE:
    case KEY_ROLLING_LEVER:
    case KEY_SETTLE_VARIANT: {
        const char *name = choice_name(key->type, *(const int *)field - first_choice_value(key->type));
        fputs(name ? name : "?", out);
        break;
    }
    case KEY_NAME: fputs(field, out); break;
    case KEY_LIST: {
        const rcdStudyList *list = (const rcdStudyList *)(const void *)field;
        for (int v = 0; v < list->count; v++) {
            if (v) fputs(", ", out);
            print_double(list->values[v], out);
        }
        break;
    }
    }
}

rcdStatus rcdConfig_Print(const rcdConfig *c, FILE *out) {
    fprintf(out, "# rollcd resolved configuration: every key, defaults included\n");
    if (c->preset[0]) fprintf(out, "# preset applied first: %s\n", c->preset);
    const char *section = "";
    for (int k = 0; k < KEY_COUNT; k++) {
        /* A run's configuration: a study's keys are its study file's. */
        if (!visible(&keys[k], false)) continue;
        if (strcmp(section, keys[k].section) != 0) {
            section = keys[k].section;
            fprintf(out, "\n[%s]\n", section);
        }
        fprintf(out, "%s = ", keys[k].name);
        print_value(c, &keys[k], out);
        fprintf(out, "\n");
    }
    return ferror(out) ? RCD_ERR_IO : RCD_OK;
}

void rcdConfig_PrintReference(FILE *out) {
    const rcdConfig defaults = rcdDefaultConfig();
    fprintf(out, "| key | default | unit | meaning |\n|---|---|---|---|\n");
    for (int k = 0; k < KEY_COUNT; k++) {
        fprintf(out, "| `%s.%s` | ", keys[k].section, keys[k].name);
        print_value(&defaults, &keys[k], out);
        fprintf(out, " | %s | %s |\n", keys[k].unit, keys[k].doc);
    }
}

rcdShearLabDef rcdConfig_ShearLabDef(const rcdConfig *config) {
    return (rcdShearLabDef){
        .packing = config->packing,
        .world = config->world,
        .shear = config->shear,
        .sample_strain = config->sample_strain,
        .pdf_strain = config->pdf_strain,
    };
}
