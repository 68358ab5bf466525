// The `coilsim` command-line client. Talks to the server over DDS only; it
// never links the physics.
#include "cli.h"

int main(int argc, char** argv) { return coilsim::cli::RunCli(argc, argv); }
