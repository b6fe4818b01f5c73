#include "io/packing_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shape/polyhedron.hpp"

namespace polyshear {
namespace {

constexpr std::int64_t format_version = 1;

std::vector<double> flat(const std::vector<Vec3>& vectors, std::size_t first, std::size_t count) {
  std::vector<double> values;
  values.reserve(3 * count);
  for (std::size_t k = first; k < first + count; ++k) values.insert(values.end(), vectors[k].data(), vectors[k].data() + 3);
  return values;
}

Vec3 row3(const std::vector<double>& values, std::size_t row) {
  return Vec3(values[3 * row], values[3 * row + 1], values[3 * row + 2]);
}

std::vector<double> read_rows(const h5::Group& group, const std::string& name, std::size_t rows, std::size_t columns) {
  auto values = group.read_doubles(name);
  if (values.size() != rows * columns)
    throw h5::Error(group.where(name) + ": expected " + std::to_string(rows) + " x " + std::to_string(columns) +
                    " values, found " + std::to_string(values.size()));
  return values;
}

void check_finite(const h5::Group& group, const std::string& name, const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) throw h5::Error(group.where(name) + ": holds a NaN or infinite value");
}

// Particle shape codes of /particles/shape.
constexpr std::int32_t sphere_code = 0;
constexpr std::int32_t polyhedron_code = 1;

// /hulls: every hull's body-frame triangles in metres (make_contact_hull at scale 1
// rebuilds it exactly) and the library shape it came from.
void write_hulls(const h5::Group& root, const Packing& packing) {
  const auto& model_hulls = packing.scene.model.hulls;
  const auto h = model_hulls.size();
  auto hulls = root.create_group("hulls");
  hulls.set_attribute("count", static_cast<std::int64_t>(h));
  std::vector<std::int64_t> vertex_offset{0}, face_offset{0};
  std::vector<double> vertices;
  std::vector<std::int32_t> faces, library_shape;
  for (std::size_t k = 0; k < h; ++k) {
    const ContactHull& hull = model_hulls[k];
    for (const Vec3& v : hull.vertices) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
    for (const auto& face : hull.faces) faces.insert(faces.end(), {face[0], face[1], face[2]});
    vertex_offset.push_back(vertex_offset.back() + static_cast<std::int64_t>(hull.vertices.size()));
    face_offset.push_back(face_offset.back() + static_cast<std::int64_t>(hull.faces.size()));
    library_shape.push_back(k < packing.hull_library_shape.size() ? packing.hull_library_shape[k] : -1);
  }
  hulls.write("vertex_offset", vertex_offset, {h + 1});
  hulls.write("vertices", vertices, {hsize_t(vertex_offset.back()), 3});
  hulls.write("face_offset", face_offset, {h + 1});
  hulls.write("faces", faces, {hsize_t(face_offset.back()), 3});
  hulls.write("library_shape", library_shape, {h});
}

// One hull as stored in /hulls.
struct HullSource {
  int library_shape = -1;
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
};

std::vector<std::int64_t> read_offsets(const h5::Group& group, const std::string& name, std::size_t items,
                                       std::size_t rows) {
  auto offset = group.read_int64(name);
  if (offset.size() != items + 1)
    throw h5::Error(group.where(name) + ": expected " + std::to_string(items + 1) + " offsets, found " +
                    std::to_string(offset.size()));
  if (offset.front() != 0 || std::uint64_t(offset.back()) != rows)
    throw h5::Error(group.where(name) + ": must run from 0 to " + std::to_string(rows));
  for (std::size_t k = 0; k < items; ++k)
    if (offset[k + 1] < offset[k]) throw h5::Error(group.where(name) + ": offsets must not decrease");
  return offset;
}

// The hulls of a packing file, or none when the file has no /hulls (spheres only,
// as written before polyhedra).
std::vector<HullSource> read_hulls(const h5::Group& root) {
  std::vector<HullSource> sources;
  if (!root.has("hulls")) return sources;
  auto hulls = root.open_group("hulls");
  const auto count = hulls.int_attribute("count");
  if (count < 0) throw h5::Error(hulls.where("count") + ": must be >= 0");
  const auto h = static_cast<std::size_t>(count);
  std::vector<hsize_t> vertex_shape, face_shape;
  auto vertices = hulls.read_doubles("vertices", &vertex_shape);
  auto faces = hulls.read_int32("faces", &face_shape);
  if (vertices.size() % 3 != 0 || (!vertices.empty() && (vertex_shape.size() != 2 || vertex_shape[1] != 3)))
    throw h5::Error(hulls.where("vertices") + ": expected [V, 3] values");
  if (faces.size() % 3 != 0 || (!faces.empty() && (face_shape.size() != 2 || face_shape[1] != 3)))
    throw h5::Error(hulls.where("faces") + ": expected [F, 3] indices");
  check_finite(hulls, "vertices", vertices);
  const auto vertex_offset = read_offsets(hulls, "vertex_offset", h, vertices.size() / 3);
  const auto face_offset = read_offsets(hulls, "face_offset", h, faces.size() / 3);
  auto library_shape = hulls.read_int32("library_shape");
  if (library_shape.size() != h) throw h5::Error(hulls.where("library_shape") + ": one entry per hull expected");
  sources.resize(h);
  for (std::size_t k = 0; k < h; ++k) {
    HullSource& source = sources[k];
    source.library_shape = library_shape[k];
    if (source.library_shape < -1) throw h5::Error(hulls.where("library_shape") + ": must be >= -1");
    for (auto v = vertex_offset[k]; v < vertex_offset[k + 1]; ++v) source.vertices.push_back(row3(vertices, std::size_t(v)));
    const auto vertex_count = static_cast<int>(source.vertices.size());
    for (auto f = face_offset[k]; f < face_offset[k + 1]; ++f) {
      const auto row = 3 * std::size_t(f);
      std::array<int, 3> face{faces[row], faces[row + 1], faces[row + 2]};
      for (int index : face)
        if (index < 0 || index >= vertex_count)
          throw h5::Error(hulls.where("faces") + ": hull " + std::to_string(k) + " has a face index " +
                          std::to_string(index) + " outside its " + std::to_string(vertex_count) + " vertices");
      source.faces.push_back(face);
    }
    if (source.vertices.size() < 4 || source.faces.size() < 4)
      throw h5::Error(hulls.where("vertex_offset") + ": hull " + std::to_string(k) +
                      " needs at least 4 vertices and 4 faces");
  }
  return sources;
}

double max_radius(const std::vector<Vec3>& vertices) {
  double r = 0;
  for (const Vec3& v : vertices) r = std::max(r, v.norm());
  return r;
}

}  // namespace

