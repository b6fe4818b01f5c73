// Polyhedra in the engine, each scene compared with its analytic answer: resting
// on a face, sticking and sliding on an incline, a tower carrying its weight, a
// random grain dropped on a plane settling on a face, and extreme shapes at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "engine_scenes.hpp"
#include "shape/generate.hpp"
#include "shape/hull.hpp"
#include "shape/polyhedron.hpp"

namespace polyshear {
namespace {

using testing::density;
using testing::gravity;

constexpr double side = 0.03;  // m

// Adds a polyhedron given in its principal frame (centroid at the origin, inertia
// diagonal), at `centre`, turned by `orientation`.
int add_convex(Scene& scene, const ConvexPolyhedron& poly, const Vec3& centre, const Quat& orientation,
               int material) {
  const MassProperties mass = mass_properties(poly);
  EXPECT_LT(mass.centroid.norm(), 1e-12);
  EXPECT_LT((mass.inertia - Mat3(mass.inertia.diagonal().asDiagonal())).norm(), 1e-12 * mass.inertia.norm());
  const int hull = add_hull(scene, make_contact_hull(poly.vertices, poly.faces, 1.0));
  return add_polyhedron(scene, hull, centre, orientation, density * mass.volume, density * mass.inertia.diagonal(),
                        material);
}

// Regular tetrahedron of edge a resting on its face z = -a sqrt(2/3) / 4 (centroid at
// the origin; its inertia is isotropic, so every frame is principal).
ConvexPolyhedron tetrahedron(double a) {
  const double height = a * std::sqrt(2.0 / 3.0);
  const double circumradius = a / std::sqrt(3.0);
  std::vector<Vec3> corners;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2 * std::numbers::pi * k / 3;
    corners.push_back(Vec3(circumradius * std::cos(angle), circumradius * std::sin(angle), -height / 4));
  }
  corners.push_back(Vec3(0, 0, 0.75 * height));
  return convex_hull(corners);
}

double tetrahedron_base_depth(double a) { return a * std::sqrt(2.0 / 3.0) / 4; }

// Several points per body make the contact problem coupled (a single sphere's is
// solved in one sweep): a tight tolerance lets the tests compare with analytic
// answers at 1e-9 instead of at the default tolerance.
StepOptions with_gravity(double time_step, int face_points = 3) {
  StepOptions options;
  options.time_step = time_step;
  options.nlgs.tolerance = 1e-10;
  options.nlgs.max_sweeps = 100000;
  options.gravity = Vec3(0, 0, -gravity);
  options.polyhedra.face_points = face_points;
  return options;
}

struct OnPlane {
  Scene scene;
  int plane = 0;
  int body = 0;
};

// `poly` resting on its face at depth `depth` below the centroid on a plane of
// normal `normal` through the origin (the body frame's z turned onto the normal).
OnPlane resting_on_plane(const ConvexPolyhedron& poly, double depth, const Vec3& normal, double friction) {
  OnPlane setup;
  const int material = add_material(setup.scene);
  set_contact_law(setup.scene, material, material, friction, 0);
  setup.plane = add_wall(setup.scene, Vec3::Zero(), normal, 1.0, material);
  const Quat tilt = Quat::FromTwoVectors(Vec3::UnitZ(), normal);
  setup.body = add_convex(setup.scene, poly, normal.normalized() * depth, tilt, material);
  return setup;
}

double rotation_angle(const Quat& from, const Quat& to) { return Eigen::AngleAxisd(to * from.conjugate()).angle(); }

// 10^5 steps: a triple contact (face-face) on 3 points, the weight carried to
// rounding, the cube neither drifting, sinking nor rocking (u^{n+1} = 0 exactly at
// each resting point, so only rounding moves it).
TEST(PolyhedronEngine, CubeRestsFaceDownOnAPlane) {
  OnPlane setup = resting_on_plane(box_polyhedron(Vec3::Constant(side / 2)), side / 2, Vec3::UnitZ(), 0.5);
  MoreauJean stepper(setup.scene, with_gravity(2e-4));
  const Vec3 start = setup.scene.state.position[1];
  const Quat start_orientation = setup.scene.state.orientation[1];
  const double weight = setup.scene.model.mass[1] * gravity;
  double worst_force_error = 0;
  for (int step = 0; step < 100000; ++step) {
    ASSERT_TRUE(stepper.step().converged);
    worst_force_error = std::max(worst_force_error, std::abs(stepper.contact_force(1).z() - weight) / weight);
  }
  ASSERT_EQ(stepper.contact_points().size(), 3u);
  for (const ContactPoint& point : stepper.contact_points()) {
    EXPECT_EQ(point.type, 3);
    EXPECT_EQ(point.pair_points, 3);
  }
  EXPECT_LT(worst_force_error, 1e-9);
  EXPECT_LT((setup.scene.state.position[1] - start).norm(), 1e-9 * side);
  EXPECT_LT(stepper.largest_overlap(), 1e-9 * side);
  EXPECT_LT(rotation_angle(start_orientation, setup.scene.state.orientation[1]), 1e-9);
  EXPECT_LT(setup.scene.state.angular_velocity[1].norm(), 1e-9);
}

// On an incline of angle alpha a body resting on a face sticks while tan alpha <
// mu and otherwise slides with a = g (sin alpha - mu cos alpha), without turning.
// A cube is given its 4 face corners: the paper's 3 points keep half of the square,
// and friction's tipping moment would need the missing corner.
struct InclineCase {
  const char* shape;
  double friction;
  int subspace_every = 0;  // with subspace steps after every sweep: the same answers
};

class PolyhedronIncline : public ::testing::TestWithParam<InclineCase> {};

TEST_P(PolyhedronIncline, SticksOrSlidesAsCoulombSays) {
  const double alpha = 20.0 * std::numbers::pi / 180.0;
  const Vec3 normal(std::sin(alpha), 0, std::cos(alpha));
  const Vec3 downhill(std::cos(alpha), 0, -std::sin(alpha));
  const InclineCase incline = GetParam();
  const bool cube = std::string(incline.shape) == "cube";
  OnPlane setup = cube ? resting_on_plane(box_polyhedron(Vec3::Constant(side / 2)), side / 2, normal, incline.friction)
                       : resting_on_plane(tetrahedron(side), tetrahedron_base_depth(side), normal, incline.friction);
  StepOptions options = with_gravity(1e-4, cube ? 4 : 3);
  options.nlgs.subspace_every = incline.subspace_every;
  MoreauJean stepper(setup.scene, options);
  const int steps = 2000;
  for (int step = 0; step < steps; ++step) ASSERT_TRUE(stepper.step().converged);
  const double t = stepper.time();
  const Vec3 v = setup.scene.state.velocity[1];
  const bool sticks = std::tan(alpha) < incline.friction;
  const double acceleration = sticks ? 0 : gravity * (std::sin(alpha) - incline.friction * std::cos(alpha));
  EXPECT_NEAR(v.dot(downhill), acceleration * t, 1e-9 * gravity * t);
  EXPECT_NEAR(v.dot(normal), 0, 1e-9 * gravity * t);
  EXPECT_LT(setup.scene.state.angular_velocity[1].norm() * side, 1e-9 * gravity * t);
  EXPECT_LT(stepper.largest_overlap(), 1e-9 * side);
}

INSTANTIATE_TEST_SUITE_P(StickAndSlip, PolyhedronIncline,
                         ::testing::Values(InclineCase{"cube", 0.5}, InclineCase{"cube", 0.2},
                                           InclineCase{"tetrahedron", 0.5}, InclineCase{"tetrahedron", 0.2},
                                           InclineCase{"cube", 0.5, 1}, InclineCase{"cube", 0.2, 1},
                                           InclineCase{"tetrahedron", 0.5, 1}, InclineCase{"tetrahedron", 0.2, 1}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.shape) +
                                  (param_info.param.friction > 0.3 ? "Sticks" : "Slides") +
                                  (param_info.param.subspace_every > 0 ? "WithSubspaceSteps" : "");
                         });

