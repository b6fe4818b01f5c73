#pragma once
// Statistics by contact class: simple (s, 1 point), double (d, 2), triple (t, 3)
// (paper §7). Arrays are indexed 0 = s, 1 = d, 2 = t. All over the particle–particle
// contacts of the set as given (the caller decides whether zero-force contacts stay).
//
//   k_i   = N_i / N_c
//   f_i   = k_i ⟨f_n⟩_i / ⟨f_n⟩                 (Σ_i f_i = 1)
//   F_i   = (1/N_c) Σ_{c ∈ i} n ⊗ n             (Σ_i F_i = F = ⟨n ⊗ n⟩)
//   a_i   = (5/2)(λ_max − λ_min)/tr F             (principal values of F_i; tr F = 1, so a class weighs by its share)
//   a'_i  = a_i cos 2(θ_F − θ_Fi) = a_i (2 (u·u_i)² − 1)
//           with u, u_i the major principal directions of F and F_i: in 3-D the
//           phase is the angle between the two directions. A class whose fabric
//           is oblate around the compression axis gets a'_i < 0, as the paper's a'_s.
//   strong network: f_n > ⟨f_n⟩ (mean over all classes), weak: the rest;
//   k_i^S = N_i^S / N_c and k_i^W = N_i^W / N_c, so k_i^S + k_i^W = k_i — the
//   normalisation that matches the paper's numbers (k_s^W ≈ 0.55 with k_s ≈ 0.7,
//   k_d^S ≈ k_d^W ≈ 0.07 with k_d ≈ 0.14).
#include <array>

#include "analyze/contact_set.hpp"

namespace polyshear::analyze {

using ClassArray = std::array<double, kClassCount>;

struct ClassStatistics {
  ClassArray proportion{};                // k_i
  ClassArray relative_mean_force{};       // f_i
  ClassArray fabric_anisotropy{};         // a_i ≥ 0
  ClassArray signed_fabric_anisotropy{};  // a'_i
  ClassArray strong_proportion{};         // k_i^S
  ClassArray weak_proportion{};           // k_i^W
};

// F_i as above (points = 0: the total F)
Mat3 partial_fabric_tensor(const ContactSet& set, int points);

// (5/2)(λ_max − λ_min)/tr T of a symmetric tensor; 0 when tr T = 0
double principal_anisotropy(const Mat3& tensor);

// unit eigenvector of the largest eigenvalue of a symmetric tensor
Vec3 major_direction(const Mat3& tensor);

ClassStatistics class_statistics(const ContactSet& set);

}  // namespace polyshear::analyze
