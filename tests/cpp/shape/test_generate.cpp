#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <numbers>

#include "shape/generate.hpp"

namespace polyshear {
namespace {

constexpr int kLibrarySize = 1000;
constexpr std::uint64_t kSeed = 1;

// One 1000-shape library for the whole suite, generated once.
class Library : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto start = std::chrono::steady_clock::now();
    library_ =
        new std::vector<LibraryShape>(generate_library(kLibrarySize, kSeed, ShapeGeneratorParams{}, stats_));
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  static void TearDownTestSuite() {
    delete library_;
    library_ = nullptr;
  }
  static const std::vector<LibraryShape>& library() { return *library_; }

  static std::vector<LibraryShape>* library_;
  static GenerationStats stats_;
  static double seconds_;
};

std::vector<LibraryShape>* Library::library_ = nullptr;
GenerationStats Library::stats_;
double Library::seconds_ = 0;

TEST_F(Library, MeetsCountAndMeanTargets) {
  double vertex_sum = 0;
  double face_sum = 0;
  double elongation_sum = 0;
  double flatness_sum = 0;
  for (const LibraryShape& s : library()) {
    const int v = static_cast<int>(s.poly.vertices.size());
    const int f = static_cast<int>(s.poly.faces.size());
    EXPECT_GE(v, 8);
    EXPECT_LE(v, 37);
    EXPECT_GE(f, 12);
    EXPECT_LE(f, 70);
    vertex_sum += v;
    face_sum += f;
    elongation_sum += s.elongation;
    flatness_sum += s.flatness;
  }
  ASSERT_EQ(library().size(), static_cast<std::size_t>(kLibrarySize));
  const double n = kLibrarySize;
  EXPECT_NEAR(vertex_sum / n, 20.0, 1.5);
  EXPECT_NEAR(face_sum / n, 35.0, 3.0);
  EXPECT_GT(elongation_sum / n, 0.6);
  EXPECT_LT(elongation_sum / n, 0.85);
  EXPECT_GT(flatness_sum / n, 0.6);
  EXPECT_LT(flatness_sum / n, 0.85);
  EXPECT_EQ(stats_.shapes, kLibrarySize);
  std::cout << "[library] " << kLibrarySize << " shapes, seed " << kSeed << ": mean V " << vertex_sum / n
            << ", mean F " << face_sum / n << ", mean elongation " << elongation_sum / n << ", mean flatness "
            << flatness_sum / n << ", rejected draws " << stats_.rejected_draws << ", " << seconds_ << " s\n";
}

TEST_F(Library, FacesAreConvexOutwardTriangles) {
  for (std::size_t i = 0; i < library().size(); ++i) {
    const ConvexPolyhedron& poly = library()[i].poly;
    const int v = static_cast<int>(poly.vertices.size());
    const int e = static_cast<int>(poly.edges.size());
    const int f = static_cast<int>(poly.faces.size());
    ASSERT_EQ(v - e + f, 2) << "shape " << i;
    ASSERT_EQ(f, 2 * v - 4) << "shape " << i;
    const Vec3 centroid = mass_properties(poly).centroid;
    for (const auto& face : poly.faces) {
      const Vec3& a = poly.vertices[face[0]];
      const Vec3 normal = (poly.vertices[face[1]] - a).cross(poly.vertices[face[2]] - a).normalized();
      ASSERT_GT(normal.dot(a - centroid), 0.0) << "shape " << i;
      for (const Vec3& p : poly.vertices) ASSERT_LE(normal.dot(p - a), 1e-12) << "shape " << i;
    }
  }
}

double smallest_angle_deg(const ConvexPolyhedron& poly) {
  double smallest = 180;
  for (const auto& face : poly.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = poly.vertices[face[k]];
      const Vec3 u = (poly.vertices[face[(k + 1) % 3]] - a).normalized();
      const Vec3 w = (poly.vertices[face[(k + 2) % 3]] - a).normalized();
      smallest = std::min(smallest, std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180 / std::numbers::pi);
    }
  return smallest;
}

TEST_F(Library, ShapesAreNormalizedWithoutSlivers) {
  const double min_angle = ShapeGeneratorParams{}.min_face_angle_deg;
  for (std::size_t i = 0; i < library().size(); ++i) {
    const LibraryShape& s = library()[i];
    double max_radius = 0;
    for (const Vec3& p : s.poly.vertices) max_radius = std::max(max_radius, p.norm());
    ASSERT_NEAR(2 * max_radius, 1.0, 1e-12) << "shape " << i;
    ASSERT_LT(mass_properties(s.poly).centroid.norm(), 1e-12) << "shape " << i;
    ASSERT_LE(s.principal_moments[0], s.principal_moments[1]) << "shape " << i;
    ASSERT_LE(s.principal_moments[1], s.principal_moments[2]) << "shape " << i;
    ASSERT_NEAR(s.frame.determinant(), 1.0, 1e-12) << "shape " << i;
    ASSERT_GE(smallest_angle_deg(s.poly), min_angle - 1e-9) << "shape " << i;
  }
}

bool same_vertices_bitwise(const std::vector<LibraryShape>& a, const std::vector<LibraryShape>& b,
                           std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto& va = a[i].poly.vertices;
    const auto& vb = b[i].poly.vertices;
    if (va.size() != vb.size() || std::memcmp(va.data(), vb.data(), va.size() * sizeof(Vec3)) != 0)
      return false;
  }
  return true;
}

