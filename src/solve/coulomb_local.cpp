#include "solve/coulomb_local.hpp"

#include <algorithm>
#include <cmath>

namespace polyshear {

namespace {

struct AlartCurnier {
  Vec3 phi;
  Mat3 jacobian;
};

// Alart-Curnier function, u = W r + q, with the sliding radius taken from the
// augmented normal impulse (the generalised form, smooth across separation):
//   a     = r_n - rho_n u_n,                Phi_n = r_n - max(0, a)
//   tau   = r_t - rho_t u_t,  R = mu max(0, a),  Phi_t = r_t - proj_{|x|<=R}(tau)
// Generalised Jacobian (du/dr = W; e_n, E_t pick the normal / tangential rows):
//   a > 0:      dPhi_n = rho_n W_n              else dPhi_n = e_n
//   |tau| <= R: dPhi_t = rho_t W_t              (sticking)
//   |tau| > R:  dPhi_t = E_t - tau^ dR - R/|tau| (I - tau^ tau^T) (E_t - rho_t W_t)   (sliding)
//               with dR = mu (e_n - rho_n W_n) if a > 0, else 0.
AlartCurnier alart_curnier(const Mat3& delassus, const Vec3& free_velocity, double friction,
                           const LocalScaling& scaling, const Vec3& impulse) {
  const Vec3 velocity = delassus * impulse + free_velocity;
  AlartCurnier result;
  const double augmented_normal = impulse[0] - scaling.rho_n * velocity[0];
  const bool pressing = augmented_normal > 0;
  Eigen::RowVector3d d_augmented = -scaling.rho_n * delassus.row(0);
  d_augmented[0] += 1;

  result.phi[0] = impulse[0] - std::max(0.0, augmented_normal);
  if (pressing) {
    result.jacobian.row(0) = scaling.rho_n * delassus.row(0);
  } else {
    result.jacobian.row(0) = Eigen::RowVector3d(1, 0, 0);
  }

  const double radius = friction * std::max(0.0, augmented_normal);
  const Eigen::Vector2d augmented_tangent = impulse.tail<2>() - scaling.rho_t * velocity.tail<2>();
  Eigen::Matrix<double, 2, 3> d_tangent = -scaling.rho_t * delassus.bottomRows<2>();
  d_tangent(0, 1) += 1;
  d_tangent(1, 2) += 1;
  const double tangent_norm = augmented_tangent.norm();
  if (tangent_norm <= radius) {
    result.phi.tail<2>() = scaling.rho_t * velocity.tail<2>();
    result.jacobian.bottomRows<2>() = scaling.rho_t * delassus.bottomRows<2>();
  } else {
    const Eigen::Vector2d direction = augmented_tangent / tangent_norm;
    result.phi.tail<2>() = impulse.tail<2>() - radius * direction;
    const Eigen::Matrix2d across = Eigen::Matrix2d::Identity() - direction * direction.transpose();
    Eigen::Matrix<double, 2, 3> d_projection = (radius / tangent_norm) * across * d_tangent;
    if (pressing) d_projection += friction * direction * d_augmented;
    Eigen::Matrix<double, 2, 3> d_phi = Eigen::Matrix<double, 2, 3>::Zero();
    d_phi(0, 1) = 1;
    d_phi(1, 2) = 1;
    result.jacobian.bottomRows<2>() = d_phi - d_projection;
  }
  return result;
}

// Fixed point r <- proj_K(r - rho (u + mu |u_t| e_n)) with rho = 1 / trace(W),
// below 1 / lambda_max(W): slow but needs no Jacobian.
void projection_fallback(const Mat3& delassus, const Vec3& free_velocity, double friction,
                         const LocalSolverOptions& options, Vec3& impulse) {
  const double rho = 1.0 / delassus.trace();
  for (int iteration = 0; iteration < options.max_projection_iterations; ++iteration) {
    Vec3 velocity = delassus * impulse + free_velocity;
    velocity[0] += friction * velocity.tail<2>().norm();
    const Vec3 next = project_on_cone(impulse - rho * velocity, friction);
    const double change = (next - impulse).norm();
    impulse = next;
    if (change <= options.tolerance * std::max(impulse.norm(), 1e-300)) return;
  }
}

// Damped Newton on Phi from `impulse`; true if it reached the tolerance.
bool alart_curnier_newton(const Mat3& delassus, const Vec3& free_velocity, double friction,
                          const LocalScaling& scaling, const LocalSolverOptions& options, Vec3& impulse,
                          int& iterations) {
  const double impulse_scale = scaling.rho_n * -free_velocity[0];
  AlartCurnier current = alart_curnier(delassus, free_velocity, friction, scaling, impulse);
  double merit = current.phi.squaredNorm();
  for (iterations = 0; iterations <= options.max_newton_iterations; ++iterations) {
    if (std::sqrt(merit) <= options.tolerance * std::max(impulse.norm(), impulse_scale)) return true;
    if (iterations == options.max_newton_iterations) return false;
    Mat3 inverse;
    bool invertible = false;
    current.jacobian.computeInverseWithCheck(inverse, invertible, 1e-300);
    if (!invertible) return false;
    const Vec3 step = -(inverse * current.phi);
    // Armijo on |Phi|^2/2 along the Newton direction, whose slope there is -|Phi|^2
    double fraction = 1;
    bool accepted = false;
    for (int halving = 0; halving < 30 && !accepted; ++halving, fraction *= 0.5) {
      const Vec3 trial = impulse + fraction * step;
      AlartCurnier at_trial = alart_curnier(delassus, free_velocity, friction, scaling, trial);
      const double trial_merit = at_trial.phi.squaredNorm();
      if (trial_merit <= (1 - 2e-4 * fraction) * merit) {
        impulse = trial;
        current = at_trial;
        merit = trial_merit;
        accepted = true;
      }
    }
    if (!accepted) return false;
  }
  return false;
}

}  // namespace

LocalScaling local_scaling(const Mat3& delassus) {
  const double half_sum = 0.5 * (delassus(1, 1) + delassus(2, 2));
  const double half_difference = 0.5 * (delassus(1, 1) - delassus(2, 2));
  const double off_diagonal = 0.5 * (delassus(1, 2) + delassus(2, 1));
  const double tangent_max = half_sum + std::sqrt(half_difference * half_difference + off_diagonal * off_diagonal);
  return {1.0 / delassus(0, 0), tangent_max > 0 ? 1.0 / tangent_max : 1.0 / delassus(0, 0)};
}

Vec3 precondition_free_components(const LocalBlock& block, bool sticks, const Vec3& residual) {
  if (!sticks) return Vec3(residual[0] / block.delassus(0, 0), 0, 0);
  if (block.invertible) return block.inverse * residual;
  return residual.cwiseQuotient(block.delassus.diagonal());
}

Vec3 free_components(const Vec3& impulse, double friction) {
  if (!(impulse[0] > 0)) return Vec3::Zero();
  const bool sticks = friction > 0 && impulse.tail<2>().norm() < (1 - 1e-9) * friction * impulse[0];
  return sticks ? Vec3::Ones() : Vec3(1, 0, 0);
}

// Sticking is tried first, exactly: r = -W^-1 q solves the contact if it lies in
// the cone (u = 0). Otherwise it slides, and Newton starts from the warm impulse,
// then from the sticking impulse projected on the cone. The roots of Phi do not
// depend on rho, its merit landscape does: if Newton stalls at the recommended
// scaling (strong normal-tangent coupling with mu ~ 1 and more) it is restarted with
// rho divided, then multiplied, by 10.
LocalBlock local_block(const Mat3& delassus) {
  LocalBlock block;
  block.delassus = delassus;
  delassus.computeInverseWithCheck(block.inverse, block.invertible, 1e-300);
  block.scaling = local_scaling(delassus);
  const double rounding = 1e-12 * delassus.norm();
  block.decoupled = std::abs(delassus(0, 1)) <= rounding && std::abs(delassus(0, 2)) <= rounding &&
                    std::abs(delassus(1, 2)) <= rounding && std::abs(delassus(1, 1) - delassus(2, 2)) <= rounding &&
                    block.invertible;
  return block;
}

int solve_coulomb_contact(const LocalBlock& block, const Vec3& free_velocity, double friction,
                          const LocalSolverOptions& options, Vec3& impulse) {
  // r = 0 solves the contact whenever it separates without an impulse
  if (free_velocity[0] >= 0) {
    impulse.setZero();
    return 0;
  }
  const Mat3& delassus = block.delassus;
  const LocalScaling& scaling = block.scaling;
  const Vec3 sticking = block.invertible ? Vec3(-(block.inverse * free_velocity)) : Vec3::Zero();
  if (block.invertible && sticking[0] > 0 && sticking.tail<2>().norm() <= friction * sticking[0]) {
    impulse = sticking;
    return 0;
  }
  // u_t = q_t + w r_t stays along q_t, so sliding opposes q_t with the full cone
  if (block.decoupled) {
    impulse[0] = -free_velocity[0] / delassus(0, 0);
    impulse.tail<2>() = -friction * impulse[0] / free_velocity.tail<2>().norm() * free_velocity.tail<2>();
    return 0;
  }
  const Vec3 warm = impulse;
  for (double factor : {1.0, 0.1, 10.0})
    for (bool from_warm : {true, false}) {
      // the second start is formed only when the warm one failed: most slide from it
      impulse = from_warm ? warm : project_on_cone(sticking, friction);
      int iterations = 0;
      const LocalScaling scaled{factor * scaling.rho_n, factor * scaling.rho_t};
      if (alart_curnier_newton(delassus, free_velocity, friction, scaled, options, impulse, iterations))
        return iterations;
    }
  impulse = warm;
  projection_fallback(delassus, free_velocity, friction, options, impulse);
  return -1;
}

// Cases: inside K; inside the polar cone (|r_t| mu <= -r_n) -> 0; else onto the
// boundary line through r_t's direction: r_n' = (r_n + mu |r_t|)/(1 + mu^2).
Vec3 project_on_cone(const Vec3& impulse, double friction) {
  const double normal = impulse[0];
  const double tangent = impulse.tail<2>().norm();
  // normal >= 0 first: with mu = 0 a purely normal pull has tangent = 0 = mu r_n
  if (normal >= 0 && tangent <= friction * normal) return impulse;
  if (friction * tangent <= -normal) return Vec3::Zero();
  const double projected_normal = (normal + friction * tangent) / (1 + friction * friction);
  Vec3 projected;
  projected[0] = projected_normal;
  projected.tail<2>() = friction * projected_normal / tangent * impulse.tail<2>();
  return projected;
}

Vec3 natural_map(const Vec3& impulse, const Vec3& velocity, double friction) {
  Vec3 modified = velocity;
  modified[0] += friction * velocity.tail<2>().norm();
  return impulse - project_on_cone(impulse - modified, friction);
}

}  // namespace polyshear