// `cubes` cubes of `side` stacked face on face on a floor, friction 0.5, restitution
// 0; body ids: the floor 0, the cubes 1..cubes from the bottom.
Scene stack_of_cubes(int cubes) {
  Scene scene;
  const int material = add_material(scene);
  set_contact_law(scene, material, material, 0.5, 0);
  add_wall(scene, Vec3::Zero(), Vec3::UnitZ(), 1.0, material);
  for (int k = 0; k < cubes; ++k)
    add_convex(scene, box_polyhedron(Vec3::Constant(side / 2)), Vec3(0, 0, side / 2 + k * side), Quat::Identity(),
               material);
  return scene;
}

// Five cubes stacked face on face: each interface carries the weight of the cubes
// above it (the sum over its points; the split among them is not unique). Plain
// Gauss-Seidel: warm-started, it keeps a resting stack's impulses exactly, step
// after step (1.4 sweeps a step). NNCG (physics.sweep_method nncg) does not on this stack at
// 1e-10: its conjugate steps carry the tangential impulses along the directions
// the indeterminacy leaves free, to states where the sweep change measures that
// drift and stays near 1e-9 for 1e4 sweeps (4 of 20 000 steps at that cap), and
// where slow sliding is a solution: the tower creeps by 4e-7 m (docs/benchmarks.md).
void expect_tower_carries_its_weight(int steps, int subspace_every) {
  constexpr int cubes = 5;
  Scene scene = stack_of_cubes(cubes);
  StepOptions options = with_gravity(2e-4);
  options.nlgs.method = SweepMethod::gauss_seidel;
  options.nlgs.subspace_every = subspace_every;
  MoreauJean stepper(scene, options);
  const std::vector<Vec3> start = scene.state.position;
  for (int step = 0; step < steps; ++step) {
    const StepReport report = stepper.step();
    ASSERT_TRUE(report.converged) << "step " << step << ": " << report.sweeps << " sweeps, residual "
                                  << report.residual << ", " << report.contact_points << " points";
  }
  const double h = stepper.options().time_step;
  std::map<std::pair<int, int>, double> carried;  // normal force per pair of bodies
  for (const ContactRow& row : stepper.contact_rows())
    carried[{std::min(row.body_a, row.body_b), std::max(row.body_a, row.body_b)}] += row.impulse.x() / h;
  const double weight = scene.model.mass[1] * gravity;
  ASSERT_EQ(carried.size(), static_cast<std::size_t>(cubes));
  for (int k = 0; k < cubes; ++k) {
    const double force = carried[std::make_pair(k, k + 1)];  // body k (the floor for k = 0) under cube k + 1
    EXPECT_NEAR(force, (cubes - k) * weight, 1e-9 * cubes * weight) << "interface " << k;
  }
  for (int body = 1; body <= cubes; ++body)
    EXPECT_LT((scene.state.position[static_cast<std::size_t>(body)] - start[static_cast<std::size_t>(body)]).norm(),
              1e-9 * side);
}