void write_packing_group(const h5::Group& root, const Packing& packing) {
  const auto& model = packing.scene.model;
  const auto& state = packing.scene.state;
  const auto& loading = packing.scene.loading;
  const auto n = static_cast<std::size_t>(packing.particles);

  auto particles = root.create_group("particles");
  particles.set_attribute("count", static_cast<std::int64_t>(n));
  particles.set_attribute("density", packing.density);
  std::vector<std::int32_t> kind(n), material(n), hull(n);
  std::vector<double> diameter(n), mass(n), orientation;
  std::vector<Vec3> inertia(n);
  for (std::size_t b = 0; b < n; ++b) {
    if (model.shape[b] == ShapeKind::sphere) {
      kind[b] = sphere_code;
      hull[b] = -1;
    } else if (model.shape[b] == ShapeKind::polyhedron) {
      kind[b] = polyhedron_code;
      hull[b] = model.hull[b];
    } else {
      throw std::invalid_argument("packing file: particle " + std::to_string(b) + " is neither a sphere nor a polyhedron");
    }
    inertia[b] = model.principal_inertia[b];
    material[b] = model.material[b];
    diameter[b] = 2 * model.radius[b];
    mass[b] = model.mass[b];
    const Quat& q = state.orientation[b];
    orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  particles.write("shape", kind, {n});
  particles.write("material", material, {n});
  particles.write("diameter", diameter, {n});
  particles.write("mass", mass, {n});
  particles.write("principal_inertia", flat(inertia, 0, n), {n, 3});
  particles.write("hull", hull, {n});
  particles.write("position", flat(state.position, 0, n), {n, 3});
  particles.write("orientation", orientation, {n, 4});
  particles.write("velocity", flat(state.velocity, 0, n), {n, 3});
  particles.write("angular_velocity", flat(state.angular_velocity, 0, n), {n, 3});

  write_hulls(root, packing);

  auto walls = root.create_group("walls");
  std::vector<double> wall_mass, drive_value;
  std::vector<std::int32_t> drive, wall_material;
  std::vector<Vec3> wall_position, wall_normal, wall_velocity;
  for (int wall : packing.walls) {
    const auto w = std::size_t(wall);
    wall_position.push_back(state.position[w]);
    wall_normal.push_back(model.normal[w]);
    wall_velocity.push_back(state.velocity[w]);
    wall_mass.push_back(model.mass[w]);
    wall_material.push_back(model.material[w]);
    drive.push_back(static_cast<std::int32_t>(loading.drive[w]));
    drive_value.push_back(loading.drive_value[w]);
  }
  walls.write("position", flat(wall_position, 0, 6), {6, 3});
  walls.write("normal", flat(wall_normal, 0, 6), {6, 3});
  walls.write("velocity", flat(wall_velocity, 0, 6), {6, 3});
  walls.write("mass", wall_mass, {6});
  walls.write("material", wall_material, {6});
  walls.write("drive", drive, {6});
  walls.write("drive_value", drive_value, {6});

  const auto& laws = packing.scene.materials;
  auto materials = root.create_group("materials");
  const auto m = static_cast<hsize_t>(laws.count);
  materials.set_attribute("count", static_cast<std::int64_t>(m));
  materials.write("friction", laws.friction, {m, m});
  materials.write("restitution", laws.restitution, {m, m});
}

Packing read_packing_group(const h5::Group& root) {
  auto particles = root.open_group("particles");
  const auto n = static_cast<std::size_t>(particles.int_attribute("count"));
  Packing packing;
  packing.density = particles.double_attribute("density");
  if (!(packing.density > 0)) throw h5::Error(particles.where("density") + ": must be > 0");
  auto kind = particles.read_int32("shape");
  auto material = particles.read_int32("material");
  auto diameter = read_rows(particles, "diameter", n, 1);
  auto position = read_rows(particles, "position", n, 3);
  auto orientation = read_rows(particles, "orientation", n, 4);
  auto velocity = read_rows(particles, "velocity", n, 3);
  auto angular_velocity = read_rows(particles, "angular_velocity", n, 3);
  for (const auto* name : {"position", "orientation", "velocity", "angular_velocity"})
    check_finite(particles, name, read_rows(particles, name, n, std::string(name) == "orientation" ? 4 : 3));
  if (kind.size() != n || material.size() != n) throw h5::Error(particles.where("shape") + ": one entry per particle expected");

  auto materials = root.open_group("materials");
  const auto m = static_cast<std::size_t>(materials.int_attribute("count"));
  auto friction = read_rows(materials, "friction", m, m);
  auto restitution = read_rows(materials, "restitution", m, m);
  Scene& scene = packing.scene;
  for (std::size_t k = 0; k < m; ++k) add_material(scene);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = a; b < m; ++b) set_contact_law(scene, int(a), int(b), friction[a * m + b], restitution[a * m + b]);

  // polyhedra: their hulls (body frame, metres), their hull ids, stored masses
  const auto hull_sources = read_hulls(root);
  const bool any_polyhedron = std::any_of(kind.begin(), kind.end(), [](std::int32_t k) { return k == polyhedron_code; });
  std::vector<std::int32_t> hull;
  std::vector<double> mass, inertia;
  if (any_polyhedron) {
    if (hull_sources.empty())
      throw h5::Error(root.where("hulls") + ": the file holds polyhedra (/particles/shape 1) but no hulls");
    hull = particles.read_int32("hull");
    if (hull.size() != n) throw h5::Error(particles.where("hull") + ": one entry per particle expected");
    mass = read_rows(particles, "mass", n, 1);
    inertia = read_rows(particles, "principal_inertia", n, 3);
    check_finite(particles, "mass", mass);
    check_finite(particles, "principal_inertia", inertia);
  }
  // each hull's exact mass properties per unit density, to check the stored masses
  std::vector<MassProperties> hull_mass(hull_sources.size());
  std::vector<bool> hull_checked(hull_sources.size(), false);
  for (std::size_t k = 0; k < hull_sources.size(); ++k) {
    const HullSource& source = hull_sources[k];
    try {
      add_hull(scene, make_contact_hull(source.vertices, source.faces, 1.0));
    } catch (const std::invalid_argument& error) {
      throw h5::Error(root.where("hulls") + ": hull " + std::to_string(k) + " is not a valid polyhedron: " + error.what());
    }
    packing.hull_library_shape.push_back(source.library_shape);
  }

  packing.library_shape.assign(n, -1);
  for (std::size_t b = 0; b < n; ++b) {
    if (!(diameter[b] > 0)) throw h5::Error(particles.where("diameter") + ": must be > 0");
    if (material[b] < 0 || std::size_t(material[b]) >= m) throw h5::Error(particles.where("material") + ": unknown material");
    if (kind[b] == sphere_code) {
      add_sphere(scene, row3(position, b), diameter[b] / 2, packing.density, material[b]);
    } else if (kind[b] == polyhedron_code) {
      const int h = hull[b];
      const std::string which = "particle " + std::to_string(b);
      if (h < 0 || std::size_t(h) >= hull_sources.size())
        throw h5::Error(particles.where("hull") + ": " + which + " names hull " + std::to_string(h) + " of " +
                        std::to_string(hull_sources.size()));
      const HullSource& source = hull_sources[std::size_t(h)];
      const double size = 2 * max_radius(source.vertices);
      if (std::abs(size - diameter[b]) > 1e-9 * diameter[b])
        throw h5::Error(particles.where("diameter") + ": " + which + " has d = " + std::to_string(diameter[b]) +
                        " m but its hull " + std::to_string(h) + " has size " + std::to_string(size) + " m");
      auto& exact = hull_mass[std::size_t(h)];
      if (!hull_checked[std::size_t(h)]) {
        exact = mass_properties(ConvexPolyhedron{source.vertices, source.faces, {}});
        hull_checked[std::size_t(h)] = true;
        if (!(exact.volume > 0) || exact.centroid.norm() > 1e-6 * size)
          throw h5::Error(root.where("hulls") + ": hull " + std::to_string(h) +
                          " is not a solid centred on its centroid (volume " + std::to_string(exact.volume) +
                          " m^3, centroid off by " + std::to_string(exact.centroid.norm()) + " m)");
      }
      const Vec3 moments = row3(inertia, b);
      const Vec3 expected_moments = packing.density * exact.inertia.diagonal();
      const double expected_mass = packing.density * exact.volume;
      if (std::abs(mass[b] - expected_mass) > 1e-6 * expected_mass ||
          (moments - expected_moments).norm() > 1e-6 * expected_moments.norm())
        throw h5::Error(particles.where("mass") + ": " + which + " has mass " + std::to_string(mass[b]) +
                        " kg and principal inertia that do not match its hull " + std::to_string(h) +
                        " at density " + std::to_string(packing.density) + " (expected mass " +
                        std::to_string(expected_mass) + " kg)");
      add_polyhedron(scene, h, row3(position, b), Quat::Identity(), mass[b], moments, material[b]);
      packing.library_shape[b] = source.library_shape;
    } else {
      throw h5::Error(particles.where("shape") + ": particle " + std::to_string(b) + " has shape code " +
                      std::to_string(kind[b]) + " (0 sphere, 1 polyhedron)");
    }
    scene.state.orientation[b] = Quat(orientation[4 * b], orientation[4 * b + 1], orientation[4 * b + 2], orientation[4 * b + 3]);
    scene.state.velocity[b] = row3(velocity, b);
    scene.state.angular_velocity[b] = row3(angular_velocity, b);
  }
  packing.particles = static_cast<int>(n);

  auto walls = root.open_group("walls");
  auto wall_position = read_rows(walls, "position", 6, 3);
  auto wall_velocity = read_rows(walls, "velocity", 6, 3);
  auto wall_mass = read_rows(walls, "mass", 6, 1);
  auto wall_material = walls.read_int32("material");
  auto drive = walls.read_int32("drive");
  auto drive_value = read_rows(walls, "drive_value", 6, 1);
  check_finite(walls, "position", wall_position);
  if (drive.size() != 6 || wall_material.size() != 6) throw h5::Error(walls.where("drive") + ": six walls expected");
  const Vec3 lo(wall_position[0], wall_position[7], wall_position[14]);
  const Vec3 hi(wall_position[3], wall_position[10], wall_position[17]);
  if (!(hi.array() > lo.array()).all()) throw h5::Error(walls.where("position") + ": the walls do not enclose a box");
  if (wall_material[0] < 0 || std::size_t(wall_material[0]) >= m) throw h5::Error(walls.where("material") + ": unknown material");
  packing.walls = add_box_walls(scene, lo, hi, wall_mass[0], wall_material[0]);
  for (std::size_t k = 0; k < 6; ++k) {
    const auto w = std::size_t(packing.walls[k]);
    scene.state.position[w] = row3(wall_position, k);
    scene.state.velocity[w] = row3(wall_velocity, k);
    scene.model.mass[w] = wall_mass[k];
    if (drive[k] < 0 || drive[k] > static_cast<int>(Drive::stress) || drive[k] == static_cast<int>(Drive::free))
      throw h5::Error(walls.where("drive") + ": unknown drive code " + std::to_string(drive[k]));
    set_drive(scene, int(w), static_cast<Drive>(drive[k]), drive_value[k]);
    scene.state.velocity[w] = row3(wall_velocity, k);
  }
  return packing;
}

void write_packing(const std::filesystem::path& path, const Packing& packing, const PackingStage& stage,
                   const Provenance& provenance, const std::function<void(const h5::Group&)>& more) {
  auto file = h5::File::create(path, "packing");
  auto root = file.root();
  root.set_attribute("format_version", format_version);
  write_provenance(root, provenance);
  auto stage_group = root.create_group("stage");
  stage_group.set_attribute("name", stage.name);
  stage_group.set_attribute("time", stage.time);
  stage_group.set_attribute("steps", static_cast<std::int64_t>(stage.steps));
  stage_group.set_attribute("report", stage.report.empty() ? std::string("{}") : stage.report);
  write_packing_group(root, packing);
  if (more) more(root);
  file.commit();
}

Packing read_packing(const std::filesystem::path& path, PackingStage* stage) {
  auto file = h5::File::open(path, "packing");
  auto root = file.root();
  if (stage) {
    auto group = root.open_group("stage");
    stage->name = group.string_attribute("name");
    stage->time = group.double_attribute("time");
    stage->steps = group.int_attribute("steps");
    stage->report = group.string_attribute("report");
  }
  return read_packing_group(root);
}

}  // namespace polyshear
