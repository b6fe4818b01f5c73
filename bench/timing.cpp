#include "timing.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace polyshear::bench {

namespace {

// Pairs among a step's contact points (they come sorted by identity, a pair's points adjacent).
long pairs_of(const std::vector<ContactPoint>& points) {
  long pairs = 0;
  for (std::size_t k = 0; k < points.size(); ++k)
    pairs += k == 0 || points[k].body_a != points[k - 1].body_a || points[k].body_b != points[k - 1].body_b;
  return pairs;
}

}  // namespace

double settle(MoreauJean& stepper, int steps) {
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < steps; ++step) stepper.step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Totals time_steps(MoreauJean& stepper, int steps) {
  Totals totals;
  totals.steps = steps;
  const long rebuilds_before = stepper.broad_phase_rebuilds();
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < steps; ++step) {
    const StepReport report = stepper.step();
    totals.detection += report.detection_seconds;
    totals.solver += report.solver_seconds;
    totals.sweeps += report.sweeps;
    totals.capped_steps += !report.converged;
    totals.points += report.contact_points;
    totals.pairs += pairs_of(stepper.contact_points());
    totals.candidates += stepper.broad_phase_pair_count();
    totals.point_sweeps += static_cast<double>(report.contact_points) * report.sweeps;
    totals.natural_residuals.push_back(report.natural_residual);
  }
  totals.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  totals.rebuilds = stepper.broad_phase_rebuilds() - rebuilds_before;
  return totals;
}

void print_figures(const Totals& totals, const MoreauJean& stepper, int particles, double smallest_diameter) {
  const double particle_steps = static_cast<double>(particles) * totals.steps;
  std::printf("timed steps                    %d (%.2f s)\n", totals.steps, totals.seconds);
  std::printf("contact points per particle    %.2f\n", static_cast<double>(totals.points) / particle_steps);
  std::printf("contact points per pair        %.2f\n",
              static_cast<double>(totals.points) / static_cast<double>(std::max(totals.pairs, 1L)));
  std::printf("candidate pairs per particle   %.2f\n", static_cast<double>(totals.candidates) / particle_steps);
  std::printf("sweeps per step                %.1f (steps at the sweep cap %ld)\n",
              static_cast<double>(totals.sweeps) / totals.steps, totals.capped_steps);
  // the accuracy the steps reached, in the measure common to every sweep method
  std::vector<double> residuals = totals.natural_residuals;
  std::sort(residuals.begin(), residuals.end());
  if (!residuals.empty())
    std::printf("natural-map residual           median %.3g, largest %.3g\n", residuals[residuals.size() / 2],
                residuals.back());
  std::printf("broad-phase rebuilds           %ld\n", totals.rebuilds);
  std::printf("largest overlap / d_min        %.3g\n", stepper.largest_overlap() / smallest_diameter);
  std::printf("s per particle-step            %.3g\n", totals.seconds / particle_steps);
  std::printf("  detection                    %.3g\n", totals.detection / particle_steps);
  std::printf("s per candidate pair detected  %.3g\n",
              totals.detection / static_cast<double>(std::max(totals.candidates, 1L)));
  std::printf("  solver                       %.3g\n", totals.solver / particle_steps);
  std::printf("s per contact-point sweep      %.3g\n", totals.solver / std::max(totals.point_sweeps, 1.0));
}

}  // namespace polyshear::bench
