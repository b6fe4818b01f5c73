#include "solve/newton.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <vector>

namespace polyshear {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Alart and Curnier's function (1991), whose zeros are the solutions of the Coulomb
// problem (the same as the natural map's: at r_i = 0 both ask u_n,i >= 0) for any
// rho_i > 0. With y_i = r_i - rho_i u_i, u = W r + q, a = y_n, b = y_t and the disk of
// radius R = mu_i max(a, 0):
//   F_i(r) = r_i - G(y_i),  G(y) = (max(a, 0), P_R(b)),  P_R(b) = b if |b| <= R, else R b / |b|.
// G's derivative, with h = b / |b| where b is outside the disk:
//   dG = [[a > 0, 0, 0], [0, I, 0]] inside,  [[a > 0, 0, 0], [mu (a > 0) h, (R / |b|)(I - h h^T)]] outside,
// so F's generalised Jacobian is J = I - dG + dG R W, R = blockdiag(rho_i I). Its
// smooth pieces make Newton converge where the natural map's own derivative (with
// De Saxce's |u_t| term) stalls the line search.
struct MapAtPoint {
  Eigen::VectorXd value;
  std::vector<Mat3> derivative;  // [contacts] dG(y_i)
};

MapAtPoint alart_curnier(const FrictionContactProblem& problem, const Eigen::VectorXd& rho, const Eigen::VectorXd& r) {
  const Eigen::VectorXd u = problem.W * r + problem.q;
  MapAtPoint map;
  map.value.resize(r.size());
  map.derivative.assign(std::size_t(problem.contacts), Mat3::Zero());
  for (int i = 0; i < problem.contacts; ++i) {
    const Vec3 y = r.segment<3>(3 * i) - rho[i] * u.segment<3>(3 * i);
    const bool pressed = y[0] > 0;
    const double radius = problem.mu[i] * std::max(y[0], 0.0);
    const Eigen::Vector2d b = y.tail<2>();
    const double length = b.norm();
    Mat3& derivative = map.derivative[std::size_t(i)];
    derivative(0, 0) = pressed ? 1 : 0;
    Vec3 g(std::max(y[0], 0.0), 0, 0);
    if (radius > 0 && length <= radius) {
      g.tail<2>() = b;
      derivative.block<2, 2>(1, 1).setIdentity();
    } else if (length > 0) {
      const Eigen::Vector2d h = b / length;
      g.tail<2>() = radius * h;
      derivative.block<2, 1>(1, 0) = (pressed ? problem.mu[i] : 0.0) * h;
      derivative.block<2, 2>(1, 1) = (radius / length) * (Eigen::Matrix2d::Identity() - h * h.transpose());
    }
    map.value.segment<3>(3 * i) = r.segment<3>(3 * i) - g;
  }
  return map;
}

Eigen::SparseMatrix<double> jacobian(const FrictionContactProblem& problem, const Eigen::VectorXd& rho,
                                     const MapAtPoint& map) {
  const Eigen::Index size = problem.q.size();
  std::vector<Eigen::Triplet<double>> scaled_entries, diagonal_entries;
  scaled_entries.reserve(std::size_t(9 * problem.contacts));
  diagonal_entries.reserve(std::size_t(9 * problem.contacts));
  for (int i = 0; i < problem.contacts; ++i) {
    const Mat3& derivative = map.derivative[std::size_t(i)];
    const Mat3 diagonal = Mat3::Identity() - derivative;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        scaled_entries.emplace_back(3 * i + a, 3 * i + b, rho[i] * derivative(a, b));
        diagonal_entries.emplace_back(3 * i + a, 3 * i + b, diagonal(a, b));
      }
  }
  Eigen::SparseMatrix<double> scaled(size, size), diagonal(size, size);
  scaled.setFromTriplets(scaled_entries.begin(), scaled_entries.end());
  diagonal.setFromTriplets(diagonal_entries.begin(), diagonal_entries.end());
  Eigen::SparseMatrix<double> result = diagonal + scaled * problem.W;
  result.makeCompressed();
  return result;
}

