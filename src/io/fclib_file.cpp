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

}  // namespace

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

}  // namespace polyshear
