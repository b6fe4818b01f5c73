#pragma once
// Convex hulls (CGAL) of point sets: the single entry point from points to a
// ConvexPolyhedron, used by the generator and by mesh import.
#include <string>
#include <vector>

#include "shape/polyhedron.hpp"

namespace polyshear {

// Triangulated, outward-oriented hull; throws std::runtime_error when the points
// span no volume.
ConvexPolyhedron convex_hull(const std::vector<Vec3>& points);

// The box [-half, half], centred at the origin along the axes (its principal frame).
ConvexPolyhedron box_polyhedron(const Vec3& half);

// Reads one grain from a mesh file (OFF, OBJ, STL, PLY) and returns the convex hull
// of its vertices. `points_inside` is set to the number of input vertices that are
// not hull vertices (0 when the input was convex). Throws on unreadable files.
ConvexPolyhedron hull_of_mesh_file(const std::string& path, int& points_inside);

}  // namespace polyshear
