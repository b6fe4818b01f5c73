// polyshear inspect: what a polyshear file is, what made it and what it holds, as
// lines for a person or as JSON (--json) for a script.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "io/compress_checkpoint.hpp"
#include "io/fclib_file.hpp"
#include "io/replay_file.hpp"
#include "io/shape_library_file.hpp"
#include "io/shear_file.hpp"
#include "protocol/measure.hpp"

namespace polyshear::apps {
namespace {

using Json = nlohmann::ordered_json;

// a stored JSON text as JSON, or the text itself when it is not JSON
Json parsed(const std::string& text) {
  auto value = Json::parse(text, nullptr, false);
  return value.is_discarded() ? Json(text) : value;
}

Json provenance_of(const h5::File& file) {
  if (!file.root().has("provenance")) return nullptr;
  auto group = file.root().open_group("provenance");
  Json provenance;
  for (const char* key : {"command", "git_commit", "program_version", "physics_version"})
    if (group.has_attribute(key)) provenance[key] = group.string_attribute(key);
  provenance["seed"] = group.int_attribute("seed");
  provenance["libraries"] = parsed(group.string_attribute("libraries"));
  return provenance;
}

Json count_range(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  double sum = 0;
  for (double value : values) sum += value;
  return {{"mean", sum / double(values.size())},
          {"min", *std::min_element(values.begin(), values.end())},
          {"max", *std::max_element(values.begin(), values.end())}};
}

Json shape_library_contents(const std::string& path) {
  auto library = read_shape_library(path);
  std::vector<double> vertices, faces;
  for (const auto& shape : library.shapes) {
    vertices.push_back(double(shape.poly.vertices.size()));
    faces.push_back(double(shape.poly.faces.size()));
  }
  return {{"shapes", library.shapes.size()}, {"vertices", count_range(vertices)}, {"faces", count_range(faces)}};
}

// what every packing holds: its particles and the box around them
Json packing_contents(const Packing& packing) {
  int polyhedra = 0;
  std::vector<int> shapes_used;
  for (int shape : packing.library_shape) {
    if (shape < 0) continue;
    ++polyhedra;
    shapes_used.push_back(shape);
  }
  std::sort(shapes_used.begin(), shapes_used.end());
  shapes_used.erase(std::unique(shapes_used.begin(), shapes_used.end()), shapes_used.end());
  const Vec3 extent = box_of(packing).extent();
  return {{"particles", packing.particles},
          {"spheres", packing.particles - polyhedra},
          {"polyhedra", polyhedra},
          {"library_shapes_used", shapes_used.size()},
          {"mean_diameter", mean_particle_diameter(packing)},
          {"box", {extent.x(), extent.y(), extent.z()}},
          {"H_over_L", extent.z() / extent.x()},
          {"solid_fraction", solid_fraction(packing)}};
}

Json packing_file_contents(const std::string& path) {
  PackingStage stage;
  const Packing packing = read_packing(path, &stage);
  Json contents = {{"stage", {{"name", stage.name}, {"time", stage.time}, {"steps", stage.steps}}}};
  if (!stage.report.empty()) contents["stage"]["report"] = parsed(stage.report);
  contents.update(packing_contents(packing));
  if (stage.name == "compress checkpoint") {
    const auto checkpoint = read_compress_checkpoint(path).checkpoint;
    contents["checkpoint"] = {{"resumes_compression_at_time", checkpoint.state.time},
                              {"steps", checkpoint.memory.steps},
                              {"settings", parsed(checkpoint.settings)}};
  }
  if (stage.name == "replay") contents["replay_steps"] = read_replay(path).steps.size();
  return contents;
}

double finite_or_nan(double value) { return std::isfinite(value) ? value : std::nan(""); }

Json shear_file_contents(const std::string& path) {
  const auto shear = read_shear(path);
  const auto& record = shear.record;
  Json contents = packing_contents(shear.final_state);
  Json series = {{"rows", record.series.size()}};
  if (!record.series.empty()) {
    const auto& last = record.series.back();
    series["last"] = {{"vertical_strain", last.vertical_strain},
                      {"time", last.time},
                      {"step", last.step},
                      {"q_over_p", last.p > 0 ? last.q / last.p : std::nan("")},
                      {"epsp", last.epsp},
                      {"z", last.z},
                      {"natural_residual", finite_or_nan(last.natural_residual)}};
  }
  contents["series"] = series;
  Json snapshots = Json::array();
  for (const auto& snapshot : record.snapshots)
    snapshots.push_back({{"target_strain", snapshot.target_strain},
                         {"vertical_strain", snapshot.vertical_strain},
                         {"step", snapshot.step},
                         {"contact_points", snapshot.contacts.gap.size()}});
  contents["snapshots"] = snapshots;
  contents["settings"] = parsed(record.settings);
  if (shear.checkpoint)
    contents["checkpoint"] = {{"resumes_shear_at_step", shear.checkpoint->memory.steps},
                              {"next_snapshot", shear.checkpoint->next_snapshot}};
  return contents;
}

Json fclib_contents(const std::string& path) {
  const auto problem = read_fclib_problem(path);
  return {{"contacts", problem.contacts}, {"W_nonzeros", problem.W.nonZeros()}};
}

Json describe(const std::string& path) {
  const auto file = h5::File::open_any(path);
  const std::string kind = file.kind();
  Json description = {{"file", path}, {"kind", kind}};
  if (auto provenance = provenance_of(file); !provenance.is_null()) description["provenance"] = provenance;
  Json contents;
  if (kind == "shape-library") contents = shape_library_contents(path);
  if (kind == "packing") contents = packing_file_contents(path);
  if (kind == "shear") contents = shear_file_contents(path);
  if (kind == "fclib") contents = fclib_contents(path);
  for (auto& [key, value] : contents.items()) description[key] = value;
  return description;
}

// a scalar or a list of scalars as a person reads it: numbers to 6 significant digits
std::string text_of(const Json& item) {
  if (item.is_string()) return item.get<std::string>();
  if (item.is_number_float()) return fmt::format("{:.6g}", item.get<double>());
  if (!item.is_array()) return item.dump();
  std::string text = "[";
  for (const auto& entry : item) text += (text.size() > 1 ? ", " : "") + text_of(entry);
  return text + "]";
}

// one "key: value" line per scalar, nested objects indented under their key
void print_lines(const Json& value, int depth) {
  const std::string indent(2 * std::size_t(depth), ' ');
  for (const auto& [key, item] : value.items()) {
    const bool nested_object = item.is_object() && !item.empty();
    const bool list_of_objects = item.is_array() && !item.empty() && item.front().is_object();
    if (nested_object) {
      std::printf("%s%s:\n", indent.c_str(), key.c_str());
      print_lines(item, depth + 1);
    } else if (list_of_objects) {
      std::printf("%s%s: %zu\n", indent.c_str(), key.c_str(), item.size());
      for (const auto& entry : item) {
        std::string line;
        for (const auto& [name, field] : entry.items()) line += (line.empty() ? "" : ", ") + name + " " + text_of(field);
        std::printf("%s  - %s\n", indent.c_str(), line.c_str());
      }
    } else {
      std::printf("%s%s: %s\n", indent.c_str(), key.c_str(), text_of(item).c_str());
    }
  }
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto* command = app.add_subcommand(
      "inspect",
      "print what a polyshear file is and holds: its kind and provenance; for a packing its stage, report, particles, "
      "box and solid fraction; for a shear its series (rows, strain reached, last q/p and z), snapshots and "
      "checkpoint state; for a shape library its shape counts");
  command->add_option("file", *path, "a polyshear HDF5 file")->required();
  command->add_flag("--json", *as_json, "print one JSON object (for scripts) instead of lines");
  command->callback([path, as_json] {
    const Json description = describe(*path);
    if (*as_json)
      std::printf("%s\n", description.dump(2).c_str());
    else
      print_lines(description, 0);
  });
}

}  // namespace polyshear::apps
