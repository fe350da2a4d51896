/* Private: what the jawsim command's files share. */
#ifndef JAW_CLI_CLI_H
#define JAW_CLI_CLI_H

#include "jawsim/jawsim.h"

/* "jawsim: error: <file:line:col: message>" on stderr. */
void jaw_cli_print_error(const jaw_error *err);

/* jawsim patient ARGS (argv after the command name); the exit status. */
int jaw_cli_patient(int argc, char **argv);

/* jawsim check ARGS; the exit status. */
int jaw_cli_check(int argc, char **argv);

/* jawsim articulate ARGS; the exit status. */
int jaw_cli_articulate(int argc, char **argv);

/* jawsim envelope ARGS; the exit status. */
int jaw_cli_envelope(int argc, char **argv);

/* jawsim mesh-info ARGS; the exit status. */
int jaw_cli_mesh_info(int argc, char **argv);

#endif