// rho_i: the inverse of the mean diagonal of W's block i, so that r_i and rho_i u_i
// are of one scale.
Eigen::VectorXd scales(const FrictionContactProblem& problem) {
  Eigen::VectorXd trace = Eigen::VectorXd::Zero(problem.contacts);
  for (int column = 0; column < problem.W.outerSize(); ++column)
    for (Eigen::SparseMatrix<double>::InnerIterator entry(problem.W, column); entry; ++entry)
      if (entry.row() == entry.col()) trace[entry.row() / 3] += entry.value();
  Eigen::VectorXd rho(problem.contacts);
  for (int i = 0; i < problem.contacts; ++i) rho[i] = trace[i] > 0 ? 3 / trace[i] : 1;
  return rho;
}

// One damped Newton direction: (J + lambda I) d = -F, lambda = 0 the Newton step.
// Hyperstatic packings make J singular (on sticking points J's rows are rho W), and
// there lambda > 0 (Levenberg-Marquardt) gives a direction all the same. Empty when
// the matrix cannot be factored.
Eigen::VectorXd damped_direction(const Eigen::SparseMatrix<double>& jacobian, const Eigen::VectorXd& value,
                                 double lambda) {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> factors;
  if (lambda > 0) {
    Eigen::SparseMatrix<double> identity(jacobian.rows(), jacobian.cols());
    identity.setIdentity();
    factors.compute(jacobian + lambda * identity);
  } else {
    factors.compute(jacobian);  // the undamped step, the usual one: no copy of J
  }
  if (factors.info() != Eigen::Success) return {};
  Eigen::VectorXd direction = factors.solve(-value);
  if (factors.info() != Eigen::Success || !direction.allFinite()) return {};
  return direction;
}

}  // namespace

// Newton on F with a backtracking (Armijo) line search on psi = |F|^2 / 2: along the
// Newton direction d = -J^-1 F, psi's slope is -2 psi, so a step alpha is taken once
// psi(r + alpha d) <= (1 - 2 sigma alpha) psi(r), halving alpha from 1. Where no
// step is found (or J is singular) the direction is damped, lambda raised tenfold
// from 1e-10 up to 1; each accepted step lowers lambda tenfold again. It stops at
// the tolerance (fclib's natural map, rho = 1), or when even the most damped
// direction finds no step.
NewtonResult solve_by_newton(const FrictionContactProblem& problem, const NewtonOptions& options,
                             Eigen::VectorXd& r_inout) {
  constexpr double sigma = 1e-4;
  constexpr int halvings = 30;
  constexpr double least_damping = 1e-10, most_damping = 1;
  const Eigen::VectorXd rho = scales(problem);
  NewtonResult result;
  Eigen::VectorXd r = r_inout;
  result.residual = natural_map_residual(problem, r);
  MapAtPoint map = alart_curnier(problem, rho, r);
  double psi = 0.5 * map.value.squaredNorm();
  double lambda = 0;
  while (result.residual.relative_to_one_plus_q > options.tolerance && result.iterations < options.max_iterations) {
    const Eigen::SparseMatrix<double> derivative = jacobian(problem, rho, map);
    bool stepped = false;
    while (!stepped && lambda <= most_damping) {
      const Eigen::VectorXd direction = damped_direction(derivative, map.value, lambda);
      for (double alpha = 1; direction.size() > 0 && !stepped && alpha > std::ldexp(1.0, -halvings); alpha /= 2) {
        const Eigen::VectorXd trial = r + alpha * direction;
        MapAtPoint trial_map = alart_curnier(problem, rho, trial);
        const double trial_psi = 0.5 * trial_map.value.squaredNorm();
        if (trial_psi <= (1 - 2 * sigma * alpha) * psi) {
          r = trial;
          map = std::move(trial_map);
          psi = trial_psi;
          stepped = true;
        }
      }
      if (!stepped) lambda = lambda == 0 ? least_damping : 10 * lambda;
    }
    if (!stepped) break;
    lambda = lambda < 10 * least_damping ? 0 : lambda / 10;
    ++result.iterations;
    const NaturalMapResidual residual = natural_map_residual(problem, r);
    if (residual.relative_to_one_plus_q < result.residual.relative_to_one_plus_q) {
      result.residual = residual;
      r_inout = r;
    }
  }
  result.converged = result.residual.relative_to_one_plus_q <= options.tolerance;
  return result;
}

}  // namespace polyshear
