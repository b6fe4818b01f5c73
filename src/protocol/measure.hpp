#pragma once
// What a protocol measures on a packing between steps: the box, the stresses seen
// by the walls and inside the sample, strains, coordination, inertial number.
#include <array>
#include <stdexcept>

#include "protocol/deposit.hpp"
#include "solve/moreau_jean.hpp"

namespace polyshear {

// Axis-aligned box from the six wall positions (x-, x+, y-, y+, z-, z+).
struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  Vec3 extent() const { return hi - lo; }
  double volume() const { return extent().prod(); }
};
Box box_of(const Packing& packing);

// Compressive stress on each wall: minus the contact force along its inward normal
// over its current area (Pa), in wall order.
std::array<double, 6> wall_stresses(const Packing& packing, const MoreauJean& stepper);

// Internal stress from the tensorial moments of the particles (Moreau; the paper's
// eq. 2): sigma = -(1/V) sum_particles sum_{c in i} f^c (x) r^c with r^c the contact
// point relative to the particle's centre, wall contacts included, compression
// positive as in the paper. For particles in
// equilibrium it equals (1/V) sum_c f^c (x) l^c over particle pairs plus the wall
// terms, and the wall stresses balance it exactly. Symmetrised; V the box volume.
Mat3 internal_stress(const Packing& packing, const MoreauJean& stepper);

// Mean stress and deviator with the paper's convention: p = tr/3, q = (s1 - s3)/3.
struct StressInvariants {
  Vec3 principal = Vec3::Zero();  // descending
  double p = 0;
  double q = 0;
};
StressInvariants invariants(const Mat3& stress);

// Coordination: force-bearing particle-particle pairs (points of a pair counted
// once), over the particles that are not rattlers. A rattler has fewer than two
// force-bearing contacts (walls included).
struct Coordination {
  int force_bearing_pairs = 0;
  int rattlers = 0;
  double z = 0;
  std::vector<bool> is_rattler;  // [particles]
};
Coordination coordination(const Packing& packing, const MoreauJean& stepper);

// Solid volume of the particles over the box volume.
double solid_fraction(const Packing& packing);

double mean_particle_diameter(const Packing& packing);
// Smallest particle size d (twice the radius: a sphere's diameter, a polyhedron's size).
double smallest_size(const Packing& packing);
double total_particle_mass(const Packing& packing);

// Kinetic energy of the force-bearing particles (rattlers excluded: at zero gravity
// a loose particle may drift for ever without touching the mechanical state),
// per particle, relative to sigma0 d^3 (d the mean diameter): the quietness
// measure of the equilibrium criterion.
double relative_kinetic_energy(const Packing& packing, const MoreauJean& stepper, double sigma0);

// A state gone NaN or infinite: the run cannot go on, and what it measured is void.
class NonFiniteState : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Stops a run whose state has become NaN or infinite (throws NonFiniteState naming
// the body and the time).
void check_finite_state(const Packing& packing, double time);

}  // namespace polyshear
