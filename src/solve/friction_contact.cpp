#include "solve/friction_contact.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "solve/subspace_cg.hpp"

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

namespace {

// The NLGS of the engine on an assembled problem: W copied row-major once, each
// contact's diagonal block and its local solver set-up kept, the sweeps and NNCG's
// conjugate step as in MoreauJean (moreau_jean.cpp says the maths), with u_i read
// from W r + q instead of from body velocities.
class AssembledNlgs {
 public:
  AssembledNlgs(const FrictionContactProblem& problem, const NlgsOptions& options)
      : problem_(problem), options_(options), W_(problem.W) {
    const int n = problem.contacts;
    blocks_.resize(static_cast<std::size_t>(n));
    for (int contact = 0; contact < n; ++contact) {
      Mat3 block = Mat3::Zero();
      for (int k = 0; k < 3; ++k)
        for (RowMajorMatrix::InnerIterator entry(W_, 3 * contact + k); entry; ++entry)
          if (entry.col() / 3 == contact) block(k, entry.col() % 3) = entry.value();
      blocks_[static_cast<std::size_t>(contact)] = local_block(block);
    }
    change_ = Eigen::VectorXd::Zero(3 * n);
    direction_ = Eigen::VectorXd::Zero(3 * n);
  }

  SweepChange sweep(Eigen::VectorXd& r) {
    SweepChange change;
    for (int contact = 0; contact < problem_.contacts; ++contact) {
      const LocalBlock& local = blocks_[static_cast<std::size_t>(contact)];
      const Mat3& block = local.delassus;
      if (!(block(0, 0) > 0)) continue;  // a contact that nothing can move carries no impulse
      const Vec3 impulse = r.segment<3>(3 * contact);
      const Vec3 local_velocity = contact_velocity(W_, problem_.q, r, contact) - block * impulse;
      const double friction = problem_.mu[contact];
      Vec3 next = Vec3::Zero();
      if (friction == 0) {
        next[0] = solve_normal_contact(block(0, 0), local_velocity[0]);
      } else {
        next = impulse;
        solve_coulomb_contact(local, local_velocity, friction, options_.local, next);
      }
      change.add(next - impulse, next, block, problem_.q.segment<3>(3 * contact).squaredNorm());
      change_.segment<3>(3 * contact) = next - impulse;
      r.segment<3>(3 * contact) = next;
    }
    return change;
  }

  // Nlgs::subspace_step on the assembled W (nlgs.cpp has the maths): on the free set F
  // (sticking: all three components; closed and sliding or frictionless: the normal),
  // every other impulse held, `iterations` steps of conjugate gradients on
  // W_FF dr_F = -u_F preconditioned by each contact's own block, the same stops
  // (rounding, or W curving along p less than 1e-2 of the blocks' own pT W_kk p), then
  // r + dr projected on each cone.
  void subspace_step(int iterations, Eigen::VectorXd& r) {
    const int n = problem_.contacts;
    mask_.setZero(3 * n);
    bool any = false;
    for (int contact = 0; contact < n; ++contact) {
      const Vec3 free = free_components(r.segment<3>(3 * contact), problem_.mu[contact]);
      if (free[0] == 0 || !(blocks_[std::size_t(contact)].delassus(0, 0) > 0)) continue;
      mask_.segment<3>(3 * contact) = free;
      any = true;
    }
    if (!any) return;
    Eigen::VectorXd residual = -mask_.cwiseProduct(W_ * r + problem_.q);
    Eigen::VectorXd preconditioned = precondition(residual);
    Eigen::VectorXd step = Eigen::VectorXd::Zero(3 * n);
    Eigen::VectorXd direction = Eigen::VectorXd::Zero(3 * n);
    Eigen::VectorXd product;
    subspace_conjugate_gradients(
        iterations, residual.dot(preconditioned),
        [&](double beta) {
          direction = preconditioned + beta * direction;
          product = mask_.cwiseProduct(W_ * direction);
          return SubspaceCurvature{direction.dot(product), own_curvature(direction)};
        },
        [&](double alpha) {
          step += alpha * direction;
          residual -= alpha * product;
          preconditioned = precondition(residual);
          return residual.dot(preconditioned);
        });
    for (int contact = 0; contact < n; ++contact)
      if (mask_[3 * contact] > 0)
        r.segment<3>(3 * contact) = project_on_cone(r.segment<3>(3 * contact) + step.segment<3>(3 * contact),
                                                    problem_.mu[contact]);
  }

