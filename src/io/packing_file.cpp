#include "io/packing_file.hpp"

#include <stdexcept>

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

}  // namespace

void write_packing_group(const h5::Group& root, const Packing& packing) {
  const auto& model = packing.scene.model;
  const auto& state = packing.scene.state;
  const auto& loading = packing.scene.loading;
  const auto n = static_cast<std::size_t>(packing.particles);

  auto particles = root.create_group("particles");
  particles.set_attribute("count", static_cast<std::int64_t>(n));
  particles.set_attribute("density", packing.density);
  std::vector<std::int32_t> kind(n), material(n);
  std::vector<double> diameter(n), mass(n), orientation;
  for (std::size_t b = 0; b < n; ++b) {
    if (model.shape[b] != ShapeKind::sphere) throw std::invalid_argument("packing file: only spheres are stored so far");
    kind[b] = 0;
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
  particles.write("position", flat(state.position, 0, n), {n, 3});
  particles.write("orientation", orientation, {n, 4});
  particles.write("velocity", flat(state.velocity, 0, n), {n, 3});
  particles.write("angular_velocity", flat(state.angular_velocity, 0, n), {n, 3});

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

  for (std::size_t b = 0; b < n; ++b) {
    if (kind[b] != 0) throw h5::Error(particles.where("shape") + ": only spheres (0) are supported so far");
    if (!(diameter[b] > 0)) throw h5::Error(particles.where("diameter") + ": must be > 0");
    if (material[b] < 0 || std::size_t(material[b]) >= m) throw h5::Error(particles.where("material") + ": unknown material");
    add_sphere(scene, row3(position, b), diameter[b] / 2, packing.density, material[b]);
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
                   const Provenance& provenance) {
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
