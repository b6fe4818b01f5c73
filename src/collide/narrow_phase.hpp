#pragma once
// Narrow phase: one routine per pair of shape kinds, registered only for the
// kinds a scene holds, each writing contact points whose gap is within the alert
// distance. Spheres give one point per pair; polyhedra 1, 2 or more (the face
// contact's polygon reduced to PolyhedronContactOptions::face_points), told apart
// by ContactPoint::feature. The solver only sees the points. Spheres and polyhedra
// are never mixed in one scene, so that pair kind has no routine.
#include <array>
#include <vector>

#include "collide/contact_point.hpp"
#include "collide/polyhedron_contact.hpp"
#include "scene/scene.hpp"

namespace polyshear {

// The most points one pair may give (a face-face contact kept as its whole polygon).
inline constexpr int max_points_per_pair = max_hull_points;

// What every narrow phase reads: the bodies at the detection configuration.
struct NarrowPhaseInput {
  const BodyModel& model;
  const std::vector<Vec3>& positions;
  const std::vector<Quat>& orientations;
  double alert_distance;
  const PolyhedronContactOptions& polyhedra;
};

// What a pair keeps from one detection to the next (temporal coherence).
struct PairMemory {
  SeparatingAxisCache axis;
};

// Writes the contact points of bodies `first` and `second` (either order) with
// gap <= alert distance into `out`, sorted by feature; returns how many.
using NarrowPhase = int (*)(const NarrowPhaseInput& input, int first, int second, PairMemory& memory,
                            ContactPoint* out);

int sphere_sphere(const NarrowPhaseInput& input, int first, int second, PairMemory& memory, ContactPoint* out);
int sphere_plane(const NarrowPhaseInput& input, int first, int second, PairMemory& memory, ContactPoint* out);
int polyhedron_polyhedron(const NarrowPhaseInput& input, int first, int second, PairMemory& memory,
                          ContactPoint* out);
int polyhedron_plane(const NarrowPhaseInput& input, int first, int second, PairMemory& memory, ContactPoint* out);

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
