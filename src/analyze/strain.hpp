#pragma once
// Cumulative strains and dilatancy (paper §3).
//
// Box: H along the compression axis, L and l the two lateral sizes, V = H L l.
// The paper's closed forms (StrainDefinition::paper, the default):
//   ε1 = ln(1 + ΔH/H0), ΔH = H0 − H;   ε2 = ln(1 + ΔL/L0), ΔL = L0 − L;
//   ε3 = ln(1 + Δl/l0), Δl = l0 − l;   εp = ln(1 + ΔV/V0), ΔV = V − V0;
//   εq = ε1 − ε2.
// Check against the paper: its εp form equals its integral ∫_{V0}^{V} dV'/V' = ln(V/V0)
// (dilation positive), but for ε1..ε3 the written integral ∫_{H0}^{H} dH'/H' = ln(H/H0)
// = ln(1 − ΔH/H0) differs from the closed form ln(1 + ΔH/H0) in sign and at second
// order (0.262 against −0.357 at ΔH/H0 = 0.3). The closed form is kept as the default
// because it is what the paper's strain axes show (εq ≈ 0.4 at ΔH/H0 = 0.3);
// StrainDefinition::logarithmic gives the true log strains ε1 = ln(H0/H) etc.,
// compression positive, with εp = ln(V/V0) = −(ε1 + ε2 + ε3) exactly.
//
// Dilatancy: sin ψ = dεp/dεq (the paper prints εp/εq, a slip for the rate: ψ must
// vanish at the critical plateau, where εp/εq does not). Estimated at each sample
// as the slope at εq of the least-squares parabola (unweighted) through the samples
// with |εq' − εq| ≤ w. A parabola rather than a line: a line's slope is biased by
// εp''·(window asymmetry), and real windows are asymmetric (uneven sampling, the
// ends of the series, rounding); the parabola's bias is O(εp''' w²) in every case.
// NaN where the window holds fewer than 4 samples or fewer than 3 distinct εq.
#include <vector>

namespace polyshear::analyze {

enum class StrainDefinition { paper, logarithmic };

struct BoxSize {
  double height = 0;  // H, along the compression axis
  double length = 0;  // L
  double width = 0;   // l
};

struct Strains {
  double e1 = 0;
  double e2 = 0;
  double e3 = 0;
  double ep = 0;  // volumetric, dilation positive
  double eq = 0;  // ε1 − ε2
};

Strains strains(const BoxSize& initial, const BoxSize& current,
                StrainDefinition definition = StrainDefinition::paper);

// sin ψ per sample, same order as the input; throws std::invalid_argument on unequal lengths
std::vector<double> dilatancy(const std::vector<double>& eq, const std::vector<double>& ep, double half_window);

}  // namespace polyshear::analyze
