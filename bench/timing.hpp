#pragma once
// What every packing mode of polyshear_bench measures over its timed steps, and
// how it prints it: the same figures, in the same words, whatever the packing.
#include <vector>

#include "solve/moreau_jean.hpp"

namespace polyshear::bench {

struct Totals {
  int steps = 0;
  double seconds = 0;      // wall clock of the timed steps
  double detection = 0;    // of which detection (broad and narrow phases)
  double solver = 0;       // of which the NLGS
  double point_sweeps = 0; // sum over steps of contact points x sweeps
  long sweeps = 0;
  long capped_steps = 0;   // steps that stopped at the sweep cap
  long points = 0;
  long pairs = 0;          // pairs with at least one contact point
  long candidates = 0;     // broad-phase pairs handed to the narrow phase
  long rebuilds = 0;       // broad-phase rebuilds
  std::vector<double> natural_residuals;  // [steps] each step's natural-map residual
};

// Steps `stepper` `steps` times before the timed ones; returns their wall-clock seconds.
double settle(MoreauJean& stepper, int steps);

// Steps `stepper` `steps` times and adds up what each step reports.
Totals time_steps(MoreauJean& stepper, int steps);

// Prints the figures of `totals` for a packing of `particles` grains whose smallest
// diameter is `smallest_diameter` (the overlap's unit).
void print_figures(const Totals& totals, const MoreauJean& stepper, int particles, double smallest_diameter);

}  // namespace polyshear::bench
