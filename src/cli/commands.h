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

#endif
