#pragma once
// Synthetic contact sets drawn from the paper's harmonic laws, for the estimator tests.
//
// Per contact, with c = cos θ to the compression axis e and Y = 3c² − 1:
//   n       by rejection from P(θ) ∝ 1 + a Y, azimuth uniform
//   |ℓ|     = ℓ0 (1 + a_l Y)(1 + length_noise · N(0,1))
//   f_n     = f0 (1 + a_n Y) · Gamma(k)/k          (mean f0 (1 + a_n Y))
//   f_t     = f0 a_t sin 2θ + tangential_noise f0 N(0,1)   along the meridian t
//   f_φ     = tangential_noise f0 N(0,1)                    along the azimuth
// and the pair is stored as (i, j, ℓ, f) or (j, i, −ℓ, −f) at random, which must not
// matter to any estimator.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "analyze/contact_set.hpp"
#include "math/random.hpp"

namespace polyshear::analyze::testing {

struct HarmonicLaw {
  double a = 0;
  double a_l = 0;
  double a_n = 0;
  double a_t = 0;
  double l0 = 1.0;
  double f0 = 1.0;
  double length_noise = 0.1;
  double force_gamma_shape = 2.0;
  double tangential_noise = 0.2;
  double simple_fraction = 0.7;  // the rest split evenly between double and triple
};

inline double draw_cos_theta(const HarmonicLaw& law, Rng& rng) {
  const double peak = 1 + std::max(2 * law.a, -law.a);  // max of 1 + aY over Y ∈ [−1, 2]
  for (;;) {
    const double c = rng.uniform(-1, 1);
    if (rng.uniform01() * peak <= 1 + law.a * (3 * c * c - 1)) return c;
  }
}

inline int draw_class(const HarmonicLaw& law, Rng& rng) {
  const double u = rng.uniform01();
  if (u < law.simple_fraction) return kSimple;
  return u < 0.5 * (1 + law.simple_fraction) ? kDouble : kTriple;
}

inline ContactSet draw_contacts(const HarmonicLaw& law, int count, std::uint64_t seed, int axis_index = 2) {
  Rng rng(seed);
  ContactSet set;
  set.particle_count = count / 2;
  set.volume = 1000.0;
  set.compression_axis = axis_index;
  const Vec3 e = Vec3::Unit(axis_index);
  const Vec3 lateral1 = Vec3::Unit((axis_index + 1) % 3);
  const Vec3 lateral2 = Vec3::Unit((axis_index + 2) % 3);
  for (int k = 0; k < count; ++k) {
    const double c = draw_cos_theta(law, rng);
    const double s = std::sqrt(1 - c * c);
    const double azimuth = rng.uniform(0, 2 * std::numbers::pi);
    const Vec3 n = s * std::cos(azimuth) * lateral1 + s * std::sin(azimuth) * lateral2 + c * e;
    const Vec3 meridian = (e - c * n) / s;
    const Vec3 azimuthal = n.cross(meridian);
    const double y = 3 * c * c - 1;
    const double length = law.l0 * (1 + law.a_l * y) * (1 + law.length_noise * rng.normal());
    const double shape = law.force_gamma_shape;
    const double fn = law.f0 * (1 + law.a_n * y) * rng.gamma(shape) / shape;
    const double ft = law.f0 * (law.a_t * 2 * s * c + law.tangential_noise * rng.normal());
    const double f_azimuthal = law.f0 * law.tangential_noise * rng.normal();
    const Vec3 f = fn * n + ft * meridian + f_azimuthal * azimuthal;
    const int i = rng.uniform_int(0, set.particle_count - 1);
    const int j = (i + rng.uniform_int(1, set.particle_count - 1)) % set.particle_count;
    const int points = draw_class(law, rng);
    if (rng.uniform01() < 0.5)
      set.add(i, j, length * n, f, points);
    else
      set.add(j, i, -length * n, -f, points);
  }
  return set;
}

struct ModelStress {
  double p = 0;  // in units of n_c ℓ0 f0
  double q_over_p = 0;
};

// p and q/p of the exact harmonic model (no cross products dropped), by Simpson's
// rule in c = cos θ over the unit sphere's mean; with t the meridian towards +e,
// n_3 t_3 = c s and the lateral n_1 t_1 averages to −c s/2 over the azimuth.
inline ModelStress model_stress(const HarmonicLaw& law) {
  constexpr int intervals = 2000;
  constexpr double step = 2.0 / intervals;
  double axial = 0, lateral = 0;
  for (int k = 0; k <= intervals; ++k) {
    const double c = -1.0 + k * step;
    const double s = std::sqrt(std::max(0.0, 1 - c * c));
    const double y = 3 * c * c - 1;
    const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    const double density_length = (1 + law.a * y) * (1 + law.a_l * y);
    const double fn = 1 + law.a_n * y;
    const double ft = law.a_t * 2 * s * c;
    axial += weight * density_length * (fn * c * c + ft * c * s);
    lateral += weight * density_length * (fn * s * s / 2 - ft * c * s / 2);
  }
  // mean over the sphere: half the integral over c
  axial *= step / 6;
  lateral *= step / 6;
  return {(axial + 2 * lateral) / 3, (axial - lateral) / (axial + 2 * lateral)};
}

}  // namespace polyshear::analyze::testing
