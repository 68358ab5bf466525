#pragma once
// The `coilsim` command line: top-level help and version, subcommand dispatch,
// and the mapping of errors to exit codes (exit_codes.h).
namespace coilsim::cli {

int RunCli(int argc, char** argv);

}  // namespace coilsim::cli
