#pragma once
// The engine's NLGS and local solver on an assembled global problem (fclib's
// "global" friction-contact problem in local coordinates):
//   u = W r + q,  for each contact i: (r_i, u_i) satisfy Signorini-Coulomb with mu_i,
// r_i, u_i in the contact's frame (n, t1, t2). Frictionless contacts (mu = 0) are
// solved on their normal unknown only.
#include <Eigen/Sparse>

#include "solve/convergence.hpp"

namespace polyshear {

struct FrictionContactProblem {
  int contacts = 0;
  Eigen::SparseMatrix<double> W;  // 3n x 3n, symmetric positive semi-definite
  Eigen::VectorXd q;              // 3n
  Eigen::VectorXd mu;             // n
};

// Error of a candidate r, from the natural map (fclib convention, u = W r + q and
// De Saxce's modified velocity u_n + mu |u_t|):
//   absolute = | (r_i - proj_K(r_i - (u_i + mu_i |u_t,i| e_n)))_i |_2
// and the same divided by |q|, by 1 + |q|, and by max(|q|, |r|, |u|).
struct NaturalMapResidual {
  double absolute = 0;
  double relative_to_q = 0;
  double relative_to_one_plus_q = 0;
  double relative_to_largest = 0;
};

NaturalMapResidual natural_map_residual(const FrictionContactProblem& problem, const Eigen::VectorXd& r);

struct FrictionContactResult {
  int sweeps = 0;
  bool converged = false;        // the sweep test of NlgsOptions held
  double sweep_change = 0;       // its measure after the last sweep
  double seconds = 0;            // wall time of the solve (row-major copy of W included)
  NaturalMapResidual residual;   // of the returned r
};

// Nonlinear Gauss-Seidel (or NNCG, options.method) from the impulses in r_inout
// (warm start; zeros for a cold one), in contact order, until the NlgsOptions sweep
// test holds or max_sweeps.
FrictionContactResult solve_friction_contact(const FrictionContactProblem& problem, const NlgsOptions& options,
                                             Eigen::VectorXd& r_inout);

// The same sweeps stopped by fclib's measure instead of the sweep test: the
// natural-map residual over (1 + |q|) <= options.tolerance, evaluated after every
// sweep; the reported time includes those evaluations.
FrictionContactResult solve_to_natural_map_residual(const FrictionContactProblem& problem, const NlgsOptions& options,
                                                    Eigen::VectorXd& r_inout);

}  // namespace polyshear
