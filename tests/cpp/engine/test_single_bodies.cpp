// Single spheres against planes, each compared with its analytic motion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine_scenes.hpp"

namespace polyshear {
namespace {

using testing::density;
using testing::gravity;

constexpr double radius = 0.025;

struct SphereOnPlane {
  Scene scene;
  int plane = 0;
  int sphere = 0;
};

// A sphere touching the plane through the origin with the given normal.
SphereOnPlane sphere_on_plane(const Vec3& normal, double friction, double restitution, double height = 0) {
  SphereOnPlane setup;
  const int material = add_material(setup.scene);
  set_contact_law(setup.scene, material, material, friction, restitution);
  setup.plane = add_wall(setup.scene, Vec3::Zero(), normal, 1.0, material);
  setup.sphere = add_sphere(setup.scene, normal.normalized() * (radius + height), radius, density, material);
  return setup;
}

StepOptions with_gravity(double time_step) {
  StepOptions options;
  options.time_step = time_step;
  options.gravity = Vec3(0, 0, -gravity);
  return options;
}

// 10^5 steps at rest: the gap must stay within 1e-9 d of zero (the law keeps
// u^{n+1} = 0 exactly, so only rounding moves it) and the contact must carry the
// weight to rounding.
TEST(SphereOnPlane, RestsWithoutDriftOrSinking) {
  SphereOnPlane setup = sphere_on_plane(Vec3::UnitZ(), 0.5, 0);
  MoreauJean stepper(setup.scene, with_gravity(2e-4));
  const Vec3 start = setup.scene.state.position[1];
  const double weight = setup.scene.model.mass[1] * gravity;
  double worst_force_error = 0;
  for (int step = 0; step < 100000; ++step) {
    const StepReport report = stepper.step();
    ASSERT_TRUE(report.converged);
    worst_force_error = std::max(worst_force_error, std::abs(stepper.contact_force(1).z() - weight) / weight);
  }
  const Vec3 end = setup.scene.state.position[1];
  EXPECT_LT((end - start).norm(), 1e-9 * 2 * radius);
  EXPECT_GT(end.z() - radius, -1e-9 * 2 * radius);
  EXPECT_LT(worst_force_error, 1e-9);
  EXPECT_LT(setup.scene.state.velocity[1].norm(), 1e-12);
}

// On an incline of angle alpha the theta-scheme integrates constant forces
// exactly, so velocities must match v = a t to solver precision:
//   rolling (mu >= 2/7 tan alpha): a = 5/7 g sin alpha, omega = v / R
//   sliding: a = g (sin alpha - mu cos alpha), d omega/dt = 5 mu g cos alpha / (2 R)
struct InclineCase {
  double friction;
  bool rolls;
};

class Incline : public ::testing::TestWithParam<InclineCase> {};

TEST_P(Incline, MatchesTheAnalyticAcceleration) {
  const double alpha = 20.0 * std::numbers::pi / 180.0;
  const Vec3 normal(std::sin(alpha), 0, std::cos(alpha));
  const Vec3 downhill(std::cos(alpha), 0, -std::sin(alpha));
  const Vec3 spin_axis = normal.cross(downhill);
  const InclineCase incline = GetParam();
  ASSERT_EQ(incline.rolls, incline.friction >= 2.0 / 7.0 * std::tan(alpha));
  SphereOnPlane setup = sphere_on_plane(normal, incline.friction, 0);
  MoreauJean stepper(setup.scene, with_gravity(1e-4));
  const int steps = 2000;
  for (int step = 0; step < steps; ++step) ASSERT_TRUE(stepper.step().converged);
  const double t = stepper.time();
  const Vec3 v = setup.scene.state.velocity[1];
  const double spin = setup.scene.state.angular_velocity[1].dot(spin_axis);
  const double acceleration = incline.rolls ? 5.0 / 7.0 * gravity * std::sin(alpha)
                                            : gravity * (std::sin(alpha) - incline.friction * std::cos(alpha));
  const double spin_rate = incline.rolls ? acceleration / radius
                                         : 2.5 * incline.friction * gravity * std::cos(alpha) / radius;
  EXPECT_NEAR(v.dot(downhill), acceleration * t, 1e-9 * acceleration * t);
  EXPECT_NEAR(v.dot(normal), 0, 1e-12);
  EXPECT_NEAR(spin, spin_rate * t, 1e-9 * spin_rate * t);
  const double slip = v.dot(downhill) - spin * radius;
  if (incline.rolls) {
    EXPECT_NEAR(slip, 0, 1e-9 * acceleration * t);
  } else {
    EXPECT_GT(slip, 0.1 * acceleration * t);
  }
  // the centre moves on the plane, neither sinking nor lifting
  EXPECT_NEAR(setup.scene.state.position[1].dot(normal), radius, 1e-12);
  EXPECT_NEAR(setup.scene.state.position[1].dot(downhill), 0.5 * acceleration * t * t, 1e-6 * 0.5 * acceleration * t * t);
}

INSTANTIATE_TEST_SUITE_P(StickAndSlip, Incline,
                         ::testing::Values(InclineCase{0.5, true}, InclineCase{0.2, true},
                                           InclineCase{0.05, false}));

// Thrown without spin at v0 on a flat floor: it slides, friction slows it and spins
// it up until rolling at t* = 2 v0 / (7 mu g), then rolls at 5/7 v0 (angular momentum
// about the contact point is conserved, exactly in the discrete scheme too).
TEST(SphereOnPlane, SlidesThenRolls) {
  const double friction = 0.3;
  const double v0 = 1.0;
  SphereOnPlane setup = sphere_on_plane(Vec3::UnitZ(), friction, 0);
  setup.scene.state.velocity[1] = Vec3(v0, 0, 0);
  const double h = 1e-4;
  MoreauJean stepper(setup.scene, with_gravity(h));
  double switch_time = -1;
  for (int step = 0; step < 2000; ++step) {
    ASSERT_TRUE(stepper.step().converged);
    const double slip = setup.scene.state.velocity[1].x() - setup.scene.state.angular_velocity[1].y() * radius;
    if (switch_time < 0 && std::abs(slip) < 1e-9 * v0) switch_time = stepper.time();
  }
  const double expected_switch = 2 * v0 / (7 * friction * gravity);
  EXPECT_NEAR(switch_time, expected_switch, h);  // the step that holds t*
  EXPECT_NEAR(setup.scene.state.velocity[1].x(), 5.0 / 7.0 * v0, 1e-9 * v0);
  EXPECT_NEAR(setup.scene.state.angular_velocity[1].y() * radius, 5.0 / 7.0 * v0, 1e-9 * v0);
}

// Dropped from a height H onto the floor.
//   e = 0: it stops on impact and stays (no bounce, no sinking);
//   e = 1: it comes back to H, up to one step's travel at impact speed (the impact is
//   resolved at step resolution) relative to H.
double highest_after_first_impact(SphereOnPlane& setup, double h, int steps, double* lowest_gap) {
  MoreauJean stepper(setup.scene, with_gravity(h));
  bool impacted = false;
  double highest = 0;
  *lowest_gap = INFINITY;
  for (int step = 0; step < steps; ++step) {
    stepper.step();
    const double gap = setup.scene.state.position[1].z() - radius;
    *lowest_gap = std::min(*lowest_gap, gap);
    if (setup.scene.state.velocity[1].z() > 0) impacted = true;
    if (impacted) highest = std::max(highest, gap);
  }
  return highest;
}

TEST(Impact, InelasticBallStays) {
  const double drop = 0.1;
  const double h = 1e-4;
  SphereOnPlane setup = sphere_on_plane(Vec3::UnitZ(), 0.5, 0, drop);
  double lowest_gap = 0;
  const double highest = highest_after_first_impact(setup, h, 3000, &lowest_gap);
  const double impact_speed = std::sqrt(2 * gravity * drop);
  EXPECT_LT(highest, 1e-12);
  // theta = 1/2: the contact closes at the end of a step and the next prediction
  // q + (1 - theta) h v overlaps by at most half a step's travel
  EXPECT_GT(lowest_gap, -0.5 * h * impact_speed * 1.01);
  EXPECT_LT(std::abs(setup.scene.state.velocity[1].z()), 1e-12);
}

TEST(Impact, ElasticBallKeepsItsHeight) {
  const double drop = 0.1;
  const double h = 1e-4;
  SphereOnPlane setup = sphere_on_plane(Vec3::UnitZ(), 0.5, 1, drop);
  double lowest_gap = 0;
  const double fall_time = std::sqrt(2 * drop / gravity);
  const double highest = highest_after_first_impact(setup, h, static_cast<int>(2.5 * fall_time / h), &lowest_gap);
  const double impact_speed = std::sqrt(2 * gravity * drop);
  EXPECT_NEAR(highest, drop, 2 * h * impact_speed);
  EXPECT_GT(lowest_gap, -h * impact_speed);
}

// Three equal spheres in a row, the first moving at v onto the two others at rest,
// touching, e = 0: a perfectly plastic collision, all three end at v/3.
TEST(Impact, InelasticNewtonCradleSharesMomentum) {
  Scene scene;
  const int material = add_material(scene);
  set_contact_law(scene, material, material, 0.3, 0);
  for (int k = 0; k < 3; ++k) add_sphere(scene, Vec3(2 * radius * k, 0, 0), radius, density, material);
  const double v = 1.0;
  scene.state.velocity[0] = Vec3(v, 0, 0);
  StepOptions options;
  options.time_step = 1e-4;
  options.nlgs.tolerance = 1e-10;
  MoreauJean stepper(scene, options);
  for (int step = 0; step < 100; ++step) ASSERT_TRUE(stepper.step().converged);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(scene.state.velocity[static_cast<std::size_t>(k)].x(), v / 3, 1e-8 * v);
    EXPECT_NEAR(scene.state.velocity[static_cast<std::size_t>(k)].tail<2>().norm(), 0, 1e-12);
  }
}

// A free spinning sphere: its orientation after n steps is the world rotation by
// |omega| t about omega applied to the initial one (the exponential map composes
// exactly), and stays unit.
TEST(Rotation, ExponentialMapIntegratesASpinExactly) {
  Scene scene;
  const int material = add_material(scene);
  add_sphere(scene, Vec3::Zero(), radius, density, material);
  const Vec3 omega(3.0, -1.0, 2.0);
  const Quat initial(Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()));
  scene.state.orientation[0] = initial;
  scene.state.angular_velocity[0] = omega;
  StepOptions options;
  options.time_step = 1e-3;
  MoreauJean stepper(scene, options);
  for (int step = 0; step < 10000; ++step) stepper.step();
  const Quat expected = Quat(Eigen::AngleAxisd(omega.norm() * stepper.time(), omega.normalized())) * initial;
  EXPECT_LT(scene.state.orientation[0].angularDistance(expected), 1e-10);
  EXPECT_NEAR(scene.state.orientation[0].norm(), 1, 1e-15);
  EXPECT_EQ(scene.state.angular_velocity[0], omega);
}

