#pragma once
// Packing files (kind "packing"): the bodies, box walls and contact laws of a
// sample at one stage of the protocol. Layout in docs/file-formats.md.
#include <filesystem>
#include <functional>
#include <string>

#include "io/h5.hpp"
#include "io/provenance.hpp"
#include "protocol/deposit.hpp"

namespace polyshear {

struct PackingStage {
  std::string name;        // "deposit", "import", "compress", "shear"
  double time = 0;         // simulated time at the end of the stage, s
  long steps = 0;
  std::string report;      // JSON: what the stage measured
};

void write_packing_group(const h5::Group& root, const Packing& packing);
Packing read_packing_group(const h5::Group& root);

// `more` writes further groups into the root before the file is committed.
void write_packing(const std::filesystem::path& path, const Packing& packing, const PackingStage& stage,
                   const Provenance& provenance, const std::function<void(const h5::Group&)>& more = {});
Packing read_packing(const std::filesystem::path& path, PackingStage* stage = nullptr);

}  // namespace polyshear
