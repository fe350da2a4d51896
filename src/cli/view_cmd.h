/* Private: jawsim view DIR, the 3D viewer page of a result directory. */
#ifndef JAW_CLI_VIEW_CMD_H
#define JAW_CLI_VIEW_CMD_H

/* jawsim view ARGS (argv after the command name): writes DIR/view.html (or -o FILE) and
 * prints its path and size; the exit status (0 written, 1 bad input or a failed write, 2 a
 * wrong command line). */
int jaw_cli_view(int argc, char **argv);

#endif
