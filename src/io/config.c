/* The configuration registry: one table row per key, so parsing, printing,
 * validation and the reference documentation cannot drift apart. */
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/config.h"

typedef enum KeyType { KEY_DOUBLE, KEY_COEFFICIENT, KEY_INT, KEY_SEED } KeyType;

typedef struct KeySpec {
    const char *section, *name;
    KeyType type;
    size_t offset;
    double min, max;     /* inclusive range */
    bool min_exclusive;
    const char *unit, *doc;
} KeySpec;

#define AT(field) offsetof(rcdConfig, field)
static const KeySpec keys[] = {
    {"sample", "n_particles", KEY_INT, AT(packing.disk_count), 1, 1e8, false, "-", "number of disks N"},
    {"sample", "seed", KEY_SEED, AT(packing.seed), 0, 1.8e19, false, "-", "random seed of sizes and deposition"},
    {"sample", "d_min", KEY_DOUBLE, AT(packing.d_min), 0, 1e6, true, "d", "smallest diameter"},
    {"sample", "d_max", KEY_DOUBLE, AT(packing.d_max), 0, 1e6, true, "d", "largest diameter"},
    {"sample", "box_width", KEY_DOUBLE, AT(packing.box_width), 0, 1e9, false, "d",
     "box width L; 0: 100 <d> sqrt(N / 7500), the article's aspect"},
    {"sample", "top_wall_mass_per_width", KEY_DOUBLE, AT(packing.top_wall_mass_per_width), 0, 1e9, true,
     "rho d", "top wall mass divided by L"},
    {"sample", "settle_max_steps", KEY_INT, AT(packing.settle_max_steps), 0, 1e9, false, "steps",
     "step limit of settling under the pressure"},
    {"sample", "settle_displacement", KEY_DOUBLE, AT(packing.settle_displacement), 0, 1e3, true, "d",
     "settled when the top wall moves less than this per quench interval"},
    {"sample", "settle_quench_interval", KEY_INT, AT(packing.settle_quench_interval), 1, 1e9, false, "steps",
     "kinetic energy removed every this many steps while settling"},
    {"sample", "settle_speed_cap", KEY_DOUBLE, AT(packing.settle_speed_cap), 0, 1e3, true, "sqrt(sigma/rho)",
     "speed limit while settling (impact overlaps are below dt times the speed)"},
    {"material", "mu_s", KEY_DOUBLE, AT(world.mu_s), 0, 1e6, false, "-", "sliding friction coefficient"},
    {"material", "mu_r", KEY_DOUBLE, AT(world.mu_r), 0, 1e6, false, "-",
     "rolling friction coefficient (threshold mu_r (R_i + R_j) f_n)"},
    {"material", "wall_mu_s", KEY_COEFFICIENT, AT(world.wall_mu_s), 0, INFINITY, false, "-",
     "sliding friction at the walls; inf: sliding inhibited"},
    {"material", "wall_mu_r", KEY_COEFFICIENT, AT(world.wall_mu_r), 0, INFINITY, false, "-",
     "rolling friction at the walls (lever R); inf: rolling inhibited"},
    {"shear", "pressure", KEY_DOUBLE, AT(shear.pressure), 0, 1e9, true, "sigma", "confining pressure"},
    {"shear", "inertial_number", KEY_DOUBLE, AT(shear.inertial_number), 0, 1, true, "-",
     "target inertial number I = gamma_dot <d> / sqrt(sigma / rho)"},
    {"shear", "strain", KEY_DOUBLE, AT(shear.strain), 0, 1e6, true, "-", "cumulative shear strain to reach"},
    {"shear", "steady_fraction", KEY_DOUBLE, AT(shear.steady_fraction), 0, 1, true, "-",
     "averages over this last fraction of the strain"},
    {"solver", "time_step", KEY_DOUBLE, AT(world.time_step), 0, 1e3, true, "d sqrt(rho/sigma)", "time step dt"},
    {"solver", "theta", KEY_DOUBLE, AT(world.theta), 0, 1, true, "-", "Moreau-Jean theta"},
    {"solver", "tolerance", KEY_DOUBLE, AT(world.tolerance), 0, 1, true, "-",
     "NLGS stop: relative change of impulses over a sweep"},
    {"solver", "max_sweeps", KEY_INT, AT(world.max_sweeps), 1, 1e9, false, "-", "NLGS sweep limit per step"},
    {"solver", "alert_distance", KEY_DOUBLE, AT(world.alert_distance), 0, 1e6, true, "d",
     "broad-phase margin on the gap"},
    {"output", "sample_strain", KEY_DOUBLE, AT(sample_strain), 0, 1e6, true, "-",
     "strain between measurements (time series and averages)"},
    {"output", "snapshot_strain", KEY_DOUBLE, AT(snapshot_strain), 0, 1e6, false, "-",
     "strain between stored snapshots; 0: the last one only"},
    {"output", "pdf_strain", KEY_DOUBLE, AT(pdf_strain), 0, 1e6, true, "-",
     "strain between frames pooled into the force PDFs (steady state)"},
};
#undef AT
enum { KEY_COUNT = sizeof keys / sizeof keys[0] };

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
    return c;
}

