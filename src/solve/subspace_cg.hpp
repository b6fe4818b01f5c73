#pragma once
// The conjugate-gradient loop of a subspace step (Nlgs::subspace_step has the maths),
// shared by the body-based sweeps (nlgs.cpp) and the assembled ones
// (friction_contact.cpp), which differ only in how they form W p and the dots.

namespace polyshear {

// What W curves along a direction p, on the free components:
struct SubspaceCurvature {
  double along = 0;  // p^T W p
  double own = 0;    // p^T diag(W_kk) p: what p would cost if its contacts did not interact
};

// Preconditioned conjugate gradients on W_FF dr_F = -U_F from dr = 0, p = 0:
//   p = z + beta p,  alpha = r^T z / p^T W p,  dr += alpha p,  r -= alpha W p,
//   z = M^-1 r,  beta = r'^T z' / r^T z,
// `residual_dot` the first r^T z. Two stops besides `iterations`: the residual has
// fallen to rounding (r^T z <= 1e-20 of the first), or W curves along p less than
// 1e-2 of the contacts' own blocks do. Near W's null space (the redundant points'
// self-equilibrated impulses) alpha is rounding over rounding, and on an
// ill-conditioned W_FF (the three or four nearly redundant points of a thin box's
// face) the step runs along its smallest eigenvalues; either way the projection that
// follows turns it into a real push (10:10:1 boxes flew apart with 1e-10; the study's
// own shear steps never reach 1e-2: docs/benchmarks.md, "Subspace steps").
//   direction_product(beta): p = z + beta p and W p; returns the curvature along p
//   take_step(alpha):        dr += alpha p, r -= alpha W p, z = M^-1 r; returns r^T z
template <class DirectionProduct, class TakeStep>
void subspace_conjugate_gradients(int iterations, double residual_dot, DirectionProduct&& direction_product,
                                  TakeStep&& take_step) {
  const double first_dot = residual_dot;
  double beta = 0;  // the first direction is z
  for (int iteration = 0; iteration < iterations && residual_dot > 1e-20 * first_dot; ++iteration) {
    const SubspaceCurvature curvature = direction_product(beta);
    if (!(curvature.along > 1e-2 * curvature.own)) break;
    const double next_dot = take_step(residual_dot / curvature.along);
    beta = next_dot / residual_dot;
    residual_dot = next_dot;
  }
}

}  // namespace polyshear
