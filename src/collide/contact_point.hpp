#pragma once
// What the narrow phase hands to the solver: points, never shapes. A sphere pair
// gives one point, a polyhedron pair 1-3 points told apart by `feature`.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "math/types.hpp"

namespace polyshear {

struct ContactPoint {
  int body_a = -1;             // the normal points from body a to body b
  int body_b = -1;
  int feature = 0;             // which point of the pair; with the body ids, the contact's identity over steps
  Vec3 point = Vec3::Zero();   // world, midway between the two surfaces
  Mat3 frame = Mat3::Identity();  // columns n, t1, t2: right-handed, orthonormal
  double gap = 0;              // signed distance along n, negative when overlapping
  std::uint8_t type = 1;       // the pair's contact class: 1 simple, 2 double (line), 3 triple (face); spheres 1
  std::uint8_t pair_points = 1;  // how many points the pair gave
};

// Orders contact points by identity (lower body id, higher body id, feature): the
// order in which detection emits them, so that two steps' lists merge in one pass.
inline bool identity_less(const ContactPoint& left, const ContactPoint& right) {
  const int left_low = std::min(left.body_a, left.body_b);
  const int right_low = std::min(right.body_a, right.body_b);
  if (left_low != right_low) return left_low < right_low;
  const int left_high = std::max(left.body_a, left.body_b);
  const int right_high = std::max(right.body_a, right.body_b);
  if (left_high != right_high) return left_high < right_high;
  return left.feature < right.feature;
}

// Orthonormal frame (n, t1, t2) around a unit normal, continuous except across
// n_z = 0 (Duff et al. 2017); warm start carries impulses in world axes, so the
// jump costs nothing.
inline Mat3 tangent_frame(const Vec3& normal) {
  const double sign = std::copysign(1.0, normal.z());
  const double a = -1.0 / (sign + normal.z());
  const double b = normal.x() * normal.y() * a;
  Mat3 frame;
  frame.col(0) = normal;
  frame.col(1) = Vec3(1.0 + sign * normal.x() * normal.x() * a, sign * b, -sign * normal.x());
  frame.col(2) = Vec3(b, sign + normal.y() * normal.y() * a, -normal.y());
  return frame;
}

}  // namespace polyshear
