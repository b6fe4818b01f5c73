#pragma once
// Force distributions (paper §6, §7 Fig. 20).
//
// Forces are normalised by the mean radial force over all particle–particle
// contacts of the set, f = f_n/⟨f_n⟩; a class's pdf uses the same global mean so
// the classes are comparable, and is normalised over the class's own contacts.
//
// Histogram density: P_k = N_k / (N Δf_k) with N all values, in range or not, so
// P is the sample pdf. Linear bins have arithmetic centres, log bins geometric ones
// (for P ∝ f^α on log bins the geometric centres give the exact slope α).
//
// Fits (weighted least squares on log P, weight N_k since var(ln N_k) ≈ 1/N_k;
// bins with fewer than `min_count` values are left out to keep the Poisson bias of
// ln N_k small):
//   exponential tail  ln P_k = c − β f_k            over bins with centre > f_min (1)
//   power law         ln P_k = c + α ln f_k         over bins with centre in [f_lo, f_hi]
// Weak fraction: number fraction of contacts with f_n < ⟨f_n⟩.
#include <vector>

#include "analyze/contact_set.hpp"

namespace polyshear::analyze {

struct BinEdges {
  std::vector<double> edges;    // (K+1,) increasing
  std::vector<double> centers;  // (K,)
};

BinEdges linear_bins(double lo, double hi, int bins);
BinEdges log_bins(double lo, double hi, int bins);  // needs 0 < lo < hi

struct Histogram {
  BinEdges bins;
  std::vector<long> counts;     // (K,)
  std::vector<double> density;  // (K,) counts / (all values · width)
  long values = 0;              // all values, including those out of range
};

Histogram histogram(const std::vector<double>& values, const BinEdges& bins);

// f_n of the particle–particle contacts (points = 0: all classes)
std::vector<double> normal_forces(const ContactSet& set, int points = 0);

// f_n/⟨f_n⟩ of class `points` (0: all), ⟨f_n⟩ over all particle contacts
std::vector<double> normalized_normal_forces(const ContactSet& set, int points = 0);

struct ExponentialFit {
  double beta = 0;
  double log_prefactor = 0;
  int bins_used = 0;
};

struct PowerLawFit {
  double alpha = 0;
  double log_prefactor = 0;
  int bins_used = 0;
};

// throw std::invalid_argument when fewer than two bins qualify
ExponentialFit fit_exponential_tail(const Histogram& pdf, double f_min = 1.0, long min_count = 10);
PowerLawFit fit_power_law(const Histogram& pdf, double f_lo, double f_hi = 1.0, long min_count = 10);

// fraction of values below their mean
double weak_fraction(const std::vector<double>& values);

}  // namespace polyshear::analyze