// A velocity-driven wall moves exactly as told and, reaching a free sphere, pushes
// it along at its own speed (e = 0) without running into it beyond the impact
// overlap (1 - theta) h v.
TEST(Walls, VelocityDrivenWallPushesASphere) {
  Scene scene;
  const int material = add_material(scene);
  const int wall = add_wall(scene, Vec3::Zero(), Vec3::UnitX(), 1.0, material);
  const int sphere = add_sphere(scene, Vec3(radius + 1e-3, 0, 0), radius, density, material);
  const double speed = 0.1;
  set_drive(scene, wall, Drive::velocity, speed);
  StepOptions options;
  options.time_step = 1e-4;
  MoreauJean stepper(scene, options);
  for (int step = 0; step < 1000; ++step) ASSERT_TRUE(stepper.step().converged);
  const auto w = static_cast<std::size_t>(wall);
  const auto s = static_cast<std::size_t>(sphere);
  EXPECT_NEAR(scene.state.position[w].x(), speed * stepper.time(), 1e-12);
  EXPECT_NEAR(scene.state.velocity[s].x(), speed, 1e-12);
  const double gap = scene.state.position[s].x() - radius - scene.state.position[w].x();
  EXPECT_LE(gap, 1e-12);
  EXPECT_GE(gap, -(1 - options.theta) * options.time_step * speed * (1 + 1e-9));
}

