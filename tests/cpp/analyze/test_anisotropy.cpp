#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "analyze/anisotropy.hpp"
#include "analyze/stress.hpp"
#include "synthetic_contacts.hpp"

namespace polyshear::analyze {
namespace {

using testing::HarmonicLaw;

constexpr int kContacts = 100000;
constexpr double kTolerance = 0.01;  // about 3 standard errors at 10^5 contacts

const HarmonicLaw kCompression{.a = 0.2, .a_l = 0.05, .a_n = 0.3, .a_t = 0.1};
const HarmonicLaw kExtension{.a = -0.1, .a_l = -0.04, .a_n = -0.2, .a_t = -0.05};
const HarmonicLaw kIsotropic{};

struct Recovered {
  Anisotropies tensors;
  Anisotropies fits;
};

Recovered recover(const ContactSet& set) {
  const AngularFunctions angular = angular_functions(set);
  return {anisotropies_from_tensors(fabric_tensors(set, angular), set.compression_axis),
          anisotropies_from_harmonic_fit(angular)};
}

void print(const char* name, const HarmonicLaw& law, const Anisotropies& got) {
  std::printf("[ values   ] %-22s a %+.4f (%+.2f)  a_l %+.4f (%+.2f)  a_n %+.4f (%+.2f)  a_t %+.4f (%+.2f)\n", name,
              got.a, law.a, got.a_l, law.a_l, got.a_n, law.a_n, got.a_t, law.a_t);
}

void expect_recovered(const HarmonicLaw& law, const Anisotropies& got) {
  EXPECT_NEAR(got.a, law.a, kTolerance);
  EXPECT_NEAR(got.a_l, law.a_l, kTolerance);
  EXPECT_NEAR(got.a_n, law.a_n, kTolerance);
  EXPECT_NEAR(got.a_t, law.a_t, kTolerance);
  EXPECT_NEAR(got.mean_length, law.l0, 0.01 * law.l0);
  EXPECT_NEAR(got.mean_force, law.f0, 0.01 * law.f0);
}

class HarmonicLaws : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    compression_ = new ContactSet(testing::draw_contacts(kCompression, kContacts, 11));
    extension_ = new ContactSet(testing::draw_contacts(kExtension, kContacts, 12));
    isotropic_ = new ContactSet(testing::draw_contacts(kIsotropic, kContacts, 13));
  }
  static void TearDownTestSuite() {
    delete compression_;
    delete extension_;
    delete isotropic_;
  }
  static ContactSet* compression_;
  static ContactSet* extension_;
  static ContactSet* isotropic_;
};

ContactSet* HarmonicLaws::compression_ = nullptr;
ContactSet* HarmonicLaws::extension_ = nullptr;
ContactSet* HarmonicLaws::isotropic_ = nullptr;

TEST_F(HarmonicLaws, FabricTensorsRecoverCompression) {
  const Recovered got = recover(*compression_);
  print("compression, tensors", kCompression, got.tensors);
  expect_recovered(kCompression, got.tensors);
}

TEST_F(HarmonicLaws, HarmonicFitsRecoverCompression) {
  const Recovered got = recover(*compression_);
  print("compression, fits", kCompression, got.fits);
  expect_recovered(kCompression, got.fits);
}

TEST_F(HarmonicLaws, BothMethodsRecoverNegativeAnisotropies) {
  const Recovered got = recover(*extension_);
  print("extension, tensors", kExtension, got.tensors);
  print("extension, fits", kExtension, got.fits);
  expect_recovered(kExtension, got.tensors);
  expect_recovered(kExtension, got.fits);
}

TEST_F(HarmonicLaws, IsotropicSetGivesZeroAnisotropies) {
  const Recovered got = recover(*isotropic_);
  print("isotropic, tensors", kIsotropic, got.tensors);
  print("isotropic, fits", kIsotropic, got.fits);
  expect_recovered(kIsotropic, got.tensors);
  expect_recovered(kIsotropic, got.fits);
}

TEST_F(HarmonicLaws, CompressionAlongXIsRecoveredWithAxisZero) {
  const ContactSet along_x = testing::draw_contacts(kCompression, kContacts, 14, 0);
  const Recovered got = recover(along_x);
  expect_recovered(kCompression, got.tensors);
  expect_recovered(kCompression, got.fits);
  // the same set read with the wrong axis shows the lateral (negative, halved) anisotropy
  ContactSet wrong_axis = along_x;
  wrong_axis.compression_axis = 2;
  EXPECT_NEAR(recover(wrong_axis).tensors.a, -kCompression.a / 2, kTolerance);
}

TEST_F(HarmonicLaws, StoringPairsTheOtherWayRoundChangesNothing) {
  ContactSet flipped = *compression_;
  for (std::size_t c = 0; c < flipped.size(); ++c) {
    std::swap(flipped.particle_i[c], flipped.particle_j[c]);
    for (int k = 0; k < 3; ++k) {
      flipped.branch[3 * c + k] = -flipped.branch[3 * c + k];
      flipped.force[3 * c + k] = -flipped.force[3 * c + k];
    }
  }
  const Recovered original = recover(*compression_);
  const Recovered got = recover(flipped);
  EXPECT_NEAR(got.tensors.a_t, original.tensors.a_t, 1e-12);
  EXPECT_NEAR(got.tensors.a_n, original.tensors.a_n, 1e-12);
  EXPECT_NEAR(got.fits.a_t, original.fits.a_t, 1e-12);
  EXPECT_NEAR(got.fits.a, original.fits.a, 1e-12);
}

