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

}  // namespace polyshear::apps