TEST_F(Library, DeterministicPerSeedAndIndex) {
  constexpr int kPrefix = 50;
  const std::vector<LibraryShape> again = generate_library(kPrefix, kSeed, ShapeGeneratorParams{});
  // shape i depends on (seed, i) only: a shorter run reproduces the prefix bit for bit
  EXPECT_TRUE(same_vertices_bitwise(again, library(), kPrefix));
  EXPECT_TRUE(
      same_vertices_bitwise(again, generate_library(kPrefix, kSeed, ShapeGeneratorParams{}), kPrefix));
  const std::vector<LibraryShape> other = generate_library(kPrefix, kSeed + 1, ShapeGeneratorParams{});
  for (int i = 0; i < kPrefix; ++i)
    EXPECT_FALSE(same_vertices_bitwise({other[i]}, {again[i]}, 1)) << "shape " << i;
}

// With the defaults the dart-throwing spacing keeps every angle well above 4 degrees,
// so the rule's redraw path is exercised with a stricter angle.
TEST_F(Library, StricterAngleRuleRedrawsPointsOnly) {
  constexpr int kShapes = 200;
  ShapeGeneratorParams strict;
  strict.min_face_angle_deg = 15;
  GenerationStats stats;
  const std::vector<LibraryShape> shapes = generate_library(kShapes, kSeed, strict, stats);
  EXPECT_GT(stats.rejected_draws, 0);
  for (int i = 0; i < kShapes; ++i) {
    EXPECT_GE(smallest_angle_deg(shapes[i].poly), 15 - 1e-9) << "shape " << i;
    // a redraw keeps the shape's vertex count, so the count distribution is unbiased
    EXPECT_EQ(shapes[i].poly.vertices.size(), library()[i].poly.vertices.size()) << "shape " << i;
  }
}

TEST(GenerateLibrary, UnreachableQualityRuleThrows) {
  ShapeGeneratorParams p;
  p.min_face_angle_deg = 55;
  EXPECT_THROW(generate_library(1, 1, p), std::runtime_error);
}

TEST(GenerateLibrary, RejectsInvalidParameters) {
  auto expect_invalid = [](auto change) {
    ShapeGeneratorParams p;
    change(p);
    EXPECT_THROW(generate_library(1, 1, p), std::invalid_argument);
  };
  expect_invalid([](ShapeGeneratorParams& p) { p.min_vertices = 3; });
  expect_invalid([](ShapeGeneratorParams& p) { p.max_vertices = 6; });
  expect_invalid([](ShapeGeneratorParams& p) { p.mean_vertices = 40; });
  expect_invalid([](ShapeGeneratorParams& p) { p.max_elongation = 1.2; });
  expect_invalid([](ShapeGeneratorParams& p) { p.min_flatness = 0; });
  expect_invalid([](ShapeGeneratorParams& p) { p.radial_jitter = -0.1; });
  expect_invalid([](ShapeGeneratorParams& p) { p.min_face_angle_deg = 60; });
  EXPECT_THROW(generate_library(-1, 1, ShapeGeneratorParams{}), std::invalid_argument);
}

TEST(GenerateLibrary, FixedVertexCount) {
  ShapeGeneratorParams p;
  p.min_vertices = p.max_vertices = 12;
  for (const LibraryShape& s : generate_library(20, 3, p)) EXPECT_EQ(s.poly.vertices.size(), 12u);
}

}  // namespace
}  // namespace polyshear
