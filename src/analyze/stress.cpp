#include "analyze/stress.hpp"

#include <Eigen/Eigenvalues>

namespace polyshear::analyze {
namespace {

Mat3 sum_of_moments(const ContactSet& set, StressScope scope, int points) {
  set.validate();
  Mat3 moment = Mat3::Zero();
  for (std::size_t c = 0; c < set.size(); ++c) {
    if (scope == StressScope::particle_contacts && set.is_wall(c)) continue;
    if (points != 0 && set.points[c] != points) continue;
    moment += set.force_of(c) * set.branch_of(c).transpose();
  }
  return moment / set.volume;
}

Mat3 symmetric_part(const Mat3& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

Mat3 raw_stress_tensor(const ContactSet& set, StressScope scope) { return sum_of_moments(set, scope, 0); }

Mat3 stress_tensor(const ContactSet& set, StressScope scope) {
  return symmetric_part(raw_stress_tensor(set, scope));
}

Mat3 partial_stress_tensor(const ContactSet& set, int points) {
  return symmetric_part(sum_of_moments(set, StressScope::particle_contacts, points));
}

StressInvariants stress_invariants(const Mat3& sigma) {
  // eigen sorts ascending; the paper's σ1 is the largest (compression positive)
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(symmetric_part(sigma));
  StressInvariants result;
  for (int k = 0; k < 3; ++k) {
    result.principal[k] = solver.eigenvalues()[2 - k];
    result.directions.col(k) = solver.eigenvectors().col(2 - k);
  }
  result.p = result.principal.sum() / 3;
  result.q = (result.principal[0] - result.principal[2]) / 3;
  result.q_over_p = result.q / result.p;
  result.sin_phi = 3 * result.q / (2 * result.p + result.q);
  return result;
}

std::array<double, kClassCount> partial_shear_ratios(const ContactSet& set) {
  const StressInvariants total = stress_invariants(stress_tensor(set));
  const Vec3 major = total.directions.col(0);
  const Vec3 minor = total.directions.col(2);
  std::array<double, kClassCount> ratios{};
  for (int points = kSimple; points <= kTriple; ++points) {
    const Mat3 partial = partial_stress_tensor(set, points);
    const double q_partial = (major.dot(partial * major) - minor.dot(partial * minor)) / 3;
    ratios[points - 1] = q_partial / total.p;
  }
  return ratios;
}

}  // namespace polyshear::analyze
