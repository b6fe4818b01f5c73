#pragma once
// The shape library file (kind "shape-library"); layout in docs/file-formats.md.
#include <filesystem>
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "shape/polyhedron.hpp"

namespace polyshear {

struct ShapeLibrary {
  std::vector<LibraryShape> shapes;
  std::vector<std::string> sources;  // [N] "generated" or the imported mesh file
  std::string generator;             // JSON: how the shapes were made
};

void write_shape_library(const std::filesystem::path& path, const ShapeLibrary& library,
                         const Provenance& provenance);

ShapeLibrary read_shape_library(const std::filesystem::path& path);

// One row per shape: shape,vertices,faces,edges,volume,surface_area,elongation,
// flatness,sphericity,I1,I2,I3,source (d = 1, unit density).
std::string shape_statistics_csv(const ShapeLibrary& library, const Provenance& provenance);

}  // namespace polyshear
