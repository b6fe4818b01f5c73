#include "protocol/extremes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include "protocol/loading.hpp"
#include "shape/hull.hpp"

namespace polyshear {
namespace {

constexpr double diameter = 0.025;  // m, the paper's smallest class
constexpr double density = 2700;    // kg/m^3
constexpr double standard_sigma0 = 1e4;
constexpr double standard_friction = 0.5;
constexpr int particle_material = 0;  // the materials apply_contact_laws sets
constexpr int wall_material = 1;

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

long scaled(double base_steps, double scale) { return std::max(8L, std::lround(base_steps * scale)); }

// The study's stepping defaults at step h (the case's SweepChoice then sets how the
// NLGS combines its sweeps).
StepOptions study_options(double time_step) {
  StepOptions options = study_step_options();
  options.time_step = time_step;
  return options;
}

// Walls heavy enough that the speed limit lets them exert twice sigma0 from rest
// (check_wall_speed_limit): else a stiff confinement is never reached. Returns the
// factor applied to their masses (1: the deposit's walls were heavy enough).
double walls_able_to_push(Packing& packing, const StepOptions& options, double sigma0) {
  Scene& scene = packing.scene;
  double factor = 1;
  for (int wall : packing.walls) {
    const double area = wall_area(scene, scene.state.position, wall);
    const double needed = 2 * sigma0 * options.time_step * area / options.wall_speed_limit;
    factor = std::max(factor, needed / scene.model.mass[std::size_t(wall)]);
  }
  for (int wall : packing.walls) scene.model.mass[std::size_t(wall)] *= factor;
  return factor;
}

ExtremeSetup confined(Packing packing, double friction, double sigma0, long steps) {
  CompressionParams params;
  params.confining = sigma0;
  params.laws.particle_friction = friction;
  start_compression(packing, params);
  ExtremeSetup setup{std::move(packing), study_options(2e-4), steps, sigma0, ""};
  if (const double factor = walls_able_to_push(setup.packing, setup.options, sigma0); factor > 1)
    setup.note = "walls " + fixed(factor, 1) + " x heavier than the deposit's, for the wall speed limit";
  return setup;
}

// The study's deposit (initial solid fraction 0.25: at the wall speed limit the
// walls close in within a few hundred steps, the rest of the run settles); a
// bidisperse one of 64 needs a looser start to place its large spheres.
Packing sphere_deposit(const std::vector<SizeClass>& sizes, int particles, std::uint64_t seed,
                       double initial_solid_fraction = 0.25) {
  DepositParams params;
  params.initial_solid_fraction = initial_solid_fraction;
  params.particles = particles;
  params.sizes = sizes;
  params.density = density;
  params.seed = seed;
  params.box_sizing = DepositParams::BoxSizing::scaled;  // the table's scenes as they were measured
  return deposit_spheres(params);
}

// Boxes of half extents `half` (x the longest), deposited at random orientations
// with bounding spheres apart: the loose fraction a box allows is its volume over
// its bounding sphere's times about 0.2 (30 of them in a box).
Packing box_deposit(const Vec3& half, int particles, std::uint64_t seed) {
  const LibraryShape shape = normalize_shape(box_polyhedron(half));
  DepositParams params;
  params.particles = particles;
  params.sizes = {{diameter, 1.0}};
  params.density = density;
  params.seed = seed;
  params.initial_solid_fraction = 0.2 * shape.volume / (std::numbers::pi / 6);
  params.target_solid_fraction = std::min(0.5, 4 * params.initial_solid_fraction);
  params.box_sizing = DepositParams::BoxSizing::scaled;
  return deposit_polyhedra(params, {shape});
}

// 30 boxes of half extents proportional to `half` (z the thinnest) compressed at sigma0.
ExtremeSetup thin_boxes(const Vec3& half, long steps, std::uint64_t seed) {
  ExtremeSetup setup = confined(box_deposit(half, 30, seed), standard_friction, standard_sigma0, steps);
  setup.thickness = diameter * half.z() / half.norm();  // d = 2 |half|
  return setup;
}

// A packing of the given bodies (added by `add_particles` with material 0) inside
// the walls of [lo, hi].
template <typename AddParticles>
Packing packing_in_box(const Vec3& lo, const Vec3& hi, AddParticles add_particles) {
  Packing packing;
  add_material(packing.scene);
  add_material(packing.scene);
  add_particles(packing.scene);
  packing.particles = packing.scene.body_count();
  packing.density = density;
  packing.library_shape.assign(std::size_t(packing.particles), -1);
  packing.hull_library_shape.assign(packing.scene.model.hulls.size(), -1);
  add_weighted_box_walls(packing, lo, hi, 1.0, wall_material);
  return packing;
}

Packing spheres_in_box(const std::vector<Vec3>& centres, const Vec3& lo, const Vec3& hi) {
  return packing_in_box(lo, hi, [&](Scene& scene) {
    for (const Vec3& centre : centres) add_sphere(scene, centre, diameter / 2, density, particle_material);
  });
}

// Cubes of size d (edge d / sqrt 3), axis-aligned: the hull is used as built, not
// turned to a principal frame (a cube's inertia is isotropic, any frame is principal).
Packing cubes_in_box(const std::vector<Vec3>& centres, const Vec3& lo, const Vec3& hi) {
  const double edge = diameter / std::sqrt(3.0);
  const ConvexPolyhedron cube = box_polyhedron(Vec3::Constant(edge / 2));
  const MassProperties mass = mass_properties(cube);
  return packing_in_box(lo, hi, [&](Scene& scene) {
    const int hull = add_hull(scene, make_contact_hull(cube.vertices, cube.faces, 1.0));
    for (const Vec3& centre : centres)
      add_polyhedron(scene, hull, centre, Quat::Identity(), density * mass.volume, density * mass.inertia.diagonal(),
                     particle_material);
  });
}

// n^3 touching spheres on a simple cubic lattice, the walls touching the outer layers.
ExtremeSetup simple_cubic(long steps) {
  constexpr int n = 4;
  std::vector<Vec3> centres;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) centres.push_back(diameter * (Vec3(i, j, k) + Vec3::Constant(0.5)));
  return confined(spheres_in_box(centres, Vec3::Zero(), Vec3::Constant(n * diameter)), standard_friction,
                  standard_sigma0, steps);
}

// FCC: the sites sqrt(2) r (i, j, k) with i + j + k even (neighbours 2r apart), the
// walls on (100) planes touching half of the outer sites.
ExtremeSetup fcc(long steps) {
  constexpr int n = 5;
  const double r = diameter / 2;
  std::vector<Vec3> centres;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        if ((i + j + k) % 2 == 0) centres.push_back(Vec3::Constant(r) + std::sqrt(2.0) * r * Vec3(i, j, k));
  const double extent = 2 * r + std::sqrt(2.0) * r * (n - 1);
  return confined(spheres_in_box(centres, Vec3::Zero(), Vec3::Constant(extent)), standard_friction, standard_sigma0,
                  steps);
}

ExtremeSetup cube_stack(long steps) {
  constexpr int n = 3;
  const double edge = diameter / std::sqrt(3.0);
  std::vector<Vec3> centres;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) centres.push_back(edge * (Vec3(i, j, k) + Vec3::Constant(0.5)));
  return confined(cubes_in_box(centres, Vec3::Zero(), Vec3::Constant(n * edge)), standard_friction, standard_sigma0,
                  steps);
}