  // r += beta p, p = beta p + dr; beta > 1: p = 0 (restart)
  void conjugate_step(double beta, Eigen::VectorXd& r) {
    if (beta > 1) {
      direction_.setZero();
      return;
    }
    direction_ *= beta;
    r += direction_;
    direction_ += change_;
  }

 private:
  // each contact's own block inverted on its free components (Nlgs::precondition)
  Eigen::VectorXd precondition(const Eigen::VectorXd& residual) const {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(residual.size());
    for (int contact = 0; contact < problem_.contacts; ++contact) {
      const Vec3 mask = mask_.segment<3>(3 * contact);
      if (!(mask[0] > 0)) continue;
      out.segment<3>(3 * contact) =
          precondition_free_components(blocks_[std::size_t(contact)], mask[1] != 0, residual.segment<3>(3 * contact));
    }
    return out;
  }

  // pT diag(W_kk) p on the free components: what p would cost if its contacts did not interact
  double own_curvature(const Eigen::VectorXd& direction) const {
    double sum = 0;
    for (int contact = 0; contact < problem_.contacts; ++contact) {
      const Vec3 mask = mask_.segment<3>(3 * contact);
      const Vec3 part = direction.segment<3>(3 * contact);
      sum += part.dot(mask.cwiseProduct(blocks_[std::size_t(contact)].delassus * part));
    }
    return sum;
  }

  const FrictionContactProblem& problem_;
  const NlgsOptions& options_;
  const RowMajorMatrix W_;
  std::vector<LocalBlock> blocks_;
  Eigen::VectorXd change_;     // dr of the last sweep
  Eigen::VectorXd direction_;  // NNCG's p
  Eigen::VectorXd mask_;       // the subspace step's free components, 1 or 0
};

// Sweeps until `done(change)` or the cap; the subspace step every subspace_every sweeps
// (gauss_seidel) or NNCG's step after each, never after the last.
template <typename Done>
FrictionContactResult sweep_until(const FrictionContactProblem& problem, const NlgsOptions& options,
                                  Eigen::VectorXd& r_inout, Done done) {
  check_shapes(problem);
  const auto start = std::chrono::steady_clock::now();
  const int n = problem.contacts;
  if (r_inout.size() != 3 * n) r_inout = Eigen::VectorXd::Zero(3 * n);
  AssembledNlgs nlgs(problem, options);
  FrictionContactResult result;
  result.converged = n == 0;
  double previous_change = 0;
  const int subspace_every = effective_subspace_every(options);
  for (int sweep = 1; sweep <= options.max_sweeps && n > 0 && !result.converged; ++sweep) {
    const SweepChange change = nlgs.sweep(r_inout);
    result.sweeps = sweep;
    result.sweep_change = change.value(options.norm);
    result.converged = done(result);
    if (!result.converged && subspace_every > 0 && sweep % subspace_every == 0 && sweep < options.max_sweeps)
      nlgs.subspace_step(options.subspace_iterations, r_inout);
    if (!result.converged && options.method == SweepMethod::nncg) {
      nlgs.conjugate_step(sweep == 1 || previous_change == 0 ? 0 : change.change_squared() / previous_change, r_inout);
      previous_change = change.change_squared();
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.residual = natural_map_residual(problem, r_inout);
  return result;
}

}  // namespace

FrictionContactResult solve_friction_contact(const FrictionContactProblem& problem, const NlgsOptions& options,
                                             Eigen::VectorXd& r_inout) {
  return sweep_until(problem, options, r_inout,
                     [&](const FrictionContactResult& result) { return result.sweep_change <= options.tolerance; });
}

FrictionContactResult solve_to_natural_map_residual(const FrictionContactProblem& problem, const NlgsOptions& options,
                                                    Eigen::VectorXd& r_inout) {
  if (r_inout.size() == 3 * problem.contacts &&
      natural_map_residual(problem, r_inout).relative_to_one_plus_q <= options.tolerance) {
    FrictionContactResult result;
    result.converged = true;
    result.residual = natural_map_residual(problem, r_inout);
    return result;
  }
  return sweep_until(problem, options, r_inout, [&](FrictionContactResult& result) {
    result.residual = natural_map_residual(problem, r_inout);
    return result.residual.relative_to_one_plus_q <= options.tolerance;
  });
}

}  // namespace polyshear
