#include "collide/narrow_phase.hpp"

#include <stdexcept>

namespace polyshear {

// Two spheres: n = (x_b - x_a)/|x_b - x_a|, g = |x_b - x_a| - R_a - R_b, the point
// halfway across the gap. Coincident centres get an arbitrary normal.
int sphere_sphere(const NarrowPhaseInput& input, int first, int second, PairMemory&, ContactPoint* out) {
  const BodyModel& model = input.model;
  const std::vector<Vec3>& positions = input.positions;
  const auto a = static_cast<std::size_t>(first);
  const auto b = static_cast<std::size_t>(second);
  const Vec3 between = positions[b] - positions[a];
  const double distance = between.norm();
  const double gap = distance - model.radius[a] - model.radius[b];
  if (gap > input.alert_distance) return 0;
  const Vec3 normal = distance > 0 ? Vec3(between / distance) : Vec3::UnitZ();
  out->body_a = first;
  out->body_b = second;
  out->feature = 0;
  out->type = 1;
  out->pair_points = 1;
  out->gap = gap;
  out->point = positions[a] + normal * (model.radius[a] + 0.5 * gap);
  out->frame = tangent_frame(normal);
  return 1;
}

// Sphere and plane: body a is the plane, n its normal, g = n.(x_s - p) - R.
int sphere_plane(const NarrowPhaseInput& input, int first, int second, PairMemory&, ContactPoint* out) {
  const BodyModel& model = input.model;
  const std::vector<Vec3>& positions = input.positions;
  const bool first_is_plane = model.shape[static_cast<std::size_t>(first)] == ShapeKind::plane;
  const int plane = first_is_plane ? first : second;
  const int sphere = first_is_plane ? second : first;
  const auto p = static_cast<std::size_t>(plane);
  const auto s = static_cast<std::size_t>(sphere);
  const Vec3& normal = model.normal[p];
  const double radius = model.radius[s];
  const double gap = normal.dot(positions[s] - positions[p]) - radius;
  if (gap > input.alert_distance) return 0;
  out->body_a = plane;
  out->body_b = sphere;
  out->feature = 0;
  out->type = 1;
  out->pair_points = 1;
  out->gap = gap;
  out->point = positions[s] - normal * (radius + 0.5 * gap);
  out->frame = tangent_frame(normal);
  return 1;
}

namespace {

// Copies a hull contact into the solver's points: body a is `first`, n from a to b.
int emit(const HullContact& contact, int first, int second, ContactPoint* out) {
  const Mat3 frame = tangent_frame(contact.normal);
  for (int k = 0; k < contact.count; ++k) {
    ContactPoint& point = out[k];
    point.body_a = first;
    point.body_b = second;
    point.feature = contact.features[static_cast<std::size_t>(k)];
    point.point = contact.points[static_cast<std::size_t>(k)];
    point.gap = contact.gaps[static_cast<std::size_t>(k)];
    point.frame = frame;
    point.type = static_cast<std::uint8_t>(contact.type);
    point.pair_points = static_cast<std::uint8_t>(contact.count);
  }
  return contact.count;
}

Pose pose_of(const NarrowPhaseInput& input, int body) {
  return {input.positions[static_cast<std::size_t>(body)], input.orientations[static_cast<std::size_t>(body)]};
}

const ContactHull& hull_of(const BodyModel& model, int body) {
  return model.hulls[static_cast<std::size_t>(model.hull[static_cast<std::size_t>(body)])];
}

}  // namespace

// Two polyhedra: the common plane by separating axes (collide/polyhedron_contact).
int polyhedron_polyhedron(const NarrowPhaseInput& input, int first, int second, PairMemory& memory,
                          ContactPoint* out) {
  HullContact contact;
  if (!hull_hull_contact(hull_of(input.model, first), pose_of(input, first), hull_of(input.model, second),
                         pose_of(input, second), input.alert_distance, input.polyhedra, memory.axis, contact))
    return 0;
  return emit(contact, first, second, out);
}

// Polyhedron and plane: body a is the plane, n its normal.
int polyhedron_plane(const NarrowPhaseInput& input, int first, int second, PairMemory&, ContactPoint* out) {
  const bool first_is_plane = input.model.shape[static_cast<std::size_t>(first)] == ShapeKind::plane;
  const int plane = first_is_plane ? first : second;
  const int polyhedron = first_is_plane ? second : first;
  HullContact contact;
  if (!hull_plane_contact(hull_of(input.model, polyhedron), pose_of(input, polyhedron),
                          input.positions[static_cast<std::size_t>(plane)],
                          input.model.normal[static_cast<std::size_t>(plane)], input.alert_distance, input.polyhedra,
                          contact))
    return 0;
  return emit(contact, plane, polyhedron, out);
}

NarrowPhaseTable::NarrowPhaseTable(const std::vector<ShapeKind>& shapes) {
  std::array<bool, shape_kind_count> present{};
  for (ShapeKind kind : shapes) present[static_cast<std::size_t>(kind)] = true;
  auto enable = [&](ShapeKind first, ShapeKind second, NarrowPhase narrow_phase) {
    if (!present[static_cast<std::size_t>(first)] || !present[static_cast<std::size_t>(second)]) return;
    routines_[static_cast<std::size_t>(first)][static_cast<std::size_t>(second)] = narrow_phase;
    routines_[static_cast<std::size_t>(second)][static_cast<std::size_t>(first)] = narrow_phase;
  };
  enable(ShapeKind::sphere, ShapeKind::sphere, sphere_sphere);
  enable(ShapeKind::sphere, ShapeKind::plane, sphere_plane);
  enable(ShapeKind::polyhedron, ShapeKind::polyhedron, polyhedron_polyhedron);
  enable(ShapeKind::polyhedron, ShapeKind::plane, polyhedron_plane);
  for (int first = 0; first < shape_kind_count; ++first)
    for (int second = 0; second < shape_kind_count; ++second) {
      const bool planes = first == static_cast<int>(ShapeKind::plane) && second == first;
      if (present[static_cast<std::size_t>(first)] && present[static_cast<std::size_t>(second)] && !planes &&
          routines_[static_cast<std::size_t>(first)][static_cast<std::size_t>(second)] == nullptr)
        throw std::invalid_argument(
            "no narrow phase for a pair of shape kinds in the scene (spheres and polyhedra are not mixed)");
    }
}

int NarrowPhaseTable::registered_count() const {
  int count = 0;
  for (std::size_t first = 0; first < routines_.size(); ++first)
    for (std::size_t second = first; second < routines_.size(); ++second) count += routines_[first][second] != nullptr;
  return count;
}

}  // namespace polyshear
