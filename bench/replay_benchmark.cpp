// polyshear_bench replay: solver variants compared on exactly the same step problems.
//
//   polyshear_bench replay record PACKING.h5 -o REPLAY.h5 [--particles N] [--settle S]
//                                 [--warm-up M] [--steps K] [--fclib DIR]
//   polyshear_bench replay solve REPLAY.h5 [--variant SPEC]... [--repeats R] [--problems N]
//                                [--csv TRACES.csv] [--targets TRACES.csv]
//
// `record` builds the packing benchmark's dense shear (tiling.hpp; the pipeline's
// default physics), settles it for S steps under isotropic sigma0, shears it for M
// steps, then records K consecutive steps: the state before each and the stepper's
// memory (its warm start), solved by today's default NLGS to go on. With --fclib it
// also writes each recorded step's assembled problem (W, q, mu, the warm start the
// engine's solve began from as the guess, and the default solve's r as the solution)
// as DIR/step-NNNN.hdf5, so that any fclib solver can be run on exactly our problems,
// cold or from where we start.
//
// `solve` replays every recorded step with each variant, interleaved (variants in
// turn, their order reversed every other problem and repeat), and reports per
// variant the medians over problems of sweeps, sweep time and the natural-map
// residual reached (fclib's, MoreauJean::natural_map_residual: the same measure
// whatever the variant's own stopping test), and the time each variant needs to
// reach the residual the first variant reached on the same problem (the first
// sweep at or below it; the residual is traced after every sweep and its own cost
// is not timed). Times are medians over the repeats. With --targets the reference is
// instead the first variant of another run (of another build: today's main against
// a change), read from its --csv file: each problem's last traced residual is the
// target, and its time (median over that run's repeats) the time speed-ups divide.
//
// A variant SPEC is a method, then options after colons:
//   gs | nncg             Gauss-Seidel sweeps, or NNCG (convergence.hpp)
//   :tol=T  :cap=N        the stopping test's tolerance and sweep cap (default: the recorded run's)
//   :sm=K  :cg=M          a subspace step of M conjugate-gradient products every K sweeps (nlgs.cpp)
//   :ltol=T               the local solve's tolerance (coulomb_local.hpp; default 1e-12)
//   :cold                 every point starts from r = 0 instead of the warm start (what the start is worth)
// e.g. --variant gs --variant nncg --variant nncg:tol=1e-5:cap=5000
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/fclib_file.hpp"
#include "io/packing_file.hpp"
#include "io/replay_file.hpp"
#include "modes.hpp"
#include "protocol/loading.hpp"
#include "protocol/measure.hpp"
#include "tiling.hpp"

