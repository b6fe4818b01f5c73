// The fclib reader and the engine's NLGS on the two real problems in shared/fclib.
#include <gtest/gtest.h>
#include <unistd.h>

#include "io/fclib_file.hpp"
#include "io/h5.hpp"
#include "solve/friction_contact.hpp"
#include "solve/newton.hpp"

namespace polyshear {
namespace {

namespace fs = std::filesystem;

const fs::path shared_fclib = fs::path(POLYSHEAR_SHARED_DIR) / "fclib";

FrictionContactResult solve_stored(const std::string& name, double tolerance, int max_sweeps) {
  auto problem = read_fclib_problem(shared_fclib / name);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(problem.q.size());
  NlgsOptions options;
  options.tolerance = tolerance;
  options.max_sweeps = max_sweeps;
  return solve_to_natural_map_residual(problem, options, r);
}

TEST(Fclib, LmgcPolyhedraBoxReaches1e6Within2000Sweeps) {
  auto problem = read_fclib_problem(shared_fclib / "LMGC_100_PR_PerioBox-i00361-60-03000.hdf5");
  EXPECT_EQ(problem.contacts, 60);
  auto result = solve_stored("LMGC_100_PR_PerioBox-i00361-60-03000.hdf5", 1e-6, 2000);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.residual.relative_to_one_plus_q, 1e-6);
  EXPECT_LE(result.sweeps, 2000);
}

TEST(Fclib, CapsulePileReaches1e4) {
  auto result = solve_stored("Capsules-i125-1213.hdf5", 1e-4, 2000);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.residual.relative_to_one_plus_q, 1e-4);
}

// Both shared problems from zero to a natural-map residual of 1e-8: NNCG and the
// subspace steps (every 10 sweeps, 10 products, the study's default) each take fewer
// than half Gauss-Seidel's sweeps (measured, box / capsules: Gauss-Seidel 815 / 2 302,
// NNCG 232 / 1 004, subspace steps 161 / 208).
TEST(Fclib, AcceleratedSweepsNeedFewerSweepsToTheSameResidual) {
  for (const char* name : {"LMGC_100_PR_PerioBox-i00361-60-03000.hdf5", "Capsules-i125-1213.hdf5"}) {
    const FrictionContactProblem problem = read_fclib_problem(shared_fclib / name);
    const auto sweeps_to_1e8 = [&](SweepMethod method, int subspace_every) {
      NlgsOptions options;
      options.method = method;
      options.subspace_every = subspace_every;
      options.tolerance = 1e-8;
      options.max_sweeps = 5000;
      Eigen::VectorXd r = Eigen::VectorXd::Zero(problem.q.size());
      const FrictionContactResult result = solve_to_natural_map_residual(problem, options, r);
      EXPECT_TRUE(result.converged) << name << " " << subspace_every;
      EXPECT_LE(result.residual.relative_to_one_plus_q, 1e-8) << name << " " << subspace_every;
      return result.sweeps;
    };
    const int plain = sweeps_to_1e8(SweepMethod::gauss_seidel, 0);
    EXPECT_LT(sweeps_to_1e8(SweepMethod::nncg, 0), plain / 2) << name;
    EXPECT_LT(sweeps_to_1e8(SweepMethod::gauss_seidel, study_subspace_every), plain / 2) << name;
  }
}

// A 2-contact problem written in each of fclib's three sparse storages must read
// back as the same matrix.
class FclibStorage : public ::testing::TestWithParam<int> {};

Eigen::SparseMatrix<double> small_matrix() {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(6, 6) * 2.0;
  dense(0, 3) = dense(3, 0) = 0.5;
  dense(1, 4) = dense(4, 1) = -0.25;
  return dense.sparseView();
}

void write_small_problem(const fs::path& path, int storage) {
  auto matrix = small_matrix();
  std::vector<std::int32_t> p, i;
  std::vector<double> x;
  if (storage >= 0) {  // triplets: i rows, p columns
    for (int column = 0; column < matrix.outerSize(); ++column)
      for (Eigen::SparseMatrix<double>::InnerIterator entry(matrix, column); entry; ++entry) {
        i.push_back(int(entry.row()));
        p.push_back(int(entry.col()));
        x.push_back(entry.value());
      }
  } else {
    Eigen::SparseMatrix<double> compressed = matrix;  // column major: CSC; symmetric, so also its CSR
    compressed.makeCompressed();
    p.assign(compressed.outerIndexPtr(), compressed.outerIndexPtr() + compressed.outerSize() + 1);
    i.assign(compressed.innerIndexPtr(), compressed.innerIndexPtr() + compressed.nonZeros());
    x.assign(compressed.valuePtr(), compressed.valuePtr() + compressed.nonZeros());
  }
  auto file = h5::File::create(path, "fclib-test");
  auto local = file.root().create_group("fclib_local");
  local.write("spacedim", std::vector<std::int32_t>{3}, {1});
  auto W = local.create_group("W");
  W.write("m", std::vector<std::int32_t>{6}, {1});
  W.write("n", std::vector<std::int32_t>{6}, {1});
  W.write("nz", std::vector<std::int32_t>{storage >= 0 ? int(x.size()) : storage}, {1});
  W.write("p", p, {p.size()});
  W.write("i", i, {i.size()});
  W.write("x", x, {x.size()});
  auto vectors = local.create_group("vectors");
  vectors.write("q", std::vector<double>{-1, 0.1, 0, -2, 0, 0.3}, {6});
  vectors.write("mu", std::vector<double>{0.5, 0.3}, {2});
  file.commit();
}