ExtremeSetup resting(Packing packing, long steps) {
  apply_contact_laws(packing, ContactLaws{standard_friction, 0, 0});
  ExtremeSetup setup{std::move(packing), study_options(2e-4), steps, 0, ""};
  setup.options.gravity = Vec3(0, 0, -9.81);
  return setup;
}

// A 3 x 3 base between fixed walls, a 2 x 2 layer in its pockets, one on top:
// oblique contacts that friction must hold.
ExtremeSetup rest_pyramid(long steps) {
  const double r = diameter / 2;
  std::vector<Vec3> centres;
  for (int layer = 0; layer < 3; ++layer) {
    const int side = 3 - layer;
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        centres.push_back(Vec3(r * (1 + layer + 2 * i), r * (1 + layer + 2 * j), r + layer * std::sqrt(2.0) * r));
  }
  return resting(spheres_in_box(centres, Vec3::Zero(), Vec3(6 * r, 6 * r, 8 * r)), steps);
}

// Three cubes face on face, the side walls away from them.
ExtremeSetup rest_tower(long steps) {
  const double edge = diameter / std::sqrt(3.0);
  std::vector<Vec3> centres;
  for (int k = 0; k < 3; ++k) centres.push_back(Vec3(0, 0, edge * (k + 0.5)));
  return resting(cubes_in_box(centres, Vec3(-edge, -edge, 0), Vec3(edge, edge, 4 * edge)), steps);
}

