#include "analyze/contact_set.hpp"

#include <stdexcept>
#include <string>

namespace polyshear::analyze {

void ContactSet::add(int i, int j, const Vec3& branch_vector, const Vec3& force_on_j, int point_count,
                     bool wall) {
  particle_i.push_back(i);
  particle_j.push_back(j);
  for (int k = 0; k < 3; ++k) branch.push_back(branch_vector[k]);
  for (int k = 0; k < 3; ++k) force.push_back(force_on_j[k]);
  points.push_back(static_cast<std::uint8_t>(point_count));
  on_wall.push_back(wall ? 1 : 0);
}

void ContactSet::validate() const {
  const std::size_t n = size();
  if (particle_j.size() != n || branch.size() != 3 * n || force.size() != 3 * n || points.size() != n ||
      on_wall.size() != n)
    throw std::invalid_argument("ContactSet: arrays of unequal length");
  if (!(volume > 0)) throw std::invalid_argument("ContactSet: volume must be positive");
  if (compression_axis < 0 || compression_axis > 2)
    throw std::invalid_argument("ContactSet: compression axis must be 0, 1 or 2");
  for (std::size_t c = 0; c < n; ++c) {
    if (points[c] < kSimple || points[c] > kTriple)
      throw std::invalid_argument("ContactSet: contact " + std::to_string(c) + " has a class outside 1..3");
    const bool i_ok = particle_i[c] >= 0 && particle_i[c] < particle_count;
    const bool j_ok = is_wall(c) || (particle_j[c] >= 0 && particle_j[c] < particle_count);
    if (!i_ok || !j_ok)
      throw std::invalid_argument("ContactSet: contact " + std::to_string(c) + " names an unknown particle");
    if (!(branch_of(c).squaredNorm() > 0))
      throw std::invalid_argument("ContactSet: contact " + std::to_string(c) + " has a zero branch vector");
  }
}

ContactSet select(const ContactSet& set, const std::function<bool(const ContactSet&, std::size_t)>& keep) {
  ContactSet subset;
  subset.particle_count = set.particle_count;
  subset.volume = set.volume;
  subset.compression_axis = set.compression_axis;
  for (std::size_t c = 0; c < set.size(); ++c)
    if (keep(set, c))
      subset.add(set.particle_i[c], set.particle_j[c], set.branch_of(c), set.force_of(c), set.points[c],
                 set.is_wall(c));
  return subset;
}

ContactSet particle_contacts(const ContactSet& set, int points) {
  return select(set, [points](const ContactSet& s, std::size_t c) {
    return !s.is_wall(c) && (points == 0 || s.points[c] == points);
  });
}

}  // namespace polyshear::analyze
