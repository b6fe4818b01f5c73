#pragma once
// Reads and writes local frictional-contact problems in the fclib HDF5 format
// (group /fclib_local: W sparse, vectors/q, vectors/mu, spacedim; optional
// /guesses/1/{r,u} and /solution/{r,u}).
#include <filesystem>

#include "solve/friction_contact.hpp"

namespace polyshear {

// W may be stored as triplets (nz >= 0), compressed columns (nz = -1) or compressed
// rows (nz = -2). Only 3-D problems are accepted. Throws h5::Error naming the file
// and the dataset on anything malformed.
FrictionContactProblem read_fclib_problem(const std::filesystem::path& path);

// The file's first guess r (/guesses/1/r), checked against `problem`'s size; empty
// when the file has none.
Eigen::VectorXd read_fclib_guess(const std::filesystem::path& path, const FrictionContactProblem& problem);

// Writes W as compressed rows (nz = -2, as LMGC90's and Siconos' files), atomically.
// A non-empty `guess` is stored as the one guess and a non-empty `solution` as the
// solution, each with its u = W r + q.
void write_fclib_problem(const std::filesystem::path& path, const FrictionContactProblem& problem,
                         const Eigen::VectorXd& guess, const Eigen::VectorXd& solution);

}  // namespace polyshear
