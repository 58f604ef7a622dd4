/* The rollcd subcommands; each returns the process exit status. */
#ifndef ROLLCD_CLI_COMMANDS_H
#define ROLLCD_CLI_COMMANDS_H

#include <stdbool.h>
#include <stdio.h>

#include "rollcd/analysis.h"
#include "rollcd/rollcd.h"

int rcdCommand_Shear(int argc, char **argv);
int rcdCommand_Analyze(int argc, char **argv);
int rcdCommand_Resume(int argc, char **argv);
int rcdCommand_Sweep(int argc, char **argv);

/* An option's value: false, with a one-line message "rollcd COMMAND: option
 * OPTION: 'TEXT' is not ..." on stderr, when TEXT is not a number (finite
 * unless allow_inf) or not a decimal integer in [min, max]. */
bool rcdCli_OptionNumber(const char *command, const char *option, const char *text, bool allow_inf, double *out);
bool rcdCli_OptionInt(const char *command, const char *option, const char *text, long min, long max, long *out);
/* The same for an NLGS variant's name; the message lists the names. */
bool rcdCli_OptionVariant(const char *command, const char *option, const char *text, rcdSolverVariant *out);
/* The index of text among names into *out; false with a one-line message. */
bool rcdCli_OptionChoice(const char *command, const char *option, const char *text, const char *const *names,
                         int count, int *out);

/* A command's options as a table, which both parses them and prints their
 * usage lines: one way through for every command. */
typedef enum rcdCliOptionKind {
    RCD_OPTION_FLAG,        /* bool *: true */
    RCD_OPTION_CLEAR,       /* bool *: false */
    RCD_OPTION_TEXT,        /* const char ** */
    RCD_OPTION_INT,         /* int *, an integer in [min, max] */
    RCD_OPTION_SEED,        /* uint64_t *, an integer in [min, max] */
    RCD_OPTION_NUMBER,      /* double *, finite, at least min (above it with min_exclusive) */
    RCD_OPTION_COEFFICIENT, /* double *, as NUMBER or inf */
    RCD_OPTION_VARIANT,     /* rcdSolverVariant * */
    RCD_OPTION_CHOICE,      /* int *, the index of one of choices */
} rcdCliOptionKind;

typedef struct rcdCliOption {
    const char *name;       /* "--disks" */
    const char *value_name; /* "N" in the usage line; NULL for a flag */
    const char *help;
    rcdCliOptionKind kind;
    void *target;
    double min, max;
    bool min_exclusive;
    const char *const *choices;
    int choice_count;
} rcdCliOption;

/* Parses argv against the table; arguments that are not options go into
 * positional (up to capacity; none when positional_count is NULL). 0:
 * parsed; 1: -h or --help (the caller prints its usage); 2: refused, with
 * one line naming the command and the option (the nearest known option for
 * an unknown one). */
int rcdCli_ParseOptions(const char *command, const rcdCliOption *options, int count, int argc, char **argv,
                        const char **positional, int positional_capacity, int *positional_count);
/* The table's usage lines: "  --disks N        HELP". */
void rcdCli_PrintOptions(FILE *out, const rcdCliOption *options, int count);

/* "0.1.0 (git revision)": the release and the source it was built from. */
const char *rcdCli_Version(void);

#endif