// A stress-driven wall pushed towards a distant sphere speeds up until the cap, then
// moves at it; its impact overlaps by (1 - theta) h v_cap at most.
TEST(Walls, StressDrivenWallKeepsToItsSpeedLimit) {
  Scene scene;
  const int material = add_material(scene);
  const int sphere = add_sphere(scene, Vec3(0.2, 0.05, 0.05), radius, density, material);
  const int wall = add_box_walls(scene, Vec3::Zero(), Vec3(0.3, 0.1, 0.1), 1.0, material)[0];  // x-
  set_drive(scene, wall, Drive::stress, 1e5);  // 1e5 Pa on 0.01 m^2: 1000 m/s^2 on 1 kg
  StepOptions options;
  options.time_step = 1e-4;
  options.wall_speed_limit = 0.5;
  MoreauJean stepper(scene, options);
  const auto w = static_cast<std::size_t>(wall);
  const auto s = static_cast<std::size_t>(sphere);
  double fastest = 0, worst_overlap = 0;
  for (int step = 0; step < 8000; ++step) {
    ASSERT_TRUE(stepper.step().converged);
    fastest = std::max(fastest, scene.state.velocity[w].x());
    worst_overlap = std::max(worst_overlap, scene.state.position[w].x() + radius - scene.state.position[s].x());
  }
  EXPECT_LE(fastest, options.wall_speed_limit);
  EXPECT_GT(scene.state.position[w].x(), 0.2 - radius - 1e-3);  // it did reach the sphere
  EXPECT_LE(worst_overlap, (1 - options.theta) * options.time_step * options.wall_speed_limit * (1 + 1e-9));
}

}  // namespace
}  // namespace polyshear
