#pragma once
// The physics knobs shared by every stage that steps a packing, as CLI flags.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "protocol/loading.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear::apps {

struct SteppingFlags {
  StepOptions step = study_step_options();
  ContactLaws laws;
  std::vector<double> gravity;  // empty, a magnitude (downwards along -z) or a vector
  int threads = 1;
  double progress_interval = 10;  // s of wall time between progress lines
};

void add_stepping_flags(CLI::App& command, SteppingFlags& flags);
// --sweep-method, its names those the settings record (gauss_seidel, nncg), into `method`.
void add_sweep_method_option(CLI::App& command, SweepMethod& method, const std::string& help);
std::string sweep_method_name(SweepMethod method);
// --subspace-every (its help given) and --subspace-iterations, into the two fields.
// --newton-points: StepOptions::newton_points.
void add_newton_option(CLI::App& command, int& points);

void add_subspace_options(CLI::App& command, int& every, int& iterations, const std::string& every_help);
// --face-points, --feature-tolerance and --class-tolerance of the polyhedron contacts.
void add_contact_feature_flags(CLI::App& command, PolyhedronContactOptions& polyhedra);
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

// Deletes a checkpoint the run will not resume from, saying why in the log.
void discard_checkpoint(const std::filesystem::path& checkpoint, const std::string& why);

// Each setting that differs between two settings JSON texts, "name: stored -> asked".
std::string settings_difference(const std::string& stored, const std::string& asked);

// The checkpoint a run finds, read by `read`; none when there is none, or when it cannot
// be read (truncated, damaged) and flags.discard_stale lets it go (deleted, saying so,
// and the run starts afresh); refused with what to delete otherwise.
template <class Read>
auto found_checkpoint(const std::filesystem::path& checkpoint, const CheckpointFlags& flags, Read read)
    -> std::optional<decltype(read(checkpoint))> {
  if (!std::filesystem::exists(checkpoint)) return std::nullopt;
  try {
    return read(checkpoint);
  } catch (const h5::Error& error) {
    if (!flags.discard_stale)
      throw std::runtime_error(std::string(error.what()) + ": the checkpoint cannot be read; delete " +
                               checkpoint.string() + " to start afresh, or pass --discard-stale-checkpoint");
    discard_checkpoint(checkpoint, std::string("it cannot be read (") + error.what() + ")");
    return std::nullopt;
  }
}

// Whether a run asked with `asked` settings resumes from the checkpoint it found, made
// with `stored` ones: yes when they agree; otherwise the run is refused with the list
// of settings that differ or, with discard_stale, the checkpoint is deleted (saying so,
// with the same list) and the run starts afresh.
bool resumes_from(const std::filesystem::path& checkpoint, const std::string& stored, const std::string& asked,
                  const CheckpointFlags& flags);

}  // namespace polyshear::apps
