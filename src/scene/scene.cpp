#include "scene/scene.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace polyshear {

namespace {

int append_body(Scene& scene, ShapeKind shape, const Vec3& position, double mass, const Vec3& inertia,
                int material) {
  if (material < 0 || material >= scene.materials.count) throw std::invalid_argument("unknown material");
  BodyModel& model = scene.model;
  model.shape.push_back(shape);
  model.radius.push_back(0);
  model.hull.push_back(-1);
  model.normal.push_back(Vec3::Zero());
  model.bounding_radius.push_back(0);
  model.mass.push_back(mass);
  model.principal_inertia.push_back(inertia);
  model.material.push_back(material);
  model.span_walls.push_back({-1, -1, -1, -1});
  BodyState& state = scene.state;
  state.position.push_back(position);
  state.orientation.push_back(Quat::Identity());
  state.velocity.push_back(Vec3::Zero());
  state.angular_velocity.push_back(Vec3::Zero());
  BodyLoading& loading = scene.loading;
  loading.drive.push_back(shape == ShapeKind::plane ? Drive::fixed : Drive::free);
  loading.drive_value.push_back(0);
  loading.applied_force.push_back(Vec3::Zero());
  loading.applied_torque.push_back(Vec3::Zero());
  return scene.body_count() - 1;
}

}  // namespace

int add_material(Scene& scene) {
  Materials& old = scene.materials;
  Materials grown;
  grown.count = old.count + 1;
  grown.friction.assign(static_cast<std::size_t>(grown.count * grown.count), 0.0);
  grown.restitution.assign(static_cast<std::size_t>(grown.count * grown.count), 0.0);
  for (int a = 0; a < old.count; ++a)
    for (int b = 0; b < old.count; ++b) {
      grown.friction[static_cast<std::size_t>(a * grown.count + b)] = old.friction_between(a, b);
      grown.restitution[static_cast<std::size_t>(a * grown.count + b)] = old.restitution_between(a, b);
    }
  old = std::move(grown);
  return old.count - 1;
}

void set_contact_law(Scene& scene, int material_a, int material_b, double friction, double restitution) {
  Materials& materials = scene.materials;
  if (friction < 0 || restitution < 0 || restitution > 1) throw std::invalid_argument("bad contact law");
  const auto ab = static_cast<std::size_t>(material_a * materials.count + material_b);
  const auto ba = static_cast<std::size_t>(material_b * materials.count + material_a);
  materials.friction[ab] = materials.friction[ba] = friction;
  materials.restitution[ab] = materials.restitution[ba] = restitution;
}

int add_sphere(Scene& scene, const Vec3& centre, double radius, double density, int material) {
  if (radius <= 0 || density <= 0) throw std::invalid_argument("sphere needs positive radius and density");
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double moment = 0.4 * mass * radius * radius;
  const int body = append_body(scene, ShapeKind::sphere, centre, mass, Vec3::Constant(moment), material);
  scene.model.radius.back() = radius;
  scene.model.bounding_radius.back() = radius;
  return body;
}

int add_hull(Scene& scene, ContactHull hull) {
  if (hull.vertices.size() < 4 || hull.faces.size() < 4 || !(hull.bounding_radius > 0))
    throw std::invalid_argument("a polyhedron needs at least 4 vertices, 4 faces and a positive size");
  scene.model.hulls.push_back(std::move(hull));
  return static_cast<int>(scene.model.hulls.size()) - 1;
}

int add_polyhedron(Scene& scene, int hull, const Vec3& centre, const Quat& orientation, double mass,
                   const Vec3& principal_inertia, int material) {
  if (hull < 0 || hull >= static_cast<int>(scene.model.hulls.size())) throw std::invalid_argument("unknown hull");
  if (!(mass > 0) || !(principal_inertia.minCoeff() > 0))
    throw std::invalid_argument("a polyhedron needs a positive mass and positive principal moments");
  const int body = append_body(scene, ShapeKind::polyhedron, centre, mass, principal_inertia, material);
  const double bounding_radius = scene.model.hulls[static_cast<std::size_t>(hull)].bounding_radius;
  scene.model.hull.back() = hull;
  scene.model.radius.back() = bounding_radius;
  scene.model.bounding_radius.back() = bounding_radius;
  scene.state.orientation.back() = orientation.normalized();
  return body;
}

