#pragma once
// Reads a local frictional-contact problem in the fclib HDF5 format
// (group /fclib_local: W sparse, vectors/q, vectors/mu, spacedim).
#include <filesystem>

#include "solve/friction_contact.hpp"

namespace polyshear {

// W may be stored as triplets (nz >= 0), compressed columns (nz = -1) or compressed
// rows (nz = -2). Only 3-D problems are accepted. Throws h5::Error naming the file
// and the dataset on anything malformed.
FrictionContactProblem read_fclib_problem(const std::filesystem::path& path);

}  // namespace polyshear
