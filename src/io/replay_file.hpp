#pragma once
// Replay files: consecutive step problems of a run, kept so that solver variants
// can be compared on exactly the same problems. A packing file (kind "packing",
// stage "replay") whose /replay group holds the step options the run used and, for
// each recorded step, everything the step's solve depends on: the body state at the
// step's start and the stepper's memory (the warm start). Stepping a scene set to
// that state, with a stepper restored from that memory, repeats the step's
// detection and problem bit for bit; only the solve may then differ. Layout in
// docs/file-formats.md.
#include <filesystem>
#include <vector>

#include "io/provenance.hpp"
#include "protocol/deposit.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear {

struct ReplayStep {
  BodyState state;       // every body, walls included, in the scene's order
  StepperMemory memory;
};

struct Replay {
  Packing packing;          // the model, laws and loading of the recorded steps (state: the first step's)
  StepOptions options;      // as the stepper resolved them (alert distance and margin in metres)
  std::vector<ReplayStep> steps;
};

void write_replay(const std::filesystem::path& path, const Replay& replay, const Provenance& provenance);
// Throws h5::Error naming the file and the dataset on anything missing or malformed.
Replay read_replay(const std::filesystem::path& path);

}  // namespace polyshear
