#include "solve/natural_map_solve.hpp"

#include <chrono>

namespace polyshear {

FrictionContactResult solve_to_natural_map_residual(const FrictionContactProblem& problem, double tolerance,
                                                    int max_sweeps, Eigen::VectorXd& r_inout) {
  NlgsOptions one_sweep;
  one_sweep.tolerance = 0;
  one_sweep.max_sweeps = 1;
  FrictionContactResult result;
  const auto start = std::chrono::steady_clock::now();
  result.residual = natural_map_residual(problem, r_inout);
  while (result.sweeps < max_sweeps && result.residual.relative_to_one_plus_q > tolerance) {
    result.sweep_change = solve_friction_contact(problem, one_sweep, r_inout).sweep_change;
    ++result.sweeps;
    result.residual = natural_map_residual(problem, r_inout);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.converged = result.residual.relative_to_one_plus_q <= tolerance;
  return result;
}

}  // namespace polyshear
