#include "io/run_memory.hpp"

namespace polyshear {

// particles keep their index, walls become -1..-6
int file_index(const Packing& packing, int body) {
  if (body < packing.particles) return body;
  for (int k = 0; k < 6; ++k)
    if (packing.walls[std::size_t(k)] == body) return -1 - k;
  return body;
}

int body_index(const Packing& packing, int file) { return file >= 0 ? file : packing.walls[std::size_t(-1 - file)]; }

std::vector<double> vectors(const std::vector<Vec3>& list) {
  std::vector<double> values;
  for (const auto& v : list) values.insert(values.end(), v.data(), v.data() + 3);
  return values;
}

std::vector<Vec3> read_vectors(const h5::Group& group, const std::string& name, std::size_t rows) {
  auto values = group.read_doubles(name);
  if (values.size() != 3 * rows) throw h5::Error(group.where(name) + ": expected " + std::to_string(rows) + " x 3 values");
  std::vector<Vec3> list(rows);
  for (std::size_t k = 0; k < rows; ++k) list[k] = Vec3(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
  return list;
}

void write_stepper_memory(const h5::Group& group, const Packing& packing, const StepperMemory& memory) {
  group.set_attribute("time", memory.time);
  group.set_attribute("steps", static_cast<std::int64_t>(memory.steps));
  const auto m = static_cast<hsize_t>(memory.contacts.size());
  std::vector<std::int32_t> a, b, feature;
  for (const auto& contact : memory.contacts) {
    a.push_back(file_index(packing, contact.body_a));
    b.push_back(file_index(packing, contact.body_b));
    feature.push_back(contact.feature);
  }
  group.write("body_a", a, {m});
  group.write("body_b", b, {m});
  group.write("feature", feature, {m});
  group.write("impulse", vectors(memory.impulses), {m, 3});
}

StepperMemory read_stepper_memory(const h5::Group& group, const Packing& packing) {
  StepperMemory memory;
  memory.time = group.double_attribute("time");
  memory.steps = group.int_attribute("steps");
  auto a = group.read_int32("body_a"), b = group.read_int32("body_b"), feature = group.read_int32("feature");
  memory.impulses = read_vectors(group, "impulse", a.size());
  if (b.size() != a.size() || feature.size() != a.size()) throw h5::Error(group.where("body_a") + ": ragged tables");
  for (std::size_t k = 0; k < a.size(); ++k) {
    ContactPoint contact;
    contact.body_a = body_index(packing, a[k]);
    contact.body_b = body_index(packing, b[k]);
    contact.feature = feature[k];
    memory.contacts.push_back(contact);
  }
  return memory;
}

}  // namespace polyshear
