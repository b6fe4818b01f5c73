// polyshear export-vtk: the snapshots of a shear file, or the state of any packing
// file (deposit, compression, checkpoint), as ParaView files; binary (zlib-compressed,
// appended) by default, --ascii for text.
//
//   DIR/particles_NNN.vtp  polyhedra as their triangular faces (world coordinates,
//                          cell array `particle`), spheres as vertex cells at their
//                          centres; every point carries its particle's `particle`,
//                          `radius`, `diameter`, `shape` (library shape, -1 a sphere),
//                          `velocity` (m/s), `spin` (angular velocity, rad/s) and
//                          `orientation` (unit quaternion w, x, y, z)
//   DIR/forces_NNN.vtp     one line per force-bearing particle pair between the two
//                          centres (points = every particle centre, point array
//                          `particle`); cell arrays `fn` (radial force f·ℓ/|ℓ| of the
//                          pair's summed points, N), `ft` (|f − f_n n|, N), `class`
//                          (1 simple, 2 double, 3 triple), `points` (contact points
//                          of the pair), `i`, `j`, `strong` (1 where f_n > ⟨f_n⟩),
//                          `force` (the pair's force on j, world, N); a shear's
//                          snapshots only (a packing file stores no contacts)
//   DIR/box_NNN.vtp        the 12 edges of the box of walls
//   DIR/particles.pvd, forces.pvd, box.pvd   the time-series indexes (timestep = the
//                          snapshot's vertical strain ΔH/H0, or its time with --time;
//                          a packing file's one state: its stage's time)
// Pairs are grouped as `polyshear analyze` groups them: the points of a pair are
// adjacent, forces summed; pairs without a normal impulse are left out; wall contacts
// are not drawn. Every file is written atomically.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "analyze/vtk.hpp"
#include "apps/commands.hpp"
#include "io/shear_file.hpp"
#include "protocol/measure.hpp"

namespace polyshear::apps {
namespace {

namespace vtk = analyze::vtk;

struct VtkOptions {
  std::string input;
  std::string directory;
  bool time_axis = false;
  bool ascii = false;
  std::vector<int> only;  // snapshot indices; empty: all
};

// The per-particle arrays every point of a particle carries.
struct ParticleArrays {
  std::vector<double> particle, radius, diameter, shape, velocity, spin, orientation;

  void add(const Packing& packing, int body) {
    const auto k = std::size_t(body);
    const auto& state = packing.scene.state;
    const double r = packing.scene.model.radius[k];
    const Quat& q = state.orientation[k];
    particle.push_back(body);
    radius.push_back(r);
    diameter.push_back(2 * r);
    shape.push_back(k < packing.library_shape.size() ? packing.library_shape[k] : -1);
    velocity.insert(velocity.end(), {state.velocity[k].x(), state.velocity[k].y(), state.velocity[k].z()});
    const Vec3& omega = state.angular_velocity[k];
    spin.insert(spin.end(), {omega.x(), omega.y(), omega.z()});
    orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
  }

