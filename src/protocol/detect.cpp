#include "protocol/detect.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "collide/broad_phase.hpp"
#include "collide/narrow_phase.hpp"

namespace polyshear {

DetectedContacts detect_contacts(const Packing& packing, double alert_distance,
                                 const PolyhedronContactOptions& options) {
  const Scene& scene = packing.scene;
  const BodyModel& model = scene.model;
  DetectedContacts result;
  if (alert_distance < 0) {
    double smallest = INFINITY;
    for (std::size_t body = 0; body < model.shape.size(); ++body)
      if (model.shape[body] != ShapeKind::plane) smallest = std::min(smallest, model.bounding_radius[body]);
    alert_distance = std::isfinite(smallest) ? 0.1 * smallest : 0;
  }
  result.alert_distance = alert_distance;
  BroadPhase broad_phase(model, 0.0);
  broad_phase.update(scene.state.position, alert_distance);
  const NarrowPhaseTable table(model.shape);
  const NarrowPhaseInput input{model, scene.state.position, scene.state.orientation, alert_distance, options};
  ContactPoint found[max_points_per_pair];
  for (const BodyPair& pair : broad_phase.pairs()) {
    const NarrowPhase routine = table.routine(model.shape[std::size_t(pair.low)], model.shape[std::size_t(pair.high)]);
    if (routine == nullptr) continue;
    PairMemory memory;
    const int count = routine(input, pair.low, pair.high, memory, found);
    result.points.insert(result.points.end(), found, found + count);
  }
  return result;
}

int file_body_index(const Packing& packing, int body) {
  if (body >= 0 && body < packing.particles) return body;
  for (int k = 0; k < 6; ++k)
    if (packing.walls[std::size_t(k)] == body) return -1 - k;
  throw std::out_of_range("body " + std::to_string(body) + " is neither a particle nor a box wall");
}

}  // namespace polyshear
