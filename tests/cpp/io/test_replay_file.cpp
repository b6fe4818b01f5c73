// Replay files (polyshear_bench replay): a recorded step, read back and stepped
// again from its state and the stepper's memory, repeats the original step bit for
// bit; a file that is not a replay is refused with its name.
#include <gtest/gtest.h>

#include "scratch_directory.hpp"
#include <unistd.h>

#include "io/h5.hpp"
#include "io/packing_file.hpp"
#include "io/replay_file.hpp"
#include "protocol/loading.hpp"

namespace polyshear {
namespace {

namespace fs = std::filesystem;

class ReplayFileTest : public testing::ScratchDirectoryTest {};

Packing compressing_spheres() {
  DepositParams params;
  params.particles = 60;
  params.initial_solid_fraction = 0.3;
  params.seed = 4;
  Packing packing = deposit_spheres(params);
  start_compression(packing, CompressionParams{});
  return packing;
}

struct StepOutcome {
  int sweeps = 0;
  double natural_residual = 0;
  BodyState state;
};

TEST_F(ReplayFileTest, ARecordedStepReplaysBitForBit) {
  Packing packing = compressing_spheres();
  StepOptions options;
  options.wall_speed_limit = 0.25;
  MoreauJean stepper(packing.scene, options);
  for (int step = 0; step < 30; ++step) stepper.step();  // contacts and a warm start to carry

  Replay replay;
  replay.options = stepper.options();
  std::vector<StepOutcome> original;
  for (int step = 0; step < 3; ++step) {
    replay.steps.push_back({packing.scene.state, stepper.memory()});
    if (step == 0) replay.packing = packing;
    const StepReport report = stepper.step();
    original.push_back({report.sweeps, report.natural_residual, packing.scene.state});
  }
  ASSERT_GT(original[0].sweeps, 1);
  const fs::path path = directory / "replay.h5";
  write_replay(path, replay, Provenance{"test", "{}", 0});

  const Replay read = read_replay(path);
  ASSERT_EQ(read.steps.size(), 3u);
  EXPECT_EQ(read.options.time_step, replay.options.time_step);
  EXPECT_EQ(read.options.alert_distance, replay.options.alert_distance);
  EXPECT_EQ(read.options.nlgs.tolerance, replay.options.nlgs.tolerance);
  for (std::size_t k = 0; k < read.steps.size(); ++k) {
    Packing again = read.packing;
    again.scene.state = read.steps[k].state;
    MoreauJean replayed(again.scene, read.options);
    replayed.restore(read.steps[k].memory);
    const StepReport report = replayed.step();
    EXPECT_EQ(report.sweeps, original[k].sweeps) << "step " << k;
    EXPECT_EQ(report.natural_residual, original[k].natural_residual) << "step " << k;
    EXPECT_EQ(again.scene.state.position, original[k].state.position) << "step " << k;
    EXPECT_EQ(again.scene.state.velocity, original[k].state.velocity) << "step " << k;
  }
}

TEST_F(ReplayFileTest, APackingWithoutRecordedStepsIsRefusedByName) {
  const fs::path path = directory / "packing.h5";
  write_packing(path, compressing_spheres(), PackingStage{"deposit", 0, 0, "{}"}, Provenance{"test", "{}", 0});
  try {
    read_replay(path);
    FAIL() << "a packing without /replay was read as a replay";
  } catch (const h5::Error& error) {
    EXPECT_NE(std::string(error.what()).find("not a replay file"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace polyshear
