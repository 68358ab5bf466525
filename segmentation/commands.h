#pragma once
// The subcommands of coilsim-segment (argv as main gets it; argv[1] is the command).
namespace coilsim::segmentation {
int PhantomCommand(int argc, char** argv);
int RunCommand(int argc, char** argv);
}  // namespace coilsim::segmentation
