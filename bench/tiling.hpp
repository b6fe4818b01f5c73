#pragma once
// Dense packings of any size from a compressed packing file, for the modes that
// time the study's own regime: copies of the file's box side by side (each grain at
// its copy's offset, the walls between copies removed), n x n x n copies for the
// smallest n that holds the requested count, of which the `particles` grains lowest
// in z are kept under a top wall just above them, in the file's order copy after
// copy (a deposit's order, random in space, as in a real run: sorted in space, the
// plain row order would sweep bottom to top). The result has its own six walls,
// weighted as a deposit's, and is at rest; its seams and cut top are not in
// equilibrium until it has settled.
#include "protocol/deposit.hpp"

namespace polyshear::bench {

Packing tiled(const Packing& source, int particles);

}  // namespace polyshear::bench
