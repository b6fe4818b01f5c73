#pragma once
// Contact detection on a packing at rest, outside any time stepping: the broad phase
// and the narrow-phase routines the engine's stepper runs, at the packing's current
// configuration, for `polyshear contacts` and for checks.
#include <vector>

#include "collide/contact_point.hpp"
#include "collide/polyhedron_contact.hpp"
#include "protocol/deposit.hpp"

namespace polyshear {

struct DetectedContacts {
  double alert_distance = 0;          // the one used (m)
  std::vector<ContactPoint> points;   // by pair (lower body id first), then feature; n from body_a to body_b
};

// Every contact point with gap <= alert distance; a negative alert distance means the
// engine's default, 0.1 x the smallest particle's bounding radius.
DetectedContacts detect_contacts(const Packing& packing, double alert_distance,
                                 const PolyhedronContactOptions& options = {});

// A body id as files number it: particle index 0..N-1, walls -1..-6 (x-, x+, y-, y+, z-, z+).
int file_body_index(const Packing& packing, int body);

}  // namespace polyshear
