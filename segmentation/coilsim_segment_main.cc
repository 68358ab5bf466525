// coilsim-segment: angiography volume -> aneurysm wall meshes.
#include <cstdio>
#include <cstring>
#include <string>

#include "coilsim/version.h"
#include "segmentation/segmentation.h"

namespace {

void PrintUsage(FILE* out) {
  std::fprintf(out,
               "coilsim-segment %s - angiography volume to aneurysm wall meshes\n\n"
               "Usage:\n"
               "  coilsim-segment run --input VOLUME --out DIR [options]\n"
               "  coilsim-segment phantom --out DIR [--kind KIND]\n"
               "  coilsim-segment --help | --version\n\n"
               "Pipeline stages:\n",
               coilsim::kVersion);
  for (const auto& stage : coilsim::segmentation::PipelineStages()) {
    std::fprintf(out, "  %-15s %s\n", stage.name, stage.description);
  }
  std::fprintf(out,
               "\nStatus: the segmentation pipeline is not built yet (Segmentation issue);\n"
               "'run' and 'phantom' report that and exit with status 3.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h") {
    PrintUsage(stdout);
    return 0;
  }
  if (command == "--version") {
    std::printf("coilsim-segment %s\n", coilsim::kVersion);
    return 0;
  }
  if (command == "run" || command == "phantom") {
    std::fprintf(stderr, "coilsim-segment: '%s' is not available yet in this version (%s)\n", command.c_str(),
                 coilsim::kVersion);
    return 3;
  }
  std::fprintf(stderr, "coilsim-segment: unknown command '%s' (see coilsim-segment --help)\n", command.c_str());
  return 2;
}
