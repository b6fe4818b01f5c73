#include <gtest/gtest.h>

#include <cmath>

#include "analyze/strain.hpp"

namespace polyshear::analyze {
namespace {

const BoxSize kInitial{.height = 2.0, .length = 1.0, .width = 1.0};

TEST(Strain, PaperDefinitions) {
  const BoxSize now{.height = 1.4, .length = 1.1, .width = 1.2};
  const Strains s = strains(kInitial, now);
  EXPECT_NEAR(s.e1, std::log(1.3), 1e-15);   // ΔH/H0 = 0.3
  EXPECT_NEAR(s.e2, std::log(0.9), 1e-15);   // ΔL/L0 = −0.1
  EXPECT_NEAR(s.e3, std::log(0.8), 1e-15);
  EXPECT_NEAR(s.ep, std::log(1.4 * 1.1 * 1.2 / 2.0), 1e-15);
  EXPECT_NEAR(s.eq, std::log(1.3) - std::log(0.9), 1e-15);
}

TEST(Strain, LogarithmicDefinitionsAddUpToTheVolumeChange) {
  const BoxSize now{.height = 1.4, .length = 1.1, .width = 1.2};
  const Strains s = strains(kInitial, now, StrainDefinition::logarithmic);
  EXPECT_NEAR(s.e1, std::log(2.0 / 1.4), 1e-15);
  EXPECT_NEAR(s.ep, -(s.e1 + s.e2 + s.e3), 1e-15);
  // ln(1 + x) and −ln(1 − x) agree to first order, differing by x² (x = ΔH/H0 = 0.001)
  const BoxSize small{.height = 1.998, .length = 1.0005, .width = 1.0005};
  const double gap = strains(kInitial, small, StrainDefinition::logarithmic).e1 - strains(kInitial, small).e1;
  EXPECT_NEAR(gap, 1e-6, 1e-8);
}

TEST(Dilatancy, LinearCurveGivesItsSlopeEverywhere) {
  std::vector<double> eq, ep;
  for (int k = 0; k <= 200; ++k) {
    eq.push_back(0.002 * k);
    ep.push_back(0.01 + 0.08 * eq.back());
  }
  for (double sin_psi : dilatancy(eq, ep, 0.02)) EXPECT_NEAR(sin_psi, 0.08, 1e-12);
}

// εp = A(1 − e^{−εq/B}) − C εq: dilation at rate A/B − C relaxing to a slope −C.
// A local parabola is exact on the quadratic part of the curve, whatever the window's
// symmetry; the cubic term biases its slope by about εp'''·w²/10 on an interior window
// (the bound below allows w²/6) and by more on the one-sided windows at the ends.
TEST(Dilatancy, LocalRegressionFollowsAnAnalyticCurve) {
  const double A = 0.05, B = 0.1, C = 0.02, w = 0.01;
  std::vector<double> eq, ep;
  for (int k = 0; k <= 500; ++k) {
    const double x = 0.001 * k;
    eq.push_back(x);
    ep.push_back(A * (1 - std::exp(-x / B)) - C * x);
  }
  const std::vector<double> sin_psi = dilatancy(eq, ep, w);
  const double third_derivative_max = A / (B * B * B);
  for (std::size_t k = 10; k + 10 < eq.size(); ++k) {
    const double exact = A / B * std::exp(-eq[k] / B) - C;
    EXPECT_NEAR(sin_psi[k], exact, third_derivative_max * w * w / 6 + 1e-12) << "at εq = " << eq[k];
  }
}

TEST(Dilatancy, UnsortedInputKeepsItsOrderAndSparseWindowsGiveNaN) {
  const std::vector<double> eq = {0.3, 0.1, 0.2, 0.0, 5.0};
  const std::vector<double> ep = {0.6, 0.2, 0.4, 0.0, 1.0};
  const std::vector<double> sin_psi = dilatancy(eq, ep, 0.25);
  EXPECT_NEAR(sin_psi[1], 2.0, 1e-12);
  EXPECT_NEAR(sin_psi[2], 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(sin_psi[4]));
  EXPECT_THROW(dilatancy({0.0}, {}, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace polyshear::analyze
