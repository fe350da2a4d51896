/* Private: the jawsim gltf command. */
#ifndef JAW_CLI_GLTF_CMD_H
#define JAW_CLI_GLTF_CMD_H

/* jawsim gltf DIR [-o FILE.glb] [--model MODEL.yaml] [--max-triangles N] [--maps T1,T2,...]
 * [--fps F] [--band MM] [--no-paths] (argv after the command name): a result directory as a
 * glTF binary file (jawsim/gltf.h). Returns the exit status: 0 written, 1 bad input (the
 * message on stderr, no file written), 2 a wrong command line. */
int jaw_cli_gltf(int argc, char **argv);

#endif