// The friction-0.5 packing compressed to the protocol's equilibrium (its criterion,
// checked every 20 steps, at most 20000 steps) at the study's step, once for every
// time step: each step size then starts from the same packing in equilibrium.
struct PreparedPacking {
  Packing packing;
  std::string note;
};

PreparedPacking compressed_to_equilibrium(std::uint64_t seed) {
  CompressionParams params;
  params.confining = standard_sigma0;
  params.laws.particle_friction = standard_friction;
  ExtremeSetup setup = confined(sphere_deposit({{diameter, 1.0}}, 64, seed), standard_friction, standard_sigma0, 0);
  MoreauJean stepper(setup.packing.scene, setup.options);
  CompressionState state;
  constexpr long most_steps = 20000;
  long steps = 0;
  for (; !state.in_equilibrium && steps < most_steps; steps += params.check_every) {
    for (int step = 0; step < params.check_every; ++step) stepper.step();
    check_finite_state(setup.packing, stepper.time());
    update_compression(setup.packing, stepper, params, state);
  }
  for (Vec3& v : setup.packing.scene.state.velocity) v.setZero();
  for (Vec3& w : setup.packing.scene.state.angular_velocity) w.setZero();
  const std::string how = (state.in_equilibrium ? "from equilibrium after " : "from no equilibrium after ") +
                          std::to_string(steps) + " steps at dt 2e-4";
  return {std::move(setup.packing), how};
}

ExtremeSetup time_step_case(const PreparedPacking& prepared, double time_step, long steps) {
  ExtremeSetup setup{prepared.packing, study_options(time_step), steps, standard_sigma0, prepared.note};
  return setup;
}

std::vector<ExtremeCase> sphere_cases(double scale, std::uint64_t seed) {
  std::vector<ExtremeCase> cases;
  const long steps = scaled(1200, scale);
  for (double mu : {0.0, 0.5, 10.0})
    cases.push_back({"friction", "mu", mu, [=] {
                       return confined(sphere_deposit({{diameter, 1.0}}, 64, seed), mu, standard_sigma0, steps);
                     }});
  for (double ratio : {3.0, 10.0})
    cases.push_back({"size_ratio", "d_max/d_min", ratio, [=] {
                       return confined(sphere_deposit({{diameter, 0.5}, {diameter / ratio, 0.5}}, 64, seed, 0.15),
                                       standard_friction, standard_sigma0, steps);
                     }});
  for (double sigma0 : {1e2, 1e3, 1e4, 1e5, 1e6, 1e7})
    cases.push_back({"confinement", "sigma0_Pa", sigma0, [=] {
                       return confined(sphere_deposit({{diameter, 1.0}}, 64, seed), standard_friction, sigma0, steps);
                     }});
  // the sweep's cases share one preparation, made when the first of them runs
  auto prepared = std::make_shared<std::optional<PreparedPacking>>();
  const long time_step_steps = scaled(200, scale);
  for (double dt : {1e-6, 1e-5, 1e-4, 1e-3, 1e-2})
    cases.push_back({"time_step", "dt_s", dt, [=] {
                       if (!prepared->has_value()) *prepared = compressed_to_equilibrium(seed);
                       return time_step_case(**prepared, dt, time_step_steps);
                     }});
  return cases;
}