TEST_P(FclibStorage, ReadsTheSameMatrix) {
  auto path = fs::temp_directory_path() / ("polyshear-fclib-" + std::to_string(getpid()) + ".h5");
  write_small_problem(path, GetParam());
  auto problem = read_fclib_problem(path);
  fs::remove(path);
  EXPECT_EQ(problem.contacts, 2);
  EXPECT_TRUE(Eigen::MatrixXd(problem.W).isApprox(Eigen::MatrixXd(small_matrix())));
  EXPECT_EQ(problem.mu[1], 0.3);
}

INSTANTIATE_TEST_SUITE_P(Storages, FclibStorage, ::testing::Values(0, -1, -2),
                         [](const auto& case_info) { return case_info.param == 0 ? "triplet" : case_info.param == -1 ? "csc" : "csr"; });

// What write_fclib_problem stores, read_fclib_problem and read_fclib_guess give back;
// a file written without a guess has none, and a guess of another length is refused.
TEST(Fclib, WritesAProblemAndItsGuess) {
  auto path = fs::temp_directory_path() / ("polyshear-fclib-guess-" + std::to_string(getpid()) + ".h5");
  FrictionContactProblem problem;
  problem.contacts = 2;
  problem.W = small_matrix();
  problem.q = (Eigen::VectorXd(6) << -1, 0.1, 0, -2, 0, 0.3).finished();
  problem.mu = (Eigen::VectorXd(2) << 0.5, 0.3).finished();
  const Eigen::VectorXd guess = (Eigen::VectorXd(6) << 1, 0.2, -0.1, 2, 0, 0.5).finished();
  write_fclib_problem(path, problem, guess, Eigen::VectorXd());
  const FrictionContactProblem read = read_fclib_problem(path);
  EXPECT_TRUE(Eigen::MatrixXd(read.W).isApprox(Eigen::MatrixXd(problem.W)));
  EXPECT_EQ(read.q, problem.q);
  EXPECT_EQ(read.mu, problem.mu);
  EXPECT_EQ(read_fclib_guess(path, read), guess);
  FrictionContactProblem smaller = read;
  smaller.q.conservativeResize(3);
  EXPECT_THROW(read_fclib_guess(path, smaller), h5::Error);
  write_fclib_problem(path, problem, Eigen::VectorXd(), guess);
  EXPECT_EQ(read_fclib_guess(path, problem).size(), 0);
  fs::remove(path);
}

// The extremes table's friction-10 step (tests/data/fclib/README.md): from where
// 1 000 sweeps stopped, 10 000 more leave the natural-map residual above 1e-4 (the
// stagnation of docs/benchmarks.md), while Newton from the same impulses reaches
// 1e-10 within ten iterations (Siconos' NSN_AC takes 2 from there, 6 from r = 0).
TEST(Fclib, NewtonSolvesAStepTheSweepsStagnateOn) {
  const fs::path path = fs::path(POLYSHEAR_SOURCE_DIR) / "tests/data/fclib/friction10-capped-step.hdf5";
  const FrictionContactProblem problem = read_fclib_problem(path);
  const Eigen::VectorXd capped = read_fclib_guess(path, problem);
  ASSERT_EQ(capped.size(), problem.q.size());
  Eigen::VectorXd swept = capped;
  NlgsOptions sweeps;
  sweeps.tolerance = 1e-10;
  sweeps.max_sweeps = 10000;
  sweeps.subspace_every = 10;
  const FrictionContactResult more_sweeps = solve_to_natural_map_residual(problem, sweeps, swept);
  EXPECT_FALSE(more_sweeps.converged);
  EXPECT_GT(more_sweeps.residual.relative_to_one_plus_q, 1e-4);
  Eigen::VectorXd newton = capped;
  const NewtonResult result = solve_by_newton(problem, NewtonOptions{1e-10, 50}, newton);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.iterations, 10);
  EXPECT_LT(natural_map_residual(problem, newton).relative_to_one_plus_q, 1e-10);
}

TEST(Fclib, RefusesAFileWithoutAProblem) {
  auto path = fs::temp_directory_path() / ("polyshear-fclib-empty-" + std::to_string(getpid()) + ".h5");
  {
    auto file = h5::File::create(path, "fclib-test");
    file.commit();
  }
  try {
    read_fclib_problem(path);
    ADD_FAILURE() << "no error";
  } catch (const h5::Error& error) {
    EXPECT_NE(std::string(error.what()).find("not an fclib local problem"), std::string::npos) << error.what();
  }
  fs::remove(path);
}

}  // namespace
}  // namespace polyshear
