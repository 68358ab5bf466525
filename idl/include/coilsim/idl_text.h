#pragma once
// The text of the coilsim IDL files, embedded at build time (idl/embed_idl.cmake),
// so that a recorder can store the schema of every topic next to its data.
#include <string>
#include <vector>

namespace coilsim::dds {

struct IdlFile {
  const char* name;  // e.g. "coil_state.idl"
  const char* text;  // the file's text, verbatim
};

const std::vector<IdlFile>& IdlFiles();

}  // namespace coilsim::dds
