#pragma once
// Random irregular convex polyhedra standing in for the paper's scanned ballast.
#include <cstdint>
#include <vector>

#include "shape/polyhedron.hpp"

namespace polyshear {

struct ShapeGeneratorParams {
  int min_vertices = 8;
  int max_vertices = 37;
  double mean_vertices = 19.5;      // target library mean (paper: 20)
  double min_elongation = 0.6;      // b/a of the stretched ellipsoid the points lie on
  double max_elongation = 0.9;
  double min_flatness = 0.6;        // c/b
  double max_flatness = 0.9;
  double radial_jitter = 0.03;      // relative radial noise of the points
  double min_face_angle_deg = 4.0;  // sliver rule: every triangle's smallest angle
};

// Method, per shape i (its own random stream from (seed, i), so shape i does not
// depend on count or on the other shapes):
//   vertex count V = min + round((max - min) X), X ~ Beta with mean
//     (mean_vertices - min) / (max - min): skewed to few vertices;
//   elongation e and flatness f uniform in their ranges, a random rotation;
//   V directions spread on the unit sphere by dart throwing with a minimum angular
//     spacing, mapped to the ellipsoid of semi-axes (1, e, e f), radially jittered,
//     rotated and hulled;
//   the draw is kept when all V points are hull vertices (so F = 2V - 4) and every
//     face's smallest angle is >= min_face_angle_deg; otherwise the points are
//     drawn again from the same stream;
//   the hull is normalised (normalize_shape).
// The same (count, seed, params) gives the same library on every machine.
std::vector<LibraryShape> generate_library(int count, std::uint64_t seed,
                                           const ShapeGeneratorParams& params);

// How much work the quality rule cost.
struct GenerationStats {
  int shapes = 0;          // shapes kept
  int rejected_draws = 0;  // point sets thrown away by the quality rule
};

std::vector<LibraryShape> generate_library(int count, std::uint64_t seed,
                                           const ShapeGeneratorParams& params,
                                           GenerationStats& stats);

}  // namespace polyshear
