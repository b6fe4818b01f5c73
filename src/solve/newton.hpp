#pragma once
// A semismooth Newton method (on Alart and Curnier's function) for an assembled
// frictional-contact problem (friction_contact.hpp): the exact Coulomb law, solved
// globally. Gauss-Seidel stagnates on some small problems (the extremes table's
// friction 10: the residual stays 4x the converged steps' whatever the cap), where
// Newton from the sweeps' impulses converges in a few iterations. From far (r = 0 on a
// hyperstatic packing) its line search may stall above the tolerance: it finishes
// sweeps, it does not replace them. Each iteration factors a sparse matrix of W's
// pattern, so it is meant for problems of up to a few thousand points (MoreauJean's
// finish of a capped step), not for the study's dense shears.
#include <Eigen/Sparse>

#include "solve/friction_contact.hpp"

namespace polyshear {

struct NewtonOptions {
  double tolerance = 1e-10;  // natural-map residual over 1 + |q| to stop at
  int max_iterations = 50;
};

struct NewtonResult {
  int iterations = 0;
  bool converged = false;      // the residual reached options.tolerance
  NaturalMapResidual residual;  // of the returned r
};

// From the impulses in r_inout (a warm start, or zeros). Returns the best iterate
// found (never one with a larger natural-map residual than the start).
NewtonResult solve_by_newton(const FrictionContactProblem& problem, const NewtonOptions& options,
                             Eigen::VectorXd& r_inout);

}  // namespace polyshear
