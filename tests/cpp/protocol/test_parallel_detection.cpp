// The narrow phase runs over the pair list in parallel: a polyhedra packing under
// compression must come out bit for bit the same on one thread and on two, with
// enough pairs that the parallel path is the one taken.
#include <gtest/gtest.h>
#include <omp.h>

#include "protocol/deposit.hpp"
#include "protocol/loading.hpp"
#include "shape/generate.hpp"

namespace polyshear {
namespace {

struct Outcome {
  std::uint64_t hash;
  std::size_t contact_points;
  long pairs_tested;
};

Outcome compressed_polyhedra(int threads) {
  omp_set_num_threads(threads);
  DepositParams deposit;
  deposit.particles = 150;
  deposit.initial_solid_fraction = 0.08;
  deposit.seed = 11;
  Packing packing = deposit_polyhedra(deposit, generate_library(20, 3, ShapeGeneratorParams{}));
  start_compression(packing, CompressionParams{});
  StepOptions options;
  options.wall_speed_limit = 1;
  MoreauJean stepper(packing.scene, options);
  for (int step = 0; step < 200; ++step) stepper.step();
  return {state_hash(packing.scene.state), stepper.contact_points().size(),
          stepper.narrow_phase_calls(ShapeKind::polyhedron, ShapeKind::polyhedron)};
}

TEST(ParallelDetection, PolyhedraSameBitsOnOneAndTwoThreads) {
  const int threads = omp_get_max_threads();
  const Outcome one = compressed_polyhedra(1);
  const Outcome two = compressed_polyhedra(2);
  omp_set_num_threads(threads);
  EXPECT_GT(one.pairs_tested, 200L * 256) << "too few pairs per step for the parallel narrow phase";
  EXPECT_GT(one.contact_points, 150U);
  EXPECT_EQ(one.contact_points, two.contact_points);
  EXPECT_EQ(one.pairs_tested, two.pairs_tested);
  EXPECT_EQ(one.hash, two.hash);
}

}  // namespace
}  // namespace polyshear