static void say(char *message, size_t capacity, const char *format, ...) {
    if (!message || capacity == 0) return;
    va_list args;
    va_start(args, format);
    vsnprintf(message, capacity, format, args);
    va_end(args);
}

static const KeySpec *find_key(const char *section, const char *name) {
    for (int k = 0; k < KEY_COUNT; k++)
        if (strcmp(keys[k].section, section) == 0 && strcmp(keys[k].name, name) == 0) return &keys[k];
    return NULL;
}

/* Parses and range-checks one value; where names the origin ("FILE:LINE"
 * or "--set"). */
static rcdStatus set_value(rcdConfig *c, const KeySpec *key, const char *text, const char *where, char *message,
                           size_t capacity) {
    char *end = NULL;
    errno = 0;
    double value;
    if (key->type == KEY_COEFFICIENT && (strcmp(text, "inf") == 0 || strcmp(text, "infinity") == 0)) {
        value = INFINITY;
    } else {
        value = strtod(text, &end);
        while (end && (*end == ' ' || *end == '\t')) end++;
        if (end == text || *end != '\0' || errno == ERANGE || isnan(value) ||
            (isinf(value) && key->type != KEY_COEFFICIENT)) {
            say(message, capacity, "%s: key '%s.%s': '%s' is not a %s", where, key->section, key->name, text,
                key->type == KEY_COEFFICIENT ? "number or inf" : key->type == KEY_DOUBLE ? "finite number"
                                                                                           : "integer");
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    if ((key->type == KEY_INT || key->type == KEY_SEED) && value != floor(value)) {
        say(message, capacity, "%s: key '%s.%s': '%s' is not an integer", where, key->section, key->name, text);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    const bool below = key->min_exclusive ? !(value > key->min) : !(value >= key->min);
    if (below || value > key->max) {
        say(message, capacity, "%s: key '%s.%s': %s is out of range (%s %g, at most %g)", where, key->section,
            key->name, text, key->min_exclusive ? "must be >" : "must be >=", key->min, key->max);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char *field = (char *)c + key->offset;
    switch (key->type) {
    case KEY_DOUBLE:
    case KEY_COEFFICIENT: *(double *)field = value; break;
    case KEY_INT: *(int *)field = (int)value; break;
    case KEY_SEED: *(uint64_t *)field = (uint64_t)value; break;
    }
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
    say(message, capacity, "unknown preset '%s' (known: default, estrada2008)", name);
    return RCD_ERR_INVALID_ARGUMENT;
}

typedef struct LoadState {
    rcdConfig *config;
    const char *path;
    char *message;
    size_t capacity;
    rcdStatus status;
    FILE *file;
    int line;       /* of the line read last */
    int error_line; /* of the first entry refused by the handler */
} LoadState;

/* Debian's libinih calls handlers without line numbers, so the reader counts
 * them: inih reads one line per call and handles it before the next. */
static char *read_line(char *buffer, int size, void *stream) {
    LoadState *s = stream;
    char *line = fgets(buffer, size, s->file);
    if (line) s->line++;
    return line;
}

static int on_entry(void *user, const char *section, const char *name, const char *value) {
    LoadState *s = user;
    if (s->status != RCD_OK) return 0;
    const int line = s->line;
    char where[512];
    snprintf(where, sizeof where, "%s:%d", s->path, line);
    if (strcmp(section, "") == 0 && strcmp(name, "preset") == 0) {
        s->status = rcdConfig_ApplyPreset(s->config, value, s->message, s->capacity);
        if (s->status != RCD_OK) {
            s->error_line = line;
            char inner[256];
            snprintf(inner, sizeof inner, "%s", s->message);
            say(s->message, s->capacity, "%s: key 'preset': %s", where, inner);
        }
        return s->status == RCD_OK;
    }
    const KeySpec *key = find_key(section, name);
    if (!key) {
        say(s->message, s->capacity, "%s: unknown key '%s%s%s'", where, section, section[0] ? "." : "", name);
        s->status = RCD_ERR_INVALID_ARGUMENT;
    } else {
        s->status = set_value(s->config, key, value, where, s->message, s->capacity);
    }
    if (s->status != RCD_OK) s->error_line = line;
    return s->status == RCD_OK;
}

rcdStatus rcdConfig_LoadFile(rcdConfig *c, const char *path, char *message, size_t capacity) {
    FILE *file = fopen(path, "r");
    if (!file) {
        say(message, capacity, "%s: cannot open: %s", path, strerror(errno));
        return RCD_ERR_INVALID_ARGUMENT;
    }
    LoadState state = {c, path, message, capacity, RCD_OK, file, 0, 0};
    const int result = ini_parse_stream(read_line, &state, on_entry, &state);
    fclose(file);
    /* inih goes on after a syntax error; whichever error came first wins. */
    if (state.status != RCD_OK && (result <= 0 || state.error_line <= result)) return state.status;
    if (result != 0) {
        /* A syntax error (no '=' or an unclosed section) at that line. */
        say(message, capacity, "%s:%d: malformed line (expected 'key = value' or '[section]')", path, result);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    return RCD_OK;
}

rcdStatus rcdConfig_Set(rcdConfig *c, const char *assignment, char *message, size_t capacity) {
    const char *eq = strchr(assignment, '=');
    const char *dot = strchr(assignment, '.');
    if (!eq || !dot || dot > eq || dot == assignment || eq == dot + 1) {
        say(message, capacity, "--set '%s': expected section.key=value", assignment);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    char section[64], name[64];
    const size_t section_length = (size_t)(dot - assignment), name_length = (size_t)(eq - dot - 1);
    if (section_length >= sizeof section || name_length >= sizeof name) {
        say(message, capacity, "--set '%s': unknown key", assignment);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    memcpy(section, assignment, section_length);
    section[section_length] = '\0';
    memcpy(name, dot + 1, name_length);
    name[name_length] = '\0';
    const KeySpec *key = find_key(section, name);
    if (!key) {
        say(message, capacity, "--set: unknown key '%s.%s'", section, name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    return set_value(c, key, eq + 1, "--set", message, capacity);
}

rcdStatus rcdConfig_Validate(const rcdConfig *c, char *message, size_t capacity) {
    if (c->packing.d_max < c->packing.d_min) {
        say(message, capacity, "key 'sample.d_max': %g is smaller than sample.d_min = %g", c->packing.d_max,
            c->packing.d_min);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    const double narrowest = 2.0 * (c->packing.d_max + c->world.alert_distance);
    if (c->packing.box_width != 0.0 && c->packing.box_width < narrowest) {
        say(message, capacity,
            "key 'sample.box_width': %g is too narrow for disks of diameter %g (needs at least 2 (d_max + "
            "alert_distance) = %g)",
            c->packing.box_width, c->packing.d_max, narrowest);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (c->sample_strain > c->shear.strain) {
        say(message, capacity, "key 'output.sample_strain': %g exceeds shear.strain = %g", c->sample_strain,
            c->shear.strain);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (c->packing.pressure != c->shear.pressure) {
        say(message, capacity, "internal: settling and shear pressures differ");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    return RCD_OK;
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
    }
}

rcdStatus rcdConfig_Print(const rcdConfig *c, FILE *out) {
    fprintf(out, "# rollcd resolved configuration: every key, defaults included\n");
    if (c->preset[0]) fprintf(out, "# preset applied first: %s\n", c->preset);
    const char *section = "";
    for (int k = 0; k < KEY_COUNT; k++) {
        if (strcmp(section, keys[k].section) != 0) {
            section = keys[k].section;
            fprintf(out, "\n[%s]\n", section);
        }
        fprintf(out, "%s = ", keys[k].name);
        print_value(c, &keys[k], out);
        fprintf(out, "\n");
    }
    return ferror(out) ? RCD_ERR_STATE : RCD_OK;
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
