#include "solve/friction_contact.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace polyshear {

namespace {

using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// u_i = q_i + (W r)_i from the three rows of contact i.
Vec3 contact_velocity(const RowMajorMatrix& W, const Eigen::VectorXd& q, const Eigen::VectorXd& r, int contact) {
  Vec3 velocity;
  for (int k = 0; k < 3; ++k) {
    const int row = 3 * contact + k;
    double sum = q[row];
    for (RowMajorMatrix::InnerIterator entry(W, row); entry; ++entry) sum += entry.value() * r[entry.col()];
    velocity[k] = sum;
  }
  return velocity;
}

void check_shapes(const FrictionContactProblem& problem) {
  const Eigen::Index size = 3 * static_cast<Eigen::Index>(problem.contacts);
  if (problem.W.rows() != size || problem.W.cols() != size || problem.q.size() != size ||
      problem.mu.size() != problem.contacts)
    throw std::invalid_argument("friction-contact problem: W must be 3n x 3n, q 3n, mu n");
}

}  // namespace

NaturalMapResidual natural_map_residual(const FrictionContactProblem& problem, const Eigen::VectorXd& r) {
  check_shapes(problem);
  const Eigen::VectorXd u = problem.W * r + problem.q;
  double sum = 0;
  for (int contact = 0; contact < problem.contacts; ++contact) {
    const Vec3 impulse = r.segment<3>(3 * contact);
    const Vec3 velocity = u.segment<3>(3 * contact);
    sum += natural_map(impulse, velocity, problem.mu[contact]).squaredNorm();
  }
  NaturalMapResidual residual;
  residual.absolute = std::sqrt(sum);
  const double q_norm = problem.q.norm();
  const double largest = std::max({q_norm, r.norm(), u.norm()});
  residual.relative_to_q = q_norm > 0 ? residual.absolute / q_norm : residual.absolute;
  residual.relative_to_one_plus_q = residual.absolute / (1 + q_norm);
  residual.relative_to_largest = largest > 0 ? residual.absolute / largest : residual.absolute;
  return residual;
}

FrictionContactResult solve_friction_contact(const FrictionContactProblem& problem, const NlgsOptions& options,
                                             Eigen::VectorXd& r_inout) {
  check_shapes(problem);
  const auto start = std::chrono::steady_clock::now();
  const int n = problem.contacts;
  if (r_inout.size() != 3 * n) r_inout = Eigen::VectorXd::Zero(3 * n);
  const RowMajorMatrix W = problem.W;
  std::vector<LocalBlock> blocks(static_cast<std::size_t>(n));
  for (int contact = 0; contact < n; ++contact) {
    Mat3 block = Mat3::Zero();
    for (int k = 0; k < 3; ++k)
      for (RowMajorMatrix::InnerIterator entry(W, 3 * contact + k); entry; ++entry)
        if (entry.col() / 3 == contact) block(k, entry.col() % 3) = entry.value();
    blocks[static_cast<std::size_t>(contact)] = local_block(block);
  }

  FrictionContactResult result;
  result.converged = n == 0;
  for (int sweep = 1; sweep <= options.max_sweeps && n > 0; ++sweep) {
    SweepChange change;
    for (int contact = 0; contact < n; ++contact) {
      const LocalBlock& local = blocks[static_cast<std::size_t>(contact)];
      const Mat3& block = local.delassus;
      if (!(block(0, 0) > 0)) continue;  // a contact that nothing can move carries no impulse
      const Vec3 impulse = r_inout.segment<3>(3 * contact);
      const Vec3 local_velocity = contact_velocity(W, problem.q, r_inout, contact) - block * impulse;
      const double friction = problem.mu[contact];
      Vec3 next = Vec3::Zero();
      if (friction == 0) {
        next[0] = solve_normal_contact(block(0, 0), local_velocity[0]);
      } else {
        next = impulse;
        solve_coulomb_contact(local, local_velocity, friction, options.local, next);
      }
      change.add(next - impulse, next, block, problem.q.segment<3>(3 * contact).squaredNorm());
      r_inout.segment<3>(3 * contact) = next;
    }
    result.sweeps = sweep;
    result.sweep_change = change.value(options.norm);
    if (result.sweep_change <= options.tolerance) {
      result.converged = true;
      break;
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.residual = natural_map_residual(problem, r_inout);
  return result;
}

}  // namespace polyshear
