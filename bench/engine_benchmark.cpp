// Cost of the contact-dynamics engine on a dense packing under confinement:
// seconds per particle-step, per contact-point sweep, sweeps per step, and the
// split between detection and solver. A plain program, not a timed test:
//   polyshear_bench [spheres|polyhedra] [particles = 10000] [settle steps = 500] [timed steps = 200]
//   polyshear_bench requires [particles = 1000] [timed steps = 50] [repeats = 5]
//   polyshear_bench packing FILE.h5 [particles] [settle steps] [timed steps]  (packing_benchmark.cpp)
//   polyshear_bench replay record|solve ...  (replay_benchmark.cpp)
// Grains of the paper's size distribution (50 % d = 2.5 cm, 34 % 3.75 cm,
// 16 % 5 cm) -- spheres, or polyhedra drawn from a generated library of 200 shapes
// at random orientations -- start on a loose cubic lattice inside six walls
// stress-driven at 10 kPa (zero gravity, mu = 0.5 between particles, 0 with the
// walls, h = 2e-4 s, walls no faster than 1 m/s), are compressed for the settle
// steps, then timed.
// `requires` checks that a scene pays only for what it holds: from one settled
// sphere packing it times pairs of variants that differ in one setting
// (frictionless or frictional walls, all contacts frictionless or frictional,
// gravity 0 or not), interleaved, at a fixed 100 sweeps per step, and counts the
// narrow-phase calls per pair kind of a sphere and a polyhedron packing.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "math/random.hpp"
#include "modes.hpp"
#include "scene/scene.hpp"
#include "shape/generate.hpp"
#include "solve/moreau_jean.hpp"
#include "timing.hpp"

namespace {

using namespace polyshear;
using bench::print_figures;
using bench::settle;
using bench::time_steps;
using bench::Totals;


// A uniformly random rotation (Shoemake's method from three uniform draws).
Quat random_orientation(Rng& rng) {
  const double u1 = rng.uniform01(), u2 = 2 * M_PI * rng.uniform01(), u3 = 2 * M_PI * rng.uniform01();
  return Quat(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
              std::sqrt(u1) * std::sin(u3));
}

Scene confined_packing(int particles, bool polyhedra, std::array<int, 6>& walls) {
  Scene scene;
  const int grains = add_material(scene);
  const int boundary = add_material(scene);
  set_contact_law(scene, grains, grains, 0.5, 0);
  set_contact_law(scene, grains, boundary, 0, 0);
  const int per_side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(particles))));
  const double spacing = 1.02 * 0.05;
  Rng rng(2009);
  const std::vector<LibraryShape> library =
      polyhedra ? generate_library(200, 2009, ShapeGeneratorParams{}) : std::vector<LibraryShape>{};
  std::map<std::pair<int, double>, int> hulls;  // (shape, size) -> hull id
  double mass = 0;
  int placed = 0;
  for (int i = 0; i < per_side && placed < particles; ++i)
    for (int j = 0; j < per_side && placed < particles; ++j)
      for (int k = 0; k < per_side && placed < particles; ++k, ++placed) {
        const double draw = rng.uniform01();
        const double diameter = draw < 0.5 ? 0.025 : draw < 0.84 ? 0.0375 : 0.05;
        const Vec3 centre = spacing * (Vec3(i, j, k) + Vec3::Constant(0.5));
        int body = 0;
        if (polyhedra) {
          const int shape = static_cast<int>(rng.uniform01() * static_cast<double>(library.size()));
          const LibraryShape& grain = library[static_cast<std::size_t>(shape)];
          auto [entry, fresh] = hulls.try_emplace({shape, diameter}, -1);
          if (fresh) entry->second = add_hull(scene, make_contact_hull(grain.poly.vertices, grain.poly.faces, diameter));
          body = add_polyhedron(scene, entry->second, centre, random_orientation(rng),
                                2700 * grain.volume * std::pow(diameter, 3),
                                2700 * grain.principal_moments * std::pow(diameter, 5), grains);
        } else {
          body = add_sphere(scene, centre, 0.5 * diameter, 2700, grains);
        }
        mass += scene.model.mass[static_cast<std::size_t>(body)];
      }
  walls = add_box_walls(scene, Vec3::Zero(), Vec3::Constant(spacing * per_side), mass / 6, boundary);
  for (int wall : walls) set_drive(scene, wall, Drive::stress, 1e4);
  return scene;
}

