// Discretisation, Van Loan noise, and the DARE solver (doubling) against a second method
// (plain Riccati iteration), closed forms and the residual.
#include "maglev/maggy_controller/riccati.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "maglev/maggy_controller/design.hpp"

namespace maglev::maggy_controller {
namespace {

TEST(Discretise, DoubleIntegratorIsExact) {
  Matrix a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const double h = 2e-4;
  const Discretisation d = discretise_zoh(a, b, h);
  EXPECT_NEAR(d.a(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(d.a(0, 1), h, 1e-18);
  EXPECT_NEAR(d.a(1, 0), 0.0, 1e-18);
  EXPECT_NEAR(d.b(0, 0), h * h / 2, 1e-20);
  EXPECT_NEAR(d.b(1, 0), h, 1e-18);
}

TEST(Discretise, RlCoilMatchesTheClosedForm) {
  // L di/dt = v − R i: Φ = e^{−hR/L}, Γ = (1 − Φ)/R (the H-bridge's exact step).
  const double r = 4.0, l = 6.5e-3, h = 2e-4;
  Matrix a(1, 1), b(1, 1);
  a << -r / l;
  b << 1.0 / l;
  const Discretisation d = discretise_zoh(a, b, h);
  EXPECT_NEAR(d.a(0, 0), std::exp(-h * r / l), 1e-15);
  EXPECT_NEAR(d.b(0, 0), -std::expm1(-h * r / l) / r, 1e-15);
}

TEST(Discretise, VanLoanNoiseOfADoubleIntegrator) {
  // White acceleration of intensity q: W = q [[h³/3, h²/2], [h²/2, h]].
  Matrix a(2, 2), g(2, 1), qc(1, 1);
  a << 0, 1, 0, 0;
  g << 0, 1;
  qc << 0.09;
  const double h = 2e-4;
  const Matrix w = discrete_process_noise(a, g, qc, h);
  EXPECT_NEAR(w(0, 0) / (0.09 * h * h * h / 3), 1.0, 1e-10);
  EXPECT_NEAR(w(0, 1) / (0.09 * h * h / 2), 1.0, 1e-10);
  EXPECT_NEAR(w(1, 0), w(0, 1), 0.0);
  EXPECT_NEAR(w(1, 1) / (0.09 * h), 1.0, 1e-10);
}

TEST(Dare, ScalarMatchesTheClosedForm) {
  // x = a²x − a²b²x²/(r + b²x) + q  ⇔  b²x² + (r(1 − a²) − qb²)x − qr = 0, positive root.
  const double a = 1.3, b = 0.7, q = 2.0, r = 0.5;
  const double p = r * (1 - a * a) - q * b * b;
  const double expected = (-p + std::sqrt(p * p + 4 * b * b * q * r)) / (2 * b * b);
  const Matrix am = Matrix::Constant(1, 1, a), bm = Matrix::Constant(1, 1, b);
  const Matrix qm = Matrix::Constant(1, 1, q), rm = Matrix::Constant(1, 1, r);
  const DareSolution s = solve_dare_doubling(am, bm, qm, rm);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.x(0, 0), expected, 1e-12 * expected);
  const Matrix k = lqr_gain(am, bm, rm, s.x);
  EXPECT_LT(std::abs(a - b * k(0, 0)), 1.0);
}

// A random 8-state, 3-input system with two unstable modes (fixed seed).
struct RandomSystem {
  Matrix a, b, q, r;
};
RandomSystem random_system() {
  std::mt19937_64 rng(20261212);
  std::normal_distribution<double> n(0.0, 1.0);
  RandomSystem s;
  s.a = Matrix::NullaryExpr(8, 8, [&] { return 0.35 * n(rng); });
  s.a(0, 0) += 1.1;
  s.a(1, 1) += 1.05;
  s.b = Matrix::NullaryExpr(8, 3, [&] { return n(rng); });
  const Matrix c = Matrix::NullaryExpr(5, 8, [&] { return n(rng); });
  s.q = c.transpose() * c;  // positive semidefinite, rank 5
  s.r = Matrix::Identity(3, 3) * 0.3;
  return s;
}

TEST(Dare, DoublingAgreesWithRiccatiIterationOnARandomSystem) {
  const RandomSystem s = random_system();
  ASSERT_GT(spectral_radius(s.a), 1.0);  // open loop unstable
  const DareSolution sda = solve_dare_doubling(s.a, s.b, s.q, s.r);
  const DareSolution iter = solve_dare_iteration(s.a, s.b, s.q, s.r);
  ASSERT_TRUE(sda.converged);
  ASSERT_TRUE(iter.converged);
  EXPECT_LT(sda.iterations, 20);               // quadratic
  EXPECT_GT(iter.iterations, sda.iterations);  // linear
  EXPECT_LT((sda.x - iter.x).norm() / sda.x.norm(), 1e-10);
  EXPECT_LT(dare_relative_residual(s.a, s.b, s.q, s.r, sda.x), 1e-13);
  EXPECT_LT((sda.x - sda.x.transpose()).norm(), 1e-12 * sda.x.norm());
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix>(sda.x).eigenvalues().minCoeff(),
            -1e-10 * sda.x.norm());
  const Matrix k = lqr_gain(s.a, s.b, s.r, sda.x);
  EXPECT_LT(spectral_radius(s.a - s.b * k), 1.0);
}

TEST(Dare, DoublingAgreesWithIterationOnTheMaggyDesignModel) {
  // The V2 design model (14 states, 4 duties) in the design's scaled coordinates, with a one-
  // sample delay chain (A singular: doubling does not need A⁻¹).
  DesignOptions options;
  const DesignModel dm = build_design_model(maggy::maggy_v2_parameters(), {}, options);
  const Discretisation aug = delay_augmented(dm.a, dm.b, 1);
  Eigen::VectorXd scale(18);
  scale << 1e-3, 1e-3, 1e-3, 0.05, 0.05, 0.05, 0.05, 0.05, 2, 2, 0.5, 0.5, 0.5, 0.5, 4096, 4096,
      4096, 4096;
  const Matrix s_inv = scale.cwiseInverse().asDiagonal();
  const Matrix a = s_inv * aug.a * scale.asDiagonal();
  const Matrix b = s_inv * aug.b * 4096.0;
  Matrix q = Matrix::Zero(18, 18);
  q.topLeftCorner(14, 14).setIdentity();
  const Matrix r = Matrix::Identity(4, 4) * 16.0;
  ASSERT_GT(spectral_radius(a), 1.0);
  const DareSolution sda = solve_dare_doubling(a, b, q, r);
  const DareSolution iter = solve_dare_iteration(a, b, q, r, 2'000'000, 1e-15);
  ASSERT_TRUE(iter.converged) << iter.relative_change;
  std::printf(
      "V2 design model (18 states with the delay chain): doubling %d steps, iteration %d "
      "steps, ‖X_sda − X_iter‖/‖X‖ = %.2e, residual %.2e / %.2e, ρ(A − BK) = %.6f\n",
      sda.iterations, iter.iterations, (sda.x - iter.x).norm() / sda.x.norm(),
      dare_relative_residual(a, b, q, r, sda.x), dare_relative_residual(a, b, q, r, iter.x),
      spectral_radius(a - b * lqr_gain(a, b, r, sda.x)));
  EXPECT_LT((sda.x - iter.x).norm() / sda.x.norm(), 1e-8);
  EXPECT_LT(dare_relative_residual(a, b, q, r, sda.x), 1e-12);
  EXPECT_LT(spectral_radius(a - b * lqr_gain(a, b, r, sda.x)), 1.0);
}

TEST(Dare, RejectsShapesAndUnstabilisableSystems) {
  const Matrix a = Matrix::Identity(2, 2) * 2.0;
  EXPECT_THROW(
      solve_dare_doubling(a, Matrix::Zero(3, 1), Matrix::Identity(2, 2), Matrix::Identity(1, 1)),
      std::invalid_argument);
  EXPECT_THROW(
      solve_dare_doubling(a, Matrix::Ones(2, 1), Matrix::Identity(2, 2), -Matrix::Identity(1, 1)),
      std::invalid_argument);
  // An unstable mode the input cannot reach: no stabilising solution.
  Matrix b = Matrix::Zero(2, 1);
  b(0, 0) = 1.0;
  EXPECT_THROW(solve_dare_doubling(a, b, Matrix::Identity(2, 2), Matrix::Identity(1, 1)),
               std::runtime_error);
}

}  // namespace
}  // namespace maglev::maggy_controller
