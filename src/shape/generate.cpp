#include "shape/generate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "math/random.hpp"
#include "shape/hull.hpp"

namespace polyshear {

namespace {

// Beta concentration a + b of the vertex-count draw: with the default mean this
// is Beta(2, 3), one hump at low V with a tail reaching max_vertices.
constexpr double kVertexCountConcentration = 5.0;

// Fraction of the sphere covered by the caps of half the minimum spacing; random
// sequential adsorption jams near 0.55, so 0.4 is reached without many stalls.
constexpr double kDirectionCoverage = 0.4;

// Darts thrown in a row without a placement before the spacing is relaxed.
constexpr int kDartsBeforeRelaxing = 200;
constexpr double kSpacingRelaxation = 0.9;

// Redraws of one shape's points before the parameters are declared unreachable.
constexpr int kMaxDrawsPerShape = 1000;

void validate(const ShapeGeneratorParams& p) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("generate_library: ") + what);
  };
  require(p.min_vertices >= 4, "min_vertices must be >= 4");
  require(p.max_vertices >= p.min_vertices, "max_vertices must be >= min_vertices");
  require(p.min_vertices == p.max_vertices ||
              (p.mean_vertices > p.min_vertices && p.mean_vertices < p.max_vertices),
          "mean_vertices must lie strictly between min_vertices and max_vertices");
  require(p.min_elongation > 0 && p.min_elongation <= p.max_elongation && p.max_elongation <= 1,
          "need 0 < min_elongation <= max_elongation <= 1");
  require(p.min_flatness > 0 && p.min_flatness <= p.max_flatness && p.max_flatness <= 1,
          "need 0 < min_flatness <= max_flatness <= 1");
  require(p.radial_jitter >= 0 && p.radial_jitter < 1, "radial_jitter must be in [0, 1)");
  require(p.min_face_angle_deg >= 0 && p.min_face_angle_deg < 60, "min_face_angle_deg must be in [0, 60)");
}

int draw_vertex_count(Rng& rng, const ShapeGeneratorParams& p) {
  if (p.min_vertices == p.max_vertices) return p.min_vertices;
  const double span = p.max_vertices - p.min_vertices;
  const double mean_fraction = (p.mean_vertices - p.min_vertices) / span;
  const double x =
      rng.beta(kVertexCountConcentration * mean_fraction, kVertexCountConcentration * (1 - mean_fraction));
  return p.min_vertices + static_cast<int>(std::lround(span * x));
}

// Uniform on the sphere: z uniform in [-1, 1] (Archimedes) and a uniform azimuth.
Vec3 random_direction(Rng& rng) {
  const double z = rng.uniform(-1, 1);
  const double azimuth = rng.uniform(0, 2 * std::numbers::pi);
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(azimuth), r * std::sin(azimuth), z};
}

// Uniform rotation from three uniforms (Shoemake 1992).
Quat random_rotation(Rng& rng) {
  const double u1 = rng.uniform01();
  const double a2 = 2 * std::numbers::pi * rng.uniform01();
  const double a3 = 2 * std::numbers::pi * rng.uniform01();
  const double s1 = std::sqrt(1 - u1);
  const double s2 = std::sqrt(u1);
  return Quat(s2 * std::cos(a3), s1 * std::sin(a2), s1 * std::cos(a2), s2 * std::sin(a3));
}

bool far_from_all(const Vec3& u, const std::vector<Vec3>& placed, double cos_spacing) {
  return std::none_of(placed.begin(), placed.end(), [&](const Vec3& w) { return u.dot(w) > cos_spacing; });
}