namespace polyshear::bench {

namespace {

struct Variant {
  std::string spec;
  NlgsOptions nlgs;
  bool cold = false;  // every point starts from r = 0, not from the recorded warm start
};

Variant parse_variant(const std::string& spec, const NlgsOptions& recorded) {
  Variant variant{spec, recorded};
  std::stringstream parts(spec);
  std::string part;
  std::getline(parts, part, ':');
  if (part == "gs")
    variant.nlgs.method = SweepMethod::gauss_seidel;
  else if (part == "nncg")
    variant.nlgs.method = SweepMethod::nncg;
  else
    throw std::invalid_argument("variant '" + spec + "': unknown method '" + part + "' (gs or nncg)");
  while (std::getline(parts, part, ':')) {
    const auto equals = part.find('=');
    const std::string key = part.substr(0, equals);
    const std::string value = equals == std::string::npos ? "" : part.substr(equals + 1);
    if (key == "tol" && !value.empty())
      variant.nlgs.tolerance = std::stod(value);
    else if (key == "cap" && !value.empty())
      variant.nlgs.max_sweeps = std::stoi(value);
    else if (key == "sm" && !value.empty())
      variant.nlgs.subspace_every = std::stoi(value);
    else if (key == "cg" && !value.empty())
      variant.nlgs.subspace_iterations = std::stoi(value);
    else if (key == "ltol" && !value.empty())
      variant.nlgs.local.tolerance = std::stod(value);
    else if (key == "cold" && value.empty())
      variant.cold = true;
    else
      throw std::invalid_argument("variant '" + spec + "': unknown option '" + part + "'");
  }
  return variant;
}

// The step's memory without its impulses: the step finds no point again and starts
// each from zero (a cold start), all else as recorded.
StepperMemory cold_memory(const StepperMemory& memory) { return {memory.time, memory.steps, {}, {}}; }

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// Seconds of sweeping until the residual first reaches `target`; infinity if never.
double time_to(const std::vector<SolveTracePoint>& trace, double target) {
  for (const SolveTracePoint& point : trace)
    if (point.natural_residual <= target) return point.seconds;
  return std::numeric_limits<double>::infinity();
}

struct RecordOptions {
  std::string packing;
  std::string output;
  int particles = 0;
  int settle = 200;
  int warm_up = 20;
  int steps = 20;
  std::string fclib;
};

int record(const RecordOptions& options) {
  const Packing source = read_packing(options.packing);
  Packing packing = tiled(source, options.particles > 0 ? options.particles : source.particles);
  const StepOptions step_options = study_step_options();
  start_compression(packing, CompressionParams{});
  MoreauJean stepper(packing.scene, step_options);
  for (int step = 0; step < options.settle; ++step) stepper.step();
  start_shear(packing, ShearParams{});
  for (int step = 0; step < options.warm_up; ++step) stepper.step();

  Replay replay;
  replay.options = stepper.options();
  if (!options.fclib.empty()) std::filesystem::create_directories(options.fclib);
  for (int step = 0; step < options.steps; ++step) {
    replay.steps.push_back({packing.scene.state, stepper.memory()});
    if (step == 0) replay.packing = packing;
    const StepReport report = stepper.step();
    std::printf("recorded step %d: %d points, %d sweeps, natural-map residual %.3e\n", step, report.contact_points,
                report.sweeps, report.natural_residual);
    if (options.fclib.empty()) continue;
    const FrictionContactProblem problem = stepper.contact_problem();
    const std::vector<Vec3> started_from = stepper.warm_start_impulses(replay.steps.back().memory);
    Eigen::VectorXd guess(3 * problem.contacts), solution(3 * problem.contacts);
    for (int k = 0; k < problem.contacts; ++k) {
      guess.segment<3>(3 * k) = started_from[std::size_t(k)];
      solution.segment<3>(3 * k) = stepper.contact_rows()[std::size_t(k)].impulse;
    }
    char name[32];
    std::snprintf(name, sizeof name, "step-%04d.hdf5", step);
    write_fclib_problem(std::filesystem::path(options.fclib) / name, problem, guess, solution);
  }
  const std::string command = "polyshear_bench replay record " + options.packing + " --particles " +
                              std::to_string(options.particles) + " --settle " + std::to_string(options.settle) +
                              " --warm-up " + std::to_string(options.warm_up) + " --steps " +
                              std::to_string(options.steps) + " -o " + options.output;
  write_replay(options.output, replay, Provenance{command, "{}", 0});
  std::printf("wrote %s: %zu steps of %d particles\n", options.output.c_str(), replay.steps.size(),
              replay.packing.particles);
  return 0;
}

struct SolveOptions {
  std::string replay;
  std::vector<std::string> variants = {"gs", "nncg"};
  int repeats = 3;
  int problems = 0;  // 0: every recorded step
  std::string csv;
  std::string targets;
};

// The first variant of a --csv file: per problem, its last traced residual and the
// median over repeats of its time.
struct Reference {
  std::vector<double> residual;
  std::vector<double> seconds;
};

Reference read_reference(const std::string& path, std::size_t problems) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot be read");
  std::string line;
  std::getline(file, line);
  if (line != "variant,problem,repeat,sweeps,seconds,natural_residual")
    throw std::runtime_error(path + ": not a 'replay solve --csv' file (its header is '" + line + "')");
  // the last traced point of every (problem, repeat) of the first variant
  std::vector<std::vector<std::pair<double, double>>> last(problems);
  std::string first_variant, previous_key;
  for (int number = 2; std::getline(file, line); ++number) {
    std::stringstream fields(line);
    std::string variant, problem, repeat, sweeps, seconds, residual;
    if (!std::getline(fields, variant, ',') || !std::getline(fields, problem, ',') ||
        !std::getline(fields, repeat, ',') || !std::getline(fields, sweeps, ',') ||
        !std::getline(fields, seconds, ',') || !std::getline(fields, residual))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected six fields");
    if (first_variant.empty()) first_variant = variant;
    const auto index = static_cast<std::size_t>(std::stoul(problem));
    if (variant != first_variant || index >= problems) continue;
    const std::string key = problem + "," + repeat;
    if (key != previous_key) last[index].emplace_back();
    last[index].back() = {std::stod(seconds), std::stod(residual)};
    previous_key = key;
  }
  Reference reference;
  for (std::size_t k = 0; k < problems; ++k) {
    if (last[k].empty()) throw std::runtime_error(path + ": no trace of problem " + std::to_string(k));
    std::vector<double> times;
    for (const auto& point : last[k]) times.push_back(point.first);
    reference.seconds.push_back(median(times));
    reference.residual.push_back(last[k].front().second);
  }
  return reference;
}

struct Outcome {
  int sweeps = 0;
  double natural_residual = 0;
  double q_over_p = 0;                // of the internal stress the impulses give
  double sliding = 0;                 // share of the loaded frictional points on their cone's edge
  std::vector<double> seconds;        // [repeats] of the whole solve
  std::vector<double> to_reference;   // [repeats] to the first variant's residual
};

int solve(const SolveOptions& options) {
  const Replay replay = read_replay(options.replay);
  std::vector<Variant> variants;
  for (const std::string& spec : options.variants) variants.push_back(parse_variant(spec, replay.options.nlgs));
  const std::size_t problems =
      options.problems > 0 ? std::min(replay.steps.size(), std::size_t(options.problems)) : replay.steps.size();
  if (problems == 0) throw std::runtime_error(options.replay + ": no recorded steps");
  std::vector<std::vector<Outcome>> outcomes(problems, std::vector<Outcome>(variants.size()));
  const Reference given = options.targets.empty() ? Reference{} : read_reference(options.targets, problems);
  std::vector<int> points(problems, 0);
  std::vector<int> groups(problems, 0);  // the sweeps' slab groups (1: serial, whatever the threads)
  std::ofstream csv;
  if (!options.csv.empty()) {
    csv.open(options.csv);
    csv << "variant,problem,repeat,sweeps,seconds,natural_residual\n";
  }
  std::vector<SolveTracePoint> trace;
  for (int repeat = 0; repeat < options.repeats; ++repeat)
    for (std::size_t problem = 0; problem < problems; ++problem) {
      // the first variant's residual is every variant's target, so it runs first once
      std::vector<std::size_t> order(variants.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      if (repeat > 0 && (repeat + problem) % 2 == 1) std::reverse(order.begin(), order.end());
      for (std::size_t v : order) {
        Packing packing = replay.packing;
        Scene& scene = packing.scene;
        scene.state = replay.steps[problem].state;
        StepOptions step_options = replay.options;
        step_options.nlgs = variants[v].nlgs;
        MoreauJean stepper(scene, step_options);
        stepper.restore(variants[v].cold ? cold_memory(replay.steps[problem].memory) : replay.steps[problem].memory);
        stepper.trace_solves(&trace);
        const StepReport report = stepper.step();
        Outcome& outcome = outcomes[problem][v];
        outcome.sweeps = report.sweeps;
        outcome.natural_residual = report.natural_residual;
        const StressInvariants stress = invariants(internal_stress(packing, stepper));
        outcome.q_over_p = stress.q / stress.p;
        int loaded = 0, on_edge = 0;
        for (const ContactRow& row : stepper.contact_rows()) {
          if (row.friction == 0 || !(row.impulse[0] > 0)) continue;
          ++loaded;
          on_edge += row.impulse.tail<2>().norm() >= (1 - 1e-6) * row.friction * row.impulse[0];
        }
        outcome.sliding = loaded > 0 ? double(on_edge) / loaded : 0.0;
        outcome.seconds.push_back(trace.empty() ? 0.0 : trace.back().seconds);
        const double target = given.residual.empty() ? outcomes[problem][0].natural_residual : given.residual[problem];
        outcome.to_reference.push_back(time_to(trace, target));
        points[problem] = report.contact_points;
        groups[problem] = stepper.solver_groups();
        if (csv)
          for (const SolveTracePoint& point : trace)
            csv << variants[v].spec << ',' << problem << ',' << repeat << ',' << point.sweeps << ',' << point.seconds
                << ',' << point.natural_residual << '\n';
      }
    }

  std::printf("replay        %s: %zu steps, %d particles, median %.0f contact points, threads %d, median %.0f "
              "slab groups\n",
              options.replay.c_str(), problems, replay.packing.particles,
              median(std::vector<double>(points.begin(), points.end())), omp_get_max_threads(),
              median(std::vector<double>(groups.begin(), groups.end())));
  std::printf("repeats       %d (times: medians over repeats, then over problems)\n", options.repeats);
  if (given.residual.empty())
    std::printf("target        each problem's natural-map residual reached by '%s'\n", variants[0].spec.c_str());
  else
    std::printf("target        each problem's residual and time in %s (medians %.3e, %.4g s)\n",
                options.targets.c_str(), median(given.residual), median(given.seconds));
  std::printf("%-28s %8s %11s %14s %9s %14s %9s %9s %11s %8s\n", "variant", "sweeps", "seconds", "natural res.",
              "reached", "s to target", "speed-up", "q/p", "|dq/p| last", "sliding");
  for (std::size_t v = 0; v < variants.size(); ++v) {
    std::vector<double> sweeps, seconds, residuals, to_target, speed_ups, ratios, ratio_errors, sliding;
    int reached = 0;
    for (std::size_t problem = 0; problem < problems; ++problem) {
      const Outcome& outcome = outcomes[problem][v];
      sweeps.push_back(outcome.sweeps);
      ratios.push_back(outcome.q_over_p);
      sliding.push_back(outcome.sliding);
      ratio_errors.push_back(std::abs(outcome.q_over_p - outcomes[problem].back().q_over_p));
      seconds.push_back(median(outcome.seconds));
      residuals.push_back(outcome.natural_residual);
      const double time = median(outcome.to_reference);
      to_target.push_back(time);
      if (time < std::numeric_limits<double>::infinity()) {
        ++reached;
        const double reference_time = given.seconds.empty() ? median(outcomes[problem][0].to_reference) : given.seconds[problem];
        speed_ups.push_back(reference_time / time);
      } else {
        speed_ups.push_back(0);
      }
    }
    std::printf("%-28s %8.0f %11.4g %14.3e %5d/%-3zu %14.4g %9.2f %9.5f %11.2e %8.4f\n", variants[v].spec.c_str(),
                median(sweeps), median(seconds), median(residuals), reached, problems, median(to_target),
                median(speed_ups), median(ratios), median(ratio_errors), median(sliding));
  }
  std::printf("(speed-up: median over problems of the reference's time to target over this one's; a "
              "problem never reached counts 0. q/p: of the internal stress of the step's impulses; |dq/p| last: "
              "its distance to the last variant's, median over problems; sliding: the share of loaded frictional points "
              "with |r_t| >= (1 - 1e-6) mu r_n)\n");
  return 0;
}

}  // namespace

int replay_main(int argc, char** argv) {
  CLI::App app{"solver variants on recorded step problems (see bench/replay_benchmark.cpp)", "polyshear_bench replay"};
  app.require_subcommand(1);
  RecordOptions record_options;
  auto* record_command = app.add_subcommand("record", "record consecutive step problems of a dense shear");
  record_command->add_option("packing", record_options.packing, "compressed packing file (a compress.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  record_command->add_option("-o,--output", record_options.output, "replay file to write")->required();
  record_command->add_option("--particles", record_options.particles, "grains, tiled from the file (0: the file's)")
      ->check(CLI::NonNegativeNumber);
  record_command->add_option("--settle", record_options.settle, "isotropic settling steps")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  record_command->add_option("--warm-up", record_options.warm_up, "shear steps before the recorded ones")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  record_command->add_option("--steps", record_options.steps, "steps to record")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  record_command->add_option("--fclib", record_options.fclib, "also write each step's problem as DIR/step-NNNN.hdf5");
  SolveOptions solve_options;
  auto* solve_command = app.add_subcommand("solve", "replay the recorded steps with each variant");
  solve_command->add_option("replay", solve_options.replay, "replay file")->required()->check(CLI::ExistingFile);
  solve_command->add_option("--variant", solve_options.variants, "variant SPEC (see the file's head); the first is "
                                                                  "the reference")
      ->capture_default_str();
  solve_command->add_option("--repeats", solve_options.repeats, "timed repeats")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  solve_command->add_option("--problems", solve_options.problems, "replay only the first N steps (0: all)")
      ->check(CLI::NonNegativeNumber);
  solve_command->add_option("--targets", solve_options.targets,
                            "take each problem's target residual from this --csv file of another run")
      ->check(CLI::ExistingFile);
  solve_command->add_option("--csv", solve_options.csv, "write every traced sweep: variant,problem,repeat,sweeps,"
                                                        "seconds,natural_residual");
  try {
    app.parse(argc + 1, argv - 1);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  try {
    return record_command->parsed() ? record(record_options) : solve(solve_options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "polyshear_bench replay: %s\n", error.what());
    return 1;
  }
}

}  // namespace polyshear::bench
