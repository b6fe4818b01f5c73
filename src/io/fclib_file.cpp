#include "io/fclib_file.hpp"

#include <vector>

#include "io/h5.hpp"

namespace polyshear {
namespace {

int scalar_int(const h5::Group& group, const std::string& name) {
  auto values = group.read_int32(name);
  if (values.size() != 1) throw h5::Error(group.where(name) + ": expected one integer");
  return values[0];
}

// fclib_matrix: m x n, nz >= 0 triplets (i rows, p columns, nz entries); nz = -1
// compressed columns (p[n+1], i rows); nz = -2 compressed rows (p[m+1], i columns).
Eigen::SparseMatrix<double> read_sparse(const h5::Group& group) {
  const int rows = scalar_int(group, "m");
  const int columns = scalar_int(group, "n");
  const int nz = scalar_int(group, "nz");
  auto p = group.read_int32("p");
  auto i = group.read_int32("i");
  auto x = group.read_doubles("x");
  std::vector<Eigen::Triplet<double>> entries;
  auto add = [&](long row, long column, double value) {
    if (row < 0 || row >= rows || column < 0 || column >= columns)
      throw h5::Error(group.where("i") + ": index out of range");
    entries.emplace_back(static_cast<int>(row), static_cast<int>(column), value);
  };
  if (nz >= 0) {
    if (p.size() < std::size_t(nz) || i.size() < std::size_t(nz) || x.size() < std::size_t(nz))
      throw h5::Error(group.where("x") + ": fewer entries than nz");
    for (int k = 0; k < nz; ++k) add(i[k], p[k], x[k]);
  } else if (nz == -1 || nz == -2) {
    const int outer = nz == -1 ? columns : rows;
    if (p.size() != std::size_t(outer + 1)) throw h5::Error(group.where("p") + ": wrong length for compressed storage");
    if (p.back() < 0 || std::size_t(p.back()) > i.size() || std::size_t(p.back()) > x.size())
      throw h5::Error(group.where("p") + ": offsets beyond the data");
    for (int o = 0; o < outer; ++o)
      for (int k = p[o]; k < p[o + 1]; ++k) nz == -1 ? add(i[k], o, x[k]) : add(o, i[k], x[k]);
  } else {
    throw h5::Error(group.where("nz") + ": unknown storage code " + std::to_string(nz));
  }
  Eigen::SparseMatrix<double> matrix(rows, columns);
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

void write_sparse(const h5::Group& group, const Eigen::SparseMatrix<double>& matrix) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> rows = matrix;
  rows.makeCompressed();
  const auto nonzeros = static_cast<std::int32_t>(rows.nonZeros());
  const std::vector<std::int32_t> offsets(rows.outerIndexPtr(), rows.outerIndexPtr() + rows.rows() + 1);
  const std::vector<std::int32_t> columns(rows.innerIndexPtr(), rows.innerIndexPtr() + nonzeros);
  const std::vector<double> values(rows.valuePtr(), rows.valuePtr() + nonzeros);
  group.write("m", std::vector<std::int32_t>{static_cast<std::int32_t>(rows.rows())}, {1});
  group.write("n", std::vector<std::int32_t>{static_cast<std::int32_t>(rows.cols())}, {1});
  group.write("nz", std::vector<std::int32_t>{-2}, {1});
  group.write("nzmax", std::vector<std::int32_t>{nonzeros}, {1});
  group.write("p", offsets, {offsets.size()});
  group.write("i", columns, {columns.size()});
  group.write("x", values, {values.size()});
}

void write_pair(const h5::Group& group, const FrictionContactProblem& problem, const Eigen::VectorXd& r) {
  const Eigen::VectorXd u = problem.W * r + problem.q;
  group.write("r", std::vector<double>(r.data(), r.data() + r.size()), {hsize_t(r.size())});
  group.write("u", std::vector<double>(u.data(), u.data() + u.size()), {hsize_t(u.size())});
}

}  // namespace

void write_fclib_problem(const std::filesystem::path& path, const FrictionContactProblem& problem,
                         const Eigen::VectorXd& guess, const Eigen::VectorXd& solution) {
  auto file = h5::File::create(path, "fclib");
  const auto root = file.root();
  const auto local = root.create_group("fclib_local");
  write_sparse(local.create_group("W"), problem.W);
  const auto vectors = local.create_group("vectors");
  vectors.write("q", std::vector<double>(problem.q.data(), problem.q.data() + problem.q.size()), {hsize_t(problem.q.size())});
  vectors.write("mu", std::vector<double>(problem.mu.data(), problem.mu.data() + problem.mu.size()),
                {hsize_t(problem.mu.size())});
  local.write("spacedim", std::vector<std::int32_t>{3}, {1});
  if (guess.size() > 0) {
    const auto guesses = root.create_group("guesses");
    guesses.write("number_of_guesses", std::vector<std::int32_t>{1}, {1});
    write_pair(guesses.create_group("1"), problem, guess);
  }
  if (solution.size() > 0) write_pair(root.create_group("solution"), problem, solution);
  file.commit();
}

FrictionContactProblem read_fclib_problem(const std::filesystem::path& path) {
  auto file = h5::File::open_foreign(path);
  auto root = file.root();
  if (!root.has("fclib_local")) throw h5::Error(path.string() + ": not an fclib local problem (no /fclib_local)");
  auto local = root.open_group("fclib_local");
  if (scalar_int(local, "spacedim") != 3) throw h5::Error(local.where("spacedim") + ": only 3-D problems are supported");
  FrictionContactProblem problem;
  problem.W = read_sparse(local.open_group("W"));
  auto vectors = local.open_group("vectors");
  auto q = vectors.read_doubles("q");
  auto mu = vectors.read_doubles("mu");
  problem.contacts = static_cast<int>(mu.size());
  if (q.size() != 3 * mu.size()) throw h5::Error(vectors.where("q") + ": length must be 3 x length of mu");
  if (problem.W.rows() != Eigen::Index(q.size()) || problem.W.cols() != Eigen::Index(q.size()))
    throw h5::Error(local.where("W") + ": must be square, of the size of q");
  problem.q = Eigen::Map<Eigen::VectorXd>(q.data(), Eigen::Index(q.size()));
  problem.mu = Eigen::Map<Eigen::VectorXd>(mu.data(), Eigen::Index(mu.size()));
  return problem;
}

Eigen::VectorXd read_fclib_guess(const std::filesystem::path& path, const FrictionContactProblem& problem) {
  auto file = h5::File::open_foreign(path);
  auto root = file.root();
  if (!root.has("guesses")) return {};
  auto guess = root.open_group("guesses").open_group("1");
  auto r = guess.read_doubles("r");
  if (Eigen::Index(r.size()) != problem.q.size()) throw h5::Error(guess.where("r") + ": length must be that of q");
  return Eigen::Map<Eigen::VectorXd>(r.data(), Eigen::Index(r.size()));
}

}  // namespace polyshear