// Dart throwing: n directions pairwise at least `spacing` apart. Caps of angular
// radius spacing/2 cover n pi spacing^2 / 4 of the sphere's 4 pi, which fixes the
// spacing for the target coverage; it shrinks when darts keep missing.
std::vector<Vec3> spaced_directions(Rng& rng, int n) {
  double spacing = 4 * std::sqrt(kDirectionCoverage / n);
  std::vector<Vec3> placed;
  placed.reserve(static_cast<std::size_t>(n));
  int misses = 0;
  while (static_cast<int>(placed.size()) < n) {
    const Vec3 u = random_direction(rng);
    if (far_from_all(u, placed, std::cos(spacing))) {
      placed.push_back(u);
      misses = 0;
    } else if (++misses == kDartsBeforeRelaxing) {
      spacing *= kSpacingRelaxation;
      misses = 0;
    }
  }
  return placed;
}

struct ShapeDraw {
  int vertex_count;
  double elongation;
  double flatness;
  Quat rotation;
};

std::vector<Vec3> draw_points(Rng& rng, const ShapeDraw& draw, double radial_jitter) {
  std::vector<Vec3> points = spaced_directions(rng, draw.vertex_count);
  const Vec3 semi_axes(1, draw.elongation, draw.elongation * draw.flatness);
  for (Vec3& p : points) {
    const double jitter = 1 + radial_jitter * rng.uniform(-1, 1);
    p = draw.rotation * (jitter * p.cwiseProduct(semi_axes));
  }
  return points;
}

// Interior angle at corner a of triangle (a, b, c); atan2 stays accurate for
// angles near 0 where acos of a dot product would not.
double corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a;
  const Vec3 v = c - a;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double smallest_face_angle(const ConvexPolyhedron& poly) {
  double smallest = std::numbers::pi;
  for (const auto& f : poly.faces) {
    const Vec3& a = poly.vertices[f[0]];
    const Vec3& b = poly.vertices[f[1]];
    const Vec3& c = poly.vertices[f[2]];
    smallest = std::min({smallest, corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)});
  }
  return smallest;
}

bool meets_quality_rule(const ConvexPolyhedron& hull, int vertex_count, double min_face_angle_deg) {
  return static_cast<int>(hull.vertices.size()) == vertex_count &&
         smallest_face_angle(hull) >= min_face_angle_deg * std::numbers::pi / 180;
}

LibraryShape generate_shape(std::uint64_t seed, int index, const ShapeGeneratorParams& p,
                            int& rejected_draws) {
  Rng rng = Rng::for_item(seed, static_cast<std::uint64_t>(index));
  ShapeDraw draw;
  draw.vertex_count = draw_vertex_count(rng, p);
  draw.elongation = rng.uniform(p.min_elongation, p.max_elongation);
  draw.flatness = rng.uniform(p.min_flatness, p.max_flatness);
  draw.rotation = random_rotation(rng);
  for (int attempt = 0; attempt < kMaxDrawsPerShape; ++attempt) {
    const ConvexPolyhedron hull = convex_hull(draw_points(rng, draw, p.radial_jitter));
    if (meets_quality_rule(hull, draw.vertex_count, p.min_face_angle_deg)) return normalize_shape(hull);
    ++rejected_draws;
  }
  throw std::runtime_error("generate_library: shape " + std::to_string(index) + " failed the quality rule " +
                           std::to_string(kMaxDrawsPerShape) +
                           " times; lower min_face_angle_deg or radial_jitter");
}

}  // namespace

std::vector<LibraryShape> generate_library(int count, std::uint64_t seed, const ShapeGeneratorParams& params,
                                           GenerationStats& stats) {
  validate(params);
  if (count < 0) throw std::invalid_argument("generate_library: count must be >= 0");
  stats = GenerationStats{};
  std::vector<LibraryShape> library;
  library.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) library.push_back(generate_shape(seed, i, params, stats.rejected_draws));
  stats.shapes = count;
  return library;
}

std::vector<LibraryShape> generate_library(int count, std::uint64_t seed,
                                           const ShapeGeneratorParams& params) {
  GenerationStats stats;
  return generate_library(count, seed, params, stats);
}

}  // namespace polyshear
