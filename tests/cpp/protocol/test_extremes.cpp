// The extremes table (issue 7): benign scenes run at a tiny scale finish with
// finite, bounded measures; ordered scenes in equilibrium from the start balance
// their loading; a scene that breaks becomes a row saying so, not an exception.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>

#include "math/types.hpp"
#include "protocol/extremes.hpp"
#include "protocol/loading.hpp"

namespace polyshear {
namespace {

constexpr double tiny_scale = 0.02;

ExtremeCase case_named(const std::string& scene, double value = NAN) {
  for (const ExtremeCase& extreme : extreme_cases(tiny_scale))
    if (extreme.scene == scene && (std::isnan(value) || extreme.value == value)) return extreme;
  throw std::logic_error("no case " + scene);
}

void expect_real_measures(const ExtremeRow& row) {
  SCOPED_TRACE(row.scene + " " + row.note);
  EXPECT_TRUE(row.finished);
  EXPECT_FALSE(row.nan);
  EXPECT_GT(row.bodies, 0);
  EXPECT_GE(row.steps, 8);
  EXPECT_GE(row.max_overlap_over_d, 0);
  EXPECT_LT(row.max_overlap_over_d, 0.01);
  EXPECT_GE(row.energy_drift, 0);
  EXPECT_LT(row.energy_drift, 0.01);
  EXPECT_TRUE(std::isfinite(row.stress_residual));
  EXPECT_GE(row.sweeps_median, 1);
  EXPECT_GE(row.sweeps_max, row.sweeps_median);
  EXPECT_LE(row.sweeps_max, 1000);
  EXPECT_GE(row.unconverged_fraction, 0);
  EXPECT_LE(row.unconverged_fraction, 1);
  EXPECT_GT(row.wall_seconds, 0);
}

TEST(Extremes, ACompressionFinishesWithRealMeasures) {
  const ExtremeRow row = run_extreme_case(case_named("friction", 0.5));
  expect_real_measures(row);
  EXPECT_EQ(row.bodies, 64);
  EXPECT_EQ(row.steps, 24);  // 1200 x 0.02
}

// Touching spheres on a cubic lattice between walls already at sigma0's position:
// each wall's sigma0 A goes straight through the columns, the internal stress
// equals the wall stress. The first step starts cold: stopped at the relative sweep
// change 1.666e-4, it leaves a velocity error that settles the lattice once, by
// about 1e-6 d (as the column of spheres in test_packings); warm start keeps it.
// The same with plain sweeps and with a subspace step every 3 sweeps: the sweep
// choice reaches the scene.
TEST(Extremes, SimpleCubicLatticeBalancesTheWallsAtOnce) {
  for (const SweepChoice& sweeps : {SweepChoice{}, SweepChoice{SweepMethod::gauss_seidel, 0, 10},
                                    SweepChoice{SweepMethod::gauss_seidel, 3, 10}}) {
    const ExtremeRow row = run_extreme_case(case_named("simple_cubic"), sweeps);
    expect_real_measures(row);
    EXPECT_LT(row.stress_residual, 1e-3) << sweeps.subspace_every;
    EXPECT_LT(row.max_overlap_over_d, 1e-5) << sweeps.subspace_every;
  }
}

// Three cubes face on face on a floor: the floor carries their weight and the
// tower gains no energy. At the study's NLGS tolerance a face contact held by 3
// points lets a cube tilt within the feature-tolerance band (1e-3 of the size, on
// each of the two faces: docs/extremes.md); the overlap must stay inside it.
TEST(Extremes, TowerOfCubesRestsOnItsFloor) {
  const ExtremeRow row = run_extreme_case(case_named("rest_tower"));
  expect_real_measures(row);
  EXPECT_EQ(row.steps, 2000);  // 1e5 x 0.02
  EXPECT_LT(row.stress_residual, 1e-6);
  EXPECT_LT(row.energy_drift, 1e-6);
  EXPECT_LT(row.max_overlap_over_d, 2e-3);
}

// A thin-box scene of the table run on the deposit of `seed`: its overlaps over the
// boxes' thickness (d = 2 |half|), the largest of the run and of its last quarter.
struct ThinBoxOverlaps {
  ExtremeRow row;
  double run = NAN, settled = NAN, resting = NAN;
};

ThinBoxOverlaps thin_box_overlaps(const std::string& scene, std::uint64_t seed, const SweepChoice& sweeps = {}) {
  ExtremeCase extreme;
  for (const ExtremeCase& candidate : extreme_cases(1.0, seed))
    if (candidate.scene == scene) extreme = candidate;
  ThinBoxOverlaps overlaps{run_extreme_case(extreme, sweeps)};
  const Vec3 half = scene == "flat" ? Vec3(1, 1, 0.1) : Vec3(1, 0.1, 0.1);
  const double thickness_over_d = half.z() / half.norm();
  overlaps.run = overlaps.row.max_overlap_over_d / thickness_over_d;
  overlaps.settled = overlaps.row.settled_overlap_over_d / thickness_over_d;
  overlaps.resting = overlaps.row.resting_overlap_over_d / thickness_over_d;
  return overlaps;
}

// Thin boxes compressed at sigma0 (docs/extremes.md, item 2): once the compaction's
// impacts are over, no overlap exceeds the allowance of the position projection
// (2 % of the thickness) by more than a step's growth, and no impact overlaps by a
// quarter of the thickness (each by (1 - theta) h u at most). Before the projection
// and the crossing guards, the needles sank 0.3-0.9 of their thickness into each
// other and never came out (without the guards alone: 0.6). The table's own steps:
// the compaction's last impacts come late (step ~900 of 2000). The run's bound is
// this deposit's: two of nine other deposits have one impact beyond it (the test
// below holds what must hold on any of them).
TEST(Extremes, ThinBoxesHoldTheirOverlapsAtTheAllowance) {
  for (const char* scene : {"flat", "needle"}) {
    const ThinBoxOverlaps overlaps = thin_box_overlaps(scene, extremes_seed);
    SCOPED_TRACE(overlaps.row.scene + " " + overlaps.row.note);
    ASSERT_TRUE(overlaps.row.finished);
    EXPECT_LT(overlaps.settled, 0.04);
    EXPECT_LT(overlaps.run, 0.25);
  }
}

// The same with a subspace step every 10 sweeps of 10 products: the face contacts'
// nearly redundant points make W_FF ill-conditioned, and before conjugate gradients
// stopped on a curvature ratio of 1e-2 (it was 1e-10) the step made energy until the
// plates flew apart (overlap 47 d, energy drift 5e5) and the needles passed through
// each other (1.4 of their thickness, drift 1.3). Plain sweeps drift 1-2e-5.
TEST(Extremes, ThinBoxesStayWholeWithSubspaceSteps) {
  for (const char* scene : {"flat", "needle"}) {
    const ThinBoxOverlaps overlaps = thin_box_overlaps(scene, extremes_seed, SweepChoice{SweepMethod::gauss_seidel, 10, 10});
    SCOPED_TRACE(overlaps.row.scene + " " + overlaps.row.note);
    ASSERT_TRUE(overlaps.row.finished);
    EXPECT_LT(overlaps.settled, 0.04);
    EXPECT_LT(overlaps.run, 0.25);
    EXPECT_LT(overlaps.row.energy_drift, 1e-4);
  }
}

// Other deposits of the same thin boxes (seeds 1-3): their compactions are other
// trajectories, with impacts of their own, so the table's bounds on the run and on
// its last quarter are not theirs; what must hold on any trajectory is that no pair
// passes through the other (an overlap under half the thinner thickness can still be
// undone along the pair's own normal; beyond, the separating axis may flip and push
// it through) and that between impacts the overlap rests at the allowance plus a
// step's growth (the last quarter's median). A late impact can fall in the last
// quarter with any solver: its largest overlap was 0.096 of the thickness on the
// plates of seed 3 with subspace steps, and 0.074 there with plain sweeps run twice
// as long, the median 0.020 on all nine seeds of both (docs/extremes.md). With one
// round of the projection (no detection anew) plates passed through each other on
// seeds 2 and 3 (1.85 and 0.62 of their thickness).
TEST(Extremes, ThinBoxesOfOtherDepositsDoNotPassThroughEachOther) {
  for (std::uint64_t seed : {1, 2, 3})
    for (const char* scene : {"flat", "needle"}) {
      const ThinBoxOverlaps overlaps = thin_box_overlaps(scene, seed);
      SCOPED_TRACE(overlaps.row.scene + " seed " + std::to_string(seed) + ": " + overlaps.row.note);
      ASSERT_TRUE(overlaps.row.finished);
      EXPECT_LT(overlaps.resting, 0.04);
      EXPECT_LT(overlaps.run, 0.5);
    }
}

// The seed draws the deposits, so another seed is another trajectory of the same
// scene; the default is the table's (extremes_seed), and the same seed builds the
// same bodies to the bit.
TEST(Extremes, TheSeedDrawsTheDepositsAndOnlyThem) {
  auto positions = [](std::uint64_t seed, const std::string& scene) {
    for (const ExtremeCase& extreme : extreme_cases(tiny_scale, seed))
      if (extreme.scene == scene) return extreme.build().packing.scene.state.position;
    throw std::logic_error("no case " + scene);
  };
  for (const char* scene : {"needle", "friction"}) {
    SCOPED_TRACE(scene);
    EXPECT_EQ(positions(extremes_seed, scene), case_named(scene).build().packing.scene.state.position);
    EXPECT_EQ(positions(7, scene), positions(7, scene));
    EXPECT_NE(positions(7, scene), positions(extremes_seed, scene));
  }
  // the ordered scenes draw nothing
  EXPECT_EQ(positions(7, "fcc"), positions(extremes_seed, "fcc"));
}

// The premise of check_wall_speed_limit: walls whose speed limit caps them at half
// of sigma0 (m v_lim / (h A) = sigma0 / 2) on a lattice that cannot give way carry
// that cap, not sigma0 -- and the check refuses them before a step is taken.
TEST(WallSpeedLimit, CapsTheStressOfLightWallsAndIsRefused) {
  ExtremeSetup setup = case_named("simple_cubic").build();
  Packing& packing = setup.packing;
  EXPECT_NO_THROW(check_wall_speed_limit(packing, setup.options));
  const double h = setup.options.time_step, limit = setup.options.wall_speed_limit;
  for (int wall : packing.walls)
    packing.scene.model.mass[std::size_t(wall)] =
        0.5 * setup.sigma0 * h * wall_area(packing.scene, packing.scene.state.position, wall) / limit;
  try {
    check_wall_speed_limit(packing, setup.options);
    ADD_FAILURE() << "light walls were not refused";
  } catch (const std::invalid_argument& error) {
    // the wall is named as the user knows it, not by its body index
    EXPECT_TRUE(std::regex_search(error.what(), std::regex("^the [xyz][+-] wall: the wall speed limit"))) << error.what();
  }
  MoreauJean stepper(packing.scene, setup.options);
  for (int step = 0; step < 20; ++step) stepper.step();
  for (double stress : wall_stresses(packing, stepper)) EXPECT_NEAR(stress, 0.5 * setup.sigma0, 1e-3 * setup.sigma0);
}

TEST(Extremes, ANonFiniteStateIsAnUnfinishedRowWithoutMeasures) {
  ExtremeCase broken = case_named("simple_cubic");
  const auto build = broken.build;
  broken.build = [build] {
    ExtremeSetup setup = build();
    setup.packing.scene.state.velocity[3].x() = NAN;
    return setup;
  };
  const ExtremeRow row = run_extreme_case(broken);
  EXPECT_FALSE(row.finished);
  EXPECT_TRUE(row.nan);
  EXPECT_NE(row.note.find("non-finite"), std::string::npos) << row.note;
  EXPECT_NE(row.note.find("particle 3"), std::string::npos) << row.note;
  EXPECT_TRUE(std::isnan(row.max_overlap_over_d));
  EXPECT_TRUE(std::isnan(row.energy_drift));
  EXPECT_TRUE(std::isnan(row.stress_residual));
  EXPECT_TRUE(std::isnan(row.sweeps_median));
}

TEST(Extremes, AThrowingBuilderIsAnUnfinishedRowWithItsMessage) {
  const ExtremeCase failing{"failing", "none", 0, []() -> ExtremeSetup { throw std::runtime_error("cannot build"); }};
  const ExtremeRow row = run_extreme_case(failing);
  EXPECT_FALSE(row.finished);
  EXPECT_FALSE(row.nan);
  EXPECT_EQ(row.note, "cannot build");
  EXPECT_EQ(row.steps, 0);
}

TEST(Extremes, TheTableCoversEveryExtremeOnce) {
  EXPECT_THROW(extreme_cases(0), std::invalid_argument);
  std::set<std::string> scenes;
  std::set<std::pair<std::string, double>> rows;
  for (const ExtremeCase& extreme : extreme_cases(1)) {
    scenes.insert(extreme.scene);
    EXPECT_TRUE(rows.insert({extreme.scene, extreme.value}).second) << extreme.scene << " " << extreme.value;
  }
  const std::set<std::string> expected = {"friction", "size_ratio", "confinement", "time_step",
                                          "flat",     "needle",     "simple_cubic", "fcc",
                                          "cube_stack", "rest_pyramid", "rest_tower"};
  EXPECT_EQ(scenes, expected);
}

}  // namespace
}  // namespace polyshear
