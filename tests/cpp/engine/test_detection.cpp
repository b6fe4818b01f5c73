// Contact detection: narrow phases against hand computations, the broad phase
// against all pairs, and the registry of narrow phases per scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>

#include "collide/broad_phase.hpp"
#include "collide/narrow_phase.hpp"
#include "engine_scenes.hpp"

namespace polyshear {
namespace {

TEST(NarrowPhase, SphereSphereGapNormalPoint) {
  Scene scene;
  const int material = add_material(scene);
  add_sphere(scene, Vec3(0, 0, 0), 1.0, 1, material);
  add_sphere(scene, Vec3(3, 4, 0), 2.0, 1, material);
  ContactPoint contact;
  PairMemory memory;
  const PolyhedronContactOptions polyhedra;
  ASSERT_EQ(sphere_sphere({scene.model, scene.state.position, scene.state.orientation, 2.5, polyhedra}, 0, 1, memory,
                          &contact),
            1);
  EXPECT_DOUBLE_EQ(contact.gap, 2.0);  // |(3,4,0)| - 1 - 2
  EXPECT_LT((contact.frame.col(0) - Vec3(0.6, 0.8, 0)).norm(), 1e-15);
  EXPECT_LT((contact.point - Vec3(0.6, 0.8, 0) * 2.0).norm(), 1e-15);  // halfway across the gap
  EXPECT_EQ(contact.body_a, 0);
  EXPECT_EQ(contact.body_b, 1);
  EXPECT_EQ(sphere_sphere({scene.model, scene.state.position, scene.state.orientation, 1.9, polyhedra}, 0, 1, memory,
                          &contact),
            0);
}

TEST(NarrowPhase, SpherePlaneTakesThePlaneAsBodyA) {
  Scene scene;
  const int material = add_material(scene);
  const int sphere = add_sphere(scene, Vec3(1, 2, 0.4), 0.5, 1, material);
  const int plane = add_wall(scene, Vec3(0, 0, 0), Vec3(0, 0, 2), 1, material);
  ContactPoint contact;
  PairMemory memory;
  const PolyhedronContactOptions polyhedra;
  ASSERT_EQ(sphere_plane({scene.model, scene.state.position, scene.state.orientation, 0, polyhedra}, sphere, plane,
                         memory, &contact),
            1);
  EXPECT_EQ(contact.body_a, plane);
  EXPECT_EQ(contact.body_b, sphere);
  EXPECT_NEAR(contact.gap, -0.1, 1e-15);
  EXPECT_LT((contact.frame.col(0) - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((contact.point - Vec3(1, 2, -0.05)).norm(), 1e-15);
}

TEST(NarrowPhaseTable, RegistersOnlyThePairKindsPresent) {
  Scene spheres;
  const int material = add_material(spheres);
  add_sphere(spheres, Vec3::Zero(), 1, 1, material);
  const NarrowPhaseTable sphere_table(spheres.model.shape);
  EXPECT_EQ(sphere_table.registered_count(), 1);
  EXPECT_EQ(sphere_table.routine(ShapeKind::sphere, ShapeKind::plane), nullptr);
  add_wall(spheres, Vec3::Zero(), Vec3::UnitZ(), 1, material);
  const NarrowPhaseTable mixed_table(spheres.model.shape);
  EXPECT_EQ(mixed_table.registered_count(), 2);
  EXPECT_EQ(mixed_table.routine(ShapeKind::plane, ShapeKind::sphere), &sphere_plane);
  EXPECT_EQ(mixed_table.routine(ShapeKind::plane, ShapeKind::plane), nullptr);
}

// All pairs whose bounding gap is within alert + skin, by brute force.
std::set<std::pair<int, int>> brute_force_pairs(const Scene& scene, double reach) {
  std::set<std::pair<int, int>> pairs;
  const BodyModel& model = scene.model;
  const auto& x = scene.state.position;
  for (int i = 0; i < scene.body_count(); ++i)
    for (int j = i + 1; j < scene.body_count(); ++j) {
      const auto a = static_cast<std::size_t>(i);
      const auto b = static_cast<std::size_t>(j);
      const bool plane_a = model.shape[a] == ShapeKind::plane;
      const bool plane_b = model.shape[b] == ShapeKind::plane;
      if (plane_a && plane_b) continue;
      double gap = 0;
      if (plane_a) {
        gap = model.normal[a].dot(x[b] - x[a]) - model.bounding_radius[b];
      } else if (plane_b) {
        gap = model.normal[b].dot(x[a] - x[b]) - model.bounding_radius[a];
      } else {
        gap = (x[b] - x[a]).norm() - model.bounding_radius[a] - model.bounding_radius[b];
      }
      if (gap <= reach) pairs.insert({i, j});
    }
  return pairs;
}

TEST(BroadPhase, FindsTheSamePairsAsBruteForceAndRebuildsOnlyWhenNeeded) {
  testing::BoxOfSpheres box = testing::box_of_spheres(6, 0.01, 0.5, 3.0);
  Scene& scene = box.scene;
  const double alert = 0.002;
  const double skin = 0.004;
  BroadPhase broad_phase(scene.model, skin);
  ASSERT_TRUE(broad_phase.update(scene.state.position, alert));
  auto found = [&] {
    std::set<std::pair<int, int>> pairs;
    for (const BodyPair& pair : broad_phase.pairs()) pairs.insert({pair.low, pair.high});
    return pairs;
  };
  EXPECT_EQ(found(), brute_force_pairs(scene, alert + skin));
  EXPECT_TRUE(std::is_sorted(broad_phase.pairs().begin(), broad_phase.pairs().end(),
                             [](const BodyPair& l, const BodyPair& r) {
                               return l.low != r.low ? l.low < r.low : l.high < r.high;
                             }));
  // moves below skin / 2 keep the list; every pair within the alert is in it
  std::mt19937_64 engine(3);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (Vec3& x : scene.state.position) x += 0.45 * skin / std::sqrt(3.0) * Vec3(uniform(engine), uniform(engine), uniform(engine));
  EXPECT_FALSE(broad_phase.update(scene.state.position, alert));
  const std::set<std::pair<int, int>> kept = found();
  for (const auto& pair : brute_force_pairs(scene, alert)) EXPECT_TRUE(kept.count(pair)) << pair.first << " " << pair.second;
  // one body moving beyond skin / 2 triggers a rebuild
  scene.state.position[0] += Vec3(0.6 * skin, 0, 0);
  EXPECT_TRUE(broad_phase.update(scene.state.position, alert));
  EXPECT_EQ(found(), brute_force_pairs(scene, alert + skin));
  EXPECT_EQ(broad_phase.rebuild_count(), 2);
}

// Frictionless wall contacts carry the normal unknown only; the assembled problem
// reproduces the engine's end-of-step contact velocities from its impulses, and a
// tight generic solve of it satisfies the contact laws.
TEST(ContactProblem, AssemblyMatchesTheEngine) {
  testing::BoxOfSpheres box = testing::box_of_spheres(3, 0.0125, 0.5);
  testing::drive_all_walls(box, 1e4);
  MoreauJean stepper(box.scene, StepOptions{});
  for (int step = 0; step < 150; ++step) stepper.step();
  const std::vector<ContactRow>& rows = stepper.contact_rows();
  ASSERT_GT(rows.size(), 20U);
  const FrictionContactProblem problem = stepper.contact_problem();
  Eigen::VectorXd r(3 * problem.contacts);
  for (int k = 0; k < problem.contacts; ++k) {
    const ContactRow& row = rows[static_cast<std::size_t>(k)];
    r.segment<3>(3 * k) = row.impulse;
    const bool on_wall = box.scene.model.shape[static_cast<std::size_t>(row.body_a)] == ShapeKind::plane;
    EXPECT_EQ(row.friction, on_wall ? 0.0 : 0.5);
    if (on_wall) {
      EXPECT_EQ(row.impulse.tail<2>().norm(), 0.0);
    }
    EXPECT_LT((Mat3(problem.W.block(3 * k, 3 * k, 3, 3)) - row.local.delassus).norm(), 1e-12 * row.local.delassus.norm());
  }
  const Eigen::VectorXd u = problem.W * r + problem.q;
  const auto& v = box.scene.state.velocity;
  const auto& w = box.scene.state.angular_velocity;
  for (int k = 0; k < problem.contacts; ++k) {
    const ContactRow& row = rows[static_cast<std::size_t>(k)];
    const auto a = static_cast<std::size_t>(row.body_a);
    const auto b = static_cast<std::size_t>(row.body_b);
    Vec3 end = row.frame.transpose() * (v[b] + w[b].cross(row.lever_b) - v[a] - w[a].cross(row.lever_a));
    end[0] += row.bias;
    EXPECT_LT((Vec3(u.segment<3>(3 * k)) - end).norm(), 1e-12 * std::max(1.0, end.norm())) << k;
  }
  // the packing is hyperstatic: its impulses are not unique and Gauss-Seidel drifts
  // along the indeterminate ones slowly, so a long tight solve must lower the
  // residual well below the engine's without being asked to reach rounding
  NlgsOptions tight;
  tight.tolerance = 1e-10;
  tight.max_sweeps = 5000;
  Eigen::VectorXd solved = r;
  const FrictionContactResult result = solve_friction_contact(problem, tight, solved);
  const double engine_residual = natural_map_residual(problem, r).relative_to_largest;
  std::printf("[ problem  ] %d points: engine residual %.3g; %d more sweeps (%.3g s): %.3g (natural map / max(|q|,|r|,|u|))\n",
              problem.contacts, engine_residual, result.sweeps, result.seconds, result.residual.relative_to_largest);
  EXPECT_LT(engine_residual, 1e-2);
  EXPECT_LT(result.residual.relative_to_largest, 1e-4);
  EXPECT_LT(result.residual.relative_to_largest, 0.5 * engine_residual);
}

TEST(NarrowPhaseCalls, SphereSceneNeverTestsAPolyhedronPairKind) {
  testing::BoxOfSpheres box = testing::box_of_spheres(4, 0.01, 0.5);
  testing::drive_all_walls(box, 1e4);
  MoreauJean stepper(box.scene, StepOptions{});
  const long candidates = testing::step_counting_candidates(stepper, 50);
  testing::expect_narrow_phases_called_only_for(
      stepper, candidates, {{ShapeKind::sphere, ShapeKind::sphere}, {ShapeKind::sphere, ShapeKind::plane}});
}

// Frictional spheres in frictionless walls: 3 unknowns per sphere-sphere point,
// the normal one alone per sphere-wall point.
TEST(SolverUnknowns, FrictionlessWallPointsCarryTheNormalUnknownOnly) {
  testing::BoxOfSpheres box = testing::box_of_spheres(4, 0.01, 0.5);
  testing::drive_all_walls(box, 1e4);
  MoreauJean stepper(box.scene, StepOptions{});
  int checked = 0;
  for (int step = 0; step < 200; ++step) {
    const StepReport report = stepper.step();
    int wall_points = 0;
    for (const ContactRow& row : stepper.contact_rows())
      wall_points += box.scene.model.shape[static_cast<std::size_t>(row.body_a)] == ShapeKind::plane;
    const int particle_points = report.contact_points - wall_points;
    ASSERT_EQ(report.unknowns, 3 * particle_points + wall_points) << "step " << step;
    checked += wall_points > 0 && particle_points > 0;
  }
  EXPECT_GT(checked, 0);  // the packing reached both kinds of contact
}

}  // namespace
}  // namespace polyshear
