#include "shape/hull.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace polyshear {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

std::vector<Point> to_cgal(const std::vector<Vec3>& points) {
  std::vector<Point> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.emplace_back(p.x(), p.y(), p.z());
  return out;
}

// Exact predicates decide whether the points span a volume; convex_hull_3 would
// otherwise return a point, segment or flat polygon without complaint.
void require_full_dimension(const std::vector<Point>& points) {
  const bool all_finite = std::all_of(points.begin(), points.end(), [](const Point& x) {
    return std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z());
  });
  if (!all_finite) throw std::runtime_error("convex_hull: a point has a non-finite coordinate");
  if (points.size() < 4)
    throw std::runtime_error("convex_hull: need at least 4 points, got " + std::to_string(points.size()));
  const Point& p = points[0];
  const auto q = std::find_if(points.begin(), points.end(), [&](const Point& x) { return x != p; });
  if (q == points.end()) throw std::runtime_error("convex_hull: all points coincide");
  const auto r =
      std::find_if(points.begin(), points.end(), [&](const Point& x) { return !CGAL::collinear(p, *q, x); });
  if (r == points.end()) throw std::runtime_error("convex_hull: all points are collinear");
  const bool spans_volume = std::any_of(points.begin(), points.end(),
                                        [&](const Point& x) { return !CGAL::coplanar(p, *q, *r, x); });
  if (!spans_volume) throw std::runtime_error("convex_hull: all points are coplanar");
}

// Position of each point's first occurrence in the input, keyed by its exact
// coordinates (the hull's points are copies of input points).
std::map<std::array<double, 3>, int> first_occurrence(const std::vector<Vec3>& points) {
  std::map<std::array<double, 3>, int> index;
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    index.try_emplace({points[i].x(), points[i].y(), points[i].z()}, i);
  return index;
}

// convex_hull_3 orders its output by heap addresses, which vary from run to run;
// here vertices follow the input order and faces are sorted, each starting at its
// lowest vertex, so the result depends on the point set alone. Surface_mesh faces
// are counter-clockwise seen from outside; a face with more than three corners
// (not produced by convex_hull_3, but harmless) is split into a fan, valid because
// every hull face is convex.
ConvexPolyhedron to_polyhedron(const Mesh& mesh, const std::vector<Vec3>& input) {
  const std::map<std::array<double, 3>, int> input_index = first_occurrence(input);
  std::vector<std::pair<int, Mesh::Vertex_index>> by_input_order;
  for (const Mesh::Vertex_index v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    by_input_order.emplace_back(input_index.at({p.x(), p.y(), p.z()}), v);
  }
  std::sort(by_input_order.begin(), by_input_order.end());

  ConvexPolyhedron poly;
  std::unordered_map<std::size_t, int> index_of;
  for (const auto& [input_position, v] : by_input_order) {
    index_of[static_cast<std::size_t>(v)] = static_cast<int>(poly.vertices.size());
    poly.vertices.push_back(input[static_cast<std::size_t>(input_position)]);
  }
  for (const Mesh::Face_index f : mesh.faces()) {
    std::vector<int> corners;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      corners.push_back(index_of.at(static_cast<std::size_t>(v)));
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      std::array<int, 3> triangle{corners[0], corners[k], corners[k + 1]};
      std::rotate(triangle.begin(), std::min_element(triangle.begin(), triangle.end()), triangle.end());
      poly.faces.push_back(triangle);
    }
  }
  std::sort(poly.faces.begin(), poly.faces.end());
  poly.edges = edges_of(poly.faces);
  return poly;
}

// Number of distinct points, two points being the same when no coordinate differs
// by more than `tolerance`; a sweep along x after sorting compares x-neighbours only.
int count_distinct(std::vector<Vec3> points, double tolerance) {
  std::sort(points.begin(), points.end(), [](const Vec3& a, const Vec3& b) { return a.x() < b.x(); });
  std::vector<Vec3> kept;
  for (const Vec3& p : points) {
    bool duplicate = false;
    for (auto it = kept.rbegin(); it != kept.rend() && it->x() >= p.x() - tolerance; ++it) {
      if ((*it - p).lpNorm<Eigen::Infinity>() <= tolerance) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(p);
  }
  return static_cast<int>(kept.size());
}

bool matches_any(const Vec3& p, const std::vector<Vec3>& candidates, double tolerance) {
  return std::any_of(candidates.begin(), candidates.end(),
                     [&](const Vec3& c) { return (c - p).lpNorm<Eigen::Infinity>() <= tolerance; });
}

double bounding_box_diagonal(const std::vector<Vec3>& points) {
  Vec3 lo = points[0];
  Vec3 hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace

ConvexPolyhedron convex_hull(const std::vector<Vec3>& points) {
  const std::vector<Point> cgal_points = to_cgal(points);
  require_full_dimension(cgal_points);
  Mesh mesh;
  CGAL::convex_hull_3(cgal_points.begin(), cgal_points.end(), mesh);
  return to_polyhedron(mesh, points);
}

ConvexPolyhedron box_polyhedron(const Vec3& half) {
  std::vector<Vec3> corners;
  for (int corner = 0; corner < 8; ++corner)
    corners.push_back(Vec3(corner & 1 ? half.x() : -half.x(), corner & 2 ? half.y() : -half.y(),
                           corner & 4 ? half.z() : -half.z()));
  return convex_hull(corners);
}

ConvexPolyhedron hull_of_mesh_file(const std::string& path, int& points_inside) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("hull_of_mesh_file: no such file '" + path + "'");
  std::vector<Point> cgal_points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(path, cgal_points, polygons))
    throw std::runtime_error("hull_of_mesh_file: cannot read mesh file '" + path +
                             "' (unsupported extension or malformed; OFF, OBJ, STL and PLY are read)");
  if (cgal_points.empty()) throw std::runtime_error("hull_of_mesh_file: no points in '" + path + "'");

  std::vector<Vec3> points;
  points.reserve(cgal_points.size());
  for (const Point& p : cgal_points) points.emplace_back(p.x(), p.y(), p.z());

  ConvexPolyhedron hull;
  try {
    hull = convex_hull(points);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("hull_of_mesh_file: '" + path + "': " + e.what());
  }

  // a mesh stores shared corners once, but STL repeats them per facet: match with a
  // tolerance relative to the grain's size
  const double tolerance = 1e-9 * bounding_box_diagonal(points);
  std::vector<Vec3> not_on_hull;
  for (const Vec3& p : points)
    if (!matches_any(p, hull.vertices, tolerance)) not_on_hull.push_back(p);
  points_inside = count_distinct(std::move(not_on_hull), tolerance);
  return hull;
}

}  // namespace polyshear
