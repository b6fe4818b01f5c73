#pragma once
// The single-contact 3-D Coulomb problem, solved exactly with the other contacts
// frozen: given the 3x3 Delassus block W and the velocity q the contact sees
// without its own impulse, find r = (r_n, r_t1, r_t2) and u = W r + q with
//   u_n >= 0, r_n >= 0, u_n r_n = 0                       (Signorini)
//   |r_t| <= mu r_n; |r_t| < mu r_n => u_t = 0;
//   |r_t| = mu r_n => r_t = -mu r_n u_t / |u_t|           (Coulomb)
//
// Choice: first the closed-form cases (separation r = 0 when q_n >= 0; sticking
// r = -W^-1 q when that lies in the cone; sliding when W = diag(W_nn, w, w), as for
// every sphere: r_n = -q_n / W_nn, r_t = -mu r_n q_t / |q_t|), then for sliding
// under a coupled W (polyhedra) an Alart-Curnier
// generalised Newton with a backtracking line search on |Phi|^2 / 2, started from
// the warm impulse, falling back to a projected fixed point on the De Saxce cone
// complementarity if Newton has not converged. Newton is quadratic near the
// solution, so a warm-started sliding contact takes one or two iterations; the
// fallback guards singular Jacobians and strongly coupled blocks with large mu.
// Scaling is rho_n = 1/W_nn, rho_t = 1/lambda_max(W_tt): with rho = 1 the
// iteration depends on the units of W (Acary, Bremond, Huber 2018).
#include "math/types.hpp"

namespace polyshear {

struct LocalSolverOptions {
  double tolerance = 1e-12;     // on |Phi(r)| relative to |r| (or to rho_n |q_n| when r = 0)
  int max_newton_iterations = 30;
  int max_projection_iterations = 500;
};

struct LocalScaling {
  double rho_n = 1;
  double rho_t = 1;
};

// rho_n = 1/W_nn, rho_t = 1/lambda_max of the 2x2 tangential block.
LocalScaling local_scaling(const Mat3& delassus);

// What every local solve of one contact reuses within a step.
struct LocalBlock {
  Mat3 delassus = Mat3::Identity();  // W
  Mat3 inverse = Mat3::Identity();   // W^-1, when invertible
  bool invertible = false;
  bool decoupled = false;            // W = diag(W_nn, w, w) to rounding: sliding has a closed form
  LocalScaling scaling;
};

LocalBlock local_block(const Mat3& delassus);

// Solves the contact in place, `impulse` holding the warm start on entry.
// Returns the Newton iterations used (0 for the closed-form cases), or -1 if the
// projection fallback ran.
int solve_coulomb_contact(const LocalBlock& block, const Vec3& free_velocity, double friction,
                          const LocalSolverOptions& options, Vec3& impulse);

// The same contact when W = diag(W_nn, w, w) (block.decoupled, every sphere):
//   q_n >= 0:                         r = 0 (it separates);
//   |q_t| / w <= mu (-q_n / W_nn):    r = -(q_n / W_nn, q_t / w), u = 0 (it sticks);
//   otherwise it slides, u_t = q_t + w r_t staying along q_t:
//                                     r_n = -q_n / W_nn,  r_t = -mu r_n q_t / |q_t|.
// Inline, for the sweep's most frequent row; the general solver's answers to rounding.
inline Vec3 solve_decoupled_contact(const Mat3& delassus, const Vec3& free_velocity, double friction) {
  if (free_velocity[0] >= 0) return Vec3::Zero();
  const double normal = -free_velocity[0] / delassus(0, 0);
  const double tangent_speed = free_velocity.tail<2>().norm();
  const double limit = friction * normal;
  if (tangent_speed <= limit * delassus(1, 1))
    return Vec3(normal, -free_velocity[1] / delassus(1, 1), -free_velocity[2] / delassus(1, 1));
  const double scale = -limit / tangent_speed;
  return Vec3(normal, scale * free_velocity[1], scale * free_velocity[2]);
}

// Frictionless contact, normal unknown only: r_n = max(0, -q_n / W_nn).
inline double solve_normal_contact(double delassus_nn, double free_normal_velocity) {
  return free_normal_velocity >= 0 ? 0.0 : -free_normal_velocity / delassus_nn;
}

// Projection onto the cone |r_t| <= mu r_n (mu = 0: the half-line r_t = 0, r_n >= 0).
Vec3 project_on_cone(const Vec3& impulse, double friction);

// A subspace step's preconditioner on one contact: its own block W_kk inverted on its
// free components, all three for a sticking contact, the normal alone otherwise
// (1 / W_nn); the diagonal where W_kk is singular.
Vec3 precondition_free_components(const LocalBlock& block, bool sticks, const Vec3& residual);

// A subspace step's free components of one contact, 1 (solved) or 0 (held): none for
// an open one (r_n <= 0), all three for one strictly inside its cone (by more than
// rounding: it sticks), the normal alone otherwise (it slides, or has no friction).
Vec3 free_components(const Vec3& impulse, double friction);

// Natural-map residual of one contact, fclib convention:
//   r - proj_K(r - (u + mu |u_t| e_n)),  u = W r + q.
Vec3 natural_map(const Vec3& impulse, const Vec3& velocity, double friction);

}  // namespace polyshear
