#include "analyze/anisotropy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "analyze/least_squares.hpp"

namespace polyshear::analyze {
namespace {

constexpr double kPi = std::numbers::pi;

int bin_of(double cos_theta, int bins) {
  const int k = static_cast<int>(std::floor(0.5 * (cos_theta + 1.0) * bins));
  return std::clamp(k, 0, bins - 1);
}

// antiderivatives in c = cos θ of c² and of c sin θ, for the bin integrals
double cube_third(double c) { return c * c * c / 3; }
double cos_sin_antiderivative(double c) { return -std::pow(std::max(0.0, 1 - c * c), 1.5) / 3; }

struct BinSums {
  long entries = 0;
  double length = 0;
  double normal_force = 0;
  double orthoradial_force = 0;
};

void add_entry(BinSums& sums, double length, double normal_force, double orthoradial) {
  ++sums.entries;
  sums.length += length;
  sums.normal_force += normal_force;
  sums.orthoradial_force += orthoradial;
}

// the symmetric tensor α e⊗e + β (I − e⊗e)
Mat3 axisymmetric(double along_axis, double lateral, const Vec3& axis) {
  const Mat3 axial = axis * axis.transpose();
  return along_axis * axial + lateral * (Mat3::Identity() - axial);
}

Mat3 radial_bin_integral(const AngularFunctions& angular, int k, const Vec3& axis) {
  const double c0 = angular.cos_edges[k], c1 = angular.cos_edges[k + 1];
  const double j = cube_third(c1) - cube_third(c0);
  return axisymmetric(2 * kPi * j, kPi * (c1 - c0 - j), axis);
}

Mat3 orthoradial_bin_integral(const AngularFunctions& angular, int k, const Vec3& axis) {
  const double s = cos_sin_antiderivative(angular.cos_edges[k + 1]) - cos_sin_antiderivative(angular.cos_edges[k]);
  return axisymmetric(2 * kPi * s, -kPi * s, axis);
}

// Σ_k g_k ∫_bin M dΩ over non-empty bins
template <typename BinIntegral>
Mat3 binned_tensor(const AngularFunctions& angular, const std::vector<double>& values, const Vec3& axis,
                   BinIntegral integral) {
  Mat3 tensor = Mat3::Zero();
  for (int k = 0; k < angular.bins(); ++k)
    if (angular.entries[k] > 0) tensor += values[k] * integral(angular, k, axis);
  return tensor;
}

struct HarmonicFit {
  double isotropic = 0;
  double anisotropy = 0;
};

// values_k = A (1 + a ⟨Y⟩_k) by least squares over non-empty bins
HarmonicFit fit_second_harmonic(const AngularFunctions& angular, const std::vector<double>& values) {
  std::vector<double> x, y, w;
  for (int k = 0; k < angular.bins(); ++k) {
    x.push_back(angular.mean_y(k));
    y.push_back(angular.entries[k] > 0 ? values[k] : 0.0);
    w.push_back(angular.entries[k] > 0 ? 1.0 : 0.0);
  }
  const LineFit line = fit_line(x, y, w);
  return {line.intercept, line.slope / line.intercept};
}

}  // namespace

double orthoradial_force(const Vec3& n, const Vec3& f, const Vec3& axis) {
  const double c = n.dot(axis);
  const double s = std::sqrt(std::max(0.0, 1 - c * c));
  if (s < 1e-12) return 0;
  return (f.dot(axis) - c * f.dot(n)) / s;
}

double AngularFunctions::solid_angle(int k) const { return 2 * kPi * (cos_edges[k + 1] - cos_edges[k]); }

double AngularFunctions::theta(int k) const { return std::acos(0.5 * (cos_edges[k] + cos_edges[k + 1])); }

double AngularFunctions::mean_y(int k) const {
  const double c0 = cos_edges[k], c1 = cos_edges[k + 1];
  return (c1 * c1 * c1 - c1 - (c0 * c0 * c0 - c0)) / (c1 - c0);
}

double AngularFunctions::mean_sin_2theta(int k) const {
  const double c0 = cos_edges[k], c1 = cos_edges[k + 1];
  return 2 * (cos_sin_antiderivative(c1) - cos_sin_antiderivative(c0)) / (c1 - c0);
}

AngularFunctions angular_functions(const ContactSet& set, int bins) {
  if (bins < 2) throw std::invalid_argument("angular_functions: need at least two bins");
  set.validate();
  const Vec3 axis = set.axis();
  std::vector<BinSums> sums(static_cast<std::size_t>(bins));
  long total = 0;
  for (std::size_t c = 0; c < set.size(); ++c) {
    if (set.is_wall(c)) continue;
    const Vec3 branch = set.branch_of(c);
    const double length = branch.norm();
    const Vec3 n = branch / length;
    const Vec3 f = set.force_of(c);
    const double fn = f.dot(n);
    const double ft = orthoradial_force(n, f, axis);
    const double cos_theta = n.dot(axis);
    add_entry(sums[static_cast<std::size_t>(bin_of(cos_theta, bins))], length, fn, ft);
    add_entry(sums[static_cast<std::size_t>(bin_of(-cos_theta, bins))], length, fn, -ft);
    total += 2;
  }
  AngularFunctions result;
  for (int k = 0; k <= bins; ++k) result.cos_edges.push_back(-1.0 + 2.0 * k / bins);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < bins; ++k) {
    const BinSums& bin = sums[static_cast<std::size_t>(k)];
    const double count = static_cast<double>(bin.entries);
    result.entries.push_back(bin.entries);
    result.density.push_back(total > 0 ? count / (static_cast<double>(total) * result.solid_angle(k)) : 0.0);
    result.mean_length.push_back(bin.entries > 0 ? bin.length / count : nan);
    result.mean_normal_force.push_back(bin.entries > 0 ? bin.normal_force / count : nan);
    result.mean_orthoradial_force.push_back(bin.entries > 0 ? bin.orthoradial_force / count : nan);
  }
  return result;
}

