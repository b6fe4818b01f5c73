#pragma once
// NLGS stopped by fclib's measure instead of the engine's sweep test: the
// natural-map residual over (1 + |q|), evaluated after every sweep.
#include "solve/friction_contact.hpp"

namespace polyshear {

// Sweeps from r_inout until natural_map_residual(...).relative_to_one_plus_q <=
// tolerance or max_sweeps; the reported time includes the residual evaluations.
FrictionContactResult solve_to_natural_map_residual(const FrictionContactProblem& problem, double tolerance,
                                                    int max_sweeps, Eigen::VectorXd& r_inout);

}  // namespace polyshear
