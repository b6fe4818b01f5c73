// The step's accuracy measure and the NLGS sweep methods: the natural-map residual
// computed from body velocities is fclib's on the assembled problem, and every
// sweep method solves the same problem to the same answer.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "engine_scenes.hpp"
#include "solve/friction_contact.hpp"

namespace polyshear {
namespace {

using testing::BoxOfSpheres;

// A box of 64 spheres of two sizes (radius ratio 2: a box of equal spheres on a
// lattice is hyperstatic enough that no sweep method converges tightly on it)
// compressed for `steps` steps by its six stress-driven walls.
BoxOfSpheres compressed_box(double friction, int steps) {
  BoxOfSpheres box = testing::box_of_spheres(4, 0.0125, friction, 2.0);
  testing::drive_all_walls(box, 1e4);
  MoreauJean stepper(box.scene, StepOptions{});
  for (int step = 0; step < steps; ++step) stepper.step();
  return box;
}

Eigen::VectorXd impulses_of(const MoreauJean& stepper) {
  Eigen::VectorXd r(3 * static_cast<Eigen::Index>(stepper.contact_rows().size()));
  for (std::size_t k = 0; k < stepper.contact_rows().size(); ++k)
    r.segment<3>(3 * static_cast<Eigen::Index>(k)) = stepper.contact_rows()[k].impulse;
  return r;
}

TEST(NaturalMapResidual, IsTheAssembledProblemsAndShrinksAsTheSolveConverges) {
  std::vector<double> residuals;
  for (int sweeps : {1, 100, 100000}) {
    BoxOfSpheres box = compressed_box(0.5, 150);
    StepOptions options;
    options.nlgs.max_sweeps = sweeps;
    options.nlgs.tolerance = 1e-12;
    MoreauJean stepper(box.scene, options);
    const StepReport report = stepper.step();
    ASSERT_GT(report.contact_points, 50);
    const double assembled =
        natural_map_residual(stepper.contact_problem(), impulses_of(stepper)).relative_to_one_plus_q;
    // the bodies' velocities carry the impulses' rounding, W r + q its own
    EXPECT_NEAR(report.natural_residual, assembled, 1e-9 * assembled + 1e-15) << sweeps << " sweeps";
    EXPECT_EQ(report.natural_residual, stepper.natural_map_residual());
    residuals.push_back(report.natural_residual);
  }
  EXPECT_GT(residuals[0], 1e-4);
  EXPECT_LT(residuals[1], residuals[0] / 2);
  EXPECT_LT(residuals[2], 1e-12);
}

// Every method solves one step of the compressed box to a tight natural-map
// residual and lands on the same velocities: Gauss-Seidel, NNCG, and Gauss-Seidel
// with a subspace step every 5 sweeps. Without friction the velocities solve a
// strictly convex problem, so they are unique whatever path the sweeps take; with
// friction they need not be, but on this box they are.
TEST(SweepMethods, FindTheSameVelocities) {
  for (double friction : {0.0, 0.5}) {
    const BoxOfSpheres start = compressed_box(friction, 150);
    std::vector<BodyState> solved;
    for (int method = 0; method < 3; ++method) {
      Scene scene = start.scene;
      StepOptions options;
      options.nlgs.method = method == 1 ? SweepMethod::nncg : SweepMethod::gauss_seidel;
      options.nlgs.subspace_every = method == 2 ? 5 : 0;
      options.nlgs.tolerance = 1e-12;
      options.nlgs.max_sweeps = 100000;
      MoreauJean stepper(scene, options);
      const StepReport report = stepper.step();
      ASSERT_TRUE(report.converged) << friction << " " << method;
      ASSERT_GT(report.sweeps, 10) << "the subspace steps ran";
      EXPECT_LT(report.natural_residual, 1e-12);
      solved.push_back(scene.state);
    }
    double fastest = 0;
    for (const Vec3& v : solved[0].velocity) fastest = std::max(fastest, v.norm());
    ASSERT_GT(fastest, 0);
    for (std::size_t k = 1; k < solved.size(); ++k)
      for (std::size_t body = 0; body < solved[0].velocity.size(); ++body)
        EXPECT_LT((solved[k].velocity[body] - solved[0].velocity[body]).norm(), 1e-8 * fastest)
            << friction << " body " << body;
  }
}

// NNCG's conjugate directions would take a subspace step's change for a sweep's, so
// nncg takes no subspace step whatever subspace_every says (the programs' default is
// 10): the same bits as with subspace_every = 0, where Gauss-Seidel's differ. The
// tolerance is tight so that every solve runs past its tenth sweep.
TEST(SweepMethods, NncgTakesNoSubspaceSteps) {
  const auto velocities_after = [](SweepMethod method, int every) {
    BoxOfSpheres box = compressed_box(0.5, 150);
    StepOptions options;
    options.nlgs.method = method;
    options.nlgs.subspace_every = every;
    options.nlgs.tolerance = 1e-9;
    MoreauJean stepper(box.scene, options);
    for (int step = 0; step < 3; ++step) EXPECT_GT(stepper.step().sweeps, 10);
    return box.scene.state.velocity;
  };
  EXPECT_EQ(velocities_after(SweepMethod::nncg, 0), velocities_after(SweepMethod::nncg, 10));
  EXPECT_NE(velocities_after(SweepMethod::gauss_seidel, 0), velocities_after(SweepMethod::gauss_seidel, 10));
}

// A warm-started step stopped at a cap of 20 sweeps and finished by Newton
// (StepOptions::newton_points) ends at Newton's tolerance by the assembled problem's
// own measure, with the bodies at the velocities a tight Gauss-Seidel solve of the
// same step finds (unique on this box, above); with the finish off, the capped step
// is far from them. (From a cold start Newton's line search may stall short of the
// tolerance; the finish keeps the sweeps' answer then, and the step stays unconverged.)
TEST(NewtonFinish, TakesACappedStepToTheTightVelocities) {
  for (double friction : {0.0, 0.5}) {
    BoxOfSpheres start = compressed_box(friction, 150);
    StepOptions tight_options;
    tight_options.nlgs.subspace_every = 0;
    tight_options.nlgs.tolerance = 1e-12;
    tight_options.nlgs.max_sweeps = 100000;
    MoreauJean lead(start.scene, tight_options);
    lead.step();
    const StepperMemory memory = lead.memory();
    const auto solved = [&](int max_sweeps, int newton_points, StepReport& report) {
      Scene scene = start.scene;
      StepOptions options = tight_options;
      options.nlgs.max_sweeps = max_sweeps;
      options.newton_points = newton_points;
      options.newton_tolerance = 1e-11;
      MoreauJean stepper(scene, options);
      stepper.restore(memory);
      report = stepper.step();
      const double assembled =
          natural_map_residual(stepper.contact_problem(), impulses_of(stepper)).relative_to_one_plus_q;
      EXPECT_NEAR(report.natural_residual, assembled, 1e-6 * assembled + 1e-13) << friction;
      return scene.state.velocity;
    };
    StepReport tight, capped, finished;
    const std::vector<Vec3> reference = solved(100000, 0, tight);
    const std::vector<Vec3> unfinished = solved(20, 0, capped);
    const std::vector<Vec3> newton = solved(20, 1000, finished);
    ASSERT_TRUE(tight.converged);
    ASSERT_FALSE(capped.converged);
    EXPECT_EQ(capped.newton_iterations, 0);
    EXPECT_TRUE(finished.converged) << friction;
    EXPECT_GT(finished.newton_iterations, 0);
    EXPECT_LT(finished.natural_residual, 1e-11);
    double fastest = 0, capped_error = 0, newton_error = 0;
    for (const Vec3& v : reference) fastest = std::max(fastest, v.norm());
    for (std::size_t body = 0; body < reference.size(); ++body) {
      capped_error = std::max(capped_error, (unfinished[body] - reference[body]).norm());
      newton_error = std::max(newton_error, (newton[body] - reference[body]).norm());
    }
    EXPECT_GT(capped_error, 1e-6 * fastest) << friction;
    EXPECT_LT(newton_error, 1e-8 * fastest) << friction;
  }
}

}  // namespace
}  // namespace polyshear
