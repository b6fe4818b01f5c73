#include "analyze/least_squares.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace polyshear::analyze {
namespace {

void require_same_length(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& weight) {
  if (x.size() != y.size() || x.size() != weight.size())
    throw std::invalid_argument("least squares: arrays of unequal length");
}

}  // namespace

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& weight) {
  require_same_length(x, y, weight);
  // centred sums: better conditioned than the raw normal equations
  double w_sum = 0, x_mean = 0, y_mean = 0;
  LineFit fit;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(weight[k] > 0)) continue;
    w_sum += weight[k];
    x_mean += weight[k] * x[k];
    y_mean += weight[k] * y[k];
    ++fit.points;
  }
  if (fit.points < 2) throw std::invalid_argument("fit_line: fewer than two weighted points");
  x_mean /= w_sum;
  y_mean /= w_sum;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(weight[k] > 0)) continue;
    sxx += weight[k] * (x[k] - x_mean) * (x[k] - x_mean);
    sxy += weight[k] * (x[k] - x_mean) * (y[k] - y_mean);
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: all x equal");
  fit.slope = sxy / sxx;
  fit.intercept = y_mean - fit.slope * x_mean;
  return fit;
}

double fit_proportional(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& weight) {
  require_same_length(x, y, weight);
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(weight[k] > 0)) continue;
    sxx += weight[k] * x[k] * x[k];
    sxy += weight[k] * x[k] * y[k];
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_proportional: Σ w x² = 0");
  return sxy / sxx;
}

double local_parabola_slope(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  if (x.size() != y.size()) throw std::invalid_argument("local_parabola_slope: arrays of unequal length");
  const auto n = static_cast<Eigen::Index>(x.size());
  // u scaled to order one so the three columns are comparable
  double scale = 0;
  for (double xk : x) scale = std::max(scale, std::abs(xk - x0));
  if (!(scale > 0)) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd design(n, 3);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = (x[static_cast<std::size_t>(k)] - x0) / scale;
    design.row(k) << 1.0, u, u * u;
    rhs[k] = y[static_cast<std::size_t>(k)];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < 3) return std::numeric_limits<double>::quiet_NaN();
  return qr.solve(rhs)[1] / scale;
}

}  // namespace polyshear::analyze
