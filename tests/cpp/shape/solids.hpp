#pragma once
// Point sets of solids with known mass properties, shared by the shape tests.
#include <vector>

#include "math/types.hpp"

namespace polyshear::test {

// Corners of the box [0, sx] x [0, sy] x [0, sz].
inline std::vector<Vec3> box_corners(double sx, double sy, double sz) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back((i & 1) * sx, ((i >> 1) & 1) * sy, ((i >> 2) & 1) * sz);
  return corners;
}

// Regular tetrahedron of edge 2 sqrt(2) centred at the origin.
inline std::vector<Vec3> regular_tetrahedron() { return {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}; }

// Regular octahedron |x| + |y| + |z| <= 1.
inline std::vector<Vec3> regular_octahedron() {
  return {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
}

}  // namespace polyshear::test
