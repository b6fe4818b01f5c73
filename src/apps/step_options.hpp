#pragma once
// The physics knobs shared by every stage that steps a packing, as CLI flags.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "protocol/loading.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear::apps {

struct SteppingFlags {
  SteppingFlags() { step.wall_speed_limit = 0.25; }
  StepOptions step;
  ContactLaws laws;
  std::vector<double> gravity;  // empty, a magnitude (downwards along -z) or a vector
  std::string sweep_method = "gauss_seidel";  // gauss_seidel | nncg
  int threads = 1;
  double progress_interval = 10;  // s of wall time between progress lines
};

void add_stepping_flags(CLI::App& command, SteppingFlags& flags);
// Gravity from the flag, the thread count set; throws on a malformed gravity.
StepOptions resolved_step_options(const SteppingFlags& flags);

// The physics of a run that steps, as JSON: what a checkpoint records, so that a
// run resumed under other settings is refused.
nlohmann::ordered_json stepping_settings(const SteppingFlags& flags, const StepOptions& step);

// Where a long run OUTPUT keeps the checkpoint it resumes from.
inline std::filesystem::path checkpoint_path(const std::string& output) { return output + ".checkpoint"; }

// The checkpoint flags of a long run (compress, shear).
struct CheckpointFlags {
  double every = 300;          // s of wall time between checkpoints
  bool discard_stale = false;  // a checkpoint of other settings is deleted, not refused
};
void add_checkpoint_flags(CLI::App& command, CheckpointFlags& flags);

// Each setting that differs between two settings JSON texts, "name: stored -> asked".
std::string settings_difference(const std::string& stored, const std::string& asked);

// Whether a run asked with `asked` settings resumes from the checkpoint it found, made
// with `stored` ones: yes when they agree; otherwise the run is refused with the list
// of settings that differ or, with discard_stale, the checkpoint is deleted (saying so,
// with the same list) and the run starts afresh.
bool resumes_from(const std::filesystem::path& checkpoint, const std::string& stored, const std::string& asked,
                  const CheckpointFlags& flags);

}  // namespace polyshear::apps
