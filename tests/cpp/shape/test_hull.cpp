#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "shape/hull.hpp"
#include "solids.hpp"

namespace polyshear {
namespace {

// Every face is a plane of support with the solid behind it: all vertices on its
// inner side, normal pointing away from the centroid.
void expect_outward_convex(const ConvexPolyhedron& poly) {
  const MassProperties props = mass_properties(poly);
  for (const auto& f : poly.faces) {
    const Vec3& a = poly.vertices[f[0]];
    const Vec3 n = (poly.vertices[f[1]] - a).cross(poly.vertices[f[2]] - a).normalized();
    EXPECT_GT(n.dot(a - props.centroid), 0.0);
    for (const Vec3& v : poly.vertices) EXPECT_LE(n.dot(v - a), 1e-12);
  }
  const int v = static_cast<int>(poly.vertices.size());
  const int e = static_cast<int>(poly.edges.size());
  const int f = static_cast<int>(poly.faces.size());
  EXPECT_EQ(v - e + f, 2);
  EXPECT_EQ(poly.edges, edges_of(poly.faces));
}

TEST(ConvexHull, CubeWithInteriorPointsKeepsCorners) {
  std::vector<Vec3> points = test::box_corners(1, 1, 1);
  points.emplace_back(0.5, 0.5, 0.5);
  points.emplace_back(0.2, 0.7, 0.4);
  points.emplace_back(0, 0, 0);  // duplicate corner
  const ConvexPolyhedron hull = convex_hull(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.faces.size(), 12u);
  EXPECT_EQ(hull.edges.size(), 18u);
  expect_outward_convex(hull);
}

TEST(ConvexHull, OctahedronIsOutward) { expect_outward_convex(convex_hull(test::regular_octahedron())); }

TEST(ConvexHull, VerticesFollowInputOrder) {
  std::vector<Vec3> points = test::regular_octahedron();
  points.insert(points.begin() + 2, Vec3(0.1, 0.2, 0.3));  // interior, dropped
  const ConvexPolyhedron hull = convex_hull(points);
  std::vector<Vec3> corners = test::regular_octahedron();
  EXPECT_EQ(hull.vertices, corners);
}

// CGAL's output order depends on heap addresses; ours must not
TEST(ConvexHull, RepeatedCallsAgree) {
  std::vector<Vec3> points;
  for (int i = 0; i < 40; ++i)
    points.emplace_back(std::sin(1.3 * i), std::cos(2.1 * i), std::sin(0.7 * i + 1));
  const ConvexPolyhedron first = convex_hull(points);
  std::vector<std::vector<double>> heap_churn;
  for (int round = 0; round < 20; ++round) {
    heap_churn.emplace_back(static_cast<std::size_t>(17 * round + 3));
    const ConvexPolyhedron again = convex_hull(points);
    EXPECT_EQ(again.vertices, first.vertices);
    EXPECT_EQ(again.faces, first.faces);
  }
}

TEST(ConvexHull, RejectsDegenerateInput) {
  auto expect_message = [](const std::vector<Vec3>& points, const std::string& word) {
    try {
      convex_hull(points);
      ADD_FAILURE() << "no exception for degenerate input (" << word << ")";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "at least 4");
  expect_message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}}, "non-finite");
  expect_message({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}, "coincide");
  expect_message({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {-1, -1, -1}}, "collinear");
  std::vector<Vec3> grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) grid.emplace_back(i, j, 0.5 * i - 0.25 * j);  // a tilted plane
  expect_message(grid, "coplanar");
}

// Writes mesh files into a fresh directory removed after each test.
class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("polyshear_test_shape_" + std::string(info->name()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  std::filesystem::path dir_;
};

// the unit cube as quads, shared corners stored once
const char* const kCubeOff = R"(OFF
8 6 0
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 1 2 6 5
4 2 3 7 6
4 3 0 4 7
)";

// the unit cube with its top dented down to a ninth vertex at height 0.7
const char* const kDentedCubeObj = R"(# dented cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
v 0.5 0.5 0.7
f 1 4 3 2
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
f 5 6 9
f 6 7 9
f 7 8 9
f 8 5 9
)";

