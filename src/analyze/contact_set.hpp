#pragma once
// One snapshot's contacts as flat arrays, the input of every analysis in this room.
//
// A contact is a pair (i, j): the points of a polyhedron pair are already summed
// into one force on one branch vector, so a face-face contact counts once.
//
// Sign convention: `force` is the force exerted ON j BY i, `branch` points from the
// center of i to the center of j. A compressive contact then has f·ℓ > 0, and the
// stress (1/V) Σ f ⊗ ℓ is positive in compression (the granular convention).
//
// Wall contacts: j is a wall id (not a particle index), `branch` runs from the center
// of particle i to the contact point and `force` is the force on the wall by the
// particle. They are left out of fabric, coordination counts and force statistics;
// the stress over all contacts, walls included, is the boundary stress of the box.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "math/types.hpp"

namespace polyshear::analyze {

// number of contact points of a pair: simple (1), double (2), triple (3)
inline constexpr int kClassCount = 3;
inline constexpr int kSimple = 1;
inline constexpr int kDouble = 2;
inline constexpr int kTriple = 3;

struct ContactSet {
  // per contact c in [0, nc):
  std::vector<int> particle_i;         // (nc,)
  std::vector<int> particle_j;         // (nc,) a wall id where on_wall[c] = 1
  std::vector<double> branch;          // (nc, 3) row-major, ℓ = x_j − x_i
  std::vector<double> force;           // (nc, 3) row-major, force on j by i
  std::vector<std::uint8_t> points;    // (nc,) contact class: 1, 2 or 3 points
  std::vector<std::uint8_t> on_wall;   // (nc,) 1 for a particle–wall contact

  int particle_count = 0;              // particles are 0 .. particle_count−1
  double volume = 0;                   // box volume V
  int compression_axis = 2;            // index 3 of the paper (major principal axis)

  std::size_t size() const { return particle_i.size(); }
  Vec3 branch_of(std::size_t c) const { return {branch[3 * c], branch[3 * c + 1], branch[3 * c + 2]}; }
  Vec3 force_of(std::size_t c) const { return {force[3 * c], force[3 * c + 1], force[3 * c + 2]}; }
  bool is_wall(std::size_t c) const { return on_wall[c] != 0; }
  // radial component f·ℓ/|ℓ|
  double normal_force_of(std::size_t c) const { return force_of(c).dot(branch_of(c).normalized()); }
  Vec3 axis() const { return Vec3::Unit(compression_axis); }

  void add(int i, int j, const Vec3& branch_vector, const Vec3& force_on_j, int point_count,
           bool wall = false);

  // throws std::invalid_argument on unequal array lengths, a class outside 1..3, an unknown
  // particle id, a zero branch vector, a volume ≤ 0 or an axis outside 0..2
  void validate() const;
};

// the contacts for which keep(set, c) holds, with the same particles, volume and axis
ContactSet select(const ContactSet& set, const std::function<bool(const ContactSet&, std::size_t)>& keep);

// particle–particle contacts only, optionally of one class (points = 0: all classes)
ContactSet particle_contacts(const ContactSet& set, int points = 0);

}  // namespace polyshear::analyze
