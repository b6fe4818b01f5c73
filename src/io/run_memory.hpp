#pragma once
// What a checkpoint keeps beside the packing so that a killed run resumes
// bit-identically: the stepper's memory (warm-start impulses by contact identity),
// with bodies named in file order (particles 0..N-1, walls -1..-6).
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "protocol/deposit.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear {

int file_index(const Packing& packing, int body);
int body_index(const Packing& packing, int file);

// [rows x 3] doubles, row-major
std::vector<double> vectors(const std::vector<Vec3>& list);
std::vector<Vec3> read_vectors(const h5::Group& group, const std::string& name, std::size_t rows);

void write_stepper_memory(const h5::Group& group, const Packing& packing, const StepperMemory& memory);
StepperMemory read_stepper_memory(const h5::Group& group, const Packing& packing);

}  // namespace polyshear
