/* Command-line option values, one way for every subcommand: a one-line
 * message naming the command, the option and the text when they are bad. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <stdint.h>
#include <string.h>

#include "cli/commands.h"
#include "util/nearest.h"

bool rcdCli_OptionNumber(const char *command, const char *option, const char *text, bool allow_inf, double *out) {
    char *end = NULL;
    errno = 0;
    const double value = strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0' || isnan(value) || (!allow_inf && isinf(value))) {
        fprintf(stderr, "rollcd %s: option %s: '%s' is not a %snumber\n", command, option, text,
                allow_inf ? "" : "finite ");
        return false;
    }
    *out = value;
    return true;
}

bool rcdCli_OptionInt(const char *command, const char *option, const char *text, long min, long max, long *out) {
    char *end = NULL;
    errno = 0;
    const long value = strtol(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || value < min || value > max) {
        fprintf(stderr, "rollcd %s: option %s: '%s' is not an integer in [%ld, %ld]\n", command, option, text, min,
                max);
        return false;
    }
    *out = value;
    return true;
}

bool rcdCli_OptionVariant(const char *command, const char *option, const char *text, rcdSolverVariant *out) {
    if (rcdSolverVariant_FromString(text, out)) return true;
    fprintf(stderr, "rollcd %s: option %s: '%s' is not one of", command, option, text);
    for (int v = 0; v < (int)RCD_SOLVER_VARIANT_COUNT; v++)
        fprintf(stderr, " %s", rcdSolverVariant_String((rcdSolverVariant)v));
    fputc('\n', stderr);
    return false;
}

bool rcdCli_OptionChoice(const char *command, const char *option, const char *text, const char *const *names,
                         int count, int *out) {
    for (int k = 0; k < count; k++)
        if (strcmp(text, names[k]) == 0) {
            *out = k;
            return true;
        }
    fprintf(stderr, "rollcd %s: option %s: '%s' is not one of", command, option, text);
    for (int k = 0; k < count; k++) fprintf(stderr, " %s", names[k]);
    fputc('\n', stderr);
    return false;
}

static bool takes_value(rcdCliOptionKind kind) { return kind != RCD_OPTION_FLAG && kind != RCD_OPTION_CLEAR; }

/* One option's value into its target, with the command's one-line message
 * when the text will not do. */
static bool set_option(const char *command, const rcdCliOption *o, const char *text) {
    long n = 0;
    double x = 0.0;
    switch (o->kind) {
    case RCD_OPTION_FLAG: *(bool *)o->target = true; return true;
    case RCD_OPTION_CLEAR: *(bool *)o->target = false; return true;
    case RCD_OPTION_TEXT: *(const char **)o->target = text; return true;
    case RCD_OPTION_INT:
        if (!rcdCli_OptionInt(command, o->name, text, (long)o->min, (long)o->max, &n)) return false;
        *(int *)o->target = (int)n;
        return true;
    case RCD_OPTION_SEED:
        if (!rcdCli_OptionInt(command, o->name, text, (long)o->min, (long)o->max, &n)) return false;
        *(uint64_t *)o->target = (uint64_t)n;
        return true;
    case RCD_OPTION_NUMBER:
    case RCD_OPTION_COEFFICIENT:
        if (!rcdCli_OptionNumber(command, o->name, text, o->kind == RCD_OPTION_COEFFICIENT, &x)) return false;
        if (o->min_exclusive ? !(x > o->min) : !(x >= o->min)) {
            fprintf(stderr, "rollcd %s: option %s: '%s' is not %s %g\n", command, o->name, text,
                    o->min_exclusive ? ">" : ">=", o->min);
            return false;
        }
        *(double *)o->target = x;
        return true;
    case RCD_OPTION_VARIANT: return rcdCli_OptionVariant(command, o->name, text, (rcdSolverVariant *)o->target);
    case RCD_OPTION_CHOICE: return rcdCli_OptionChoice(command, o->name, text, o->choices, o->choice_count, o->target);
    }
    return false;
}

int rcdCli_ParseOptions(const char *command, const rcdCliOption *options, int count, int argc, char **argv,
                        const char **positional, int positional_capacity, int *positional_count) {
    if (positional_count) *positional_count = 0;
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) return 1;
        if (arg[0] != '-' || arg[1] == '\0') {
            if (!positional_count || *positional_count == positional_capacity) {
                fprintf(stderr, "rollcd %s: unexpected argument '%s'\n", command, arg);
                return 2;
            }
            positional[(*positional_count)++] = arg;
            continue;
        }
        const rcdCliOption *o = NULL;
        for (int k = 0; k < count && !o; k++)
            if (strcmp(arg, options[k].name) == 0) o = &options[k];
        if (!o) {
            const rcdCliOption *near = NULL;
            int best = rcdNearest_Reach(arg) + 1;
            for (int k = 0; k < count; k++) {
                const int d = rcdNearest_Distance(arg, options[k].name);
                if (d < best) best = d, near = &options[k];
            }
            if (near) fprintf(stderr, "rollcd %s: unknown option '%s' (did you mean %s?)\n", command, arg, near->name);
            else fprintf(stderr, "rollcd %s: unknown option '%s' (rollcd %s --help)\n", command, arg, command);
            return 2;
        }
        const char *value = NULL;
        if (takes_value(o->kind)) {
            /* A text value is a path or a name: "-o --collect" lacks one. */
            const bool text = o->kind == RCD_OPTION_TEXT || o->kind == RCD_OPTION_CHOICE || o->kind == RCD_OPTION_VARIANT;
            if (a + 1 >= argc || argv[a + 1][0] == '\0' || (text && argv[a + 1][0] == '-')) {
                fprintf(stderr, "rollcd %s: %s needs a value\n", command, arg);
                return 2;
            }
            value = argv[++a];
        }
        if (!set_option(command, o, value)) return 2;
    }
    return 0;
}

void rcdCli_PrintOptions(FILE *out, const rcdCliOption *options, int count) {
    for (int k = 0; k < count; k++) {
        char head[64];
        snprintf(head, sizeof head, "%s%s%s", options[k].name, options[k].value_name ? " " : "",
                 options[k].value_name ? options[k].value_name : "");
        fprintf(out, "  %-16s %s\n", head, options[k].help);
    }
}
