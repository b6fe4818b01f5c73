// Cost of the contact-dynamics engine on a dense packing under confinement:
// seconds per particle-step, per contact-point sweep, sweeps per step, and the
// split between detection and solver. A plain program, not a timed test:
//   polyshear_bench [spheres|polyhedra] [particles = 10000] [settle steps = 500] [timed steps = 200]
// Grains of the paper's size distribution (50 % d = 2.5 cm, 34 % 3.75 cm,
// 16 % 5 cm) -- spheres, or polyhedra drawn from a generated library of 200 shapes
// at random orientations -- start on a loose cubic lattice inside six walls
// stress-driven at 10 kPa (zero gravity, mu = 0.5 between particles, 0 with the
// walls, h = 2e-4 s, walls no faster than 1 m/s), are compressed for the settle
// steps, then timed.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "math/random.hpp"
#include "scene/scene.hpp"
#include "shape/generate.hpp"
#include "solve/moreau_jean.hpp"

namespace {

using namespace polyshear;

struct Totals {
  double detection = 0;
  double solver = 0;
  double point_sweeps = 0;
  long sweeps = 0;
  long points = 0;
  long pairs = 0;          // pairs with at least one contact point
  long candidates = 0;     // broad-phase pairs handed to the narrow phase
  int unconverged = 0;
};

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

}  // namespace

// Pairs among a step's contact points (they come sorted by identity, a pair's points adjacent).
long pairs_of(const std::vector<ContactPoint>& points) {
  long pairs = 0;
  for (std::size_t k = 0; k < points.size(); ++k)
    pairs += k == 0 || points[k].body_a != points[k - 1].body_a || points[k].body_b != points[k - 1].body_b;
  return pairs;
}

int main(int argc, char** argv) {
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
                 "[timed steps >= 1]\n");
    return 2;
  }
  std::array<int, 6> walls{};
  Scene scene = confined_packing(particles, polyhedra, walls);
  StepOptions options;
  options.wall_speed_limit = 1.0;  // impacts overlap by 1e-4 m at most
  MoreauJean stepper(scene, options);

  const auto settle_start = std::chrono::steady_clock::now();
  for (int step = 0; step < settle_steps; ++step) stepper.step();
  const double settle_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - settle_start).count();

  Totals totals;
  const long rebuilds_before = stepper.broad_phase_rebuilds();
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < timed_steps; ++step) {
    const StepReport report = stepper.step();
    totals.detection += report.detection_seconds;
    totals.solver += report.solver_seconds;
    totals.sweeps += report.sweeps;
    totals.points += report.contact_points;
    totals.pairs += pairs_of(stepper.contact_points());
    totals.candidates += stepper.broad_phase_pair_count();
    totals.point_sweeps += static_cast<double>(report.contact_points) * report.sweeps;
    totals.unconverged += !report.converged;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double particle_steps = static_cast<double>(particles) * timed_steps;

  std::printf("grains                         %s\n", polyhedra ? "polyhedra (library of 200)" : "spheres");
  std::printf("particles                      %d (threads %d)\n", particles, omp_get_max_threads());
  std::printf("settle steps                   %d (%.2f s)\n", settle_steps, settle_seconds);
  std::printf("timed steps                    %d (%.2f s)\n", timed_steps, seconds);
  std::printf("contact points per particle    %.2f\n", static_cast<double>(totals.points) / particle_steps);
  std::printf("contact points per pair        %.2f\n",
              static_cast<double>(totals.points) / static_cast<double>(std::max(totals.pairs, 1L)));
  std::printf("candidate pairs per particle   %.2f\n", static_cast<double>(totals.candidates) / particle_steps);
  std::printf("sweeps per step                %.1f (unconverged steps %d)\n",
              static_cast<double>(totals.sweeps) / timed_steps, totals.unconverged);
  std::printf("broad-phase rebuilds           %ld\n", stepper.broad_phase_rebuilds() - rebuilds_before);
  std::printf("largest overlap / d_min        %.3g\n", stepper.largest_overlap() / 0.025);
  std::printf("s per particle-step            %.3g\n", seconds / particle_steps);
  std::printf("  detection                    %.3g\n", totals.detection / particle_steps);
  std::printf("s per candidate pair detected  %.3g\n",
              totals.detection / static_cast<double>(std::max(totals.candidates, 1L)));
  std::printf("  solver                       %.3g\n", totals.solver / particle_steps);
  std::printf("s per contact-point sweep      %.3g\n", totals.solver / std::max(totals.point_sweeps, 1.0));
  return 0;
}
