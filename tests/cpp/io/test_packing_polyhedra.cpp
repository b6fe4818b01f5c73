// Packing files holding polyhedra: self-contained (hulls stored), read back
// bit-identical, corrupt or mismatched data refused with a message naming it; the
// vertices and detected-contacts tables.
#include <gtest/gtest.h>

#include "scratch_directory.hpp"

#include <unistd.h>

#include "io/packing_file.hpp"
#include "io/particle_csv.hpp"
#include "protocol/detect.hpp"
#include "shape/generate.hpp"

namespace polyshear {
namespace {

namespace fs = std::filesystem;

class PackingPolyhedraTest : public testing::ScratchDirectoryTest {
 protected:

  static Packing deposit() {
    static const auto shapes = generate_library(12, 5, ShapeGeneratorParams{});
    DepositParams params;
    params.particles = 60;
    params.initial_solid_fraction = 0.08;
    params.seed = 9;
    Packing packing = deposit_polyhedra(params, shapes);
    // a state that is not the deposit's rest: velocities and spins to carry
    for (int b = 0; b < packing.particles; ++b) {
      packing.scene.state.velocity[std::size_t(b)] = Vec3(0.1 * b, -0.2, 1.0 / (b + 3));
      packing.scene.state.angular_velocity[std::size_t(b)] = Vec3(1.0 / (b + 7), 0.3, -2.0 * b);
    }
    return packing;
  }

