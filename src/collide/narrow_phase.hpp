#pragma once
// Narrow phase: one routine per pair of shape kinds, registered only for the
// kinds a scene holds, each writing contact points whose gap is within the alert
// distance. A new kind (convex polyhedra) adds its ShapeKind, its shape data in
// BodyModel and its routines here (polyhedron-polyhedron, polyhedron-plane, 1 to 3
// points told apart by ContactPoint::feature); the solver only sees the points.
#include <array>
#include <vector>

#include "collide/contact_point.hpp"
#include "scene/scene.hpp"

namespace polyshear {

// The most points one pair may give (a polyhedron face-face contact: 3).
inline constexpr int max_points_per_pair = 3;

// Writes the contact points of bodies `first` and `second` (either order) with
// gap <= alert_distance into `out`; returns how many.
using NarrowPhase = int (*)(const BodyModel& model, const std::vector<Vec3>& positions,
                            const std::vector<Quat>& orientations, int first, int second,
                            double alert_distance, ContactPoint* out);

int sphere_sphere(const BodyModel& model, const std::vector<Vec3>& positions,
                  const std::vector<Quat>& orientations, int first, int second, double alert_distance,
                  ContactPoint* out);
int sphere_plane(const BodyModel& model, const std::vector<Vec3>& positions,
                 const std::vector<Quat>& orientations, int first, int second, double alert_distance,
                 ContactPoint* out);

class NarrowPhaseTable {
 public:
  // Registers the routines for the pair kinds present among `shapes` (two planes
  // never touch); throws if a present pair kind has none.
  explicit NarrowPhaseTable(const std::vector<ShapeKind>& shapes);
  NarrowPhase routine(ShapeKind first, ShapeKind second) const {
    return routines_[static_cast<std::size_t>(first)][static_cast<std::size_t>(second)];
  }
  // Unordered pairs of kinds with a routine.
  int registered_count() const;

 private:
  std::array<std::array<NarrowPhase, shape_kind_count>, shape_kind_count> routines_{};
};

}  // namespace polyshear
