// The local Coulomb solver and the generic friction-contact solve on small
// hand-built problems with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collide/contact_point.hpp"
#include "solve/coulomb_local.hpp"
#include "solve/friction_contact.hpp"

namespace polyshear {
namespace {

FrictionContactProblem single_contact(const Mat3& W, const Vec3& q, double mu) {
  FrictionContactProblem problem;
  problem.contacts = 1;
  problem.W = W.sparseView();
  problem.q = q;
  problem.mu = Eigen::VectorXd::Constant(1, mu);
  return problem;
}

NlgsOptions tight() {
  NlgsOptions options;
  options.tolerance = 1e-12;
  return options;
}

// Checks Signorini-Coulomb directly on u = W r + q, contact by contact.
void expect_coulomb_solution(const FrictionContactProblem& problem, const Eigen::VectorXd& r, double tolerance) {
  const Eigen::VectorXd u = problem.W * r + problem.q;
  const double scale = std::max({problem.q.norm(), r.norm(), 1e-300});
  for (int c = 0; c < problem.contacts; ++c) {
    const Vec3 impulse = r.segment<3>(3 * c);
    const Vec3 velocity = u.segment<3>(3 * c);
    const double mu = problem.mu[c];
    EXPECT_GE(impulse[0], -tolerance * scale) << c;
    EXPECT_GE(velocity[0], -tolerance * scale) << c;
    EXPECT_NEAR(impulse[0] * velocity[0], 0, tolerance * scale * scale) << c;
    const double tangent = impulse.tail<2>().norm();
    EXPECT_LE(tangent, mu * impulse[0] + tolerance * scale) << c;
    if (velocity.tail<2>().norm() > tolerance * scale) {
      // sliding: on the cone's boundary, opposing the slip
      EXPECT_NEAR(tangent, mu * impulse[0], tolerance * scale) << c;
      if (tangent > 0) {
        EXPECT_NEAR(impulse.tail<2>().normalized().dot(velocity.tail<2>().normalized()), -1, 1e-8) << c;
      }
    }
  }
}

TEST(TangentFrame, IsOrthonormalAndRightHanded) {
  for (const Vec3& normal : {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 0, 0), Vec3(0.3, -0.4, 0.866),
                             Vec3(-0.2, 0.9, -1e-9), Vec3(1e-12, 0, -1)}) {
    const Mat3 frame = tangent_frame(normal.normalized());
    EXPECT_LT((frame.transpose() * frame - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(frame.determinant(), 1, 1e-14);
    EXPECT_LT((frame.col(0) - normal.normalized()).norm(), 1e-15);
  }
}

TEST(ConeProjection, CoversTheThreeCases) {
  EXPECT_EQ(project_on_cone(Vec3(1, 0.3, 0.4), 0.5), Vec3(1, 0.3, 0.4));         // inside
  EXPECT_EQ(project_on_cone(Vec3(-1, 0.3, 0.4), 0.5), Vec3::Zero());            // polar cone
  const Vec3 onto = project_on_cone(Vec3(1, 2, 0), 0.5);                        // onto the side
  EXPECT_NEAR(onto[0], (1 + 0.5 * 2) / 1.25, 1e-15);
  EXPECT_NEAR(onto[1], 0.5 * onto[0], 1e-15);
  EXPECT_EQ(project_on_cone(Vec3(2, 1, 0), 0), Vec3(2, 0, 0));                  // frictionless ray
  EXPECT_EQ(project_on_cone(Vec3(-2, 0, 0), 0), Vec3::Zero());                  // a pull, off the ray
  EXPECT_EQ(project_on_cone(Vec3(-2, 0, 0), 0.5), Vec3::Zero());
}

// W = I: sticking gives r = -q (u = 0); sliding r_n = -q_n, r_t = -mu r_n q_t/|q_t|,
// u_t = q_t + r_t; separating r = 0.
TEST(FrictionContact, OneContactSticksSlidesOrSeparates) {
  struct Case {
    Vec3 q;
    Vec3 expected;
  };
  const double mu = 0.5;
  for (const Case& c : {Case{Vec3(-1, 0.2, -0.1), Vec3(1, -0.2, 0.1)}, Case{Vec3(-1, 0.6, 0.8), Vec3(1, -0.3, -0.4)},
                        Case{Vec3(1, 3, 0), Vec3::Zero()}}) {
    const FrictionContactProblem problem = single_contact(Mat3::Identity(), c.q, mu);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(3);
    const FrictionContactResult result = solve_friction_contact(problem, tight(), r);
    EXPECT_TRUE(result.converged);
    EXPECT_LT((Vec3(r) - c.expected).norm(), 1e-12) << c.q.transpose();
    EXPECT_LT(result.residual.absolute, 1e-12);
  }
}

// Units must not matter (rho scaling): the same sliding contact on a body a million
// times lighter, W = 1e6 W0, q unchanged, has r = 1e-6 r0.
TEST(FrictionContact, ScalesWithTheDelassusOperator) {
  Mat3 W0;
  W0 << 2, 0.3, -0.2, 0.3, 1.5, 0.1, -0.2, 0.1, 1.2;
  const Vec3 q(-1, 0.7, -0.5);
  Eigen::VectorXd r0 = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd r1 = Eigen::VectorXd::Zero(3);
  solve_friction_contact(single_contact(W0, q, 0.3), tight(), r0);
  solve_friction_contact(single_contact(1e6 * W0, q, 0.3), tight(), r1);
  EXPECT_LT((1e6 * r1 - r0).norm(), 1e-10 * r0.norm());
  expect_coulomb_solution(single_contact(W0, q, 0.3), r0, 1e-10);
}

// Two equal spheres stacked on the floor under gravity for one step: the floor
// contact carries 2 m g h, the contact between them m g h, no friction force.
// W = H M^-1 H^T assembled from the bodies, q = H v_free.
TEST(FrictionContact, StackOfTwoCarriesTheWeights) {
  const double m = 0.5;
  const double radius = 0.02;
  const double inertia = 0.4 * m * radius * radius;
  const double h = 1e-3;
  const double g = 9.81;
  const Mat3 frame = tangent_frame(Vec3::UnitZ());
  auto skew = [](const Vec3& v) {
    Mat3 s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
  };
  // u_c = F^T (v_b - l_b x omega_b - v_a + l_a x omega_a); body 0 is sphere 1, body 1 sphere 2
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6, 12);
  H.block<3, 3>(0, 0) = frame.transpose();
  H.block<3, 3>(0, 3) = -frame.transpose() * skew(Vec3(0, 0, -radius));
  H.block<3, 3>(3, 6) = frame.transpose();
  H.block<3, 3>(3, 9) = -frame.transpose() * skew(Vec3(0, 0, -radius));
  H.block<3, 3>(3, 0) = -frame.transpose();
  H.block<3, 3>(3, 3) = frame.transpose() * skew(Vec3(0, 0, radius));
  Eigen::VectorXd inverse_mass(12);
  inverse_mass << Vec3::Constant(1 / m), Vec3::Constant(1 / inertia), Vec3::Constant(1 / m), Vec3::Constant(1 / inertia);
  Eigen::VectorXd free_velocity = Eigen::VectorXd::Zero(12);
  free_velocity[2] = free_velocity[8] = -g * h;
  FrictionContactProblem problem;
  problem.contacts = 2;
  const Eigen::MatrixXd W = H * inverse_mass.asDiagonal() * H.transpose();
  problem.W = W.sparseView();
  problem.q = H * free_velocity;
  problem.mu = Eigen::Vector2d(0.5, 0.5);
  for (ConvergenceNorm norm : {ConvergenceNorm::quad, ConvergenceNorm::maxm}) {
    NlgsOptions options = tight();
    options.norm = norm;
    Eigen::VectorXd r = Eigen::VectorXd::Zero(6);
    const FrictionContactResult result = solve_friction_contact(problem, options, r);
    EXPECT_TRUE(result.converged);
    EXPECT_NEAR(r[0], 2 * m * g * h, 1e-10 * m * g * h);
    EXPECT_NEAR(r[3], m * g * h, 1e-10 * m * g * h);
    EXPECT_LT(r.segment<2>(1).norm() + r.segment<2>(4).norm(), 1e-12 * m * g * h);
    EXPECT_LT(result.residual.relative_to_q, 1e-10);
  }
}

// Random coupled problems (W = H H^T with contacts sharing bodies, mixed frictions,
// one frictionless): the NLGS answer must satisfy Signorini-Coulomb contact by
// contact, and the natural-map residual must say so.
TEST(FrictionContact, CoupledRandomProblemsAreSolved) {
  std::mt19937_64 engine(12345);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int contacts = 4;
    const int dofs = 18;  // three bodies' worth: contacts share them
    Eigen::MatrixXd H(3 * contacts, dofs);
    for (Eigen::Index i = 0; i < H.size(); ++i) H.data()[i] = uniform(engine);
    FrictionContactProblem problem;
    problem.contacts = contacts;
    const Eigen::MatrixXd W = H * H.transpose() + 1e-3 * Eigen::MatrixXd::Identity(3 * contacts, 3 * contacts);
    problem.W = W.sparseView();
    problem.q.resize(3 * contacts);
    for (Eigen::Index i = 0; i < problem.q.size(); ++i) problem.q[i] = uniform(engine);
    problem.mu = Eigen::Vector4d(0.3, 1.0, 0.0, 0.1);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(3 * contacts);
    NlgsOptions options = tight();
    options.max_sweeps = 100000;
    const FrictionContactResult result = solve_friction_contact(problem, options, r);
    ASSERT_TRUE(result.converged) << trial;
    EXPECT_LT(result.residual.relative_to_largest, 1e-8) << trial;
    expect_coulomb_solution(problem, r, 1e-7);
  }
}

// The residual's normalisations on a known wrong answer: W = I, q = (-1, 0, 0),
// r = 0 gives F_nat = -proj_K(-q) = (-1, 0, 0).
TEST(FrictionContact, ResidualNormalisations) {
  const FrictionContactProblem problem = single_contact(Mat3::Identity(), Vec3(-1, 0, 0), 0.5);
  const NaturalMapResidual residual = natural_map_residual(problem, Eigen::VectorXd::Zero(3));
  EXPECT_DOUBLE_EQ(residual.absolute, 1);
  EXPECT_DOUBLE_EQ(residual.relative_to_q, 1);
  EXPECT_DOUBLE_EQ(residual.relative_to_one_plus_q, 0.5);
  EXPECT_DOUBLE_EQ(residual.relative_to_largest, 1);
  // De Saxce's modification: sliding with u_t != 0 at r on the cone edge is solved
  const FrictionContactProblem sliding = single_contact(Mat3::Identity(), Vec3(-1, 0.6, 0.8), 0.5);
  Eigen::VectorXd solution(3);
  solution << 1, -0.3, -0.4;
  EXPECT_LT(natural_map_residual(sliding, solution).absolute, 1e-15);
}

// The local solver alone, from a cold start over friction 0.03 .. 30 on random SPD
// blocks: everything is solved to 1e-9. Blocks without normal-tangent coupling
// (every sphere contact) are Newton's alone; strongly coupled blocks with mu ~ 1 or
// more (where the Coulomb problem may have several solutions) can need the
// projection fallback, in a few percent of cases.
TEST(LocalSolver, SolvesRandomContacts) {
  std::mt19937_64 engine(777);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (bool coupled : {false, true}) {
    int fallbacks = 0;
    const int trials = 2000;
    for (int trial = 0; trial < trials; ++trial) {
      Mat3 A;
      for (int i = 0; i < 9; ++i) A.data()[i] = uniform(engine);
      Mat3 W = A * A.transpose() + 0.05 * Mat3::Identity();
      if (!coupled) W.row(0).tail<2>().setZero(), W.col(0).tail<2>().setZero();
      const Vec3 q(uniform(engine) - 0.5, 2 * uniform(engine), 2 * uniform(engine));
      const double mu = std::pow(10.0, 1.5 * uniform(engine));
      Vec3 r = Vec3::Zero();
      const int iterations = solve_coulomb_contact(local_block(W), q, mu, LocalSolverOptions{}, r);
      fallbacks += iterations < 0;
      const Vec3 u = W * r + q;
      EXPECT_LT(natural_map(r, u, mu).norm(), 1e-9 * std::max(r.norm(), q.norm())) << trial;
    }
    if (coupled) {
      EXPECT_LT(fallbacks, trials / 20);
    } else {
      EXPECT_EQ(fallbacks, 0);
    }
  }
}

}  // namespace
}  // namespace polyshear
