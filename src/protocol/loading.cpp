#include "protocol/loading.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polyshear {
namespace {

constexpr int particle_material = 0;
constexpr int wall_material = 1;
constexpr std::size_t bottom = 4, top = 5;

StressCheck stress_check(const Packing& packing, const MoreauJean& stepper, double confining) {
  StressCheck check{stepper.time(), {}};
  check.relative[0] = invariants(internal_stress(packing, stepper)).p / confining;
  const auto walls = wall_stresses(packing, stepper);
  for (std::size_t k = 0; k < walls.size(); ++k) check.relative[k + 1] = walls[k] / confining;
  return check;
}

// largest |mean - 1| over the window, one mean per stress
double mean_mismatch(const std::deque<StressCheck>& window) {
  double mismatch = 0;
  for (std::size_t k = 0; k < 7; ++k) {
    double sum = 0;
    for (const auto& check : window) sum += check.relative[k];
    mismatch = std::max(mismatch, std::abs(sum / double(window.size()) - 1));
  }
  return mismatch;
}

}  // namespace

void apply_contact_laws(Packing& packing, const ContactLaws& laws) {
  set_contact_law(packing.scene, particle_material, particle_material, laws.particle_friction, laws.restitution);
  set_contact_law(packing.scene, particle_material, wall_material, laws.wall_friction, laws.restitution);
}

StepOptions study_step_options() {
  StepOptions options;
  options.wall_speed_limit = 0.25;
  options.nlgs.subspace_every = study_subspace_every;
  return options;
}

void check_wall_speed_limit(const Packing& packing, const StepOptions& options) {
  const Scene& scene = packing.scene;
  const double h = options.time_step, limit = options.wall_speed_limit;
  for (int wall : packing.walls) {
    const auto w = std::size_t(wall);
    if (scene.loading.drive[w] != Drive::stress) continue;
    const double area = wall_area(scene, scene.state.position, wall);
    const double cap = scene.model.mass[w] * limit / (h * area);
    if (scene.loading.drive_value[w] <= cap) continue;
    char message[400];
    std::snprintf(message, sizeof message,
                  "%s: the wall speed limit %.3g m/s caps the stress it can exert at dt %.3g s to m v / (dt A) "
                  "= %.3g Pa, below its %.3g Pa; raise --wall-speed-limit to %.3g m/s, lower --dt to %.3g s or make "
                  "the walls heavier (deposit --wall-mass-factor)",
                  body_name(packing, wall).c_str(), limit, h, cap, scene.loading.drive_value[w],
                  scene.loading.drive_value[w] * h * area / scene.model.mass[w], scene.model.mass[w] * limit /
                  (scene.loading.drive_value[w] * area));
    throw std::invalid_argument(message);
  }
}

void start_compression(Packing& packing, const CompressionParams& params) {
  ContactLaws compaction = params.laws;
  if (!std::isnan(params.compaction_friction)) compaction.particle_friction = params.compaction_friction;
  apply_contact_laws(packing, compaction);
  for (int wall : packing.walls) set_drive(packing.scene, wall, Drive::stress, params.confining);
}

bool settle_after_compaction(Packing& packing, const MoreauJean& stepper, const CompressionParams& params,
                             CompressionState& state) {
  if (!state.in_equilibrium || state.settling || std::isnan(params.compaction_friction)) return false;
  state.compacted = {state.time, state.steps, state.solid_fraction, coordination(packing, stepper).z};
  apply_contact_laws(packing, params.laws);
  state.settling = true;
  state.in_equilibrium = false;
  state.quiet_since = -1;
  state.quiet_window.clear();
  return true;
}

void update_compression(const Packing& packing, const MoreauJean& stepper, const CompressionParams& params,
                        CompressionState& state) {
  state.time = stepper.time();
  state.kinetic = relative_kinetic_energy(packing, stepper, params.confining);
  state.solid_fraction = solid_fraction(packing);
  if (state.kinetic > params.kinetic_tolerance) {
    state.quiet_since = -1;
    state.quiet_window.clear();
  } else if (state.quiet_since < 0) {
    state.quiet_since = state.time;
  }
  // the window keeps the checks of the last quiet_time (at least the newest one)
  state.quiet_window.push_back(stress_check(packing, stepper, params.confining));
  while (state.quiet_window.size() > 1 && state.time - state.quiet_window.front().time > params.quiet_time)
    state.quiet_window.pop_front();
  state.stress_mismatch = mean_mismatch(state.quiet_window);
  state.in_equilibrium = state.quiet_since >= 0 && state.time - state.quiet_since >= params.quiet_time &&
                         state.stress_mismatch <= params.stress_tolerance;
}

void start_shear(Packing& packing, const ShearParams& params) {
  apply_contact_laws(packing, params.laws);
  for (std::size_t k = 0; k < 4; ++k) set_drive(packing.scene, packing.walls[k], Drive::stress, params.confining);
  set_drive(packing.scene, packing.walls[bottom], Drive::fixed, 0);
  set_drive(packing.scene, packing.walls[top], Drive::velocity, params.velocity);
}

ShearReference shear_reference(const Packing& packing) {
  const Box box = box_of(packing);
  return {box.extent(), box.volume()};
}

SeriesRow measure_shear(const Packing& packing, const MoreauJean& stepper, const StepReport& report,
                        const ShearReference& reference, const ShearParams& params) {
  SeriesRow row;
  row.time = stepper.time();
  row.step = report.step;
  const Box box = box_of(packing);
  row.extent = box.extent();
  row.wall_stress = wall_stresses(packing, stepper);
  for (std::size_t k = 0; k < 6; ++k)
    row.wall_force[k] = row.wall_stress[k] * wall_area(packing.scene, packing.scene.state.position, packing.walls[k]);
  row.stress = internal_stress(packing, stepper);
  const Vec3 shortening = reference.extent - row.extent;  // dL, dl, dH
  row.eps1 = std::log1p(shortening.z() / reference.extent.z());
  row.eps2 = std::log1p(shortening.x() / reference.extent.x());
  row.eps3 = std::log1p(shortening.y() / reference.extent.y());
  row.epsp = std::log1p((box.volume() - reference.volume) / reference.volume);
  row.epsq = row.eps1 - row.eps2;
  const auto stress = invariants(row.stress);
  row.p = stress.p;
  row.q = stress.q;
  row.z = coordination(packing, stepper).z;
  row.kinetic_energy = kinetic_energy(packing.scene);
  row.sweeps = report.sweeps;
  row.residual = report.residual;
  row.natural_residual = report.natural_residual;
  // I = (dH/dt / H) sqrt(m / (d p)) (eq. 3) with m the mean particle mass: the paper
  // says "total mass", but only a particle's mass gives its I ~ 1e-3 (GDR MiDi's
  // I = strain rate x d / sqrt(p / density))
  const double strain_rate = params.velocity / row.extent.z();
  const double pressure = std::max(stress.p, 1e-300);
  const double particle_mass = total_particle_mass(packing) / packing.particles;
  row.inertial_number = strain_rate * std::sqrt(particle_mass / (mean_particle_diameter(packing) * pressure));
  row.largest_overlap = stepper.largest_overlap();
  row.vertical_strain = shortening.z() / reference.extent.z();
  return row;
}

}  // namespace polyshear
