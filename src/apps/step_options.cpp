#include "apps/step_options.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli_checks.hpp"

namespace polyshear::apps {

void add_contact_feature_flags(CLI::App& command, PolyhedronContactOptions& polyhedra) {
  command.add_option("--face-points", polyhedra.face_points,
                     "polyhedra: points of a face-face or face-wall contact: 1 (centroid), 3 (largest triangle, the "
                     "paper's), 4 (largest quadrilateral), 0 (the whole contact polygon)")
      ->check(CLI::IsMember({0, 1, 3, 4}))
      ->capture_default_str();
  command.add_option("--feature-tolerance", polyhedra.feature_tolerance,
                     "polyhedra: a vertex within this fraction of the hull's size of its support plane belongs to "
                     "the contact feature, whose points carry the contact")
      ->check(in_range(0.0, 0.5))
      ->capture_default_str();
  command.add_option("--class-tolerance", polyhedra.class_tolerance,
                     "polyhedra: the contact's class (simple, double, triple) by LMGC90's rule: the vertices within "
                     "this fraction of the smaller centre-to-support distance along the normal (plus half the "
                     "overlap) make each body's feature, 0.1 as LMGC90's cundall_neighbor (faces within ~3 degrees "
                     "are parallel); a label for the analysis, the points stay the feature tolerance's; 0: the "
                     "feature tolerance's class")
      ->check(in_range(0.0, 0.5))
      ->capture_default_str();
}

namespace {

const std::map<std::string, SweepMethod> sweep_methods{{"gauss_seidel", SweepMethod::gauss_seidel},
                                                       {"nncg", SweepMethod::nncg}};

}  // namespace

std::string sweep_method_name(SweepMethod method) {
  for (const auto& [name, named] : sweep_methods)
    if (named == method) return name;
  throw std::logic_error("a sweep method without a name");
}

void add_sweep_method_option(CLI::App& command, SweepMethod& method, const std::string& help) {
  std::vector<std::string> names;
  for (const auto& [name, named] : sweep_methods) names.push_back(name);
  command
      .add_option_function<std::string>(
          "--sweep-method", [&method](const std::string& name) { method = sweep_methods.at(name); }, help)
      ->check(CLI::IsMember(names))
      ->default_str(sweep_method_name(method));
}

void add_subspace_options(CLI::App& command, int& every, int& iterations, const std::string& every_help) {
  command.add_option("--subspace-every", every, every_help)->check(in_range(0, 100000000))->capture_default_str();
  command.add_option("--subspace-iterations", iterations,
                     "conjugate-gradient products of each subspace solve (--subspace-every)")
      ->check(in_range(1, 100000))
      ->capture_default_str();
}

void add_newton_option(CLI::App& command, int& points) {
  command
      .add_option("--newton-points", points,
                  "finish a step whose sweeps stop at the cap by a semismooth Newton on its assembled problem "
                  "(Alart-Curnier, sparse LU) when it has at most this many contact points; 0: never. Gauss-Seidel "
                  "stagnates on some small problems (friction 10) that Newton from its impulses solves in a few "
                  "iterations; each iteration factors a sparse matrix, about a minute a step at 2000 points where "
                  "it does not converge (a perfect FCC block), so keep it to small scenes (docs/benchmarks.md)")
      ->check(in_range(0, 100000000))
      ->capture_default_str();
}

void add_stepping_flags(CLI::App& command, SteppingFlags& flags) {
  command.add_option("--dt", flags.step.time_step, "time step (s)")->check(in_range(1e-9, 1.0))->capture_default_str();
  command.add_option("--theta", flags.step.theta, "theta of the Moreau-Jean scheme")
      ->check(in_range(0.5, 1.0))
      ->capture_default_str();
  command.add_option("--tolerance", flags.step.nlgs.tolerance,
                     "NLGS tolerance: the sweeps stop when Quad = sqrt(sum |dr_c|_W^2 / sum |r_c|_W^2) is below it, "
                     "dr_c a contact's impulse change over a sweep, |x|_W^2 = x^T W_c x with W_c its Delassus block "
                     "(LMGC90's quadratic-mean test, in the relative velocities the impulses cause)")
      ->check(in_range(1e-14, 1.0))
      ->capture_default_str();
  command.add_option("--max-sweeps", flags.step.nlgs.max_sweeps, "NLGS sweep cap per step")
      ->check(in_range(1, 100000000))
      ->capture_default_str();
  add_sweep_method_option(command, flags.step.nlgs.method,
                          "gauss_seidel: plain sweeps (LMGC90's NLGS); nncg: the same sweeps combined by nonsmooth "
                          "nonlinear conjugate gradients (Silcowitz et al. 2010), 2-2.5x faster to the same residual "
                          "on the study's shears but with a critical q/p 0.011 higher on 1000 spheres "
                          "(docs/benchmarks.md)");
  add_subspace_options(command, flags.step.nlgs.subspace_every, flags.step.nlgs.subspace_iterations,
                       "every this many sweeps, one conjugate-gradient solve of the contacts that stick (and of the "
                       "normal impulses of the others that are closed), the sweeps then repairing what it changed "
                       "(subspace minimisation after Silcowitz et al. 2010); 0: never (plain sweeps, the default "
                       "before physics 5); nncg takes none. On the default study's shear steps 10 reached plain "
                       "sweeps' residual 1.4x (spheres) and 2.1x (polyhedra) faster on one thread; whole shears of "
                       "1000 spheres and of 500 polyhedra: q/p, eps_p and z within the packings' scatter. "
                       "Thin grains: 10:10:1 boxes blew apart until conjugate gradients stopped on a curvature ratio "
                       "of 1e-2 (docs/benchmarks.md)");
  add_newton_option(command, flags.step.newton_points);
  command.add_option("--friction", flags.laws.particle_friction, "particle-particle friction coefficient")
      ->check(in_range(0.0, 1e6))
      ->capture_default_str();
  command.add_option("--wall-friction", flags.laws.wall_friction, "particle-wall friction coefficient")
      ->check(in_range(0.0, 1e6))
      ->capture_default_str();
  command.add_option("--restitution", flags.laws.restitution, "normal restitution of every contact")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  command.add_option("--gravity", flags.gravity, "gravity (m/s^2): a magnitude (along -z) or gx gy gz [default: 0]")
      ->expected(1, 3);
  command.add_option("--alert-distance", flags.step.alert_distance,
                     "contact alert distance (m); negative: 0.1 x the smallest radius")
      ->capture_default_str();
  command.add_option("--margin", flags.step.margin, "broad-phase skin (m); negative: 0.3 x the smallest radius")
      ->capture_default_str();
  command.add_option("--wall-speed-limit", flags.step.wall_speed_limit,
                     "largest inward speed of a stress-driven wall (m/s): bounds the overlap of each impact, "
                     "(1 - theta) dt speed, during a compaction")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command.add_option("--overlap-allowance", flags.step.overlap_allowance,
                     "an overlap deeper than this fraction of the thinner body's thickness is undone at the end of "
                     "the step by moving positions alone (velocities untouched); inf: never")
      ->check(in_range(1e-6, INFINITY))
      ->capture_default_str();
  add_contact_feature_flags(command, flags.step.polyhedra);
  command.add_option("--threads,-j", flags.threads,
                     "threads; beside other work on the same cores set OMP_WAIT_POLICY=passive, else a 2-thread "
                     "solve can run 13x slower than a 1-thread one (docs/benchmarks.md)")
      ->check(in_range(1, 256))
      ->capture_default_str();
  command.add_option("--progress-every", flags.progress_interval, "seconds of wall time between progress lines")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

StepOptions resolved_step_options(const SteppingFlags& flags) {
  StepOptions options = flags.step;
  if (flags.gravity.size() == 1) {
    options.gravity = Vec3(0, 0, -flags.gravity[0]);
  } else if (flags.gravity.size() == 3) {
    options.gravity = Vec3(flags.gravity[0], flags.gravity[1], flags.gravity[2]);
  } else if (!flags.gravity.empty()) {
    throw std::invalid_argument("--gravity takes a magnitude or three components");
  }
  omp_set_num_threads(flags.threads);
  return options;
}

// The subspace steps as they run (none under nncg).
nlohmann::ordered_json stepping_settings(const SteppingFlags& flags, const StepOptions& step) {
  nlohmann::ordered_json settings = {{"friction", flags.laws.particle_friction},
          {"wall_friction", flags.laws.wall_friction},
          {"restitution", flags.laws.restitution},
          {"dt", step.time_step},
          {"theta", step.theta},
          {"tolerance", step.nlgs.tolerance},
          {"max_sweeps", step.nlgs.max_sweeps},
          {"sweep_method", sweep_method_name(step.nlgs.method)},
          {"gravity", {step.gravity.x(), step.gravity.y(), step.gravity.z()}},
          {"alert_distance", step.alert_distance},
          {"margin", step.margin},
          {"face_points", step.polyhedra.face_points},
          {"class_tolerance", step.polyhedra.class_tolerance},
          {"feature_tolerance", step.polyhedra.feature_tolerance},
          {"wall_speed_limit", step.wall_speed_limit},
          {"overlap_allowance", step.overlap_allowance},
          {"subspace_every", effective_subspace_every(step.nlgs)},
          {"subspace_iterations", step.nlgs.subspace_iterations}};
  // only when on, so that runs without it keep the settings (and the checkpoints)
  // written before the option existed
  if (step.newton_points > 0) settings["newton_points"] = step.newton_points;
  return settings;
}

void add_checkpoint_flags(CLI::App& command, CheckpointFlags& flags) {
  command.add_option("--checkpoint-every", flags.every, "seconds of wall time between checkpoints")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command.add_flag("--discard-stale-checkpoint", flags.discard_stale,
                   "a checkpoint made with other settings is deleted (the log names the settings that differ) and "
                   "the run starts afresh; without this flag such a checkpoint stops the run");
}

std::string settings_difference(const std::string& stored, const std::string& asked) {
  const auto before = nlohmann::ordered_json::parse(stored, nullptr, false);
  const auto after = nlohmann::ordered_json::parse(asked, nullptr, false);
  if (before.is_discarded() || !before.is_object()) return "the checkpoint's settings are unreadable";
  const auto value_of = [](const nlohmann::ordered_json& settings, const std::string& key) {
    return settings.contains(key) ? settings[key].dump() : std::string("(absent)");
  };
  std::string difference;
  const auto note = [&](const std::string& key) {
    const std::string old_value = value_of(before, key), new_value = value_of(after, key);
    if (old_value == new_value) return;
    difference += (difference.empty() ? "" : ", ") + key + ": " + old_value + " -> " + new_value;
  };
  for (const auto& [key, value] : before.items()) note(key);
  for (const auto& [key, value] : after.items())
    if (!before.contains(key)) note(key);
  return difference;
}

bool resumes_from(const std::filesystem::path& checkpoint, const std::string& stored, const std::string& asked,
                  const CheckpointFlags& flags) {
  if (stored == asked) return true;
  const std::string difference = settings_difference(stored, asked);
  if (!flags.discard_stale)
    throw std::runtime_error(checkpoint.string() + " was made with other settings (" + difference +
                             "); delete it to start afresh, or pass --discard-stale-checkpoint");
  discard_checkpoint(checkpoint, "it was made with other settings (" + difference + ")");
  return false;
}

void discard_checkpoint(const std::filesystem::path& checkpoint, const std::string& why) {
  spdlog::warn("deleting {}: {}; starting afresh", checkpoint.string(), why);
  std::filesystem::remove(checkpoint);
}

}  // namespace polyshear::apps
