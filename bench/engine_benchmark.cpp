// Cost of the contact-dynamics engine on a dense sphere packing under confinement:
// seconds per particle-step, per contact-point sweep, sweeps per step, and the
// split between detection and solver. A plain program, not a timed test:
//   polyshear_bench [particles = 10000] [settle steps = 500] [timed steps = 200]
// Spheres of the paper's size distribution (50 % d = 2.5 cm, 34 % 3.75 cm,
// 16 % 5 cm) start on a loose cubic lattice inside six walls stress-driven at
// 10 kPa (zero gravity, mu = 0.5 between particles, 0 with the walls, h = 2e-4 s),
// are compressed for the settle steps, then timed.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "math/random.hpp"
#include "scene/scene.hpp"
#include "solve/moreau_jean.hpp"

namespace {

using namespace polyshear;

struct Totals {
  double detection = 0;
  double solver = 0;
  double point_sweeps = 0;
  long sweeps = 0;
  long points = 0;
  int unconverged = 0;
};

Scene confined_packing(int particles, std::array<int, 6>& walls) {
  Scene scene;
  const int grains = add_material(scene);
  const int boundary = add_material(scene);
  set_contact_law(scene, grains, grains, 0.5, 0);
  set_contact_law(scene, grains, boundary, 0, 0);
  const int per_side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(particles))));
  const double spacing = 1.02 * 0.05;
  Rng rng(2009);
  double mass = 0;
  int placed = 0;
  for (int i = 0; i < per_side && placed < particles; ++i)
    for (int j = 0; j < per_side && placed < particles; ++j)
      for (int k = 0; k < per_side && placed < particles; ++k, ++placed) {
        const double draw = rng.uniform01();
        const double diameter = draw < 0.5 ? 0.025 : draw < 0.84 ? 0.0375 : 0.05;
        const Vec3 centre = spacing * (Vec3(i, j, k) + Vec3::Constant(0.5));
        const int body = add_sphere(scene, centre, 0.5 * diameter, 2700, grains);
        mass += scene.model.mass[static_cast<std::size_t>(body)];
      }
  walls = add_box_walls(scene, Vec3::Zero(), Vec3::Constant(spacing * per_side), mass / 6, boundary);
  for (int wall : walls) set_drive(scene, wall, Drive::stress, 1e4);
  return scene;
}

}  // namespace

int main(int argc, char** argv) {
  const int particles = argc > 1 ? std::atoi(argv[1]) : 10000;
  const int settle_steps = argc > 2 ? std::atoi(argv[2]) : 500;
  const int timed_steps = argc > 3 ? std::atoi(argv[3]) : 200;
  if (argc > 4 || particles < 1 || settle_steps < 0 || timed_steps < 1) {
    std::fprintf(stderr, "usage: polyshear_bench [particles >= 1] [settle steps >= 0] [timed steps >= 1]\n");
    return 2;
  }
  std::array<int, 6> walls{};
  Scene scene = confined_packing(particles, walls);
  StepOptions options;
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
    totals.point_sweeps += static_cast<double>(report.contact_points) * report.sweeps;
    totals.unconverged += !report.converged;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double particle_steps = static_cast<double>(particles) * timed_steps;

  std::printf("particles                      %d (threads %d)\n", particles, omp_get_max_threads());
  std::printf("settle steps                   %d (%.2f s)\n", settle_steps, settle_seconds);
  std::printf("timed steps                    %d (%.2f s)\n", timed_steps, seconds);
  std::printf("contact points per particle    %.2f\n", static_cast<double>(totals.points) / particle_steps);
  std::printf("sweeps per step                %.1f (unconverged steps %d)\n",
              static_cast<double>(totals.sweeps) / timed_steps, totals.unconverged);
  std::printf("broad-phase rebuilds           %ld\n", stepper.broad_phase_rebuilds() - rebuilds_before);
  std::printf("largest overlap / d_min        %.3g\n", stepper.largest_overlap() / 0.025);
  std::printf("s per particle-step            %.3g\n", seconds / particle_steps);
  std::printf("  detection                    %.3g\n", totals.detection / particle_steps);
  std::printf("  solver                       %.3g\n", totals.solver / particle_steps);
  std::printf("s per contact-point sweep      %.3g\n", totals.solver / std::max(totals.point_sweeps, 1.0));
  return 0;
}
