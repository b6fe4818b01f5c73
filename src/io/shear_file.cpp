#include "io/shear_file.hpp"

#include "io/run_memory.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace polyshear {
namespace {

constexpr std::int64_t format_version = 1;

template <class Get>
std::vector<double> column(const std::vector<SeriesRow>& rows, Get get) {
  std::vector<double> values;
  values.reserve(rows.size());
  for (const auto& row : rows) values.push_back(get(row));
  return values;
}

// Series columns: name, getter, setter. One table so that writing and reading
// cannot drift apart.
struct ScalarColumn {
  const char* name;
  double (*get)(const SeriesRow&);
  void (*set)(SeriesRow&, double);
};

#define POLYSHEAR_COLUMN(field) \
  ScalarColumn { #field, [](const SeriesRow& r) { return double(r.field); }, [](SeriesRow& r, double v) { r.field = decltype(r.field)(v); } }
const ScalarColumn scalar_columns[] = {
    POLYSHEAR_COLUMN(time),   POLYSHEAR_COLUMN(step),           POLYSHEAR_COLUMN(eps1),
    POLYSHEAR_COLUMN(eps2),   POLYSHEAR_COLUMN(eps3),           POLYSHEAR_COLUMN(epsp),
    POLYSHEAR_COLUMN(epsq),   POLYSHEAR_COLUMN(p),              POLYSHEAR_COLUMN(q),
    POLYSHEAR_COLUMN(z),      POLYSHEAR_COLUMN(kinetic_energy), POLYSHEAR_COLUMN(sweeps),
    POLYSHEAR_COLUMN(residual), POLYSHEAR_COLUMN(inertial_number), POLYSHEAR_COLUMN(largest_overlap),
    POLYSHEAR_COLUMN(vertical_strain), POLYSHEAR_COLUMN(natural_residual),
};
// columns a file may lack because it was written before they existed: read as NaN
bool added_later(const char* name) { return std::string(name) == "natural_residual"; }
#undef POLYSHEAR_COLUMN

void write_series(const h5::Group& root, const std::vector<SeriesRow>& rows) {
  auto group = root.create_group("series");
  const auto n = static_cast<hsize_t>(rows.size());
  group.set_attribute("rows", static_cast<std::int64_t>(n));
  for (const auto& c : scalar_columns) group.write(c.name, column(rows, c.get), {n});
  std::vector<double> extent, wall_force, wall_stress, stress;
  for (const auto& row : rows) {
    extent.insert(extent.end(), row.extent.data(), row.extent.data() + 3);
    wall_force.insert(wall_force.end(), row.wall_force.begin(), row.wall_force.end());
    wall_stress.insert(wall_stress.end(), row.wall_stress.begin(), row.wall_stress.end());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) stress.push_back(row.stress(i, j));
  }
  group.write("extent", extent, {n, 3});
  group.write("wall_force", wall_force, {n, 6});
  group.write("wall_stress", wall_stress, {n, 6});
  group.write("stress", stress, {n, 3, 3});
}

std::vector<SeriesRow> read_series(const h5::Group& root) {
  auto group = root.open_group("series");
  const auto n = static_cast<std::size_t>(group.int_attribute("rows"));
  std::vector<SeriesRow> rows(n);
  for (const auto& c : scalar_columns) {
    if (added_later(c.name) && !group.has(c.name)) {
      for (auto& row : rows) c.set(row, std::nan(""));
      continue;
    }
    auto values = group.read_doubles(c.name);
    if (values.size() != n) throw h5::Error(group.where(c.name) + ": one value per row expected");
    for (std::size_t k = 0; k < n; ++k) c.set(rows[k], values[k]);
  }
  auto extent = group.read_doubles("extent");
  auto wall_force = group.read_doubles("wall_force");
  auto wall_stress = group.read_doubles("wall_stress");
  auto stress = group.read_doubles("stress");
  if (extent.size() != 3 * n || wall_force.size() != 6 * n || wall_stress.size() != 6 * n || stress.size() != 9 * n)
    throw h5::Error(group.where("stress") + ": series tables of unequal length");
  for (std::size_t k = 0; k < n; ++k) {
    rows[k].extent = Vec3(extent[3 * k], extent[3 * k + 1], extent[3 * k + 2]);
    for (std::size_t w = 0; w < 6; ++w) {
      rows[k].wall_force[w] = wall_force[6 * k + w];
      rows[k].wall_stress[w] = wall_stress[6 * k + w];
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rows[k].stress(i, j) = stress[9 * k + std::size_t(3 * i + j)];
  }
  return rows;
}

void write_contacts(const h5::Group& group, const ContactSnapshot& contacts) {
  const auto m = static_cast<hsize_t>(contacts.gap.size());
  group.set_attribute("count", static_cast<std::int64_t>(m));
  group.write("body_a", std::vector<std::int32_t>(contacts.body_a.begin(), contacts.body_a.end()), {m});
  group.write("body_b", std::vector<std::int32_t>(contacts.body_b.begin(), contacts.body_b.end()), {m});
  group.write("feature", std::vector<std::int32_t>(contacts.feature.begin(), contacts.feature.end()), {m});
  group.write("type", std::vector<std::int32_t>(contacts.type.begin(), contacts.type.end()), {m});
  group.write("point", vectors(contacts.point), {m, 3});
  group.write("normal", vectors(contacts.normal), {m, 3});
  group.write("gap", contacts.gap, {m});
  group.write("impulse", vectors(contacts.impulse), {m, 3});
  group.write("force", vectors(contacts.force), {m, 3});
}

ContactSnapshot read_contacts(const h5::Group& group) {
  const auto m = static_cast<std::size_t>(group.int_attribute("count"));
  ContactSnapshot contacts;
  auto a = group.read_int32("body_a"), b = group.read_int32("body_b"), feature = group.read_int32("feature");
  if (a.size() != m || b.size() != m || feature.size() != m) throw h5::Error(group.where("body_a") + ": one id per point expected");
  contacts.body_a.assign(a.begin(), a.end());
  contacts.body_b.assign(b.begin(), b.end());
  contacts.feature.assign(feature.begin(), feature.end());
  auto type = group.read_int32("type");
  if (type.size() != m) throw h5::Error(group.where("type") + ": one class per point expected");
  for (std::int32_t value : type)
    if (value < 1 || value > 3) throw h5::Error(group.where("type") + ": classes are 1, 2 or 3");
  contacts.type.assign(type.begin(), type.end());
  contacts.point = read_vectors(group, "point", m);
  contacts.normal = read_vectors(group, "normal", m);
  contacts.gap = group.read_doubles("gap");
  if (contacts.gap.size() != m) throw h5::Error(group.where("gap") + ": one value per point expected");
  contacts.impulse = read_vectors(group, "impulse", m);
  contacts.force = read_vectors(group, "force", m);
  return contacts;
}

std::string snapshot_name(std::size_t k) {
  char name[24];
  std::snprintf(name, sizeof name, "%03zu", k);
  return name;
}

}  // namespace

std::vector<SnapshotPair> snapshot_pairs(const ContactSnapshot& contacts) {
  std::vector<SnapshotPair> pairs;
  std::size_t first = 0;
  while (first < contacts.gap.size()) {
    SnapshotPair pair;
    pair.first = first;
    pair.body_a = contacts.body_a[first];
    pair.body_b = contacts.body_b[first];
    pair.type = contacts.type.empty() ? 1 : contacts.type[first];
    std::size_t end = first;
    for (; end < contacts.gap.size() && contacts.body_a[end] == pair.body_a && contacts.body_b[end] == pair.body_b;
         ++end) {
      pair.force += contacts.force[end];
      pair.mean_point += contacts.point[end];
      pair.normal_impulse += contacts.impulse[end][0];
    }
    pair.end = end;
    pair.mean_point /= static_cast<double>(end - first);
    pairs.push_back(pair);
    first = end;
  }
  return pairs;
}

ContactSnapshot snapshot_contacts(const Packing& packing, const MoreauJean& stepper) {
  ContactSnapshot snapshot;
  const double h = stepper.options().time_step;
  const auto& points = stepper.contact_points();
  const auto& rows = stepper.contact_rows();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    snapshot.body_a.push_back(file_index(packing, rows[k].body_a));
    snapshot.body_b.push_back(file_index(packing, rows[k].body_b));
    snapshot.feature.push_back(points[k].feature);
    snapshot.type.push_back(points[k].type);
    snapshot.point.push_back(points[k].point);
    snapshot.normal.push_back(rows[k].frame.col(0));
    snapshot.gap.push_back(points[k].gap);
    snapshot.impulse.push_back(rows[k].impulse);
    snapshot.force.push_back(rows[k].frame * rows[k].impulse / h);
  }
  return snapshot;
}