  std::string error_reading(const Packing& packing) const {
    const auto path = directory / "bad.h5";
    write_packing(path, packing, {"deposit", 0, 0, "{}"}, {"test", "{}", 0});
    try {
      read_packing(path);
    } catch (const h5::Error& error) {
      return error.what();
    }
    return "";
  }

};

TEST_F(PackingPolyhedraTest, RoundTripIsBitIdenticalWithItsHulls) {
  const Packing packing = deposit();
  const auto path = directory / "packing.h5";
  write_packing(path, packing, {"deposit", 0.5, 7, "{}"}, {"test", "{}", 9});
  const Packing back = read_packing(path);
  ASSERT_EQ(back.particles, packing.particles);
  const auto &a = packing.scene, &b = back.scene;
  EXPECT_EQ(b.state.position, a.state.position);
  EXPECT_EQ(b.state.velocity, a.state.velocity);
  EXPECT_EQ(b.state.angular_velocity, a.state.angular_velocity);
  for (std::size_t k = 0; k < a.state.orientation.size(); ++k)
    EXPECT_EQ(b.state.orientation[k].coeffs(), a.state.orientation[k].coeffs()) << k;
  EXPECT_EQ(state_hash(b.state), state_hash(a.state));
  EXPECT_EQ(b.model.shape, a.model.shape);
  EXPECT_EQ(b.model.hull, a.model.hull);
  EXPECT_EQ(b.model.mass, a.model.mass);
  EXPECT_EQ(b.model.principal_inertia, a.model.principal_inertia);
  EXPECT_EQ(b.model.radius, a.model.radius);
  EXPECT_EQ(b.model.bounding_radius, a.model.bounding_radius);
  EXPECT_EQ(back.library_shape, packing.library_shape);
  EXPECT_EQ(back.hull_library_shape, packing.hull_library_shape);
  ASSERT_EQ(b.model.hulls.size(), a.model.hulls.size());
  for (std::size_t h = 0; h < a.model.hulls.size(); ++h) {
    const ContactHull &x = a.model.hulls[h], &y = b.model.hulls[h];
    EXPECT_EQ(y.vertices, x.vertices) << h;
    EXPECT_EQ(y.faces, x.faces) << h;
    EXPECT_EQ(y.face_normals, x.face_normals) << h;
    EXPECT_EQ(y.face_offsets, x.face_offsets) << h;
    EXPECT_EQ(y.edges, x.edges) << h;
    EXPECT_EQ(y.edge_faces, x.edge_faces) << h;
    EXPECT_EQ(y.bounding_radius, x.bounding_radius) << h;
    EXPECT_EQ(y.interior_point, x.interior_point) << h;
  }
  // written again, the same bytes
  const auto again = directory / "again.h5";
  write_packing(again, back, {"deposit", 0.5, 7, "{}"}, {"test", "{}", 9});
  const Packing twice = read_packing(again);
  EXPECT_EQ(state_hash(twice.scene.state), state_hash(a.state));
}

TEST_F(PackingPolyhedraTest, MismatchedOrCorruptDataIsRefusedNamingIt) {
  {
    Packing packing = deposit();
    packing.scene.model.mass[3] *= 1.01;
    const auto message = error_reading(packing);
    EXPECT_NE(message.find("particle 3"), std::string::npos) << message;
    EXPECT_NE(message.find("mass"), std::string::npos) << message;
  }
  {
    Packing packing = deposit();
    packing.scene.model.principal_inertia[5].x() *= 2;
    EXPECT_NE(error_reading(packing).find("particle 5"), std::string::npos);
  }
  {
    Packing packing = deposit();
    packing.scene.model.radius[2] *= 1.5;  // the stored diameter no longer the hull's size
    const auto message = error_reading(packing);
    EXPECT_NE(message.find("diameter"), std::string::npos) << message;
    EXPECT_NE(message.find("particle 2"), std::string::npos) << message;
  }
  {
    Packing packing = deposit();
    packing.scene.model.hull[4] = 999;
    const auto message = error_reading(packing);
    EXPECT_NE(message.find("hull 999"), std::string::npos) << message;
  }
  {
    Packing packing = deposit();
    packing.scene.model.hulls[0].faces[0][1] = 500;  // a face naming a vertex the hull lacks
    const auto message = error_reading(packing);
    EXPECT_NE(message.find("/hulls"), std::string::npos) << message;
    EXPECT_NE(message.find("face index 500"), std::string::npos) << message;
  }
}

TEST_F(PackingPolyhedraTest, VerticesTableIsWorldSpaceInFileOrder) {
  const Packing packing = deposit();
  const std::string csv = vertices_csv(packing, "# head\n");
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# head");
  std::getline(in, line);
  EXPECT_EQ(line, "particle,x,y,z");
  std::size_t rows = 0, expected = 0;
  for (int b = 0; b < packing.particles; ++b)
    expected += packing.scene.model.hulls[std::size_t(packing.scene.model.hull[std::size_t(b)])].vertices.size();
  int previous = -1;
  std::size_t vertex = 0;
  while (std::getline(in, line)) {
    int particle = 0;
    double x = 0, y = 0, z = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%lf,%lf,%lf", &particle, &x, &y, &z), 4) << line;
    vertex = particle == previous ? vertex + 1 : 0;
    ASSERT_GE(particle, previous);
    previous = particle;
    const auto b = std::size_t(particle);
    const auto& hull = packing.scene.model.hulls[std::size_t(packing.scene.model.hull[b])];
    const Vec3 expected_point =
        packing.scene.state.orientation[b].toRotationMatrix() * hull.vertices[vertex] + packing.scene.state.position[b];
    EXPECT_TRUE(Vec3(x, y, z).isApprox(expected_point, 1e-15)) << line;
    EXPECT_LE((Vec3(x, y, z) - packing.scene.state.position[b]).norm(), packing.scene.model.radius[b] * (1 + 1e-12));
    ++rows;
  }
  EXPECT_EQ(rows, expected);
  EXPECT_THROW(vertices_csv(Packing{}, ""), std::invalid_argument);
}

TEST_F(PackingPolyhedraTest, ParticlesTableCarriesTheLibraryShape) {
  const Packing packing = deposit();
  const std::string csv = particles_csv(packing, "");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "particle,shape,x,y,z,d,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz");
  const std::string second = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(second.substr(0, second.find(',', 2)), "0," + std::to_string(packing.library_shape[0]));
}

TEST_F(PackingPolyhedraTest, DetectedContactsTableNamesPairsTypesAndWalls) {
  Packing packing = deposit();
  // particle 0 pushed into the bottom wall: at least one contact with wall z- (-5)
  auto& state = packing.scene.state;
  state.position[0].z() = 0.3 * packing.scene.model.radius[0];
  const auto detected = detect_contacts(packing, -1);
  const std::string csv = detected_contacts_csv(packing, detected.points, "");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "pair,i,j,type,points,x,y,z,gap,nx,ny,nz");
  EXPECT_NE(csv.find(",-5,0,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace polyshear
