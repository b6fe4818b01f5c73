#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "math/random.hpp"

namespace polyshear {
namespace {

TEST(Random, SplitmixMatchesReferenceOutput) {
  // first output of Vigna's splitmix64.c from state 0
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xE220A8397B1DCDAFULL);
}

TEST(Random, XoshiroStreamIsFixed) {
  // golden words from an independent Python transcription of the reference
  // algorithms; a change here changes every generated library
  Rng rng(1);
  EXPECT_EQ(rng.next(), 0xB3F2AF6D0FC710C5ULL);
  EXPECT_EQ(rng.next(), 0x853B559647364CEAULL);
  EXPECT_EQ(rng.next(), 0x92F89756082A4514ULL);
  Rng item = Rng::for_item(7, 3);
  EXPECT_EQ(item.next(), 0xC5904459558A493CULL);
  EXPECT_EQ(item.next(), 0x9847B9ED32C984D7ULL);
}

TEST(Random, ItemStreamsDependOnSeedAndIndexOnly) {
  EXPECT_EQ(Rng::for_item(5, 9).next(), Rng::for_item(5, 9).next());
  std::set<std::uint64_t> firsts;
  for (std::uint64_t seed = 0; seed < 10; ++seed)
    for (std::uint64_t index = 0; index < 100; ++index) firsts.insert(Rng::for_item(seed, index).next());
  EXPECT_EQ(firsts.size(), 1000u);
}

// 10^5 draws: the standard error of a mean of unit-variance draws is 0.0032, so the
// tolerances below are >= 5 standard errors
constexpr int kDraws = 100000;

TEST(Random, Uniform01MeanAndRange) {
  Rng rng(2);
  double sum = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.005);
}

TEST(Random, UniformIntCoversClosedRange) {
  Rng rng(3);
  int counts[7] = {};
  for (int i = 0; i < 70000; ++i) {
    const int k = rng.uniform_int(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
    ++counts[k + 3];
  }
  // each bin expects 10^4 with a standard deviation of about 93
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  EXPECT_EQ(rng.uniform_int(4, 4), 4);
  EXPECT_THROW(rng.uniform_int(2, 1), std::invalid_argument);
}

TEST(Random, NormalMomentsMatch) {
  Rng rng(4);
  double sum = 0;
  double sum_sq = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.normal();
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 0.02);
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 0.025);  // variance of x^2 is 2
}

TEST(Random, GammaAndBetaMeans) {
  Rng rng(5);
  double gamma_small = 0;
  double gamma_large = 0;
  double beta = 0;
  for (int i = 0; i < kDraws; ++i) {
    gamma_small += rng.gamma(0.5);
    gamma_large += rng.gamma(3.0);
    beta += rng.beta(2.0, 3.0);
  }
  EXPECT_NEAR(gamma_small / kDraws, 0.5, 0.015);  // sd 0.71
  EXPECT_NEAR(gamma_large / kDraws, 3.0, 0.03);   // sd 1.73
  EXPECT_NEAR(beta / kDraws, 0.4, 0.005);         // sd 0.2
  EXPECT_THROW(rng.gamma(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace polyshear