std::vector<ExtremeCase> shape_and_order_cases(double scale, std::uint64_t seed) {
  const long compress = scaled(2000, scale);
  const long ordered = scaled(300, scale);
  const long rest = scaled(1e5, scale);
  return {
      {"flat", "aspect", 10, [=] { return thin_boxes(Vec3(1, 1, 0.1), compress, seed); }},
      {"needle", "aspect", 10, [=] { return thin_boxes(Vec3(1, 0.1, 0.1), compress, seed); }},
      {"simple_cubic", "sigma0_Pa", standard_sigma0, [=] { return simple_cubic(ordered); }},
      {"fcc", "sigma0_Pa", standard_sigma0, [=] { return fcc(ordered); }},
      {"cube_stack", "sigma0_Pa", standard_sigma0, [=] { return cube_stack(ordered); }},
      {"rest_pyramid", "steps", double(rest), [=] { return rest_pyramid(rest); }},
      {"rest_tower", "steps", double(rest), [=] { return rest_tower(rest); }},
  };
}

// E of the header: what e = 0 contacts may only dissipate.
double mechanical_energy(const ExtremeSetup& setup) {
  const Scene& scene = setup.packing.scene;
  double energy = kinetic_energy(scene);
  if (setup.sigma0 > 0) {
    for (int wall : setup.packing.walls) {
      const auto w = std::size_t(wall);
      energy += 0.5 * scene.model.mass[w] * scene.state.velocity[w].squaredNorm();
    }
    return energy + setup.sigma0 * box_of(setup.packing).volume();
  }
  for (int body = 0; body < setup.packing.particles; ++body)
    energy -= scene.model.mass[std::size_t(body)] * setup.options.gravity.dot(scene.state.position[std::size_t(body)]);
  return energy;
}

double energy_scale(const ExtremeSetup& setup) {
  const double d = mean_particle_diameter(setup.packing);
  if (setup.sigma0 > 0) return setup.packing.particles * setup.sigma0 * d * d * d;
  return total_particle_mass(setup.packing) * setup.options.gravity.norm() * d;
}

// Means over the last quarter of the run of what must balance the loading.
class BalanceTail {
 public:
  void add(const ExtremeSetup& setup, const MoreauJean& stepper) {
    ++samples_;
    if (setup.sigma0 > 0) {
      const auto walls = wall_stresses(setup.packing, stepper);
      for (std::size_t k = 0; k < 6; ++k) wall_[k] += walls[k];
      internal_ += internal_stress(setup.packing, stepper).diagonal();
    } else {
      const int floor_wall = setup.packing.walls[4];
      floor_ -= setup.packing.scene.model.normal[std::size_t(floor_wall)].dot(stepper.contact_force(floor_wall));
    }
  }

  double residual(const ExtremeSetup& setup) const {
    if (setup.sigma0 > 0) {
      double worst = 0;
      for (double stress : wall_) worst = std::max(worst, std::abs(stress / samples_ - setup.sigma0));
      for (int axis = 0; axis < 3; ++axis) worst = std::max(worst, std::abs(internal_[axis] / samples_ - setup.sigma0));
      return worst / setup.sigma0;
    }
    const double weight = total_particle_mass(setup.packing) * setup.options.gravity.norm();
    return std::abs(floor_ / samples_ - weight) / weight;
  }

 private:
  long samples_ = 0;
  std::array<double, 6> wall_{};
  Vec3 internal_ = Vec3::Zero();
  double floor_ = 0;
};

// The upper median (a copy is partly sorted).
template <typename Value>
double median(std::vector<Value> values) {
  const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return double(*middle);
}

