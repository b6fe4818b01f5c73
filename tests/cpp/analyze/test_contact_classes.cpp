#include <gtest/gtest.h>

#include "analyze/contact_classes.hpp"
#include "synthetic_contacts.hpp"

namespace polyshear::analyze {
namespace {

constexpr int kS = 0, kD = 1, kT = 2;

// 4 triple contacts along ±z with f_n = 3, 2 simple along ±x with f_n = 1, one double
// along y with f_n = 2, and a wall contact that must be ignored: ⟨f_n⟩ = 16/7
ContactSet hand_built_classes() {
  ContactSet set;
  set.particle_count = 10;
  set.volume = 1;
  for (int k = 0; k < 4; ++k) {
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    set.add(k, k + 1, Vec3(0, 0, sign), Vec3(0, 0, 3 * sign), kTriple);
  }
  set.add(5, 6, Vec3(1, 0, 0), Vec3(1, 0, 0), kSimple);
  set.add(6, 7, Vec3(-1, 0, 0), Vec3(-1, 0, 0), kSimple);
  set.add(7, 8, Vec3(0, 2, 0), Vec3(0, 2, 0), kDouble);
  set.add(8, 0, Vec3(0, 0, 1), Vec3(0, 0, 50), kSimple, true);
  return set;
}

TEST(ContactClasses, ProportionsAndRelativeForcesOfAHandBuiltSet) {
  const ClassStatistics stats = class_statistics(hand_built_classes());
  EXPECT_DOUBLE_EQ(stats.proportion[kS], 2.0 / 7);
  EXPECT_DOUBLE_EQ(stats.proportion[kD], 1.0 / 7);
  EXPECT_DOUBLE_EQ(stats.proportion[kT], 4.0 / 7);
  EXPECT_DOUBLE_EQ(stats.relative_mean_force[kS], 2.0 / 16);
  EXPECT_DOUBLE_EQ(stats.relative_mean_force[kD], 2.0 / 16);
  EXPECT_DOUBLE_EQ(stats.relative_mean_force[kT], 12.0 / 16);
  // only the triples exceed the mean force
  EXPECT_DOUBLE_EQ(stats.strong_proportion[kT], 4.0 / 7);
  EXPECT_DOUBLE_EQ(stats.strong_proportion[kS], 0.0);
  EXPECT_DOUBLE_EQ(stats.weak_proportion[kS], 2.0 / 7);
  EXPECT_DOUBLE_EQ(stats.weak_proportion[kD], 1.0 / 7);
}

TEST(ContactClasses, SignedAnisotropyIsNegativeAcrossTheMajorDirection) {
  const ClassStatistics stats = class_statistics(hand_built_classes());
  // each class is a single direction, F_i = k_i n n^T: (5/2)(λmax − λmin)/tr F = (5/2) k_i
  for (int i = 0; i < kClassCount; ++i) EXPECT_NEAR(stats.fabric_anisotropy[i], 2.5 * stats.proportion[i], 1e-12);
  EXPECT_NEAR(stats.signed_fabric_anisotropy[kT], 2.5 * 4 / 7, 1e-12);
  EXPECT_NEAR(stats.signed_fabric_anisotropy[kS], -2.5 * 2 / 7, 1e-12);
  EXPECT_NEAR(stats.signed_fabric_anisotropy[kD], -2.5 * 1 / 7, 1e-12);
}

TEST(ContactClasses, PartialFabricsAddUpToTheFabric) {
  const ContactSet set = testing::draw_contacts({.a = 0.2}, 5000, 3);
  const Mat3 sum =
      partial_fabric_tensor(set, kSimple) + partial_fabric_tensor(set, kDouble) + partial_fabric_tensor(set, kTriple);
  EXPECT_LT((sum - partial_fabric_tensor(set, 0)).norm(), 1e-12);
  EXPECT_NEAR(partial_fabric_tensor(set, 0).trace(), 1.0, 1e-12);
}

TEST(ContactClasses, ClassesDrawnApartRecoverTheirSignedAnisotropies) {
  // simple contacts oblate (a = −0.2), double and triple prolate (a = 0.5), as many of each
  ContactSet set = testing::draw_contacts({.a = -0.2, .simple_fraction = 1.0}, 50000, 21);
  const ContactSet others = testing::draw_contacts({.a = 0.5, .simple_fraction = 0.0}, 50000, 22);
  for (std::size_t c = 0; c < others.size(); ++c)
    set.add(others.particle_i[c], others.particle_j[c], others.branch_of(c), others.force_of(c), others.points[c]);
  const ClassStatistics stats = class_statistics(set);
  // a class's share of F carries its own anisotropy times its proportion
  EXPECT_NEAR(stats.signed_fabric_anisotropy[kS], -0.2 * stats.proportion[kS], 0.01);
  EXPECT_NEAR(stats.signed_fabric_anisotropy[kD], 0.5 * stats.proportion[kD], 0.01);
  EXPECT_NEAR(stats.signed_fabric_anisotropy[kT], 0.5 * stats.proportion[kT], 0.01);
}

TEST(ContactClasses, SumsOverClassesAreConsistent) {
  const ContactSet set = testing::draw_contacts({.a = 0.2, .a_n = 0.3}, 20000, 4);
  const ClassStatistics stats = class_statistics(set);
  double k = 0, f = 0;
  for (int i = 0; i < kClassCount; ++i) {
    k += stats.proportion[i];
    f += stats.relative_mean_force[i];
    EXPECT_NEAR(stats.strong_proportion[i] + stats.weak_proportion[i], stats.proportion[i], 1e-15);
    // classes drawn independently of force: each carries its share
    EXPECT_NEAR(stats.relative_mean_force[i], stats.proportion[i], 0.02);
  }
  EXPECT_NEAR(k, 1.0, 1e-12);
  EXPECT_NEAR(f, 1.0, 1e-12);
  EXPECT_NEAR(stats.proportion[kS], 0.7, 0.01);
}

}  // namespace
}  // namespace polyshear::analyze
