#pragma once
// The NLGS stopping test, LMGC90 style, measured on the change of the impulses
// between two sweeps in each contact's energy norm |x|_W^2 = x^T W_c x, i.e. on
// the relative velocity change the impulses cause (Cambou & Jean), which weighs
// wall and particle contacts alike whatever their masses:
//   Quad = sqrt( sum_c |dr_c|_W^2 / sum_c |r_c|_W^2 )
//   Maxm = max_c |dr_c|_W / sqrt( sum_c |r_c|_W^2 / n )
// A sweep that changes nothing has converged, loaded or not; and a change at the
// rounding level of the velocities involved counts as nothing: a contact whose
// change moves its velocity by at most 1e-13 v_c, v_c^2 the sum of the squared
// velocities whose difference makes its relative velocity (else an unloaded contact
// between two bodies moving together would chase rounding noise forever).
#include <algorithm>
#include <cmath>

#include "math/types.hpp"
#include "solve/coulomb_local.hpp"

namespace polyshear {

enum class ConvergenceNorm { quad, maxm };

// How the sweeps are combined (moreau_jean.cpp says the maths):
//   gauss_seidel  plain sweeps, each contact solved with the others frozen;
//   nncg          the same sweeps, each followed by a conjugate-direction step
//                 (Silcowitz, Niebe & Erleben 2010), restarted when it stops paying:
//                 the same natural-map residual in 2-2.3x less time on the study's
//                 shears (replays), but whole shears of 1000 spheres came out with a
//                 critical q/p 0.011 higher than Gauss-Seidel's at the same
//                 tolerance, beyond the packings' scatter, so it is not the default
//                 (docs/benchmarks.md). Over-relaxed and symmetric sweeps were
//                 measured too and lost (same page).
// gauss_seidel adds subspace steps (subspace_every below); nncg takes none, whatever
// subspace_every says: its conjugate directions would count a subspace step's change
// as a sweep's.
enum class SweepMethod { gauss_seidel, nncg };

struct NlgsOptions {
  ConvergenceNorm norm = ConvergenceNorm::quad;
  double tolerance = 1.666e-4;
  // A capped NLGS carries forces a finite number of contacts per step (Unger et al.
  // 2002): the cap must exceed the number of contact layers across the sample.
  int max_sweeps = 1000;
  SweepMethod method = SweepMethod::gauss_seidel;
  // gauss_seidel: every subspace_every sweeps (0: never), a conjugate-gradient solve
  // of the contacts that stick, subspace_iterations products long (Nlgs::subspace_step).
  // The library's default is plain sweeps; the programs' is the study's,
  // study_subspace_every below.
  int subspace_every = 0;
  int subspace_iterations = 10;
  LocalSolverOptions local;
};

// The subspace steps of the study and of the programs' defaults (physics 5): to the
// same natural-map residual 1.3-2x faster than plain sweeps on its shear steps, the
// whole tests within the packings' scatter (docs/benchmarks.md, "Subspace steps").
inline constexpr int study_subspace_every = 10;

// The subspace_every a solve runs: 0 under nncg.
inline int effective_subspace_every(const NlgsOptions& options) {
  return options.method == SweepMethod::gauss_seidel ? options.subspace_every : 0;
}

class SweepChange {
 public:
  void add(const Vec3& change, const Vec3& impulse, const Mat3& delassus, double velocity_scale_squared) {
    add_products(change.dot(delassus * change), impulse.dot(delassus * impulse), delassus(0, 0),
                 velocity_scale_squared);
  }
  // the same from dr^T W dr and r^T W r, when the sweep has formed W dr and W r already
  void add_products(double change_squared, double impulse_squared, double delassus_nn, double velocity_scale_squared) {
    count_change(std::max(0.0, change_squared), delassus_nn, velocity_scale_squared);
    impulse_sum_ += std::max(0.0, impulse_squared);
    ++count_;
  }
  void add_normal(double change, double impulse, double delassus_nn, double velocity_scale_squared) {
    count_change(delassus_nn * change * change, delassus_nn, velocity_scale_squared);
    impulse_sum_ += delassus_nn * impulse * impulse;
    ++count_;
  }
  // a row whose impulse is 0 before and after: what add_products(0, 0, ...) adds
  void add_unchanged() { ++count_; }
  // the sums of `other` (rows swept apart) added to these
  void absorb(const SweepChange& other) {
    change_sum_ += other.change_sum_;
    change_max_ = std::max(change_max_, other.change_max_);
    impulse_sum_ += other.impulse_sum_;
    count_ += other.count_;
  }
  // sum_c |dr_c|_W^2 over the contacts whose change is above rounding
  double change_squared() const { return change_sum_; }
  // sum_c |r_c|_W^2
  double impulse_squared() const { return impulse_sum_; }
  double value(ConvergenceNorm norm) const {
    if (change_sum_ == 0) return 0;
    if (impulse_sum_ == 0) return INFINITY;
    if (norm == ConvergenceNorm::quad) return std::sqrt(change_sum_ / impulse_sum_);
    return std::sqrt(change_max_ / (impulse_sum_ / static_cast<double>(count_)));
  }

 private:
  // |dr|_W^2 W_nn is about the square of the velocity change dr causes
  void count_change(double change_squared, double delassus_nn, double velocity_scale_squared) {
    if (change_squared * delassus_nn <= 1e-26 * velocity_scale_squared) return;
    change_sum_ += change_squared;
    change_max_ = std::max(change_max_, change_squared);
  }

  double change_sum_ = 0;
  double change_max_ = 0;
  double impulse_sum_ = 0;
  long count_ = 0;
};

}  // namespace polyshear