void write_shear(const std::filesystem::path& path, const ShearRecord& record, const Packing& final_state,
                 const Provenance& provenance, const ShearCheckpoint* checkpoint) {
  auto file = h5::File::create(path, "shear");
  auto root = file.root();
  root.set_attribute("format_version", format_version);
  write_provenance(root, provenance);
  root.set_attribute("settings", record.settings);
  auto reference = root.create_group("reference");
  reference.write("extent", std::vector<double>(record.reference.extent.data(), record.reference.extent.data() + 3), {3});
  reference.set_attribute("volume", record.reference.volume);
  write_series(root, record.series);
  auto snapshots = root.create_group("snapshots");
  snapshots.set_attribute("count", static_cast<std::int64_t>(record.snapshots.size()));
  for (std::size_t k = 0; k < record.snapshots.size(); ++k) {
    const auto& snapshot = record.snapshots[k];
    auto group = snapshots.create_group(snapshot_name(k));
    group.set_attribute("target_strain", snapshot.target_strain);
    group.set_attribute("vertical_strain", snapshot.vertical_strain);
    group.set_attribute("time", snapshot.time);
    group.set_attribute("step", static_cast<std::int64_t>(snapshot.step));
    write_packing_group(group, snapshot.packing);
    write_contacts(group.create_group("contacts"), snapshot.contacts);
  }
  write_packing_group(root.create_group("final"), final_state);
  if (checkpoint) {
    auto group = root.create_group("checkpoint");
    group.set_attribute("next_snapshot", static_cast<std::int64_t>(checkpoint->next_snapshot));
    write_stepper_memory(group, final_state, checkpoint->memory);
  }
  file.commit();
}