TEST(PolyhedronEngine, TowerOfCubesCarriesItsWeight) { expect_tower_carries_its_weight(20000, 0); }

// A subspace step after every sweep: its conjugate gradients run on the stack's
// singular (hyperstatic) sticking block, and must leave it resting as the sweeps do.
TEST(PolyhedronEngine, TowerOfCubesCarriesItsWeightWithSubspaceSteps) { expect_tower_carries_its_weight(5000, 1); }

// The guess fclib files get (MoreauJean::warm_start_impulses): at rest, warm-started
// Gauss-Seidel keeps every point's impulse (above), so the impulses a step started
// from are the ones it ends with, point by point, each interface its own load; from a
// memory without contacts every point starts from zero.
TEST(PolyhedronEngine, WarmStartImpulsesAreWhereTheSolveBegan) {
  Scene scene = stack_of_cubes(3);
  StepOptions options = with_gravity(2e-4);
  options.nlgs.method = SweepMethod::gauss_seidel;
  options.nlgs.subspace_every = 0;
  MoreauJean stepper(scene, options);
  for (int step = 0; step < 2000; ++step) stepper.step();
  const StepperMemory before = stepper.memory();
  stepper.step();
  const std::vector<ContactRow>& rows = stepper.contact_rows();
  const std::vector<Vec3> started_from = stepper.warm_start_impulses(before);
  ASSERT_EQ(started_from.size(), rows.size());
  ASSERT_GE(rows.size(), 9U);
  for (std::size_t k = 0; k < rows.size(); ++k)
    EXPECT_LT((started_from[k] - rows[k].impulse).norm(), 1e-12 * rows[k].impulse.norm()) << "point " << k;
  for (const Vec3& impulse : stepper.warm_start_impulses(StepperMemory{})) EXPECT_EQ(impulse, Vec3::Zero());
}

// A polyhedron scene never calls a sphere narrow phase: two cubes on a floor test
// only polyhedron-polyhedron and polyhedron-plane pairs, one call per candidate.
TEST(PolyhedronEngine, NeverTestsASpherePairKind) {
  Scene scene = stack_of_cubes(2);
  MoreauJean stepper(scene, with_gravity(2e-4));
  const long candidates = testing::step_counting_candidates(stepper, 20);
  testing::expect_narrow_phases_called_only_for(
      stepper, candidates,
      {{ShapeKind::polyhedron, ShapeKind::polyhedron}, {ShapeKind::polyhedron, ShapeKind::plane}});
}