std::string stl_facet(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  std::string text = "facet normal " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " +
                     std::to_string(n.z()) + "\n outer loop\n";
  for (const Vec3* p : {&a, &b, &c})
    text += "  vertex " + std::to_string(p->x()) + " " + std::to_string(p->y()) + " " +
            std::to_string(p->z()) + "\n";
  return text + " endloop\nendfacet\n";
}

// ASCII STL repeats every corner in each facet: a tetrahedron (0,0,0), e_x, e_y, e_z
// dented on its slanted face by a point at its centre pushed towards the origin
std::string dented_tetrahedron_stl() {
  const Vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1), dent(0.25, 0.25, 0.25);
  return "solid dented\n" + stl_facet(o, y, x) + stl_facet(o, x, z) + stl_facet(o, z, y) +
         stl_facet(x, y, dent) + stl_facet(y, z, dent) + stl_facet(z, x, dent) + "endsolid dented\n";
}

const char* const kOctahedronPly = R"(ply
format ascii 1.0
element vertex 6
property float x
property float y
property float z
element face 8
property list uchar int vertex_indices
end_header
1 0 0
-1 0 0
0 1 0
0 -1 0
0 0 1
0 0 -1
3 0 2 4
3 2 1 4
3 1 3 4
3 3 0 4
3 2 0 5
3 1 2 5
3 3 1 5
3 0 3 5
)";

TEST_F(MeshFiles, ConvexOffCube) {
  int inside = -1;
  const ConvexPolyhedron hull = hull_of_mesh_file(write("cube.off", kCubeOff), inside);
  EXPECT_EQ(inside, 0);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_NEAR(mass_properties(hull).volume, 1.0, 1e-12);
  expect_outward_convex(hull);
}

TEST_F(MeshFiles, NonConvexObjCountsInnerPoint) {
  int inside = -1;
  const ConvexPolyhedron hull = hull_of_mesh_file(write("dented.obj", kDentedCubeObj), inside);
  EXPECT_EQ(inside, 1);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_NEAR(mass_properties(hull).volume, 1.0, 1e-12);
}

TEST_F(MeshFiles, NonConvexStlMergesRepeatedCorners) {
  int inside = -1;
  const ConvexPolyhedron hull = hull_of_mesh_file(write("dented.STL", dented_tetrahedron_stl()), inside);
  EXPECT_EQ(inside, 1);
  EXPECT_EQ(hull.vertices.size(), 4u);
  EXPECT_NEAR(mass_properties(hull).volume, 1.0 / 6.0, 1e-12);
}

TEST_F(MeshFiles, ConvexPlyOctahedron) {
  int inside = -1;
  const ConvexPolyhedron hull = hull_of_mesh_file(write("octahedron.ply", kOctahedronPly), inside);
  EXPECT_EQ(inside, 0);
  EXPECT_EQ(hull.vertices.size(), 6u);
  EXPECT_NEAR(mass_properties(hull).volume, 4.0 / 3.0, 1e-12);
}

void expect_error_naming(const std::string& path, const std::string& word) {
  int inside = 0;
  try {
    hull_of_mesh_file(path, inside);
    ADD_FAILURE() << "no exception for " << path;
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(word), std::string::npos) << message;
  }
}

TEST_F(MeshFiles, MissingFileNamesThePath) {
  expect_error_naming((dir_ / "absent.off").string(), "no such file");
}

TEST_F(MeshFiles, GarbageFileNamesThePath) {
  expect_error_naming(write("garbage.off", "this is not a mesh\n\x01\x02 12 x y\n"), "cannot read");
  expect_error_naming(write("garbage.ply", "ply\nnonsense\n"), "cannot read");
  expect_error_naming(write("grain.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"), "cannot read");
}

TEST_F(MeshFiles, EmptyMeshNamesThePath) {
  expect_error_naming(write("empty.off", "OFF\n0 0 0\n"), "no points");
}

TEST_F(MeshFiles, FlatMeshNamesThePath) {
  expect_error_naming(write("square.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"), "coplanar");
}

}  // namespace
}  // namespace polyshear
