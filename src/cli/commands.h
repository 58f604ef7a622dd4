/* The rollcd subcommands; each returns the process exit status. */
#ifndef ROLLCD_CLI_COMMANDS_H
#define ROLLCD_CLI_COMMANDS_H

int rcdCommand_Shear(int argc, char **argv);

#endif