ShearFile read_shear(const std::filesystem::path& path) {
  auto file = h5::File::open(path, "shear");
  auto root = file.root();
  ShearFile shear;
  shear.record.settings = root.string_attribute("settings");
  auto reference = root.open_group("reference");
  auto extent = reference.read_doubles("extent");
  if (extent.size() != 3) throw h5::Error(reference.where("extent") + ": three values expected");
  shear.record.reference = {Vec3(extent[0], extent[1], extent[2]), reference.double_attribute("volume")};
  shear.record.series = read_series(root);
  auto snapshots = root.open_group("snapshots");
  const auto count = static_cast<std::size_t>(snapshots.int_attribute("count"));
  for (std::size_t k = 0; k < count; ++k) {
    auto group = snapshots.open_group(snapshot_name(k));
    Snapshot snapshot;
    snapshot.target_strain = group.double_attribute("target_strain");
    snapshot.vertical_strain = group.double_attribute("vertical_strain");
    snapshot.time = group.double_attribute("time");
    snapshot.step = group.int_attribute("step");
    snapshot.packing = read_packing_group(group);
    snapshot.contacts = read_contacts(group.open_group("contacts"));
    shear.record.snapshots.push_back(std::move(snapshot));
  }
  shear.final_state = read_packing_group(root.open_group("final"));
  if (root.has("checkpoint")) {
    auto group = root.open_group("checkpoint");
    ShearCheckpoint checkpoint;
    checkpoint.next_snapshot = static_cast<std::size_t>(group.int_attribute("next_snapshot"));
    checkpoint.memory = read_stepper_memory(group, shear.final_state);
    shear.checkpoint = checkpoint;
  }
  return shear;
}

}  // namespace polyshear
