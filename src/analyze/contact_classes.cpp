#include "analyze/contact_classes.hpp"

#include <Eigen/Eigenvalues>

namespace polyshear::analyze {
namespace {

struct ClassCounts {
  ClassArray contacts{};
  ClassArray normal_force_sum{};
  ClassArray strong{};
  double total = 0;
  double total_normal_force = 0;
};

ClassCounts count_classes(const ContactSet& set) {
  ClassCounts counts;
  for (std::size_t c = 0; c < set.size(); ++c) {
    if (set.is_wall(c)) continue;
    const double fn = set.normal_force_of(c);
    counts.contacts[set.points[c] - 1] += 1;
    counts.normal_force_sum[set.points[c] - 1] += fn;
    counts.total += 1;
    counts.total_normal_force += fn;
  }
  const double mean_force = counts.total > 0 ? counts.total_normal_force / counts.total : 0;
  for (std::size_t c = 0; c < set.size(); ++c)
    if (!set.is_wall(c) && set.normal_force_of(c) > mean_force) counts.strong[set.points[c] - 1] += 1;
  return counts;
}

}  // namespace

Mat3 partial_fabric_tensor(const ContactSet& set, int points) {
  set.validate();
  Mat3 fabric = Mat3::Zero();
  long all = 0;
  for (std::size_t c = 0; c < set.size(); ++c) {
    if (set.is_wall(c)) continue;
    ++all;
    if (points != 0 && set.points[c] != points) continue;
    const Vec3 n = set.branch_of(c).normalized();
    fabric += n * n.transpose();
  }
  return all > 0 ? Mat3(fabric / static_cast<double>(all)) : fabric;
}

double principal_anisotropy(const Mat3& tensor) {
  const double trace = tensor.trace();
  if (trace == 0) return 0;
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(tensor);
  return 2.5 * (solver.eigenvalues()[2] - solver.eigenvalues()[0]) / trace;
}

Vec3 major_direction(const Mat3& tensor) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(tensor);
  return solver.eigenvectors().col(2);
}

ClassStatistics class_statistics(const ContactSet& set) {
  set.validate();
  const ClassCounts counts = count_classes(set);
  ClassStatistics stats;
  if (counts.total == 0) return stats;
  const Vec3 total_major = major_direction(partial_fabric_tensor(set, 0));
  for (int i = 0; i < kClassCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    stats.proportion[k] = counts.contacts[k] / counts.total;
    stats.relative_mean_force[k] = counts.normal_force_sum[k] / counts.total_normal_force;
    stats.strong_proportion[k] = counts.strong[k] / counts.total;
    stats.weak_proportion[k] = (counts.contacts[k] - counts.strong[k]) / counts.total;
    if (counts.contacts[k] == 0) continue;
    const Mat3 partial = partial_fabric_tensor(set, i + 1);
    const double cos_phase = total_major.dot(major_direction(partial));
    // the paper splits F = F_s + F_d + F_t: each class's anisotropy is read against
    // tr F = 1, not its own trace, so that a class of few contacts weighs little
    const Eigen::SelfAdjointEigenSolver<Mat3> solver(partial);
    stats.fabric_anisotropy[k] = 2.5 * (solver.eigenvalues()[2] - solver.eigenvalues()[0]);
    stats.signed_fabric_anisotropy[k] = stats.fabric_anisotropy[k] * (2 * cos_phase * cos_phase - 1);
  }
  return stats;
}

}  // namespace polyshear::analyze
