#include "protocol/measure.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace polyshear {
namespace {

bool is_particle(const Packing& packing, int body) { return body >= 0 && body < packing.particles; }

}  // namespace

Box box_of(const Packing& packing) {
  const auto& position = packing.scene.state.position;
  Box box;
  for (int axis = 0; axis < 3; ++axis) {
    box.lo[axis] = position[std::size_t(packing.walls[std::size_t(2 * axis)])][axis];
    box.hi[axis] = position[std::size_t(packing.walls[std::size_t(2 * axis + 1)])][axis];
  }
  return box;
}

std::array<double, 6> wall_stresses(const Packing& packing, const MoreauJean& stepper) {
  std::array<double, 6> stresses{};
  const auto& scene = packing.scene;
  for (std::size_t k = 0; k < 6; ++k) {
    const int wall = packing.walls[k];
    const double force_inward = stepper.contact_force(wall).dot(scene.model.normal[std::size_t(wall)]);
    stresses[k] = -force_inward / wall_area(scene, scene.state.position, wall);
  }
  return stresses;
}

Mat3 internal_stress(const Packing& packing, const MoreauJean& stepper) {
  Mat3 moment = Mat3::Zero();
  const double h = stepper.options().time_step;
  for (const ContactRow& row : stepper.contact_rows()) {
    const Vec3 force_on_b = row.frame * row.impulse / h;
    if (is_particle(packing, row.body_b)) moment += force_on_b * row.lever_b.transpose();
    if (is_particle(packing, row.body_a)) moment -= force_on_b * row.lever_a.transpose();
  }
  // minus: the paper counts compression positive, while f (x) r is negative for a
  // particle squeezed by its neighbours (f points inwards, r outwards)
  return -0.5 * (moment + moment.transpose()) / box_of(packing).volume();
}

StressInvariants invariants(const Mat3& stress) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(stress, Eigen::EigenvaluesOnly);
  StressInvariants result;
  const Vec3 ascending = solver.eigenvalues();
  result.principal = Vec3(ascending[2], ascending[1], ascending[0]);
  result.p = ascending.sum() / 3;
  result.q = (ascending[2] - ascending[0]) / 3;
  return result;
}

Coordination coordination(const Packing& packing, const MoreauJean& stepper) {
  std::vector<int> contacts(std::size_t(packing.particles), 0);
  Coordination result;
  // rows of one pair are adjacent (detection emits them by identity)
  int last_a = -1, last_b = -1;
  bool last_bears = false;
  auto close_pair = [&] {
    if (!last_bears) return;
    if (is_particle(packing, last_a)) ++contacts[std::size_t(last_a)];
    if (is_particle(packing, last_b)) ++contacts[std::size_t(last_b)];
    if (is_particle(packing, last_a) && is_particle(packing, last_b)) ++result.force_bearing_pairs;
  };
  for (const ContactRow& row : stepper.contact_rows()) {
    if (row.body_a != last_a || row.body_b != last_b) {
      close_pair();
      last_a = row.body_a;
      last_b = row.body_b;
      last_bears = false;
    }
    last_bears = last_bears || row.impulse[0] > 0;
  }
  close_pair();
  result.is_rattler.resize(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    result.is_rattler[k] = contacts[k] < 2;
    result.rattlers += contacts[k] < 2;
  }
  const int active = packing.particles - result.rattlers;
  result.z = active > 0 ? 2.0 * result.force_bearing_pairs / active : 0;
  return result;
}

double solid_fraction(const Packing& packing) {
  return total_particle_mass(packing) / packing.density / box_of(packing).volume();
}

double mean_particle_diameter(const Packing& packing) {
  double sum = 0;
  for (int body = 0; body < packing.particles; ++body) sum += 2 * packing.scene.model.bounding_radius[std::size_t(body)];
  return sum / packing.particles;
}

double smallest_size(const Packing& packing) {
  double smallest = INFINITY;
  for (int body = 0; body < packing.particles; ++body)
    smallest = std::min(smallest, 2 * packing.scene.model.radius[std::size_t(body)]);
  return smallest;
}

double total_particle_mass(const Packing& packing) {
  double mass = 0;
  for (int body = 0; body < packing.particles; ++body) mass += packing.scene.model.mass[std::size_t(body)];
  return mass;
}

double relative_kinetic_energy(const Packing& packing, const MoreauJean& stepper, double sigma0) {
  const auto network = coordination(packing, stepper);
  const auto& model = packing.scene.model;
  const auto& state = packing.scene.state;
  double energy = 0;
  for (int body = 0; body < packing.particles; ++body) {
    const auto b = std::size_t(body);
    if (network.is_rattler[b]) continue;
    const Vec3 body_omega = state.orientation[b].conjugate() * state.angular_velocity[b];
    energy += 0.5 * model.mass[b] * state.velocity[b].squaredNorm() +
              0.5 * body_omega.dot(model.principal_inertia[b].cwiseProduct(body_omega));
  }
  const int bearing = packing.particles - network.rattlers;
  if (bearing == 0) return INFINITY;  // nothing carries load yet: far from equilibrium
  const double d = mean_particle_diameter(packing);
  return energy / bearing / (sigma0 * d * d * d);
}

void check_finite_state(const Packing& packing, double time) {
  const auto& state = packing.scene.state;
  for (std::size_t body = 0; body < state.position.size(); ++body)
    if (!state.position[body].allFinite() || !state.velocity[body].allFinite() ||
        !state.angular_velocity[body].allFinite())
      throw NonFiniteState("the state became non-finite (NaN or inf) at t = " + std::to_string(time) + " s, " +
                           body_name(packing, int(body)) + "; try a smaller --dt");
}

}  // namespace polyshear