// A generated grain dropped at a random orientation comes to rest, and a grain at
// rest on a convex body under gravity stands on a face: the pair is a triple
// contact with zero velocity.
TEST(PolyhedronEngine, RandomGrainDroppedOnAPlaneRestsOnAFace) {
  const std::vector<LibraryShape> library = generate_library(4, 7, ShapeGeneratorParams{});
  for (const LibraryShape& shape : library) {
    Scene scene;
    const int material = add_material(scene);
    set_contact_law(scene, material, material, 0.5, 0);
    add_wall(scene, Vec3::Zero(), Vec3::UnitZ(), 1.0, material);
    const int hull = add_hull(scene, make_contact_hull(shape.poly.vertices, shape.poly.faces, side));
    const Quat orientation = Quat(0.3, -0.5, 0.8, 0.1).normalized();
    const int grain = add_polyhedron(scene, hull, Vec3(0, 0, side), orientation,
                                     density * shape.volume * std::pow(side, 3),
                                     density * shape.principal_moments * std::pow(side, 5), material);
    StepOptions options = with_gravity(1e-4);
    options.nlgs.tolerance = 1e-6;  // the answer is qualitative: a face, at rest
    MoreauJean stepper(scene, options);
    double worst_overlap = 0;
    for (int step = 0; step < 30000; ++step) {
      ASSERT_TRUE(std::isfinite(stepper.step().residual));
      worst_overlap = std::max(worst_overlap, stepper.largest_overlap());
    }
    const auto g = static_cast<std::size_t>(grain);
    EXPECT_LT(scene.state.velocity[g].norm(), 1e-9);
    EXPECT_LT(scene.state.angular_velocity[g].norm() * side, 1e-9);
    ASSERT_FALSE(stepper.contact_points().empty());
    for (const ContactPoint& point : stepper.contact_points()) EXPECT_EQ(point.type, 3);
    // an impact at speed u overlaps by (1 - theta) h u at most: u <= sqrt(2 g d)
    EXPECT_LT(worst_overlap, 0.5 * 1e-4 * std::sqrt(2 * gravity * side) * 1.01);
  }
}

// Flat (10:10:1) and needle-like (10:1:1) boxes and a cube with tiny corner faces,
// frictionless and at mu = 10, 10^5 steps at rest: finite, no drift, no sinking.
struct ExtremeCase {
  const char* name;
  double friction;
};

class PolyhedronExtreme : public ::testing::TestWithParam<ExtremeCase> {};

// A cube with its 8 corners cut off by 1e-3 a: 8 tiny triangles beside 6 big faces
// (cubic symmetry keeps the centroid at the origin and the inertia diagonal).
ConvexPolyhedron cube_with_tiny_faces(double a) {
  std::vector<Vec3> points;
  const double cut = 1e-3 * a;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 sign(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 point = 0.5 * a * sign;
      point[axis] -= sign[axis] * cut;
      points.push_back(point);
    }
  }
  return convex_hull(points);
}

TEST_P(PolyhedronExtreme, RestsForAHundredThousandSteps) {
  const ExtremeCase extreme = GetParam();
  const std::string name = extreme.name;
  ConvexPolyhedron poly;
  if (name == "flat") poly = box_polyhedron(0.5 * side * Vec3(1, 1, 0.1));
  if (name == "needle") poly = box_polyhedron(0.5 * side * Vec3(1, 0.1, 0.1));
  if (name == "tiny_face") poly = cube_with_tiny_faces(side);
  double depth = 0;
  for (const Vec3& vertex : poly.vertices) depth = std::max(depth, -vertex.z());
  OnPlane setup = resting_on_plane(poly, depth, Vec3::UnitZ(), extreme.friction);
  MoreauJean stepper(setup.scene, with_gravity(2e-4));
  const Vec3 start = setup.scene.state.position[1];
  double worst_overlap = 0;
  for (int step = 0; step < 100000; ++step) {
    const StepReport report = stepper.step();
    ASSERT_TRUE(std::isfinite(report.residual)) << "step " << step;
    worst_overlap = std::max(worst_overlap, stepper.largest_overlap());
  }
  const Vec3 end = setup.scene.state.position[1];
  ASSERT_TRUE(end.allFinite());
  // The cut corners lie 1e-3 a above the bottom face, within the feature tolerance
  // (1e-3 of the bounding diameter): they count as points of the face, the face
  // polygon takes them as its corners and the cube settles until they touch, the
  // real face then 1e-3 a into the plane. The overlap is bounded by the tolerance.
  const double tolerance_band = stepper.options().polyhedra.feature_tolerance * 2 * setup.scene.model.bounding_radius[1];
  const double allowed = name == "tiny_face" ? 1.01 * tolerance_band : 1e-9 * side;
  std::printf("%s mu %g: worst overlap %.3g d, drift %.3g d\n", name.c_str(), extreme.friction, worst_overlap / side,
              (end - start).norm() / side);
  EXPECT_LT(worst_overlap, allowed);
  EXPECT_LT((end - start).norm(), allowed);
  EXPECT_LT(setup.scene.state.velocity[1].norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(ShapesAndFriction, PolyhedronExtreme,
                         ::testing::Values(ExtremeCase{"flat", 0}, ExtremeCase{"flat", 10}, ExtremeCase{"needle", 0},
                                           ExtremeCase{"needle", 10}, ExtremeCase{"tiny_face", 0},
                                           ExtremeCase{"tiny_face", 10}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.name) + (param_info.param.friction > 0 ? "_mu10" : "_mu0");
                         });

}  // namespace
}  // namespace polyshear