TEST_F(HarmonicLaws, StressForceFabricRelationHoldsToSecondOrder) {
  const double measured = stress_invariants(stress_tensor(*compression_)).q_over_p;
  const double model = testing::model_stress(kCompression).q_over_p;
  const Anisotropies estimated = recover(*compression_).tensors;
  const double predicted = stress_force_fabric_prediction(estimated);
  const double exact_first_order = 0.4 * (kCompression.a + kCompression.a_l + kCompression.a_n + kCompression.a_t);
  // the relation drops the products of anisotropies: bound the error by their sum
  const double a[] = {kCompression.a, kCompression.a_l, kCompression.a_n, kCompression.a_t};
  double cross_products = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) cross_products += std::abs(a[i] * a[j]);
  std::printf("[ values   ] q/p measured %.4f, exact model %.4f, (2/5)Σa estimated %.4f, true %.4f, bound %.4f\n",
              measured, model, predicted, exact_first_order, cross_products);
  EXPECT_NEAR(measured, model, kTolerance);
  // the gap between measurement and prediction is the model's own second-order term
  EXPECT_NEAR(measured - predicted, model - exact_first_order, kTolerance);
  EXPECT_LT(std::abs(measured - predicted), cross_products);
}

// the piecewise-constant tensor estimator loses a relative (5/4)Δc² of a_n; the fits,
// which regress on the bin mean of Y, do not
TEST_F(HarmonicLaws, BinningBiasOfTheTensorsIsTheStatedOne) {
  const auto tensors_with = [](int bins) {
    const AngularFunctions angular = angular_functions(*compression_, bins);
    return anisotropies_from_tensors(fabric_tensors(*compression_, angular), 2);
  };
  const auto relative_loss = [](int bins) { return 1.25 * (2.0 / bins) * (2.0 / bins); };
  const double coarse = tensors_with(10).a_n, fine = tensors_with(80).a_n;
  EXPECT_NEAR(fine - coarse, kCompression.a_n * (relative_loss(10) - relative_loss(80)), 0.002);
  const double coarse_fit = anisotropies_from_harmonic_fit(angular_functions(*compression_, 10)).a_n;
  const double fine_fit = anisotropies_from_harmonic_fit(angular_functions(*compression_, 80)).a_n;
  EXPECT_NEAR(coarse_fit, fine_fit, 0.003);
}

// p = (1/3) tr σ = n_c ⟨f_n ℓ⟩/3: n_c ℓ0 f0/3 to first order (the paper's p ≃ n_c ℓ0 f0
// drops the 1/3 that its q/p ≈ (2/5)Σa needs)
TEST_F(HarmonicLaws, MeanStressIsAThirdOfContactDensityTimesLengthTimesForce) {
  const double contact_density = static_cast<double>(compression_->size()) / compression_->volume;
  const double p = stress_invariants(stress_tensor(*compression_)).p / contact_density;
  EXPECT_NEAR(p, testing::model_stress(kCompression).p, 0.01 * p);
  EXPECT_NEAR(stress_invariants(stress_tensor(*isotropic_)).p / contact_density, 1.0 / 3, 0.01 / 3);
}

TEST_F(HarmonicLaws, AngularFunctionsAreNormalisedAndSymmetric) {
  const AngularFunctions angular = angular_functions(*compression_, 20);
  double integral = 0;
  for (int k = 0; k < angular.bins(); ++k) integral += angular.density[k] * angular.solid_angle(k);
  EXPECT_NEAR(integral, 1.0, 1e-12);
  for (int k = 0; k < angular.bins(); ++k) {
    const int mirror = angular.bins() - 1 - k;
    EXPECT_EQ(angular.entries[k], angular.entries[mirror]);
    EXPECT_NEAR(angular.mean_normal_force[k], angular.mean_normal_force[mirror], 1e-12);
    EXPECT_NEAR(angular.mean_orthoradial_force[k], -angular.mean_orthoradial_force[mirror], 1e-12);
  }
  // peaks on the compression axis (θ = 0 at the last bin, cos θ → 1)
  EXPECT_GT(angular.density.back(), angular.density[angular.bins() / 2]);
}

TEST(OrthoradialForce, IsTheSignedMeridianComponentTowardsTheAxis) {
  const Vec3 axis = Vec3::UnitZ();
  const double theta = std::numbers::pi / 3;
  const Vec3 n(std::sin(theta), 0, std::cos(theta));
  // a purely axial force leans towards the axis: f·t = sin θ > 0
  EXPECT_NEAR(orthoradial_force(n, axis, axis), std::sin(theta), 1e-15);
  EXPECT_NEAR(orthoradial_force(n, -axis, axis), -std::sin(theta), 1e-15);
  EXPECT_NEAR(orthoradial_force(n, n, axis), 0.0, 1e-15);
  EXPECT_NEAR(orthoradial_force(n, Vec3::UnitY(), axis), 0.0, 1e-15);
  EXPECT_EQ(orthoradial_force(axis, Vec3(1, 2, 3), axis), 0.0);
}

TEST(AngularFunctions, RejectsFewerThanTwoBins) {
  ContactSet set;
  set.volume = 1;
  EXPECT_THROW(angular_functions(set, 1), std::invalid_argument);
}

}  // namespace
}  // namespace polyshear::analyze
