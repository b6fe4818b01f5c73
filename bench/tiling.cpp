#include "tiling.hpp"

#include <algorithm>
#include <vector>

#include "protocol/measure.hpp"

namespace polyshear::bench {

namespace {

constexpr int particle_material = 0;
constexpr int wall_material = 1;

// Adds a copy of particle `body` of `source` to `target`, shifted by `offset`.
void add_copy(const Packing& source, int body, const Vec3& offset, Packing& target) {
  const auto b = static_cast<std::size_t>(body);
  const BodyModel& model = source.scene.model;
  const Vec3 centre = source.scene.state.position[b] + offset;
  if (model.shape[b] == ShapeKind::sphere)
    add_sphere(target.scene, centre, model.radius[b], source.density, particle_material);
  else
    add_polyhedron(target.scene, model.hull[b], centre, source.scene.state.orientation[b], model.mass[b],
                   model.principal_inertia[b], particle_material);
  target.library_shape.push_back(source.library_shape.empty() ? -1 : source.library_shape[b]);
}

}  // namespace

Packing tiled(const Packing& source, int particles) {
  const Box box = box_of(source);
  int copies = 1;
  while (static_cast<long>(copies) * copies * copies * source.particles < particles) ++copies;
  struct Placed {
    int copy;
    int body;
    Vec3 offset;
    double z;
  };
  std::vector<Placed> placed;
  for (int i = 0; i < copies; ++i)
    for (int j = 0; j < copies; ++j)
      for (int k = 0; k < copies; ++k)
        for (int body = 0; body < source.particles; ++body) {
          const Vec3 offset = box.extent().cwiseProduct(Vec3(i, j, k));
          placed.push_back({(i * copies + j) * copies + k, body, offset,
                            source.scene.state.position[std::size_t(body)].z() + offset.z()});
        }
  std::stable_sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) { return a.z < b.z; });
  placed.resize(static_cast<std::size_t>(particles));
  std::sort(placed.begin(), placed.end(),
            [](const Placed& a, const Placed& b) { return a.copy != b.copy ? a.copy < b.copy : a.body < b.body; });

  Packing packing;
  packing.particles = particles;
  packing.density = source.density;
  packing.hull_library_shape = source.hull_library_shape;
  add_material(packing.scene);
  add_material(packing.scene);
  for (const ContactHull& hull : source.scene.model.hulls) add_hull(packing.scene, hull);
  double top = box.lo.z();
  for (const Placed& grain : placed) {
    add_copy(source, grain.body, grain.offset, packing);
    top = std::max(top, grain.z + source.scene.model.bounding_radius[std::size_t(grain.body)]);
  }
  const Vec3 hi(box.lo.x() + copies * box.extent().x(), box.lo.y() + copies * box.extent().y(), top);
  add_weighted_box_walls(packing, box.lo, hi, DepositParams{}.wall_mass_factor, wall_material);
  return packing;
}

}  // namespace polyshear::bench
