#pragma once
// Eigen aliases shared by every room of the library.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace polyshear {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;  // (w, x, y, z); x_world = R(q) x_body + position
}  // namespace polyshear