void run_and_measure(ExtremeSetup& setup, ExtremeRow& row) {
  check_wall_speed_limit(setup.packing, setup.options);
  MoreauJean stepper(setup.packing.scene, setup.options);
  const double d = smallest_size(setup.packing);
  const double scale = energy_scale(setup);
  const long tail_start = setup.steps - std::max(1L, setup.steps / 4);
  double lowest_energy = mechanical_energy(setup);
  double largest_rise = 0, largest_overlap = 0, settled_overlap = 0;
  long unconverged = 0;
  std::vector<int> sweeps;
  sweeps.reserve(std::size_t(setup.steps));
  std::vector<double> tail_overlaps;
  tail_overlaps.reserve(std::size_t(setup.steps - tail_start));
  BalanceTail balance;
  double projection_work = 0;  // the volume the position projection gave back (not made by the scheme)
  for (long step = 0; step < setup.steps; ++step) {
    const StepReport report = stepper.step();
    projection_work += report.projection_work;
    check_finite_state(setup.packing, stepper.time());
    row.steps = step + 1;
    sweeps.push_back(report.sweeps);
    unconverged += !report.converged;
    const double overlap = stepper.largest_overlap();
    largest_overlap = std::max(largest_overlap, overlap);
    const double energy = mechanical_energy(setup) - projection_work;
    largest_rise = std::max(largest_rise, energy - lowest_energy);
    lowest_energy = std::min(lowest_energy, energy);
    if (step >= tail_start) {
      balance.add(setup, stepper);
      settled_overlap = std::max(settled_overlap, overlap);
      tail_overlaps.push_back(overlap);
    }
  }
  row.max_overlap_over_d = largest_overlap / d;
  row.settled_overlap_over_d = settled_overlap / d;
  row.resting_overlap_over_d = median(tail_overlaps) / d;
  row.energy_drift = largest_rise / scale;
  row.stress_residual = balance.residual(setup);
  row.sweeps_median = median(sweeps);
  row.sweeps_max = *std::max_element(sweeps.begin(), sweeps.end());
  row.unconverged_fraction = double(unconverged) / double(setup.steps);
  std::vector<std::string> notes;
  if (!setup.note.empty()) notes.push_back(setup.note);
  if (setup.sigma0 > 0) notes.push_back("solid fraction " + fixed(solid_fraction(setup.packing), 3));
  if (setup.thickness > 0)
    notes.push_back("overlap " + fixed(largest_overlap / setup.thickness, 3) + " of the thickness, " +
                    fixed(settled_overlap / setup.thickness, 3) + " over the last quarter");
  setup.note.clear();
  for (const std::string& note : notes) setup.note += (setup.note.empty() ? "" : "; ") + note;
}

}  // namespace

std::vector<ExtremeCase> extreme_cases(double steps_scale, std::uint64_t seed) {
  if (!(steps_scale > 0)) throw std::invalid_argument("extremes: the steps scale must be > 0");
  std::vector<ExtremeCase> cases = sphere_cases(steps_scale, seed);
  for (ExtremeCase& extreme : shape_and_order_cases(steps_scale, seed)) cases.push_back(std::move(extreme));
  return cases;
}

ExtremeRow run_extreme_case(const ExtremeCase& extreme, const SweepChoice& sweeps) {
  ExtremeRow row;
  row.scene = extreme.scene;
  row.parameter = extreme.parameter;
  row.value = extreme.value;
  const auto start = std::chrono::steady_clock::now();
  try {
    ExtremeSetup setup = extreme.build();
    sweeps.apply_to(setup.options);
    row.bodies = setup.packing.particles;
    run_and_measure(setup, row);
    row.finished = true;
    row.note = setup.note;
  } catch (const NonFiniteState& error) {
    row.nan = true;
    row.note = error.what();
  } catch (const std::exception& error) {
    row.note = error.what();
  }
  if (!row.finished) {  // measures of a run cut short are absent, not partial
    row.max_overlap_over_d = row.energy_drift = row.stress_residual = row.sweeps_median = NAN;
    row.sweeps_max = 0;
    row.unconverged_fraction = NAN;
  }
  row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

}  // namespace polyshear
