// polyshear inspect: what a polyshear file is, what made it, what it holds.
#include <cstdio>
#include <memory>
#include <numeric>

#include "apps/commands.hpp"
#include "io/shape_library_file.hpp"

namespace polyshear::apps {
namespace {

void print_provenance(const h5::File& file) {
  if (!file.root().has("provenance")) return;
  auto provenance = file.root().open_group("provenance");
  for (const char* key : {"command", "git_commit", "program_version", "libraries"})
    std::printf("%s: %s\n", key, provenance.string_attribute(key).c_str());
  std::printf("seed: %lld\n", static_cast<long long>(provenance.int_attribute("seed")));
}

void print_shape_library(const std::string& path) {
  auto library = read_shape_library(path);
  double vertices = 0, faces = 0;
  for (const auto& shape : library.shapes) {
    vertices += double(shape.poly.vertices.size());
    faces += double(shape.poly.faces.size());
  }
  auto n = double(library.shapes.size());
  std::printf("shapes: %zu\nmean vertices: %.3f\nmean faces: %.3f\n", library.shapes.size(), vertices / n, faces / n);
}

void inspect(const std::string& path) {
  auto file = h5::File::open_any(path);
  std::printf("file: %s\nkind: %s\n", path.c_str(), file.kind().c_str());
  print_provenance(file);
  if (file.kind() == "shape-library") print_shape_library(path);
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto* command = app.add_subcommand("inspect", "print the kind, provenance and a summary of a polyshear file");
  command->add_option("file", *path, "a polyshear HDF5 file")->required();
  command->callback([path] { inspect(*path); });
}

}  // namespace polyshear::apps
