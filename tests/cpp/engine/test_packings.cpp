// Many-body scenes: a resting column, stress-driven walls, extremes, determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "engine_scenes.hpp"

namespace polyshear {
namespace {

using testing::BoxOfSpheres;
using testing::density;
using testing::gravity;

// Ten spheres stacked on the floor: contact k (from the bottom) carries the weight
// of the 10 - k spheres above it, and nothing moves. The first step starts cold:
// stopping at a relative sweep change of 1.666e-4 leaves the chain a velocity error
// of about 1 % of g h that settles it once by about 1e-6 d; warm start then keeps
// the exact impulses, so after that nothing may move beyond rounding.
TEST(Column, CarriesTheWeightWithoutCreep) {
  const double radius = 0.025;
  Scene scene;
  const int material = add_material(scene);
  set_contact_law(scene, material, material, 0.5, 0);
  add_wall(scene, Vec3::Zero(), Vec3::UnitZ(), 1.0, material);
  for (int k = 0; k < 10; ++k) add_sphere(scene, Vec3(0, 0, radius * (2 * k + 1)), radius, density, material);
  StepOptions options;
  options.gravity = Vec3(0, 0, -gravity);
  MoreauJean stepper(scene, options);
  const BodyState start = scene.state;
  const double weight = scene.model.mass[1] * gravity;
  for (int step = 0; step < 1000; ++step) ASSERT_TRUE(stepper.step().converged);
  const BodyState settled = scene.state;
  for (int step = 0; step < 4000; ++step) ASSERT_TRUE(stepper.step().converged);
  ASSERT_EQ(stepper.contact_rows().size(), 10U);
  for (const ContactRow& row : stepper.contact_rows()) {
    const int carried = 10 - row.body_a;  // bodies 1..10 bottom up, the floor is body 0
    EXPECT_NEAR(row.impulse[0] / options.time_step, carried * weight, 1e-6 * carried * weight);
    EXPECT_NEAR(row.impulse.tail<2>().norm(), 0, 1e-12 * weight * options.time_step);
  }
  for (std::size_t body = 1; body <= 10; ++body) {
    EXPECT_LT((settled.position[body] - start.position[body]).norm(), 1e-5 * 2 * radius) << body;
    EXPECT_LT((scene.state.position[body] - settled.position[body]).norm(), 1e-9 * 2 * radius) << body;
  }
}

// All six walls stress-driven at sigma0, zero gravity: once the packing has come to
// rest, each wall's contact force balances sigma0 times its current area. During
// the first impacts a few steps may hit the sweep cap (a heavy wall on many light
// spheres is Gauss-Seidel's slow case); at rest every step must converge.
TEST(StressDrivenWalls, ReachTheImposedStress) {
  const double sigma0 = 1e4;
  BoxOfSpheres box = testing::box_of_spheres(4, 0.0125, 0.5);
  testing::drive_all_walls(box, sigma0);
  StepOptions options;
  options.time_step = 2e-4;
  MoreauJean stepper(box.scene, options);
  const int steps = 2000;
  const int averaged = 500;
  std::array<double, 6> mean_stress{};
  int unconverged = 0;
  for (int step = 0; step < steps; ++step) {
    const StepReport report = stepper.step();
    unconverged += !report.converged;
    if (step < steps - averaged) continue;
    ASSERT_TRUE(report.converged) << step;
    for (std::size_t w = 0; w < 6; ++w) mean_stress[w] += testing::wall_stress(box, stepper, box.walls[w]) / averaged;
  }
  EXPECT_LT(unconverged, steps / 100);
  for (std::size_t w = 0; w < 6; ++w) EXPECT_NEAR(mean_stress[w], sigma0, 0.01 * sigma0) << "wall " << w;
  const double volume = testing::box_volume(box);
  const double initial_volume = std::pow(4 * 2.4 * 0.0125, 3);
  EXPECT_LT(volume, 0.9 * initial_volume);  // it did compress
}

// Extremes: each case shakes (random velocities up to 0.5 m/s) and compresses a
// small box, and must
//  - stay finite;
//  - overlap by no more than an impact can make with theta = 1/2: the prediction
//    q + (1 - theta) h v runs a closing pair into each other by (1 - theta) h |u|,
//    |u| <= 2 s_max (s_max: the fastest body of the run), and nothing grows it later;
//  - not gain energy beyond the discretisation of the walls' work: kinetic + sigma V
//    only decreases through e = 0 contacts, but a wall's force sigma A takes the
//    area at the start of the step, an O(h) error in the work (with the area held
//    fixed the gain falls below 1e-4 of the energy released) - allow 2 % (below).
struct ExtremeCase {
  const char* name;
  double friction;
  double size_ratio;
  double stress;
  double time_step;
  int steps;
};

class Extremes : public ::testing::TestWithParam<ExtremeCase> {};

TEST_P(Extremes, StayFiniteBoundedAndDissipative) {
  const ExtremeCase extreme = GetParam();
  const double radius = 0.0125;
  BoxOfSpheres box = testing::box_of_spheres(4, radius, extreme.friction, extreme.size_ratio);
  testing::drive_all_walls(box, extreme.stress);
  for (int body = 0; body < box.scene.body_count(); ++body)
    if (box.scene.loading.drive[static_cast<std::size_t>(body)] == Drive::free)
      box.scene.state.velocity[static_cast<std::size_t>(body)] =
          Vec3(testing::site_noise(body, 4), testing::site_noise(body, 5), testing::site_noise(body, 6));
  StepOptions options;
  options.time_step = extreme.time_step;
  MoreauJean stepper(box.scene, options);
  const double initial_energy = testing::confined_energy(box, extreme.stress);
  double lowest_energy = initial_energy;
  double largest_gain = 0;
  double largest_overlap = 0;
  double fastest = 0;
  double projection_work = 0;  // the volume the position projection gave back, not made by the scheme
  for (int step = 0; step < extreme.steps; ++step) {
    for (const Vec3& velocity : box.scene.state.velocity) fastest = std::max(fastest, velocity.norm());
    projection_work += stepper.step().projection_work;
    const double energy = testing::confined_energy(box, extreme.stress) - projection_work;
    ASSERT_TRUE(std::isfinite(energy)) << step;
    largest_gain = std::max(largest_gain, energy - lowest_energy);
    lowest_energy = std::min(lowest_energy, energy);
    largest_overlap = std::max(largest_overlap, stepper.largest_overlap());
  }
  const double smallest_diameter = 2 * radius / extreme.size_ratio;
  const double released = initial_energy - lowest_energy;
  const double impact_overlap = (1 - options.theta) * options.time_step * 2 * fastest;
  std::printf("[ extreme  ] %s: overlap/d_min = %.3g (impact bound %.3g), energy gain / released = %.3g\n",
              extreme.name, largest_overlap / smallest_diameter, impact_overlap / smallest_diameter,
              largest_gain / std::max(released, 1e-300));
  EXPECT_GT(released, 0);
  EXPECT_LE(largest_overlap, impact_overlap);
  EXPECT_LT(largest_overlap, 0.5 * smallest_diameter);  // never near passing through
  // 2 %: at 1e7 Pa the gain is 0.53 % of the release without the position projection
  // and 1.14 % with it, its own sigma dV taken out; where the other 0.6 % comes from
  // is not isolated (docs/extremes.md, item 2).
  EXPECT_LE(largest_gain, 2e-2 * released + 1e-12 * initial_energy);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Extremes,
    ::testing::Values(ExtremeCase{"friction_0", 0.0, 1, 1e4, 2e-4, 600},
                      ExtremeCase{"friction_10", 10.0, 1, 1e4, 2e-4, 600},
                      ExtremeCase{"size_ratio_10", 0.5, 10, 1e4, 2e-4, 600},
                      ExtremeCase{"stress_1e2", 0.5, 1, 1e2, 2e-4, 600},
                      ExtremeCase{"stress_1e7", 0.5, 1, 1e7, 2e-4, 600},
                      ExtremeCase{"dt_1e_minus_6", 0.5, 1, 1e4, 1e-6, 3000},
                      ExtremeCase{"dt_2e_minus_3", 0.5, 1, 1e4, 2e-3, 300}),
    [](const ::testing::TestParamInfo<ExtremeCase>& param_info) { return std::string(param_info.param.name); });

// 343 spheres: enough bodies and contact points for the stepper's loops to run in
// parallel (the sweeps in slab groups); with subspace_every, subspace steps too.
std::uint64_t compressed_box_hash(int threads, int subspace_every = 0) {
  omp_set_num_threads(threads);
  BoxOfSpheres box = testing::box_of_spheres(7, 0.0125, 0.5);
  testing::drive_all_walls(box, 1e4);
  StepOptions options;
  options.nlgs.subspace_every = subspace_every;
  MoreauJean stepper(box.scene, options);
  for (int step = 0; step < 120; ++step) stepper.step();
  EXPECT_GT(stepper.contact_rows().size(), 256U);
  EXPECT_GT(stepper.solver_groups(), 1);
  return state_hash(box.scene.state);
}

TEST(Determinism, SameRunSameBitsWhateverTheThreads) {
  const int threads = omp_get_max_threads();
  for (int subspace_every : {0, 5}) {
    const std::uint64_t first = compressed_box_hash(1, subspace_every);
    EXPECT_EQ(first, compressed_box_hash(1, subspace_every)) << subspace_every;
    EXPECT_EQ(first, compressed_box_hash(2, subspace_every)) << subspace_every;
    if (subspace_every > 0) {
      EXPECT_NE(first, compressed_box_hash(1)) << "the subspace steps ran";
    }
  }
  omp_set_num_threads(threads);
}

// A checkpoint (scene + stepper memory) resumed by a fresh stepper continues bit
// for bit: the fresh broad phase finds every pair the old list held within the
// alert distance, so the same contact points come out in the same order.
TEST(Determinism, ResumeFromMemoryIsBitIdentical) {
  BoxOfSpheres straight = testing::box_of_spheres(4, 0.0125, 0.5);
  testing::drive_all_walls(straight, 1e4);
  MoreauJean through(straight.scene, StepOptions{});
  for (int step = 0; step < 300; ++step) through.step();

  BoxOfSpheres first_half = testing::box_of_spheres(4, 0.0125, 0.5);
  testing::drive_all_walls(first_half, 1e4);
  MoreauJean before(first_half.scene, StepOptions{});
  for (int step = 0; step < 150; ++step) before.step();
  Scene resumed_scene = first_half.scene;
  MoreauJean after(resumed_scene, StepOptions{});
  after.restore(before.memory());
  for (int step = 0; step < 150; ++step) after.step();
  EXPECT_EQ(state_hash(resumed_scene.state), state_hash(straight.scene.state));
  EXPECT_EQ(after.time(), through.time());
}

}  // namespace
}  // namespace polyshear
