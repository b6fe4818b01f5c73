#pragma once
// Compression checkpoints: a packing file (kind "packing", stage "compress
// checkpoint") plus a /checkpoint group with the stepper's memory, the criterion's
// state and the physics settings, so that a killed compression resumes where it
// stopped, bit-identically. Layout in docs/file-formats.md.
#include <filesystem>
#include <string>

#include "io/provenance.hpp"
#include "protocol/loading.hpp"

namespace polyshear {

struct CompressCheckpoint {
  std::string settings;  // JSON of the physics: a resumed run must use the same
  StepperMemory memory;
  CompressionState state;
};

void write_compress_checkpoint(const std::filesystem::path& path, const Packing& packing,
                               const CompressCheckpoint& checkpoint, const Provenance& provenance);

struct CompressCheckpointFile {
  Packing packing;
  CompressCheckpoint checkpoint;
};
CompressCheckpointFile read_compress_checkpoint(const std::filesystem::path& path);

}  // namespace polyshear
