#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "analyze/force_pdf.hpp"
#include "math/random.hpp"

namespace polyshear::analyze {
namespace {

constexpr int kSamples = 100000;

std::vector<double> exponential_sample(double beta, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> values;
  for (int k = 0; k < kSamples; ++k) values.push_back(-std::log(1 - rng.uniform01()) / beta);
  return values;
}

// P(f) ∝ f^α on (0, 1]: f = U^{1/(α+1)}
std::vector<double> power_law_sample(double alpha, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> values;
  for (int k = 0; k < kSamples; ++k) values.push_back(std::pow(1 - rng.uniform01(), 1 / (alpha + 1)));
  return values;
}

// the paper's shape: P ∝ f^α below f = 1, ∝ e^{−β(f−1)} above, continuous at 1;
// weights 1/(α+1) and 1/β, sampled by composition
std::vector<double> paper_like_sample(double alpha, double beta, std::uint64_t seed) {
  Rng rng(seed);
  const double below = (1 / (alpha + 1)) / (1 / (alpha + 1) + 1 / beta);
  std::vector<double> values;
  for (int k = 0; k < kSamples; ++k) {
    if (rng.uniform01() < below)
      values.push_back(std::pow(1 - rng.uniform01(), 1 / (alpha + 1)));
    else
      values.push_back(1 - std::log(1 - rng.uniform01()) / beta);
  }
  return values;
}

TEST(ForcePdf, HistogramIsANormalisedDensity) {
  const std::vector<double> values = exponential_sample(1.0, 1);
  const Histogram pdf = histogram(values, linear_bins(0, 100, 1000));
  double integral = 0;
  for (std::size_t k = 0; k < pdf.density.size(); ++k)
    integral += pdf.density[k] * (pdf.bins.edges[k + 1] - pdf.bins.edges[k]);
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_EQ(std::accumulate(pdf.counts.begin(), pdf.counts.end(), 0L), kSamples);
  // values out of range lower the integral but stay in the normalisation
  const Histogram part = histogram(values, log_bins(1, 100, 50));
  EXPECT_NEAR(part.density[0] * (part.bins.edges[1] - part.bins.edges[0]) * kSamples, part.counts[0], 1e-9);
  EXPECT_NEAR(part.bins.centers[0], std::sqrt(part.bins.edges[0] * part.bins.edges[1]), 1e-15);
}

TEST(ForcePdf, ExponentialTailFitRecoversBeta) {
  for (double beta : {0.9, 1.1}) {
    const Histogram pdf = histogram(exponential_sample(beta, 2), linear_bins(0, 10, 50));
    const ExponentialFit fit = fit_exponential_tail(pdf);
    std::printf("[ values   ] exponential tail: beta %.4f (true %.2f), %d bins\n", fit.beta, beta, fit.bins_used);
    EXPECT_NEAR(fit.beta, beta, 0.02);
    EXPECT_GE(fit.bins_used, 20);
  }
}

TEST(ForcePdf, PowerLawFitRecoversAlpha) {
  for (double alpha : {-0.24, 0.05}) {
    const Histogram pdf = histogram(power_law_sample(alpha, 3), log_bins(1e-3, 1, 30));
    const PowerLawFit fit = fit_power_law(pdf, 1e-3, 1.0);
    std::printf("[ values   ] power law: alpha %+.4f (true %+.2f), %d bins\n", fit.alpha, alpha, fit.bins_used);
    EXPECT_NEAR(fit.alpha, alpha, 0.02);
  }
}

TEST(ForcePdf, BothFitsOnAPaperLikeDistribution) {
  const std::vector<double> values = paper_like_sample(-0.24, 0.9, 4);
  const ExponentialFit tail = fit_exponential_tail(histogram(values, linear_bins(0, 12, 60)));
  const PowerLawFit weak = fit_power_law(histogram(values, log_bins(1e-3, 1, 30)), 1e-3, 1.0);
  std::printf("[ values   ] composite: beta %.4f (0.90), alpha %+.4f (-0.24)\n", tail.beta, weak.alpha);
  EXPECT_NEAR(tail.beta, 0.9, 0.02);
  EXPECT_NEAR(weak.alpha, -0.24, 0.02);
}

TEST(ForcePdf, WeakFractionOfAnExponentialIsOneMinusOneOverE) {
  EXPECT_NEAR(weak_fraction(exponential_sample(1.3, 5)), 1 - std::exp(-1.0), 0.005);
  EXPECT_DOUBLE_EQ(weak_fraction({1, 1, 1, 5}), 0.75);
}

TEST(ForcePdf, NormalForcesAreRadialProjectionsOverParticleContacts) {
  ContactSet set;
  set.particle_count = 3;
  set.volume = 1;
  set.add(0, 1, Vec3(0, 0, 2), Vec3(1, 0, 4), kSimple);
  set.add(1, 2, Vec3(3, 0, 0), Vec3(2, 5, 0), kTriple);
  set.add(2, 9, Vec3(1, 0, 0), Vec3(7, 0, 0), kSimple, true);
  EXPECT_EQ(normal_forces(set), (std::vector<double>{4, 2}));
  EXPECT_EQ(normal_forces(set, kTriple), (std::vector<double>{2}));
  EXPECT_EQ(normalized_normal_forces(set, kTriple), (std::vector<double>{2.0 / 3}));
}

TEST(ForcePdf, FitsNeedTwoBins) {
  const Histogram pdf = histogram({0.5, 1.5}, linear_bins(0, 2, 2));
  EXPECT_THROW(fit_exponential_tail(pdf, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(log_bins(0, 1, 10), std::invalid_argument);
}

}  // namespace
}  // namespace polyshear::analyze
