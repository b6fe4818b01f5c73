#pragma once
// Stability at the extremes (issue 7): small confined or resting scenes at the
// edges of the parameter space, each stepped a fixed number of steps and measured.
// The scenes (scene, parameter, values; bodies; steps at scale 1):
//   friction     mu                 0, 0.5, 10       deposit + compression of 64 spheres at sigma0 = 1e4 Pa; 1200
//   size_ratio   d_max/d_min        3, 10            64 bidisperse spheres, 50/50 by number (mass ratio 1e3); 1200
//   confinement  sigma0_Pa          1e2 ... 1e7      as friction at mu = 0.5; 1200
//   time_step    dt_s               1e-6 ... 1e-2    the mu = 0.5 packing compressed once to the protocol's
//                                                    equilibrium at dt = 2e-4, then run at dt; 200
//   flat         aspect             10               30 boxes 10:10:1, deposited and compressed; 2000
//   needle       aspect             10               30 boxes 10:1:1, deposited and compressed; 2000
//   simple_cubic sigma0_Pa          1e4              64 touching spheres on a cubic lattice, walls touching; 300
//   fcc          sigma0_Pa          1e4              63 touching spheres on an FCC lattice, walls touching; 300
//   cube_stack   sigma0_Pa          1e4              27 cubes face to face (coplanar faces, aligned contacts); 300
//   rest_pyramid steps              1e5              14 spheres in a square pyramid on a floor, gravity; 1e5
//   rest_tower   steps              1e5              3 cubes stacked on a floor, gravity; 1e5
// Each confined scene has six stress-driven walls at sigma0, zero gravity, e = 0,
// friction 0 with the walls, the study's stepping defaults (theta 1/2, NLGS
// tolerance 1.666e-4 capped at 1000 sweeps, a subspace step every 10 sweeps (the
// SweepChoice's default), wall speed limit 0.25 m/s), the walls
// made heavy enough that at h = 2e-4 the speed limit lets them exert sigma0
// (check_wall_speed_limit; the time-step sweep keeps them, so a large h is refused).
//
// Measures of a run (the row):
//   max_overlap_over_d    largest overlap of any contact point over the run / the
//                         smallest particle size d (for flat and needle boxes, whose
//                         thickness is d/14 and d/10, the note gives it over the thickness);
//   energy_drift          largest rise of E above its running minimum over the run,
//                         over the energy scale: E only decreases through e = 0
//                         contacts, so any rise is energy the scheme made.
//                         Confined: E = kinetic (particles and walls) + sigma0 V,
//                         scale N sigma0 d_mean^3. Rest: E = kinetic + sum m g z,
//                         scale M g d_mean (M the total mass);
//   stress_residual       over the last quarter of the steps, mean stresses compared.
//                         Confined: max over the six walls and the three diagonal
//                         components of the internal stress (protocol/measure) of
//                         |mean - sigma0| / sigma0. Rest: |floor force - weight| / weight;
//   sweeps_median, sweeps_max, unconverged_fraction   of the NLGS over every step.
// A scene whose state becomes non-finite, or that throws otherwise, is a row with
// finished = false, the measures absent (NaN) and the message in note.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "protocol/deposit.hpp"
#include "protocol/loading.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear {

// Seed of every deposit of the table by default (the ordered scenes need none).
inline constexpr std::uint64_t extremes_seed = 2009;

// What a case builds: the packing, how it is stepped, for how long, under what.
struct ExtremeSetup {
  Packing packing;
  StepOptions options;
  long steps = 0;
  double sigma0 = 0;  // > 0: confined at sigma0 (stress-driven walls); 0: a rest under options.gravity
  std::string note;   // what the builder wants the row to say (e.g. how it prepared the packing)
  double thickness = 0;  // > 0 for thin bodies: their smallest dimension, the overlap is also told against it
};

struct ExtremeCase {
  std::string scene;
  std::string parameter;
  double value = 0;
  std::function<ExtremeSetup()> build;
};

struct ExtremeRow {
  std::string scene;
  std::string parameter;
  double value = 0;
  int bodies = 0;   // particles (walls not counted)
  long steps = 0;   // steps completed
  bool finished = false;
  bool nan = false;
  double max_overlap_over_d = NAN;
  double settled_overlap_over_d = NAN;  // the largest over the last quarter of the steps
  double resting_overlap_over_d = NAN;  // the median over it: between a late impact's spikes
  double energy_drift = NAN;
  double stress_residual = NAN;
  double sweeps_median = NAN;
  int sweeps_max = 0;
  double unconverged_fraction = NAN;
  double wall_seconds = 0;
  std::string note;
};

// Every case of the table, step counts multiplied by steps_scale (> 0; each case
// keeps at least 8 steps), its deposits drawn with `seed`. A compaction is chaotic:
// another seed is another trajectory of the same scene, which says whether a row's
// measure belongs to the scene or to one run of it (docs/extremes.md, item 2).
std::vector<ExtremeCase> extreme_cases(double steps_scale, std::uint64_t seed = extremes_seed);

// How every scene's NLGS combines its sweeps (convergence.hpp); the rest of the
// stepping is the scene's own.
struct SweepChoice {
  // the study's (study_step_options), unless a row of the table asks otherwise
  SweepMethod method = study_step_options().nlgs.method;
  int subspace_every = study_step_options().nlgs.subspace_every;
  int subspace_iterations = study_step_options().nlgs.subspace_iterations;
  int newton_points = study_step_options().newton_points;
  void apply_to(StepOptions& options) const {
    options.nlgs.method = method;
    options.nlgs.subspace_every = subspace_every;
    options.nlgs.subspace_iterations = subspace_iterations;
    options.newton_points = newton_points;
  }
};

// Builds and runs one case, its NLGS combining the sweeps as `sweeps` says. A failure
// of the scene (non-finite state, an exception from the engine) is recorded in the
// row, not thrown.
ExtremeRow run_extreme_case(const ExtremeCase& extreme, const SweepChoice& sweeps = {});

}  // namespace polyshear
