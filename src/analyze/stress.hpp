#pragma once
// Stress tensor and its invariants (paper §3, Eq. M and q; §7 partial stresses).
//
//   σ_αβ = (1/V) Σ_c f_α^c ℓ_β^c          (raw; symmetric in static equilibrium)
//   σ_sym = (σ + σᵀ)/2                       (what the invariants use)
//   σ1 ≥ σ2 ≥ σ3 principal values (compression positive, σ1 major)
//   p = (σ1 + σ2 + σ3)/3,  q = (σ1 − σ3)/3   (the paper's q carries the 1/3)
//   sin φ = 3q/(2p + q)
//
// Check of sin φ: with q = (σ1−σ3)/3 and σ2 = σ3, 2p + q = σ1 + σ3, so
// 3q/(2p+q) = (σ1−σ3)/(σ1+σ3), the Mohr–Coulomb angle; the paper's formula is
// consistent with its own q (q/p = 0.46 gives φ = 34°, 0.23 gives 18°, as stated).
// It is (σ1−σ3)/(σ1+σ3) only when σ2 = σ3.
//
// Partial stresses: σ_i = (1/V) Σ_{c of class i} f ⊗ ℓ, so σ_s + σ_d + σ_t = σ
// (up to rounding). The partial deviators are projected on the principal frame
// (e1 major, e3 minor) of the total σ: q_i = (e1·σ_i·e1 − e3·σ_i·e3)/3. This keeps
// q_s + q_d + q_t = q, which the paper's "s+d+t" curve implies.
#include <array>

#include "analyze/contact_set.hpp"

namespace polyshear::analyze {

enum class StressScope {
  particle_contacts,  // the paper's σ: particle–particle contacts only
  all_contacts,       // walls included: the boundary (wall) stress in equilibrium
};

// (1/V) Σ f ⊗ ℓ, not symmetrised: element (α, β) = Σ f_α ℓ_β / V
Mat3 raw_stress_tensor(const ContactSet& set, StressScope scope = StressScope::particle_contacts);

// (σ + σᵀ)/2 of the raw tensor
Mat3 stress_tensor(const ContactSet& set, StressScope scope = StressScope::particle_contacts);

// symmetrised partial stress of the particle contacts with `points` contact points
Mat3 partial_stress_tensor(const ContactSet& set, int points);

struct StressInvariants {
  Vec3 principal;       // σ1 ≥ σ2 ≥ σ3
  Mat3 directions;      // column k: unit principal direction of principal[k]
  double p = 0;
  double q = 0;
  double q_over_p = 0;
  double sin_phi = 0;   // 3q/(2p+q)
};

StressInvariants stress_invariants(const Mat3& sigma);

// q_s/p, q_d/p, q_t/p (indices 0, 1, 2), deviators projected on σ's principal frame
std::array<double, kClassCount> partial_shear_ratios(const ContactSet& set);

}  // namespace polyshear::analyze
