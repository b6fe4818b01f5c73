#pragma once
// Broad phase: a uniform cell grid over bounding spheres, Verlet style. Pairs
// whose bounding spheres are closer than the alert distance plus a skin at a
// rebuild are kept until some body has moved far enough that a pair left out could
// come within the alert distance, so the grid is rebuilt every few steps rather
// than every step.
#include <vector>

#include "scene/scene.hpp"

namespace polyshear {

struct BodyPair {
  int low;   // lower body id
  int high;  // higher body id
};

class BroadPhase {
 public:
  // skin >= 0, in metres.
  BroadPhase(const BodyModel& model, double skin);

  // Rebuilds the pair list when 2 * (largest displacement since the last build) >
  // reach - alert_distance, reach being the alert distance + skin of the last
  // rebuild: two bodies that each moved less cannot have brought a pair that was
  // farther than the reach within the alert distance. Returns whether it rebuilt.
  bool update(const std::vector<Vec3>& positions, double alert_distance);

  // Candidate pairs, sorted by (low, high); planes are paired with every body
  // within the reach of them, never with each other.
  const std::vector<BodyPair>& pairs() const { return pairs_; }
  // The pairs before the last rebuild, same order: to carry per-pair memory over.
  const std::vector<BodyPair>& previous_pairs() const { return previous_pairs_; }
  long rebuild_count() const { return rebuilds_; }

 private:
  void rebuild(const std::vector<Vec3>& positions);

  const BodyModel& model_;
  double skin_;
  double reach_ = 0;  // bounding-sphere gap under which pairs were kept at the last rebuild
  std::vector<int> particles_;             // [particles] ids of the bodies that are not planes
  std::vector<int> planes_;                // [planes]
  std::vector<Vec3> reference_positions_;  // [bodies] positions at the last rebuild
  std::vector<int> cell_of_;               // [particles] cell of each entry of particles_
  std::vector<int> cell_start_;            // [cells + 1] offsets into cell_bodies_
  std::vector<int> cell_bodies_;           // [particles] particle ids grouped by cell
  std::vector<int> cell_cursor_;           // [cells] next free slot of each cell while sorting
  std::vector<BodyPair> pairs_;
  std::vector<BodyPair> previous_pairs_;
  long rebuilds_ = 0;
  bool built_ = false;
};

}  // namespace polyshear
