// polyshear_bench packing: the engine's cost on a dense packing the protocol made.
// The lattice modes time a packing still being compacted; this one starts from a
// compressed packing file (a `compress` stage output, e.g. results/default/S2/
// compress.h5) and times the study's own regime, the quasistatic triaxial shear.
// To reach sizes beyond the file's, the packing is tiled (tiling.hpp). The
// seams and the cut top are not in equilibrium: the settle steps, all six walls
// stress-driven at sigma0, close them; then the top wall moves down at the shear
// speed, the bottom one is fixed and the four lateral ones keep sigma0, and the
// timed steps are the shear's. Physics: the pipeline's defaults (sigma0 = 10 kPa,
// mu 0.5 between grains and 0 with the walls, h = 2e-4 s, theta 0.5, tolerance
// 1.666e-4, cap 1000 sweeps, subspace steps every 10 sweeps, walls no faster than
// 0.25 m/s, top wall 0.1 m/s).
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "io/packing_file.hpp"
#include "modes.hpp"
#include "protocol/loading.hpp"
#include "protocol/measure.hpp"
#include "tiling.hpp"
#include "timing.hpp"

namespace polyshear::bench {

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: polyshear_bench packing FILE.h5 [particles >= 1, default: the file's] "
               "[settle steps >= 0 = 200] [timed steps >= 1 = 50]\n");
  return 2;
}

}  // namespace

int packing_main(int argc, char** argv) {
  if (argc < 1 || argc > 4) return usage();
  Packing source;
  try {
    source = read_packing(argv[0]);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "polyshear_bench packing: %s\n", error.what());
    return 1;
  }
  const int particles = argc > 1 ? std::atoi(argv[1]) : source.particles;
  const int settle_steps = argc > 2 ? std::atoi(argv[2]) : 200;
  const int timed_steps = argc > 3 ? std::atoi(argv[3]) : 50;
  if (particles < 1 || settle_steps < 0 || timed_steps < 1) return usage();

  Packing packing = tiled(source, particles);
  const StepOptions options = study_step_options();
  const CompressionParams compression;
  const ShearParams shear;
  start_compression(packing, compression);
  MoreauJean stepper(packing.scene, options);
  const double settle_seconds = settle(stepper, settle_steps);
  const double settled_fraction = solid_fraction(packing);

  start_shear(packing, shear);
  const Totals totals = time_steps(stepper, timed_steps);
  const bool polyhedra = packing.scene.model.shape[0] == ShapeKind::polyhedron;
  const Box box = box_of(packing);
  std::printf("packing                        %s (%d %s)\n", argv[0], source.particles,
              polyhedra ? "polyhedra" : "spheres");
  std::printf("particles                      %d (threads %d)\n", particles, omp_get_max_threads());
  std::printf("box L x L x H                  %.3f x %.3f x %.3f m\n", box.extent().x(), box.extent().y(),
              box.extent().z());
  std::printf("settle steps (isotropic)       %d (%.2f s), solid fraction then %.3f\n", settle_steps,
              settle_seconds, settled_fraction);
  std::printf("loading of the timed steps     triaxial shear at %.3g m/s, strain %.2e\n", shear.velocity,
              shear.velocity * options.time_step * timed_steps / box.extent().z());
  print_figures(totals, stepper, particles, smallest_size(packing));
  return 0;
}

}  // namespace polyshear::bench