  std::vector<vtk::DataArray> arrays() const {
    return {{"particle", 1, particle, true}, {"radius", 1, radius, false},   {"diameter", 1, diameter, false},
            {"shape", 1, shape, true},       {"velocity", 3, velocity, false}, {"spin", 3, spin, false},
            {"orientation", 4, orientation, false}};
  }
};

vtk::PolyData particles_of(const Packing& packing) {
  const auto& model = packing.scene.model;
  const auto& state = packing.scene.state;
  vtk::PolyData data;
  ParticleArrays per_point;
  std::vector<double> face_particle;
  for (int b = 0; b < packing.particles; ++b) {
    const auto k = std::size_t(b);
    if (model.shape[k] == ShapeKind::polyhedron) {
      const int h = model.hull[k];
      if (h < 0 || std::size_t(h) >= model.hulls.size())
        throw std::runtime_error("particle " + std::to_string(b) + " is a polyhedron without a hull");
      const auto& hull = model.hulls[std::size_t(h)];
      const int first = int(data.points.size());
      const Mat3 rotation = state.orientation[k].toRotationMatrix();
      for (const Vec3& v : hull.vertices) {
        data.points.push_back(rotation * v + state.position[k]);
        per_point.add(packing, b);
      }
      for (const auto& face : hull.faces) {
        data.polygons.push_back({first + face[0], first + face[1], first + face[2]});
        face_particle.push_back(b);
      }
    } else {
      data.vertices.push_back(int(data.points.size()));
      data.points.push_back(state.position[k]);
      per_point.add(packing, b);
    }
  }
  // cell order: vertices (spheres), then polygons (faces)
  std::vector<double> cell_particle;
  for (const int v : data.vertices) cell_particle.push_back(per_point.particle[std::size_t(v)]);
  cell_particle.insert(cell_particle.end(), face_particle.begin(), face_particle.end());
  data.point_data = per_point.arrays();
  data.cell_data = {{"particle", 1, cell_particle, true}};
  return data;
}

vtk::PolyData forces_of(const Packing& packing, const ContactSnapshot& contacts) {
  const auto& position = packing.scene.state.position;
  const int particles = packing.particles;
  vtk::PolyData data;
  std::vector<double> ids;
  for (int b = 0; b < particles; ++b) {
    data.points.push_back(position[std::size_t(b)]);
    ids.push_back(b);
  }
  std::vector<double> fn, ft, type, points, first_body, second_body, force_vector;
  for (const SnapshotPair& pair : snapshot_pairs(contacts)) {
    const int a = pair.body_a, b = pair.body_b;
    const Vec3& force = pair.force;
    if (a >= 0 && b >= 0 && pair.normal_impulse > 0) {
      const Vec3 branch = position[std::size_t(b)] - position[std::size_t(a)];
      const Vec3 n = branch.normalized();
      const double normal = force.dot(n);
      data.lines.push_back({a, b});
      fn.push_back(normal);
      ft.push_back((force - normal * n).norm());
      type.push_back(pair.type);
      points.push_back(double(pair.points()));
      first_body.push_back(a);
      second_body.push_back(b);
      force_vector.insert(force_vector.end(), {force.x(), force.y(), force.z()});
    }
  }
  double mean = 0;
  for (const double f : fn) mean += f;
  mean = fn.empty() ? 0 : mean / double(fn.size());
  std::vector<double> strong;
  for (const double f : fn) strong.push_back(f > mean ? 1 : 0);
  data.point_data = {{"particle", 1, ids, true}};
  data.cell_data = {{"fn", 1, fn, false},       {"ft", 1, ft, false},         {"class", 1, type, true},
                    {"points", 1, points, true}, {"i", 1, first_body, true},   {"j", 1, second_body, true},
                    {"strong", 1, strong, true}, {"force", 3, force_vector, false}};
  return data;
}

vtk::PolyData box_of_walls(const Packing& packing) {
  const Box box = box_of(packing);
  vtk::PolyData data;
  for (int corner = 0; corner < 8; ++corner)
    data.points.emplace_back(corner & 1 ? box.hi.x() : box.lo.x(), corner & 2 ? box.hi.y() : box.lo.y(),
                             corner & 4 ? box.hi.z() : box.lo.z());
  for (int corner = 0; corner < 8; ++corner)
    for (const int bit : {1, 2, 4})
      if (!(corner & bit)) data.lines.push_back({corner, corner | bit});
  return data;
}

std::string numbered(const char* stem, std::size_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%03zu.vtp", stem, index);
  return name;
}

// The exported states: the chosen snapshots of a shear file, or a packing file's one.
struct ExportedState {
  std::size_t index = 0;  // the NNN of the file names
  double time = 0;        // the .pvd timestep
  Packing packing;
  std::optional<ContactSnapshot> contacts;  // none for a packing file
};

std::vector<ExportedState> shear_states(const VtkOptions& options) {
  auto shear = read_shear(options.input);  // the states are moved out of it
  auto& snapshots = shear.record.snapshots;
  if (snapshots.empty()) throw std::runtime_error(options.input + ": holds no snapshot to export");
  std::vector<std::size_t> chosen;
  for (const int k : options.only) {
    const long index = k < 0 ? long(snapshots.size()) + k : k;
    if (index < 0 || index >= long(snapshots.size()))
      throw std::runtime_error(options.input + ": no snapshot " + std::to_string(k) + " (the file holds " +
                               std::to_string(snapshots.size()) + ")");
    chosen.push_back(std::size_t(index));
  }
  if (options.only.empty())
    for (std::size_t k = 0; k < snapshots.size(); ++k) chosen.push_back(k);
  std::vector<ExportedState> states;
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const std::size_t k = chosen[c];
    Snapshot& snapshot = snapshots[k];
    const double time = options.time_axis ? snapshot.time : snapshot.vertical_strain;
    // a snapshot named again later is copied, else moved
    if (std::find(chosen.begin() + long(c) + 1, chosen.end(), k) != chosen.end())
      states.push_back({k, time, snapshot.packing, snapshot.contacts});
    else
      states.push_back({k, time, std::move(snapshot.packing), std::move(snapshot.contacts)});
  }
  return states;
}

std::vector<ExportedState> packing_states(const VtkOptions& options) {
  if (!options.only.empty())
    throw std::runtime_error(options.input + " is a packing file, one state without snapshots: drop --snapshot");
  PackingStage stage;
  Packing packing = read_packing(options.input, &stage);
  return {{0, stage.time, std::move(packing), std::nullopt}};
}

void run_vtk(const VtkOptions& options) {
  const std::string kind = h5::File::open_any(options.input).kind();
  if (kind != "shear" && kind != "packing")
    throw std::runtime_error(options.input + " is a '" + kind + "' file: export-vtk reads a shear or a packing file");
  const auto states = kind == "shear" ? shear_states(options) : packing_states(options);
  const auto encoding = options.ascii ? vtk::Encoding::ascii : vtk::Encoding::compressed;
  const std::filesystem::path directory(options.directory);
  std::filesystem::create_directories(directory);
  std::vector<vtk::CollectionEntry> particles, forces, box;
  for (const ExportedState& state : states) {
    const auto write = [&](const char* stem, const vtk::PolyData& data, std::vector<vtk::CollectionEntry>& series) {
      h5::write_text_atomically(directory / numbered(stem, state.index), vtk::polydata_file(data, encoding));
      series.push_back({state.time, numbered(stem, state.index), 0});
    };
    write("particles", particles_of(state.packing), particles);
    write("box", box_of_walls(state.packing), box);
    if (state.contacts) write("forces", forces_of(state.packing, *state.contacts), forces);
  }
  h5::write_text_atomically(directory / "particles.pvd", vtk::collection_xml(particles));
  h5::write_text_atomically(directory / "box.pvd", vtk::collection_xml(box));
  if (!forces.empty()) h5::write_text_atomically(directory / "forces.pvd", vtk::collection_xml(forces));
  spdlog::info("exported {} state{} of {} to {} (particles.pvd, {}box.pvd)", states.size(),
               states.size() == 1 ? "" : "s", options.input, options.directory, forces.empty() ? "" : "forces.pvd, ");
}

}  // namespace

void add_vtk_command(CLI::App& app) {
  auto options = std::make_shared<VtkOptions>();
  auto* command = app.add_subcommand(
      "export-vtk",
      "the snapshots of a shear file, or the state of a packing file (deposit, compression, checkpoint), as "
      "ParaView files (.vtp + .pvd): particles with velocity, spin, orientation, size and shape; force chains by "
      "class (snapshots); the box. Binary (zlib-compressed) unless --ascii");
  command->add_option("input", options->input, "shear or packing file (HDF5)")->required()->check(CLI::ExistingFile);
  command->add_option("--out", options->directory, "output directory")->required();
  command->add_option("--snapshot", options->only, "snapshot indices to export (negative from the end); default all");
  command->add_flag("--ascii", options->ascii, "write the .vtp as text (about 3-5x larger) instead of compressed binary");
  command->add_flag("--time", options->time_axis,
                    "index the .pvd by simulated time (s) instead of the vertical strain dH/H0");
  command->callback([options] { run_vtk(*options); });
}

}  // namespace polyshear::apps
