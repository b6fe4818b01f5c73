#pragma once
// Provenance written into every output: what made it, from what, with which code.
#include <cstdint>
#include <string>

#include "io/h5.hpp"

namespace polyshear {

struct Provenance {
  std::string command;            // the command line, as run
  std::string config = "{}";      // the study configuration (JSON text) the stage ran under
  std::uint64_t seed = 0;
};

// git commit, program version and linked library versions, as JSON
std::string build_description_json();

// Attributes of group /provenance: command, config, seed, git_commit,
// program_version, libraries (JSON).
void write_provenance(const h5::Group& root, const Provenance& provenance);

// The same facts as '# key: value' lines, for the head of CSV outputs.
std::string provenance_comment(const Provenance& provenance);

// argv joined with single spaces, arguments with spaces or quotes shell-quoted
std::string command_line(int argc, const char* const* argv);

}  // namespace polyshear