int add_wall(Scene& scene, const Vec3& point, const Vec3& normal, double mass, int material) {
  if (normal.norm() == 0 || mass <= 0) throw std::invalid_argument("wall needs a normal and a mass");
  const int body = append_body(scene, ShapeKind::plane, point, mass, Vec3::Zero(), material);
  scene.model.normal.back() = normal.normalized();
  return body;
}

std::array<int, 6> add_box_walls(Scene& scene, const Vec3& lo, const Vec3& hi, double wall_mass, int material) {
  std::array<int, 6> walls{};
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 inward = Vec3::Unit(axis);
    walls[static_cast<std::size_t>(2 * axis)] = add_wall(scene, lo, inward, wall_mass, material);
    walls[static_cast<std::size_t>(2 * axis + 1)] = add_wall(scene, hi, -inward, wall_mass, material);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int first = (axis + 1) % 3;
    const int second = (axis + 2) % 3;
    const std::array<int, 4> span{walls[static_cast<std::size_t>(2 * first)], walls[static_cast<std::size_t>(2 * first + 1)],
                                  walls[static_cast<std::size_t>(2 * second)], walls[static_cast<std::size_t>(2 * second + 1)]};
    scene.model.span_walls[static_cast<std::size_t>(walls[static_cast<std::size_t>(2 * axis)])] = span;
    scene.model.span_walls[static_cast<std::size_t>(walls[static_cast<std::size_t>(2 * axis + 1)])] = span;
  }
  return walls;
}

void set_drive(Scene& scene, int wall, Drive drive, double value) {
  const auto w = static_cast<std::size_t>(wall);
  if (scene.model.shape[w] != ShapeKind::plane) throw std::invalid_argument("only walls are driven");
  if (drive == Drive::free) throw std::invalid_argument("a wall moves along its normal only");
  if (drive == Drive::stress && scene.model.span_walls[w][0] < 0)
    throw std::invalid_argument("a stress-driven wall needs the walls bounding its face");
  scene.loading.drive[w] = drive;
  scene.loading.drive_value[w] = value;
  if (drive == Drive::fixed) scene.state.velocity[w].setZero();
  if (drive == Drive::velocity) scene.state.velocity[w] = value * scene.model.normal[w];
}

// the distance between two opposite walls with inward normals n_lo = -n_hi is
// n_lo . (p_hi - p_lo); the face is the product of the two spans.
double wall_area(const Scene& scene, const std::vector<Vec3>& positions, int wall) {
  const std::array<int, 4>& span = scene.model.span_walls[static_cast<std::size_t>(wall)];
  auto distance = [&](int lo, int hi) {
    const Vec3& inward = scene.model.normal[static_cast<std::size_t>(lo)];
    return inward.dot(positions[static_cast<std::size_t>(hi)] - positions[static_cast<std::size_t>(lo)]);
  };
  return distance(span[0], span[1]) * distance(span[2], span[3]);
}

double kinetic_energy(const Scene& scene) {
  double energy = 0;
  for (std::size_t body = 0; body < scene.model.shape.size(); ++body) {
    if (scene.loading.drive[body] != Drive::free) continue;
    const Vec3 body_omega = scene.state.orientation[body].conjugate() * scene.state.angular_velocity[body];
    energy += 0.5 * scene.model.mass[body] * scene.state.velocity[body].squaredNorm() +
              0.5 * body_omega.dot(scene.model.principal_inertia[body].cwiseProduct(body_omega));
  }
  return energy;
}

}  // namespace polyshear
