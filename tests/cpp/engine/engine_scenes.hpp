#pragma once
// Small scenes, and checks on them, shared by the engine tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "scene/scene.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear::testing {

inline constexpr double gravity = 9.81;
inline constexpr double density = 2700;

// Spheres on a jittered n^3 lattice in a box of six walls, particles and walls
// of separate materials (friction mu between particles, 0 with the walls). Radii
// alternate between radius and radius / size_ratio; the jitter is a fixed hash
// of the site so that every run builds the same scene.
struct BoxOfSpheres {
  Scene scene;
  std::array<int, 6> walls{};
  int particle_material = 0;
  int wall_material = 0;
};

inline double site_noise(int site, int salt) {
  std::uint64_t x = static_cast<std::uint64_t>(site) * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(salt) * 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 31;
  x *= 0x94D049BB133111EBULL;
  x ^= x >> 29;
  return static_cast<double>(x >> 11) / 9007199254740992.0 - 0.5;  // in [-0.5, 0.5)
}

inline BoxOfSpheres box_of_spheres(int per_side, double radius, double friction, double size_ratio = 1.0) {
  BoxOfSpheres box;
  box.particle_material = add_material(box.scene);
  box.wall_material = add_material(box.scene);
  set_contact_law(box.scene, box.particle_material, box.particle_material, friction, 0);
  set_contact_law(box.scene, box.particle_material, box.wall_material, 0, 0);
  const double spacing = 2.4 * radius;
  int site = 0;
  double mass = 0;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k, ++site) {
        const double r = (i + j + k) % 2 == 0 ? radius : radius / size_ratio;
        const Vec3 jitter(site_noise(site, 1), site_noise(site, 2), site_noise(site, 3));
        const Vec3 centre = spacing * (Vec3(i, j, k) + Vec3::Constant(0.5)) + 0.3 * radius * jitter;
        const int body = add_sphere(box.scene, centre, r, density, box.particle_material);
        mass += box.scene.model.mass[static_cast<std::size_t>(body)];
      }
  box.walls = add_box_walls(box.scene, Vec3::Zero(), Vec3::Constant(spacing * per_side), mass,
                            box.wall_material);
  return box;
}

inline void drive_all_walls(BoxOfSpheres& box, double stress) {
  for (int wall : box.walls) set_drive(box.scene, wall, Drive::stress, stress);
}

// Volume between the three pairs of opposite box walls.
inline double box_volume(const BoxOfSpheres& box) {
  const auto& x = box.scene.state.position;
  auto span = [&](int lo, int hi) {
    return box.scene.model.normal[static_cast<std::size_t>(box.walls[static_cast<std::size_t>(lo)])].dot(
        x[static_cast<std::size_t>(box.walls[static_cast<std::size_t>(hi)])] -
        x[static_cast<std::size_t>(box.walls[static_cast<std::size_t>(lo)])]);
  };
  return span(0, 1) * span(2, 3) * span(4, 5);
}

// Kinetic energy of particles and walls plus the potential sigma V of a constant
// confining stress: what contacts with e = 0 may only dissipate.
inline double confined_energy(const BoxOfSpheres& box, double stress) {
  double energy = kinetic_energy(box.scene) + stress * box_volume(box);
  for (int wall : box.walls) {
    const auto w = static_cast<std::size_t>(wall);
    energy += 0.5 * box.scene.model.mass[w] * box.scene.state.velocity[w].squaredNorm();
  }
  return energy;
}

// Compressive stress on a wall from its contacts over the last step.
inline double wall_stress(const BoxOfSpheres& box, const MoreauJean& stepper, int wall) {
  const auto w = static_cast<std::size_t>(wall);
  return -box.scene.model.normal[w].dot(stepper.contact_force(wall)) /
         wall_area(box.scene, box.scene.state.position, wall);
}

// Steps a scene, summing the broad phase's candidate pairs over the steps: every
// candidate but a plane-plane one (never paired) is one narrow-phase call.
inline long step_counting_candidates(MoreauJean& stepper, int steps) {
  long candidates = 0;
  for (int step = 0; step < steps; ++step) {
    stepper.step();
    candidates += stepper.broad_phase_pair_count();
  }
  return candidates;
}

// The narrow phase ran for the pair kinds `tested` (either order) and no other,
// each at least once, one call per broad-phase candidate.
inline void expect_narrow_phases_called_only_for(const MoreauJean& stepper, long candidates,
                                                 const std::vector<std::pair<ShapeKind, ShapeKind>>& tested) {
  constexpr std::array<ShapeKind, shape_kind_count> kinds{ShapeKind::sphere, ShapeKind::plane, ShapeKind::polyhedron};
  long calls = 0;
  for (std::size_t first = 0; first < kinds.size(); ++first)
    for (std::size_t second = first; second < kinds.size(); ++second) {
      const ShapeKind a = kinds[first], b = kinds[second];
      const bool expected = std::any_of(tested.begin(), tested.end(), [&](const std::pair<ShapeKind, ShapeKind>& kind) {
        return (kind.first == a && kind.second == b) || (kind.first == b && kind.second == a);
      });
      const long count = stepper.narrow_phase_calls(a, b);
      if (expected)
        EXPECT_GT(count, 0) << static_cast<int>(a) << "-" << static_cast<int>(b);
      else
        EXPECT_EQ(count, 0) << static_cast<int>(a) << "-" << static_cast<int>(b);
      calls += count;
    }
  EXPECT_EQ(calls, candidates);
}

}  // namespace polyshear::testing
