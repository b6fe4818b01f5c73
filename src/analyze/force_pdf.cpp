#include "analyze/force_pdf.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analyze/least_squares.hpp"

namespace polyshear::analyze {
namespace {

void require_bins(double lo, double hi, int bins) {
  if (bins < 1 || !(hi > lo)) throw std::invalid_argument("bins: need hi > lo and at least one bin");
}

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return 0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

struct LogData {
  std::vector<double> x, log_density, weight;
};

// bins of `pdf` with centre in [lo, hi] and at least min_count values, x mapped by `to_x`
template <typename ToX>
LogData log_density_in(const Histogram& pdf, double lo, double hi, long min_count, ToX to_x) {
  LogData data;
  for (std::size_t k = 0; k < pdf.counts.size(); ++k) {
    const double center = pdf.bins.centers[k];
    if (center < lo || center > hi || pdf.counts[k] < min_count) continue;
    data.x.push_back(to_x(center));
    data.log_density.push_back(std::log(pdf.density[k]));
    data.weight.push_back(static_cast<double>(pdf.counts[k]));
  }
  return data;
}

}  // namespace

BinEdges linear_bins(double lo, double hi, int bins) {
  require_bins(lo, hi, bins);
  BinEdges result;
  for (int k = 0; k <= bins; ++k) result.edges.push_back(lo + (hi - lo) * k / bins);
  for (int k = 0; k < bins; ++k) result.centers.push_back(0.5 * (result.edges[k] + result.edges[k + 1]));
  return result;
}

BinEdges log_bins(double lo, double hi, int bins) {
  require_bins(lo, hi, bins);
  if (!(lo > 0)) throw std::invalid_argument("log_bins: lo must be positive");
  BinEdges result;
  const double ratio = std::log(hi / lo);
  for (int k = 0; k <= bins; ++k) result.edges.push_back(lo * std::exp(ratio * k / bins));
  for (int k = 0; k < bins; ++k) result.centers.push_back(std::sqrt(result.edges[k] * result.edges[k + 1]));
  return result;
}

Histogram histogram(const std::vector<double>& values, const BinEdges& bins) {
  Histogram result;
  result.bins = bins;
  result.values = static_cast<long>(values.size());
  const std::size_t count = bins.centers.size();
  result.counts.assign(count, 0);
  for (double v : values) {
    const auto upper = std::upper_bound(bins.edges.begin(), bins.edges.end(), v);
    if (upper == bins.edges.begin() || upper == bins.edges.end()) continue;
    ++result.counts[static_cast<std::size_t>(upper - bins.edges.begin() - 1)];
  }
  for (std::size_t k = 0; k < count; ++k) {
    const double width = bins.edges[k + 1] - bins.edges[k];
    result.density.push_back(result.values > 0 ? static_cast<double>(result.counts[k]) /
                                                     (static_cast<double>(result.values) * width)
                                               : 0.0);
  }
  return result;
}

std::vector<double> normal_forces(const ContactSet& set, int points) {
  set.validate();
  std::vector<double> forces;
  for (std::size_t c = 0; c < set.size(); ++c) {
    if (set.is_wall(c) || (points != 0 && set.points[c] != points)) continue;
    forces.push_back(set.normal_force_of(c));
  }
  return forces;
}

std::vector<double> normalized_normal_forces(const ContactSet& set, int points) {
  const double mean = mean_of(normal_forces(set, 0));
  std::vector<double> forces = normal_forces(set, points);
  for (double& f : forces) f /= mean;
  return forces;
}

ExponentialFit fit_exponential_tail(const Histogram& pdf, double f_min, long min_count) {
  const LogData data = log_density_in(pdf, std::nextafter(f_min, INFINITY), INFINITY, min_count,
                                      [](double f) { return f; });
  const LineFit line = fit_line(data.x, data.log_density, data.weight);
  return {-line.slope, line.intercept, line.points};
}

PowerLawFit fit_power_law(const Histogram& pdf, double f_lo, double f_hi, long min_count) {
  const LogData data = log_density_in(pdf, f_lo, f_hi, min_count, [](double f) { return std::log(f); });
  const LineFit line = fit_line(data.x, data.log_density, data.weight);
  return {line.slope, line.intercept, line.points};
}

double weak_fraction(const std::vector<double>& values) {
  if (values.empty()) return 0;
  const double mean = mean_of(values);
  const auto weak = std::count_if(values.begin(), values.end(), [mean](double v) { return v < mean; });
  return static_cast<double>(weak) / static_cast<double>(values.size());
}

}  // namespace polyshear::analyze
