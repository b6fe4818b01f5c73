// polyshear shear: the triaxial compression test, with its time series, contact
// snapshots at given strains, and checkpoints a killed run resumes from.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "apps/step_options.hpp"
#include "io/shear_file.hpp"

namespace polyshear::apps {
namespace {

struct ShearOptions {
  std::string input;
  std::string output;
  ShearParams params;
  SteppingFlags stepping;
  std::vector<double> snapshots{0.3};
  int series_every = 10;
  CheckpointFlags checkpoint;
  bool allow_uncompressed = false;
  std::string config = "{}";
};

// The physics of the run; a checkpoint made under other settings is refused.
std::string settings_of(const ShearOptions& options, const StepOptions& step) {
  auto settings = stepping_settings(options.stepping, step);
  settings["confining"] = options.params.confining;
  settings["velocity"] = options.params.velocity;
  settings["max_strain"] = options.params.max_strain;
  settings["snapshots"] = options.snapshots;
  settings["series_every"] = options.series_every;
  return settings.dump();
}

struct ShearRun {
  Packing packing;
  ShearRecord record;
  std::size_t next_snapshot = 0;
  std::optional<StepperMemory> memory;
};

ShearRun start_or_resume(const ShearOptions& options, const std::string& settings) {
  ShearRun run;
  const auto checkpoint = checkpoint_path(options.output);
  auto file = found_checkpoint(checkpoint, options.checkpoint, read_shear);
  if (file && !file->checkpoint) throw std::runtime_error(checkpoint.string() + ": not a checkpoint");
  if (file && resumes_from(checkpoint, file->record.settings, settings, options.checkpoint)) {
    run.packing = std::move(file->final_state);
    run.record = std::move(file->record);
    run.next_snapshot = file->checkpoint->next_snapshot;
    run.memory = file->checkpoint->memory;
    spdlog::info("resuming from {} at t = {} s (step {})", checkpoint.string(), run.memory->time, run.memory->steps);
    return run;
  }
  PackingStage stage;
  run.packing = read_packing(options.input, &stage);
  if (stage.name != "compress" && !options.allow_uncompressed)
    throw std::invalid_argument(options.input + " is a packing after its '" + stage.name +
                                "' stage, not a compressed one: shear the output of `polyshear compress`, or pass "
                                "--allow-uncompressed to shear it as it is");
  start_shear(run.packing, options.params);
  run.record.settings = settings;
  run.record.reference = shear_reference(run.packing);
  return run;
}

// snapshots the run would never reach are refused before it starts
void check_snapshots(const ShearOptions& options) {
  for (double target : options.snapshots)
    if (target > options.params.max_strain)
      throw std::invalid_argument(fmt::format("--snapshots {:g} lies beyond --max-strain {:g}: the run would end "
                                              "without it; raise --max-strain or drop that snapshot",
                                              target, options.params.max_strain));
}

void run_shear(const ShearOptions& options, const Invocation& invocation) {
  check_snapshots(options);
  ShearParams params = options.params;
  params.laws = options.stepping.laws;
  const StepOptions step_options = resolved_step_options(options.stepping);
  const std::string settings = settings_of(options, step_options);
  ShearOptions resolved = options;
  resolved.params = params;
  ShearRun run = start_or_resume(resolved, settings);
  check_wall_speed_limit(run.packing, step_options);
  std::vector<double> targets = options.snapshots;
  std::sort(targets.begin(), targets.end());

  MoreauJean stepper(run.packing.scene, step_options);
  if (run.memory) stepper.restore(*run.memory);
  const Provenance provenance{invocation.command_line, options.config, 0};
  Progress progress("shear", options.stepping.progress_interval);
  auto last_checkpoint = std::chrono::steady_clock::now();
  const long first_step = run.memory ? run.memory->steps : 0;
  double strain = 0;
  while (strain < params.max_strain) {
    const StepReport report = stepper.step();
    const ShearReference& reference = run.record.reference;
    strain = (reference.extent.z() - box_of(run.packing).extent().z()) / reference.extent.z();
    const bool last = strain >= params.max_strain;
    if (report.step % 100 == 0 || last) check_finite_state(run.packing, stepper.time());
    if ((report.step + 1) % options.series_every == 0 || last)
      run.record.series.push_back(measure_shear(run.packing, stepper, report, reference, params));
    while (run.next_snapshot < targets.size() && strain >= targets[run.next_snapshot]) {
      run.record.snapshots.push_back(
          {targets[run.next_snapshot], strain, stepper.time(), report.step, run.packing, snapshot_contacts(run.packing, stepper)});
      ++run.next_snapshot;
    }
    if (!run.record.series.empty()) {
      const auto& row = run.record.series.back();
      const double steps_per_second = double(report.step + 1 - first_step) / std::max(progress.elapsed(), 1e-9);
      progress.report(fmt::format("strain {:.4f}  q/p {:.3f}  z {:.2f}  I {:.1e}  sweeps {}  {:.1f} steps/s", strain,
                                  row.q / std::max(row.p, 1e-300), row.z, row.inertial_number, report.sweeps,
                                  steps_per_second),
                      strain / params.max_strain);
    }
    const auto now = std::chrono::steady_clock::now();
    if (!last && std::chrono::duration<double>(now - last_checkpoint).count() >= options.checkpoint.every) {
      ShearCheckpoint checkpoint{stepper.memory(), run.next_snapshot};
      write_shear(checkpoint_path(options.output), run.record, run.packing, provenance, &checkpoint);
      last_checkpoint = now;
    }
  }
  progress.finish();
  write_shear(options.output, run.record, run.packing, provenance);
  std::filesystem::remove(checkpoint_path(options.output));
  const auto& row = run.record.series.back();
  spdlog::info("sheared to dH/H0 = {:.4f} in {} steps ({:.1f} s wall): q/p {:.4f}, z {:.3f}, I {:.2e} -> {}", strain,
               stepper.memory().steps, progress.elapsed(), row.q / row.p, row.z, row.inertial_number, options.output);
}

}  // namespace

void add_shear_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<ShearOptions>();
  auto* command = app.add_subcommand(
      "shear", "triaxial compression: the top wall moves down at --velocity, the bottom is fixed, the lateral walls are "
               "stress-driven at --confining; stops at dH/H0 = --max-strain; resumes from OUTPUT.checkpoint if present");
  command->add_option("--input,-i", options->input, "compressed packing file (HDF5)")->required()->check(CLI::ExistingFile);
  command->add_option("--output,-o", options->output, "shear file (HDF5): series, snapshots, final state")->required();
  auto& p = options->params;
  command->add_option("--confining", p.confining, "lateral stress sigma2 = sigma3 (Pa)")->check(CLI::PositiveNumber)->capture_default_str();
  command->add_option("--velocity", p.velocity, "downward speed of the top wall (m/s)")->check(CLI::PositiveNumber)->capture_default_str();
  command->add_option("--max-strain", p.max_strain, "stop at this vertical strain dH/H0")->check(in_range(1e-6, 0.9))->capture_default_str();
  command->add_option("--snapshots", options->snapshots, "vertical strains dH/H0 at which to store every contact")
      ->check(in_range(0.0, 0.9))
      ->capture_default_str();
  command->add_option("--series-every", options->series_every, "steps between two rows of the time series")
      ->check(in_range(1, 100000000))
      ->capture_default_str();
  add_checkpoint_flags(*command, options->checkpoint);
  command->add_flag("--allow-uncompressed", options->allow_uncompressed,
                    "shear a packing that is not the output of `polyshear compress` (a deposit, an import), as it is");
  add_stepping_flags(*command, options->stepping);
  add_provenance_config_option(*command, options->config);
  command->callback([options, &invocation] { run_shear(*options, invocation); });
}

}  // namespace polyshear::apps
