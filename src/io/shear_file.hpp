#pragma once
// Shear files (kind "shear"): the triaxial test's time series, its contact
// snapshots and final state; the same layout plus a /checkpoint group is the
// checkpoint a killed run resumes from. Layout in docs/file-formats.md.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/packing_file.hpp"
#include "protocol/loading.hpp"

namespace polyshear {

// Every contact point of a packing at one instant. Bodies are given in file order:
// particle index 0..N-1, walls -1..-6 (x-, x+, y-, y+, z-, z+).
struct ContactSnapshot {
  std::vector<int> body_a, body_b, feature;  // [points]
  std::vector<int> type;                     // [points] the pair's class: 1 simple, 2 double, 3 triple
  std::vector<Vec3> point, normal;           // [points] world; n from a to b
  std::vector<double> gap;                   // [points] m, negative when overlapping
  std::vector<Vec3> impulse;                 // [points] (r_n, r_t1, r_t2) on b over the step, N s
  std::vector<Vec3> force;                   // [points] world, on b, N (impulse / dt)
};

// One pair of bodies of a snapshot, its points [first, end) summed: the engine emits
// a pair's points next to each other, so a pass over the points finds the pairs.
struct SnapshotPair {
  std::size_t first = 0, end = 0;  // its points
  int body_a = 0, body_b = 0;      // file order, as in ContactSnapshot
  int type = 1;                    // the pair's class
  Vec3 force = Vec3::Zero();       // on b, summed over its points, N
  Vec3 mean_point = Vec3::Zero();  // mean of its points, m
  double normal_impulse = 0;       // summed over its points, N s
  std::size_t points() const { return end - first; }
};

std::vector<SnapshotPair> snapshot_pairs(const ContactSnapshot& contacts);

struct Snapshot {
  double target_strain = 0;  // dH/H0 asked for
  double vertical_strain = 0;
  double time = 0;
  long step = 0;
  Packing packing;
  ContactSnapshot contacts;
};

struct ShearRecord {
  std::string settings;  // JSON of the physics: a resumed run must use the same
  ShearReference reference;
  std::vector<SeriesRow> series;
  std::vector<Snapshot> snapshots;
};

// What a checkpoint adds: the stepper's memory and the remaining snapshot targets.
struct ShearCheckpoint {
  StepperMemory memory;
  std::size_t next_snapshot = 0;
};

ContactSnapshot snapshot_contacts(const Packing& packing, const MoreauJean& stepper);

void write_shear(const std::filesystem::path& path, const ShearRecord& record, const Packing& final_state,
                 const Provenance& provenance, const ShearCheckpoint* checkpoint = nullptr);

struct ShearFile {
  ShearRecord record;
  Packing final_state;
  std::optional<ShearCheckpoint> checkpoint;
};
ShearFile read_shear(const std::filesystem::path& path);

}  // namespace polyshear
