#include "analyze/strain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "analyze/least_squares.hpp"

namespace polyshear::analyze {
namespace {

double volume(const BoxSize& box) { return box.height * box.length * box.width; }

// the paper's ln(1 + ΔX/X0) with ΔX = X0 − X
double paper_strain(double initial, double current) { return std::log(1 + (initial - current) / initial); }

}  // namespace

Strains strains(const BoxSize& initial, const BoxSize& current, StrainDefinition definition) {
  Strains s;
  if (definition == StrainDefinition::paper) {
    s.e1 = paper_strain(initial.height, current.height);
    s.e2 = paper_strain(initial.length, current.length);
    s.e3 = paper_strain(initial.width, current.width);
  } else {
    s.e1 = std::log(initial.height / current.height);
    s.e2 = std::log(initial.length / current.length);
    s.e3 = std::log(initial.width / current.width);
  }
  // ln(1 + ΔV/V0) with ΔV = V − V0 is ln(V/V0) in both definitions
  s.ep = std::log(volume(current) / volume(initial));
  s.eq = s.e1 - s.e2;
  return s;
}

std::vector<double> dilatancy(const std::vector<double>& eq, const std::vector<double>& ep, double half_window) {
  if (eq.size() != ep.size()) throw std::invalid_argument("dilatancy: εq and εp of unequal length");
  // sorted by εq so each window is a contiguous range
  std::vector<std::size_t> order(eq.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&eq](std::size_t a, std::size_t b) { return eq[a] < eq[b]; });
  std::vector<double> sorted_eq, sorted_ep;
  for (std::size_t k : order) {
    sorted_eq.push_back(eq[k]);
    sorted_ep.push_back(ep[k]);
  }
  std::vector<double> sin_psi(eq.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto lo = std::lower_bound(sorted_eq.begin(), sorted_eq.end(), sorted_eq[k] - half_window);
    const auto hi = std::upper_bound(sorted_eq.begin(), sorted_eq.end(), sorted_eq[k] + half_window);
    const auto first = static_cast<std::size_t>(lo - sorted_eq.begin());
    const auto last = static_cast<std::size_t>(hi - sorted_eq.begin());
    if (last - first < 4) continue;
    const std::vector<double> x(lo, hi);
    const std::vector<double> y(sorted_ep.begin() + static_cast<std::ptrdiff_t>(first),
                                sorted_ep.begin() + static_cast<std::ptrdiff_t>(last));
    sin_psi[order[k]] = local_parabola_slope(x, y, sorted_eq[k]);
  }
  return sin_psi;
}

}  // namespace polyshear::analyze
