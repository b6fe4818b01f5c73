#include "collide/broad_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace polyshear {

BroadPhase::BroadPhase(const BodyModel& model, double skin) : model_(model), skin_(skin) {
  if (!(skin >= 0)) throw std::invalid_argument("the broad-phase skin must be >= 0");
  for (int body = 0; body < static_cast<int>(model.shape.size()); ++body)
    (model.shape[static_cast<std::size_t>(body)] == ShapeKind::plane ? planes_ : particles_).push_back(body);
  cell_of_.resize(particles_.size());
  cell_bodies_.resize(particles_.size());
}

bool BroadPhase::update(const std::vector<Vec3>& positions, double alert_distance) {
  double largest_displacement = 0;
  if (built_)
    for (std::size_t body = 0; body < positions.size(); ++body)
      largest_displacement = std::max(largest_displacement, (positions[body] - reference_positions_[body]).norm());
  if (built_ && 2 * largest_displacement <= reach_ - alert_distance) return false;
  reach_ = alert_distance + skin_;
  rebuild(positions);
  return true;
}

// cells of side 2 R_max + reach: a pair within the reach lies in the same or a
// neighbouring cell. The grid spans the particles' centres and holds at most
// about two cells per particle, so sparse scenes do not pay for empty cells.
void BroadPhase::rebuild(const std::vector<Vec3>& positions) {
  reference_positions_ = positions;
  built_ = true;
  ++rebuilds_;
  previous_pairs_.swap(pairs_);
  pairs_.clear();

  if (!particles_.empty()) {
    double largest_radius = 0;
    Vec3 lo = Vec3::Constant(INFINITY);
    Vec3 hi = Vec3::Constant(-INFINITY);
    for (int body : particles_) {
      largest_radius = std::max(largest_radius, model_.bounding_radius[static_cast<std::size_t>(body)]);
      lo = lo.cwiseMin(positions[static_cast<std::size_t>(body)]);
      hi = hi.cwiseMax(positions[static_cast<std::size_t>(body)]);
    }
    double cell = std::max(2 * largest_radius + reach_, 1e-300);
    const double cell_cap = 2.0 * static_cast<double>(particles_.size()) + 8;
    std::array<int, 3> counts{};
    for (;;) {
      double total = 1;
      for (int axis = 0; axis < 3; ++axis) {
        counts[static_cast<std::size_t>(axis)] = static_cast<int>(std::floor((hi[axis] - lo[axis]) / cell)) + 1;
        total *= counts[static_cast<std::size_t>(axis)];
      }
      if (total <= cell_cap) break;
      cell *= 1.25;
    }
    auto cell_coordinate = [&](const Vec3& x, int axis) {
      const int c = static_cast<int>(std::floor((x[axis] - lo[axis]) / cell));
      return std::clamp(c, 0, counts[static_cast<std::size_t>(axis)] - 1);
    };
    auto cell_index = [&](int cx, int cy, int cz) { return (cz * counts[1] + cy) * counts[0] + cx; };

    // counting sort of the particles by cell
    const int cell_count = counts[0] * counts[1] * counts[2];
    cell_start_.assign(static_cast<std::size_t>(cell_count) + 1, 0);
    for (std::size_t k = 0; k < particles_.size(); ++k) {
      const Vec3& x = positions[static_cast<std::size_t>(particles_[k])];
      cell_of_[k] = cell_index(cell_coordinate(x, 0), cell_coordinate(x, 1), cell_coordinate(x, 2));
      ++cell_start_[static_cast<std::size_t>(cell_of_[k]) + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    cell_cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < particles_.size(); ++k)
      cell_bodies_[static_cast<std::size_t>(cell_cursor_[static_cast<std::size_t>(cell_of_[k])]++)] = particles_[k];

    for (int body : particles_) {
      const Vec3& x = positions[static_cast<std::size_t>(body)];
      const double radius = model_.bounding_radius[static_cast<std::size_t>(body)];
      const int cx = cell_coordinate(x, 0), cy = cell_coordinate(x, 1), cz = cell_coordinate(x, 2);
      for (int nz = std::max(cz - 1, 0); nz <= std::min(cz + 1, counts[2] - 1); ++nz)
        for (int ny = std::max(cy - 1, 0); ny <= std::min(cy + 1, counts[1] - 1); ++ny)
          for (int nx = std::max(cx - 1, 0); nx <= std::min(cx + 1, counts[0] - 1); ++nx) {
            const auto c = static_cast<std::size_t>(cell_index(nx, ny, nz));
            for (int slot = cell_start_[c]; slot < cell_start_[c + 1]; ++slot) {
              const int other = cell_bodies_[static_cast<std::size_t>(slot)];
              if (other <= body) continue;
              const double within = radius + model_.bounding_radius[static_cast<std::size_t>(other)] + reach_;
              if ((positions[static_cast<std::size_t>(other)] - x).squaredNorm() <= within * within)
                pairs_.push_back({body, other});
            }
          }
    }
  }

  for (int plane : planes_) {
    const Vec3& normal = model_.normal[static_cast<std::size_t>(plane)];
    const Vec3& point = positions[static_cast<std::size_t>(plane)];
    for (int body : particles_) {
      const double gap = normal.dot(positions[static_cast<std::size_t>(body)] - point) -
                         model_.bounding_radius[static_cast<std::size_t>(body)];
      if (gap <= reach_) pairs_.push_back({std::min(plane, body), std::max(plane, body)});
    }
  }
  std::sort(pairs_.begin(), pairs_.end(),
            [](const BodyPair& left, const BodyPair& right) {
              return left.low != right.low ? left.low < right.low : left.high < right.high;
            });
}

}  // namespace polyshear
