#include <gtest/gtest.h>

#include <cmath>

#include "analyze/stress.hpp"
#include "synthetic_contacts.hpp"

namespace polyshear::analyze {
namespace {

void expect_matrix_near(const Mat3& got, const Mat3& want, double tolerance) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got(r, c), want(r, c), tolerance) << "element " << r << "," << c;
}

ContactSet two_contacts() {
  ContactSet set;
  set.particle_count = 3;
  set.volume = 2.0;
  set.add(0, 1, Vec3(0.5, 0, -1), Vec3(1, 2, 3), kSimple);
  set.add(1, 2, Vec3(1, 1, 0), Vec3(-2, 0.5, 1), kTriple);
  return set;
}

TEST(Stress, RawTensorIsTheSumOfForceBranchProductsOverVolume) {
  // Σ f_α ℓ_β by hand: [[0.5,0,-1],[1,0,-2],[1.5,0,-3]] + [[-2,-2,0],[0.5,0.5,0],[1,1,0]], over V = 2
  Mat3 want;
  want << -0.75, -1.0, -0.5, 0.75, 0.25, -1.0, 1.25, 0.5, -1.5;
  expect_matrix_near(raw_stress_tensor(two_contacts()), want, 1e-12);
}

TEST(Stress, SymmetrisedTensorIsTheMeanOfRawAndTranspose) {
  Mat3 want;
  want << -0.75, -0.125, 0.375, -0.125, 0.25, -0.25, 0.375, -0.25, -1.5;
  expect_matrix_near(stress_tensor(two_contacts()), want, 1e-12);
}

// a column of particles between two walls at z = 0 and z = H, pushed with force F:
// the internal stress is F (z_n − z_1)/V and, walls included, F H/V, the wall stress
TEST(Stress, ContactsWithWallsGiveTheBoundaryStress) {
  const double force = 3.0, height = 10.0, area = 4.0;
  const double z[] = {0.5, 2.0, 4.5, 7.0, 9.0};
  ContactSet set;
  set.particle_count = 5;
  set.volume = height * area;
  for (int k = 0; k + 1 < 5; ++k) set.add(k, k + 1, Vec3(0, 0, z[k + 1] - z[k]), Vec3(0, 0, force), kSimple);
  set.add(0, 100, Vec3(0, 0, -z[0]), Vec3(0, 0, -force), kSimple, true);
  set.add(4, 101, Vec3(0, 0, height - z[4]), Vec3(0, 0, force), kSimple, true);
  EXPECT_NEAR(stress_tensor(set)(2, 2), force * (z[4] - z[0]) / set.volume, 1e-12);
  EXPECT_NEAR(stress_tensor(set, StressScope::all_contacts)(2, 2), force / area, 1e-12);
  EXPECT_NEAR(stress_tensor(set, StressScope::all_contacts).norm(), force / area, 1e-12);
}

TEST(Stress, InvariantsOfATriaxialState) {
  // σ1 = 3 along z, σ2 = σ3 = 1: p = 5/3, q = (3 − 1)/3
  const Mat3 sigma = Vec3(1, 1, 3).asDiagonal();
  const StressInvariants inv = stress_invariants(sigma);
  EXPECT_NEAR(inv.principal[0], 3, 1e-12);
  EXPECT_NEAR(inv.principal[2], 1, 1e-12);
  EXPECT_NEAR(inv.p, 5.0 / 3, 1e-12);
  EXPECT_NEAR(inv.q, 2.0 / 3, 1e-12);
  EXPECT_NEAR(inv.q_over_p, 0.4, 1e-12);
  EXPECT_NEAR(std::abs(inv.directions.col(0).z()), 1, 1e-12);
  // the paper's 3q/(2p+q) is the Mohr–Coulomb (σ1−σ3)/(σ1+σ3) when σ2 = σ3
  EXPECT_NEAR(inv.sin_phi, (3.0 - 1.0) / (3.0 + 1.0), 1e-12);
}

TEST(Stress, PaperStrengthsGiveThePaperFrictionAngles) {
  const double degrees = 180 / std::numbers::pi;
  const auto phi = [&](double q_over_p) {
    const Mat3 sigma = Vec3(1, 1, (1 + 2 * q_over_p) / (1 - q_over_p)).asDiagonal();
    return std::asin(stress_invariants(sigma).sin_phi) * degrees;
  };
  EXPECT_NEAR(phi(0.46), 34, 0.5);
  EXPECT_NEAR(phi(0.23), 18, 0.5);
}

TEST(Stress, PartialStressesAddUpToTheTotal) {
  const ContactSet set = testing::draw_contacts({.a = 0.2, .a_n = 0.3, .a_t = 0.1}, 20000, 5);
  const Mat3 total = stress_tensor(set);
  const Mat3 sum = partial_stress_tensor(set, kSimple) + partial_stress_tensor(set, kDouble) +
                   partial_stress_tensor(set, kTriple);
  expect_matrix_near(sum, total, 1e-12 * total.norm());
  const auto ratios = partial_shear_ratios(set);
  EXPECT_NEAR(ratios[0] + ratios[1] + ratios[2], stress_invariants(total).q_over_p, 1e-12);
  // the classes were drawn independently of force, 70/15/15
  EXPECT_NEAR(ratios[0] / stress_invariants(total).q_over_p, 0.7, 0.03);
}

TEST(Stress, InconsistentSetsAreRejected) {
  ContactSet set = two_contacts();
  set.volume = 0;
  EXPECT_THROW(raw_stress_tensor(set), std::invalid_argument);
  set = two_contacts();
  set.points[1] = 4;
  EXPECT_THROW(raw_stress_tensor(set), std::invalid_argument);
  set = two_contacts();
  set.force.pop_back();
  EXPECT_THROW(raw_stress_tensor(set), std::invalid_argument);
  set = two_contacts();
  set.particle_j[0] = 3;
  EXPECT_THROW(raw_stress_tensor(set), std::invalid_argument);
  set = two_contacts();
  set.add(0, 2, Vec3::Zero(), Vec3(1, 0, 0), kSimple);
  EXPECT_THROW(raw_stress_tensor(set), std::invalid_argument);
}

}  // namespace
}  // namespace polyshear::analyze
