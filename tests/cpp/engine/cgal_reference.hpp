#pragma once
// Reference for the polyhedron narrow phase: the Minkowski difference K = A - B =
// hull{a_i - b_j}, hulled by CGAL (exact predicates). The pair overlaps iff the
// origin is inside K; then the penetration depth is the smallest distance from the
// origin to a facet plane of K (outward facet normal m: moving b by depth along m
// separates them), else the distance is the origin's distance to K's surface.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "math/types.hpp"

namespace polyshear::reference {

struct MinkowskiFacet {
  Vec3 normal;    // outward, unit (from the facet's own triangle)
  double offset;  // normal . x on the facet: the origin's distance to its plane (> 0: origin inside)
};

struct MinkowskiResult {
  bool overlapping = false;
  double depth = 0;     // overlapping: min facet offset
  double distance = 0;  // separated: distance of the origin to K
  std::vector<MinkowskiFacet> facets;
};

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
inline Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

inline MinkowskiResult minkowski_reference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  std::vector<Point> points;
  points.reserve(a.size() * b.size());
  for (const Vec3& p : a)
    for (const Vec3& q : b) {
      const Vec3 d = p - q;
      points.emplace_back(d.x(), d.y(), d.z());
    }
  Mesh mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  MinkowskiResult result;
  double min_offset = std::numeric_limits<double>::infinity();
  double min_distance = std::numeric_limits<double>::infinity();
  for (const Mesh::Face_index f : mesh.faces()) {
    Vec3 corner[3];
    int k = 0;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      const Point& p = mesh.point(v);
      corner[k++] = Vec3(p.x(), p.y(), p.z());
    }
    const Vec3 normal = (corner[1] - corner[0]).cross(corner[2] - corner[0]).normalized();
    const double offset = normal.dot((corner[0] + corner[1] + corner[2]) / 3);
    result.facets.push_back({normal, offset});
    min_offset = std::min(min_offset, offset);
    min_distance = std::min(min_distance, closest_on_triangle(Vec3::Zero(), corner[0], corner[1], corner[2]).norm());
  }
  result.overlapping = min_offset > 0;
  result.depth = result.overlapping ? min_offset : 0;
  result.distance = result.overlapping ? 0 : min_distance;
  return result;
}

}  // namespace polyshear::reference