// --- polyshear_bench requires -------------------------------------------------

// Materials of confined_packing.
constexpr int grain_material = 0;
constexpr int wall_material = 1;

// CPU seconds of the process: on a shared, oversubscribed machine the wall clock
// mostly measures the wait for a core; run `requires` on one thread.
double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// The cost of one variant over one run.
struct RunCost {
  double seconds = 0;       // CPU time of the timed steps (stepping only, not the counting)
  double point_sweeps = 0;  // sum over steps of contact points x sweeps
  long points = 0;
  long unknowns = 0;
  long sweeps = 0;
  long wall_points = 0;
};

// A variant of the settled packing: what it changes in the scene and in the options.
struct Variant {
  const char* name;
  std::function<void(Scene&, StepOptions&)> apply;
};

StepOptions packing_options() {
  StepOptions options;
  options.wall_speed_limit = 1.0;
  return options;
}

// Steps a copy of `settled` changed by `variant`: a few untimed steps fill the
// warm start (a fresh stepper starts cold), then `steps` timed ones. Every step
// runs the same number of sweeps (no tolerance can be met), so that a variant
// that changes the mechanics, and with it how fast the NLGS converges, is still
// compared on the same work: the same points swept as often.
RunCost run_variant(const Scene& settled, const Variant& variant, int steps) {
  constexpr int untimed_steps = 5;
  constexpr int sweeps_per_step = 100;
  Scene scene = settled;
  StepOptions options = packing_options();
  options.nlgs.tolerance = 0;
  options.nlgs.max_sweeps = sweeps_per_step;
  variant.apply(scene, options);
  MoreauJean stepper(scene, options);
  for (int step = 0; step < untimed_steps; ++step) stepper.step();
  RunCost cost;
  for (int step = 0; step < steps; ++step) {
    const double start = cpu_seconds();
    const StepReport report = stepper.step();
    cost.seconds += cpu_seconds() - start;
    cost.point_sweeps += static_cast<double>(report.contact_points) * report.sweeps;
    cost.points += report.contact_points;
    cost.unknowns += report.unknowns;
    cost.sweeps += report.sweeps;
    for (const ContactRow& row : stepper.contact_rows())
      cost.wall_points += scene.model.shape[static_cast<std::size_t>(row.body_a)] == ShapeKind::plane;
  }
  return cost;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// One line of the table: a quantity's median over the repeats of A and of B, and B / A.
void print_ratio(const char* comparison, const char* quantity, const std::vector<double>& a,
                 const std::vector<double>& b) {
  const double median_a = median(a), median_b = median(b);
  std::printf("| %s | %s | %.3g | %.3g | %.3f |\n", comparison, quantity, median_a, median_b, median_b / median_a);
}

// Times A and B `repeats` times each, interleaved and alternating which goes
// first (AB BA AB ...) so that a load change on the machine hits both alike.
void compare(const Scene& settled, const Variant& a, const Variant& b, int steps, int repeats) {
  std::vector<RunCost> runs_a, runs_b;
  for (int repeat = 0; repeat < repeats; ++repeat) {
    const bool a_first = repeat % 2 == 0;
    if (a_first) runs_a.push_back(run_variant(settled, a, steps));
    runs_b.push_back(run_variant(settled, b, steps));
    if (!a_first) runs_a.push_back(run_variant(settled, a, steps));
  }
  auto column = [](const std::vector<RunCost>& runs, const std::function<double(const RunCost&)>& quantity) {
    std::vector<double> values;
    for (const RunCost& run : runs) values.push_back(quantity(run));
    return values;
  };
  const std::string comparison = std::string(a.name) + " → " + b.name;
  const double per_step = 1.0 / steps;
  const auto seconds_per_step = [&](const RunCost& run) { return run.seconds * per_step; };
  const auto per_point_sweep = [](const RunCost& run) { return run.seconds / std::max(run.point_sweeps, 1.0); };
  const auto points = [&](const RunCost& run) { return static_cast<double>(run.points) * per_step; };
  const auto wall_points = [&](const RunCost& run) { return static_cast<double>(run.wall_points) * per_step; };
  const auto unknowns = [&](const RunCost& run) { return static_cast<double>(run.unknowns) * per_step; };
  const auto sweeps = [&](const RunCost& run) { return static_cast<double>(run.sweeps) * per_step; };
  print_ratio(comparison.c_str(), "CPU s per step", column(runs_a, seconds_per_step), column(runs_b, seconds_per_step));
  print_ratio(comparison.c_str(), "CPU s per contact-point sweep", column(runs_a, per_point_sweep),
              column(runs_b, per_point_sweep));
  print_ratio(comparison.c_str(), "sweeps per step", column(runs_a, sweeps), column(runs_b, sweeps));
  print_ratio(comparison.c_str(), "contact points per step", column(runs_a, points), column(runs_b, points));
  print_ratio(comparison.c_str(), "wall points per step", column(runs_a, wall_points), column(runs_b, wall_points));
  print_ratio(comparison.c_str(), "solver unknowns per step", column(runs_a, unknowns), column(runs_b, unknowns));
}

// Narrow-phase calls per pair kind over `steps` steps of a settled packing.
void print_narrow_phase_calls(const char* grains, Scene scene, int steps) {
  MoreauJean stepper(scene, packing_options());
  long rows = 0, coupled_rows = 0;  // frictional rows whose local solve needs Newton (coupled W)
  for (int step = 0; step < steps; ++step) {
    stepper.step();
    for (const ContactRow& row : stepper.contact_rows()) {
      rows += row.friction > 0;
      coupled_rows += row.friction > 0 && !row.local.decoupled;
    }
  }
  const ShapeKind sphere = ShapeKind::sphere, plane = ShapeKind::plane, polyhedron = ShapeKind::polyhedron;
  std::printf("| %s | %d | %ld | %ld | %ld | %ld | %ld | %ld | %ld of %ld |\n", grains,
              stepper.narrow_phases().registered_count(), stepper.narrow_phase_calls(sphere, sphere),
              stepper.narrow_phase_calls(sphere, plane), stepper.narrow_phase_calls(polyhedron, polyhedron),
              stepper.narrow_phase_calls(polyhedron, plane), stepper.narrow_phase_calls(sphere, polyhedron),
              stepper.narrow_phase_calls(plane, plane), coupled_rows, rows);
}

// A packing compressed for `settle_steps` from the loose lattice.
Scene settled_packing(int particles, bool polyhedra, int settle_steps) {
  std::array<int, 6> walls{};
  Scene scene = confined_packing(particles, polyhedra, walls);
  MoreauJean stepper(scene, packing_options());
  for (int step = 0; step < settle_steps; ++step) stepper.step();
  return scene;
}

int requires_main(int argc, char** argv) {
  const int particles = argc > 0 ? std::atoi(argv[0]) : 1000;
  const int steps = argc > 1 ? std::atoi(argv[1]) : 50;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  if (argc > 3 || particles < 1 || steps < 1 || repeats < 1) {
    std::fprintf(stderr, "usage: polyshear_bench requires [particles >= 1] [timed steps >= 1] [repeats >= 1]\n");
    return 2;
  }
  constexpr int settle_steps = 300;
  constexpr int polyhedra = 300;  // a small packing: only its counters are shown
  constexpr int counted_steps = 20;
  const Scene spheres = settled_packing(particles, false, settle_steps);
  std::printf("spheres %d, settled %d steps, timed %d steps x %d repeats per variant, threads %d, CPU time\n\n",
              particles, settle_steps, steps, repeats, omp_get_max_threads());
  std::printf("| A → B | quantity | median A | median B | B / A |\n|---|---|---|---|---|\n");
  const Variant frictionless_walls{"walls μ = 0", [](Scene&, StepOptions&) {}};
  const Variant frictional_walls{"walls μ = 0.5", [](Scene& scene, StepOptions&) {
                                   set_contact_law(scene, grain_material, wall_material, 0.5, 0);
                                 }};
  compare(spheres, frictionless_walls, frictional_walls, steps, repeats);
  const Variant all_frictionless{"all μ = 0", [](Scene& scene, StepOptions&) {
                                   set_contact_law(scene, grain_material, grain_material, 0, 0);
                                 }};
  const Variant all_frictional{"all μ = 0.5", [](Scene& scene, StepOptions&) {
                                 set_contact_law(scene, grain_material, wall_material, 0.5, 0);
                               }};
  compare(spheres, all_frictionless, all_frictional, steps, repeats);
  const Variant no_gravity{"g = 0", [](Scene&, StepOptions&) {}};
  const Variant gravity{"g = 9.81 m/s²", [](Scene&, StepOptions& options) { options.gravity = Vec3(0, 0, -9.81); }};
  compare(spheres, no_gravity, gravity, steps, repeats);

  std::printf("\nnarrow-phase calls over %d steps of a settled packing\n\n", counted_steps);
  std::printf("| grains | pair kinds registered | sphere-sphere | sphere-plane | polyhedron-polyhedron | "
              "polyhedron-plane | sphere-polyhedron | plane-plane | frictional points with a coupled block (Newton) |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  print_narrow_phase_calls("spheres", spheres, counted_steps);
  print_narrow_phase_calls("polyhedra", settled_packing(polyhedra, true, settle_steps), counted_steps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "requires") return requires_main(argc - 2, argv + 2);
  if (argc > 1 && std::string(argv[1]) == "packing") return bench::packing_main(argc - 2, argv + 2);
  if (argc > 1 && std::string(argv[1]) == "replay") return bench::replay_main(argc - 2, argv + 2);
  int first = 1;
  const bool named = argc > 1 && (std::string(argv[1]) == "spheres" || std::string(argv[1]) == "polyhedra");
  const bool polyhedra = named && std::string(argv[1]) == "polyhedra";
  if (named) ++first;
  const int particles = argc > first ? std::atoi(argv[first]) : 10000;
  const int settle_steps = argc > first + 1 ? std::atoi(argv[first + 1]) : 500;
  const int timed_steps = argc > first + 2 ? std::atoi(argv[first + 2]) : 200;
  if (argc > first + 3 || particles < 1 || settle_steps < 0 || timed_steps < 1) {
    std::fprintf(stderr,
                 "usage: polyshear_bench [spheres|polyhedra] [particles >= 1] [settle steps >= 0] "
                 "[timed steps >= 1]\n       polyshear_bench packing FILE.h5 [particles] [settle steps] [timed steps]\n"
                 "       polyshear_bench requires [particles] [timed steps] [repeats]\n");
    return 2;
  }
  std::array<int, 6> walls{};
  Scene scene = confined_packing(particles, polyhedra, walls);
  StepOptions options;
  options.wall_speed_limit = 1.0;  // impacts overlap by 1e-4 m at most
  MoreauJean stepper(scene, options);

  const double settle_seconds = settle(stepper, settle_steps);

  const Totals totals = time_steps(stepper, timed_steps);
  std::printf("grains                         %s\n", polyhedra ? "polyhedra (library of 200)" : "spheres");
  std::printf("particles                      %d (threads %d)\n", particles, omp_get_max_threads());
  std::printf("settle steps                   %d (%.2f s)\n", settle_steps, settle_seconds);
  print_figures(totals, stepper, particles, 0.025);
  return 0;
}
