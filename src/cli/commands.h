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

/* "0.1.0 (git revision)": the release and the source it was built from. */
const char *rcdCli_Version(void);

/* One "key": value line of a flat JSON object (null when not finite). */
void rcdJson_Number(FILE *f, const char *key, double value, bool comma);
/* "key" (mean) and "key_error" (standard error) of a running average. */
void rcdJson_Measure(FILE *f, const rcdMeasureAverages *a, rcdMeasureId id, const char *key);
/* The steady-state averages both summary.json and analysis.json carry:
 * mu*, the wall ratio, partial coefficients, stresses, k, nu, nu*, z, z*,
 * fractions and anisotropies, each with its error. */
void rcdJson_Averages(FILE *f, const rcdMeasureAverages *a);
/* The mean of a running average, NaN when it has no value. */
double rcdMeasure_Mean(const rcdMeasureAverages *a, rcdMeasureId id);

#endif
