#pragma once
// The two loadings of the paper's protocol, stepped by the caller so that it can
// write series, snapshots and checkpoints between steps (the protocol knows no files).
#include <deque>
#include <limits>
#include <functional>

#include "protocol/measure.hpp"

namespace polyshear {

struct ContactLaws {
  double particle_friction = 0.5;  // particle-particle (paper 0.5)
  double wall_friction = 0;        // particle-wall (paper 0)
  double restitution = 0;          // normal, every contact (paper 0)
};
void apply_contact_laws(Packing& packing, const ContactLaws& laws);

// Isotropic compression: every wall stress-driven at sigma0, until equilibrium:
// relative kinetic energy <= kinetic_tolerance at every check for quiet_time without
// a break, and every wall stress and the mean internal stress, each averaged over
// the checks of that quiet_time, within stress_tolerance of sigma0.
// Why averaged: one step's stresses are its impulses over h, and they carry the part
// of the impulses an NLGS stopped at its sweep cap has not settled; in a large
// polyhedra packing that part swings the instantaneous stresses by several percent
// from step to step while the packing is at rest. Momentum balance holds on the mean
// over time, which is what a static equilibrium asserts.
struct CompressionParams {
  double confining = 1e4;          // sigma0, Pa
  ContactLaws laws;
  double kinetic_tolerance = 1e-4; // kinetic energy per particle / (sigma0 d^3)
  double stress_tolerance = 0.01;  // relative
  double quiet_time = 0.02;        // s
  double max_time = 60;            // s; not in equilibrium by then is an error
  int check_every = 20;            // steps between two evaluations of the criterion
  // Particle friction while compacting, then the laws' own for a second equilibrium
  // at sigma0 (a lower one packs denser: 0 gives the densest state); NaN: one phase,
  // at the laws' friction.
  double compaction_friction = std::numeric_limits<double>::quiet_NaN();
};

// The equilibrium the compaction reached, before the settling at the laws' friction.
struct Compacted {
  double time = 0;
  long steps = 0;
  double solid_fraction = 0;
  double z = 0;
};

// The stresses of one check, relative to sigma0: the internal mean stress, then
// the six walls.
struct StressCheck {
  double time = 0;
  std::array<double, 7> relative{};
};

struct CompressionState {
  double time = 0;
  long steps = 0;
  double kinetic = 0;           // relative kinetic energy
  double stress_mismatch = 0;   // largest relative deviation from sigma0 of the quiet window's means
  double quiet_since = -1;      // time the kinetic criterion started to hold, -1 if it does not
  double solid_fraction = 0;
  bool in_equilibrium = false;
  std::deque<StressCheck> quiet_window;  // the checks since quiet_since, oldest first
  bool settling = false;        // past the compaction: at the laws' friction (two phases only)
  Compacted compacted;          // the compaction's equilibrium, once settling
};

// The engine caps a stress-driven wall's free speed at options.wall_speed_limit
// (moreau_jean.hpp), so a wall at rest against a jammed packing pushes with at most
// m v_lim / (h A): a stress above that is never reached, and nothing said so (the
// extremes table found walls at 1e6 Pa carrying 6 % of it). Throws
// std::invalid_argument naming the wall, its cap and the ways out when
// sigma A h / m > v_lim for a stress-driven wall (A its current area, the largest
// of a compression).
void check_wall_speed_limit(const Packing& packing, const StepOptions& options);

// The step options every program and the study start from, where the library's own
// (StepOptions{}) are plain sweeps and free walls: a stress-driven wall's free speed
// capped at 0.25 m/s (the overlap of an impact, (1 - theta) h v, stays ~1e-3 d at the
// study's h) and a subspace step every study_subspace_every sweeps (physics 5).
StepOptions study_step_options();

// Sets the drives and laws for the compression.
void start_compression(Packing& packing, const CompressionParams& params);
// Evaluates the criterion after a step (call every check_every steps).
void update_compression(const Packing& packing, const MoreauJean& stepper, const CompressionParams& params,
                        CompressionState& state);
// At an equilibrium reached at the compaction friction: records it, sets the laws'
// friction and starts the criterion again (returns true); otherwise does nothing.
bool settle_after_compaction(Packing& packing, const MoreauJean& stepper, const CompressionParams& params,
                             CompressionState& state);

// Triaxial compression: the top wall (z+) moves down at `velocity`, the bottom (z-)
// is fixed, the four lateral walls are stress-driven at sigma0; until the vertical
// strain dH/H0 reaches max_strain.
struct ShearParams {
  double confining = 1e4;
  ContactLaws laws;
  double velocity = 0.1;   // m/s, downwards
  double max_strain = 0.3; // dH/H0
};
void start_shear(Packing& packing, const ShearParams& params);

// The box at the start of the shear, the reference of every strain.
struct ShearReference {
  Vec3 extent = Vec3::Zero();  // L (x), l (y), H (z)
  double volume = 0;
};

// One row of the shear's time series. Strains after the paper (section 3):
// eps1 = ln(1 + dH/H0) with dH = H0 - H (compression positive), eps2 = ln(1 + dL/L0)
// with dL = L0 - L, eps3 likewise with l; eps_p = ln(1 + dV/V0) with dV = V - V0
// (dilation positive); eps_q = eps1 - eps2.
struct SeriesRow {
  double time = 0;
  long step = 0;
  Vec3 extent = Vec3::Zero();
  std::array<double, 6> wall_force{};   // N, along each wall's inward normal, compressive positive
  std::array<double, 6> wall_stress{};  // Pa
  Mat3 stress = Mat3::Zero();           // internal, Pa
  double eps1 = 0, eps2 = 0, eps3 = 0, epsp = 0, epsq = 0;
  double p = 0, q = 0;
  double z = 0;
  double kinetic_energy = 0;  // J
  int sweeps = 0;
  double residual = 0;          // the NLGS stopping test's measure
  double natural_residual = 0;  // the step's natural-map residual over 1 + |q| (NaN in files made before it)
  double inertial_number = 0;
  double largest_overlap = 0;  // m
  double vertical_strain = 0;  // dH/H0
};

SeriesRow measure_shear(const Packing& packing, const MoreauJean& stepper, const StepReport& report,
                        const ShearReference& reference, const ShearParams& params);

ShearReference shear_reference(const Packing& packing);

}  // namespace polyshear
