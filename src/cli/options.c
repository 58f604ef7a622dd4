/* Command-line option values, one way for every subcommand: a one-line
 * message naming the command, the option and the text when they are bad. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli/commands.h"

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
