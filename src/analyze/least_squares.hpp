#pragma once
// Small weighted linear least-squares fits shared by the estimators.
//
//   line:          minimise Σ w_k (y_k − b0 − b1 x_k)²
//   proportional:  minimise Σ w_k (y_k − b x_k)²  →  b = Σ w x y / Σ w x²
//   parabola:      minimise Σ (y_k − b0 − b1 u_k − b2 u_k²)², u_k = x_k − x0 → slope b1 at x0
#include <vector>

namespace polyshear::analyze {

struct LineFit {
  double intercept = 0;
  double slope = 0;
  int points = 0;  // points with positive weight
};

// throws std::invalid_argument on unequal lengths or fewer than two distinct x
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& weight);

// throws std::invalid_argument on unequal lengths or Σ w x² = 0
double fit_proportional(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& weight);

// slope at x0 of the least-squares parabola through (x, y); NaN when fewer than three
// distinct x; throws std::invalid_argument on unequal lengths
double local_parabola_slope(const std::vector<double>& x, const std::vector<double>& y, double x0);

}  // namespace polyshear::analyze
