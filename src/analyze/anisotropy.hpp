#pragma once
// Angular functions, fabric tensors and the anisotropies a, a_l, a_n, a_t
// (paper §4, §5 and appendix "Fabric tensors").
//
// Frame: e = unit compression axis (the paper's index 3); for n = ℓ/|ℓ|,
// cos θ = n·e, sin θ = |n × e| ≥ 0. The orthoradial direction is the meridian
// unit vector pointing towards +e,
//     t = (e − cos θ n)/sin θ      (= −e_θ of spherical coordinates),
// so f = f_n n + f_t t + f_φ e_φ with f_n = f·n and the signed f_t = f·t. With this
// t, a force leaning towards the compression axis has f_t sin 2θ > 0 and a_t > 0
// adds to q/p. The azimuthal part f_φ averages out by symmetry and is not used.
//
// Both hemispheres: every contact enters as (n, f) and as (−n, −f) (the same pair
// seen from j). f_n and ℓ are unchanged, cos θ and f_t change sign, so the binned
// functions are symmetric under θ → π − θ and each contact counts once per hemisphere.
//
// Bins: K bins uniform in cos θ on [−1, 1], each of solid angle ΔΩ = 4π/K (the
// functions do not depend on the azimuth). Per bin k with N_k entries out of 2N_c:
//   P_k = N_k / (2 N_c ΔΩ)                 (∫ P dΩ = 1)
//   ⟨ℓ⟩_k, ⟨f_n⟩_k, ⟨f_t⟩_k = unweighted means of |ℓ|, f_n, f_t over the bin.
//
// Estimator 1, fabric tensors (appendix), with Y = 3cos²θ − 1:
//   F      = ⟨n ⊗ n⟩ over contacts (= ∫ P n⊗n dΩ, no binning needed)
//   H^(g)  = Σ_k g_k ∫_bin n⊗n dΩ   for g = ⟨f_n⟩, ⟨ℓ⟩ (exact integral of the
//            piecewise-constant binned function)
//   H^(t)  = Σ_k ⟨f_t⟩_k ∫_bin n⊗t dΩ
//   a   = (5/2)(F_3 − F_1)/tr F,      a_l = (5/2)(H^l_3 − H^l_1)/tr H^l,
//   a_n = (5/2)(H^n_3 − H^n_1)/tr H^n, a_t = (5/2)(H^t_3 − H^t_1)/tr H^n,
//   with T_3 = e·T·e and T_1 = (tr T − T_3)/2, the mean of the two lateral
//   components (not the smallest eigenvalue, which is biased low by noise, so an
//   isotropic set would show a spurious anisotropy). The harmonic laws make these
//   exact: e.g. ∫ f0(1 + a_n Y) n⊗n dΩ has H_3 − H_1 = (2/5) a_n · 4π f0 = (2/5) a_n tr H.
//   Bin integrals used, with c = cos θ, s = sin θ, over [c0, c1]:
//     ∫ n⊗n dΩ = 2π J e⊗e + π(Δc − J)(I − e⊗e),   J = (c1³ − c0³)/3
//     ∫ n⊗t dΩ (symmetric part) = 2π S e⊗e − π S (I − e⊗e),  S = ∫ c s dc
//   Empty bins are left out of every sum.
//   Binning bias: a piecewise-constant g loses its within-bin covariance with Y, so
//   a_n, a_l (and a_t likewise) come out low by a relative (5/4)Δc² (Δc = 2/K):
//   1.25 % at K = 20, 0.3 % at the default K = 40. F needs no bins and has none.
//
// Estimator 2, least-squares harmonic fits of the binned functions (unweighted,
// one point per non-empty bin, the basis taken as its bin mean over uniform cos θ):
//   P_k = A + B ⟨Y⟩_k → a = B/A;  ⟨ℓ⟩_k = ℓ0 + B ⟨Y⟩_k → a_l = B/ℓ0;
//   ⟨f_n⟩_k = f0 + B ⟨Y⟩_k → a_n = B/f0;  ⟨f_t⟩_k = b ⟨sin 2θ⟩_k → a_t = b/f0.
//
// Stress–force–fabric relation: q/p ≈ (2/5)(a + a_l + a_n + a_t), cross products of
// anisotropies neglected (paper Eq. qp_3D_general).
#include <vector>

#include "analyze/contact_set.hpp"

namespace polyshear::analyze {

// signed orthoradial (meridian) component f·t of force f on direction n; 0 on the axis
double orthoradial_force(const Vec3& n, const Vec3& f, const Vec3& axis);

struct AngularFunctions {
  std::vector<double> cos_edges;               // (K+1,) uniform from −1 to 1
  std::vector<long> entries;                   // (K,) contacts counted as n and −n
  std::vector<double> density;                 // (K,) P(θ) per steradian
  std::vector<double> mean_length;             // (K,) ⟨ℓ⟩(θ); NaN in empty bins
  std::vector<double> mean_normal_force;       // (K,) ⟨f_n⟩(θ); NaN in empty bins
  std::vector<double> mean_orthoradial_force;  // (K,) ⟨f_t⟩(θ), signed; NaN in empty bins

  int bins() const { return static_cast<int>(entries.size()); }
  double solid_angle(int k) const;   // 2π Δcos θ
  double theta(int k) const;         // θ at the bin's middle cos θ, for plots
  double mean_y(int k) const;        // bin mean of 3cos²θ − 1
  double mean_sin_2theta(int k) const;
};

// particle–particle contacts only; throws std::invalid_argument when bins < 2
AngularFunctions angular_functions(const ContactSet& set, int bins = 40);

struct FabricTensors {
  Mat3 fabric;              // F
  Mat3 normal_force;        // H^(n)
  Mat3 orthoradial_force;   // H^(t), symmetric part
  Mat3 branch_length;       // H^(l)
};

// F from the particle contacts of `set`, the H tensors from `angular`
FabricTensors fabric_tensors(const ContactSet& set, const AngularFunctions& angular);

struct Anisotropies {
  double a = 0;
  double a_l = 0;
  double a_n = 0;
  double a_t = 0;
  double mean_length = 0;  // ℓ0
  double mean_force = 0;   // f0
};

// (5/2)(T_3 − T_1)/norm with T_3 along `axis` and T_1 the lateral mean
double axial_anisotropy(const Mat3& tensor, int axis, double norm);

Anisotropies anisotropies_from_tensors(const FabricTensors& tensors, int axis);

Anisotropies anisotropies_from_harmonic_fit(const AngularFunctions& angular);

// (2/5)(a + a_l + a_n + a_t)
double stress_force_fabric_prediction(const Anisotropies& anisotropies);

}  // namespace polyshear::analyze
