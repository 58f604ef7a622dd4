/* rollcd solve and rollcd export-problem (src/cli/solve.c); each returns
 * the process exit status. */
#ifndef ROLLCD_CLI_SOLVE_H
#define ROLLCD_CLI_SOLVE_H

#include <stdio.h>

int rcdCommand_Solve(int argc, char **argv);
int rcdCommand_ExportProblem(int argc, char **argv);
/* Their lines of the command's usage text. */
void rcdCommand_SolveUsage(FILE *out);

#endif