FabricTensors fabric_tensors(const ContactSet& set, const AngularFunctions& angular) {
  set.validate();
  const Vec3 axis = set.axis();
  FabricTensors tensors;
  tensors.fabric = Mat3::Zero();
  long count = 0;
  for (std::size_t c = 0; c < set.size(); ++c) {
    if (set.is_wall(c)) continue;
    const Vec3 n = set.branch_of(c).normalized();
    tensors.fabric += n * n.transpose();
    ++count;
  }
  if (count > 0) tensors.fabric /= static_cast<double>(count);
  tensors.normal_force = binned_tensor(angular, angular.mean_normal_force, axis, radial_bin_integral);
  tensors.branch_length = binned_tensor(angular, angular.mean_length, axis, radial_bin_integral);
  tensors.orthoradial_force =
      binned_tensor(angular, angular.mean_orthoradial_force, axis, orthoradial_bin_integral);
  return tensors;
}

double axial_anisotropy(const Mat3& tensor, int axis, double norm) {
  const double along_axis = tensor(axis, axis);
  const double lateral = 0.5 * (tensor.trace() - along_axis);
  return 2.5 * (along_axis - lateral) / norm;
}

Anisotropies anisotropies_from_tensors(const FabricTensors& tensors, int axis) {
  const double force_trace = tensors.normal_force.trace();
  Anisotropies result;
  result.a = axial_anisotropy(tensors.fabric, axis, tensors.fabric.trace());
  result.a_l = axial_anisotropy(tensors.branch_length, axis, tensors.branch_length.trace());
  result.a_n = axial_anisotropy(tensors.normal_force, axis, force_trace);
  result.a_t = axial_anisotropy(tensors.orthoradial_force, axis, force_trace);
  // ∫ g0 (1 + a Y) dΩ = 4π g0
  result.mean_length = tensors.branch_length.trace() / (4 * kPi);
  result.mean_force = force_trace / (4 * kPi);
  return result;
}

Anisotropies anisotropies_from_harmonic_fit(const AngularFunctions& angular) {
  Anisotropies result;
  result.a = fit_second_harmonic(angular, angular.density).anisotropy;
  const HarmonicFit length = fit_second_harmonic(angular, angular.mean_length);
  result.a_l = length.anisotropy;
  result.mean_length = length.isotropic;
  const HarmonicFit normal = fit_second_harmonic(angular, angular.mean_normal_force);
  result.a_n = normal.anisotropy;
  result.mean_force = normal.isotropic;
  std::vector<double> x, y, w;
  for (int k = 0; k < angular.bins(); ++k) {
    const bool filled = angular.entries[k] > 0;
    x.push_back(angular.mean_sin_2theta(k));
    y.push_back(filled ? angular.mean_orthoradial_force[k] : 0.0);
    w.push_back(filled ? 1.0 : 0.0);
  }
  result.a_t = fit_proportional(x, y, w) / result.mean_force;
  return result;
}

double stress_force_fabric_prediction(const Anisotropies& anisotropies) {
  return 0.4 * (anisotropies.a + anisotropies.a_l + anisotropies.a_n + anisotropies.a_t);
}

}  // namespace polyshear::analyze
