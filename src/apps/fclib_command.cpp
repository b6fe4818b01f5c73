// polyshear fclib-solve: the engine's NLGS and local solver on a stored fclib problem.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/step_options.hpp"
#include "io/fclib_file.hpp"
#include "solve/friction_contact.hpp"
#include "solve/newton.hpp"

namespace polyshear::apps {
namespace {

enum class Criterion { natural, quad, maxm };

struct FclibOptions {
  std::string path;
  Criterion criterion = Criterion::natural;
  double tolerance = 1e-6;
  int max_sweeps = 2000;
  SweepMethod method = SweepMethod::gauss_seidel;
  int subspace_every = study_subspace_every;
  int subspace_iterations = NlgsOptions{}.subspace_iterations;
  bool from_guess = false;
  bool newton = false;
  bool json = false;
};

NlgsOptions nlgs_options(const FclibOptions& options) {
  NlgsOptions nlgs;
  nlgs.norm = options.criterion == Criterion::maxm ? ConvergenceNorm::maxm : ConvergenceNorm::quad;
  nlgs.tolerance = options.tolerance;
  nlgs.max_sweeps = options.max_sweeps;
  nlgs.method = options.method;
  nlgs.subspace_every = options.subspace_every;
  nlgs.subspace_iterations = options.subspace_iterations;
  return nlgs;
}

FrictionContactResult solve(const FrictionContactProblem& problem, const FclibOptions& options,
                            const NlgsOptions& nlgs, Eigen::VectorXd& r) {
  if (options.criterion == Criterion::natural) return solve_to_natural_map_residual(problem, nlgs, r);
  return solve_friction_contact(problem, nlgs, r);
}

void run_fclib(const FclibOptions& options) {
  auto problem = read_fclib_problem(options.path);
  Eigen::VectorXd r = options.from_guess ? read_fclib_guess(options.path, problem) : Eigen::VectorXd();
  if (options.from_guess && r.size() == 0) throw std::invalid_argument("--from-guess: " + options.path + " has no guess (/guesses/1/r)");
  if (r.size() == 0) r = Eigen::VectorXd::Zero(problem.q.size());
  const NlgsOptions nlgs = nlgs_options(options);
  auto outcome = solve(problem, options, nlgs, r);
  NewtonResult newton;
  if (options.newton && outcome.residual.relative_to_one_plus_q > options.tolerance) {
    const auto start = std::chrono::steady_clock::now();
    newton = solve_by_newton(problem, NewtonOptions{options.tolerance, NewtonOptions{}.max_iterations}, r);
    outcome.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcome.residual = newton.residual;
    outcome.converged = newton.converged;
  }
  const char* criterion = options.criterion == Criterion::natural ? "natural" :
                          options.criterion == Criterion::quad    ? "quad"
                                                                  : "maxm";
  if (options.json) {
    nlohmann::ordered_json report = {{"file", options.path},
                                     {"contacts", problem.contacts},
                                     {"criterion", criterion},
                                     {"sweep_method", sweep_method_name(options.method)},
                                     {"subspace_every", effective_subspace_every(nlgs)},
                                     {"subspace_iterations", options.subspace_iterations},
                                     {"tolerance", options.tolerance},
                                     {"from_guess", options.from_guess},
                                     {"converged", outcome.converged},
                                     {"sweeps", outcome.sweeps},
                                     {"newton_iterations", newton.iterations},
                                     {"seconds", outcome.seconds},
                                     {"residual_over_q", outcome.residual.relative_to_q},
                                     {"residual_over_1pq", outcome.residual.relative_to_one_plus_q},
                                     {"residual_over_max", outcome.residual.relative_to_largest}};
    std::printf("%s\n", report.dump().c_str());
    return;
  }
  std::printf("%s: %d contacts, criterion %s, tolerance %g, from %s\n", options.path.c_str(), problem.contacts,
              criterion, options.tolerance, options.from_guess ? "the file's guess" : "r = 0");
  std::printf("%s after %d sweeps and %d Newton iterations in %.4f s\n", outcome.converged ? "converged" : "NOT converged",
              outcome.sweeps, newton.iterations, outcome.seconds);
  std::printf("natural-map residual: %.3e over |q|, %.3e over 1+|q|, %.3e over max(|q|,|r|,|u|)\n",
              outcome.residual.relative_to_q, outcome.residual.relative_to_one_plus_q,
              outcome.residual.relative_to_largest);
}

}  // namespace

void add_fclib_command(CLI::App& app) {
  auto options = std::make_shared<FclibOptions>();
  auto* command = app.add_subcommand("fclib-solve", "solve an fclib local frictional-contact problem (HDF5) with "
                                                    "the engine's NLGS and report the residuals");
  command->add_option("file", options->path, "fclib problem file (.hdf5)")->required()->check(CLI::ExistingFile);
  const std::map<std::string, Criterion> criteria{
      {"natural", Criterion::natural}, {"quad", Criterion::quad}, {"maxm", Criterion::maxm}};
  command
      ->add_option("--criterion", options->criterion,
                   "stopping test: natural (natural-map residual over 1+|q|, fclib's), or the engine's "
                   "sweep tests quad / maxm (LMGC90's)")
      ->transform(CLI::CheckedTransformer(criteria, CLI::ignore_case))
      ->capture_default_str();
  command->add_option("--tol", options->tolerance, "tolerance of the stopping test")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--max-sweeps", options->max_sweeps, "sweep cap")
      ->check(in_range(1, 100000000))
      ->capture_default_str();
  add_sweep_method_option(*command, options->method,
                          "gauss_seidel: Gauss-Seidel sweeps; nncg: the same sweeps combined by nonsmooth nonlinear "
                          "conjugate gradients (Silcowitz et al. 2010)");
  add_subspace_options(*command, options->subspace_every, options->subspace_iterations,
                       "with gauss_seidel, every this many sweeps one conjugate-gradient solve of the sticking "
                       "contacts, as the study's steps take them; 0: plain sweeps");
  command->add_flag("--from-guess", options->from_guess, "start from the file's first guess (/guesses/1/r), not r = 0");
  command->add_flag("--newton", options->newton,
                    "after the sweeps, a semismooth Newton on the natural map (sparse LU: small problems) until "
                    "--tol in fclib's measure, at most 50 iterations");
  command->add_flag("--json", options->json,
                    "print one JSON object: sweeps, seconds, residual_over_q, residual_over_1pq, residual_over_max");
  command->callback([options] { run_fclib(*options); });
}

}  // namespace polyshear::apps
