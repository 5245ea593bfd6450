// Field of a thin circular loop: closed form on the axis, direct Biot–Savart quadrature off
// it, AGM against std::comp_ellint, the on-axis limit, and the vector potential.
#include "maglev/maggy/loop_field.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <utility>

#include "maglev/core/constants.hpp"

namespace maglev::maggy {
namespace {

constexpr double kPi = std::numbers::pi;

// B at p of a loop (centre c, axis = third column of r, radius a, current I) by the
// periodic trapezoidal rule on Biot–Savart Eq. (2): spectrally convergent away from the
// wire, so `n` = 20000 is exact to rounding for the points used here.
Eigen::Vector3d biot_savart_quadrature(const Eigen::Vector3d& c, const Eigen::Matrix3d& r, double a,
                                       double current, const Eigen::Vector3d& p, int n = 20000) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const double dphi = 2.0 * kPi / n;
  for (int i = 0; i < n; ++i) {
    const double phi = dphi * i;
    const Eigen::Vector3d l = c + r * Eigen::Vector3d(a * std::cos(phi), a * std::sin(phi), 0.0);
    const Eigen::Vector3d dl =
        r * Eigen::Vector3d(-a * std::sin(phi), a * std::cos(phi), 0.0) * dphi;
    const Eigen::Vector3d d = p - l;
    sum += dl.cross(d) / std::pow(d.norm(), 3);
  }
  return kMu0 * current / (4.0 * kPi) * sum;
}

double relative(const Eigen::Vector3d& value, const Eigen::Vector3d& expected) {
  return (value - expected).norm() / expected.norm();
}

TEST(LoopField, OnAxisMatchesClosedForm) {
  // B_z = μ0·I·a²/(2(a² + z²)^{3/2}), B_ρ = 0.
  const double a = 0.00925, current = 480.0 * 0.7;
  for (const double z : {-0.05, -0.004, 0.0, 0.001, 0.0123, 0.3}) {
    const double expected = kMu0 * current * a * a / (2.0 * std::pow(a * a + z * z, 1.5));
    const CylindricalField fast = loop_field_agm(a, current, 0.0, z);
    const CylindricalField ref = loop_field_reference(a, current, 0.0, z);
    EXPECT_NEAR(fast.b_z_t / expected, 1.0, 1e-14) << "z = " << z;
    EXPECT_NEAR(ref.b_z_t / expected, 1.0, 1e-14) << "z = " << z;
    EXPECT_EQ(fast.b_rho_t, 0.0);
    EXPECT_EQ(ref.b_rho_t, 0.0);
  }
}

TEST(LoopField, OffAxisMatchesBiotSavartQuadrature) {
  const LoopSource loop{Eigen::Vector3d(0.02, -0.01, 0.006), 0.01};
  const double current = 7878.0;
  const Eigen::Vector3d points[] = {
      {0.02 + 1e-7, -0.01, 0.03},      // next to the axis
      {0.025, -0.004, 0.02},           // above, inside the radius
      {0.045, 0.01, 0.007},            // beside, outside the radius
      {0.0, 0.0, -0.03},               // below
      {0.02 + 0.0095, -0.01, 0.0065},  // 0.7 mm from the wire (m ≈ 0.998)
      {0.3, 0.2, 0.4},                 // far away
  };
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d expected = biot_savart_quadrature(
        loop.centre_m, Eigen::Matrix3d::Identity(), loop.radius_m, current, p);
    EXPECT_LT(relative(loop_field_at(loop, current, p), expected), 1e-9) << p.transpose();
    EXPECT_LT(relative(loop_field_at(loop, current, p, true), expected), 1e-9) << p.transpose();
  }
}

TEST(LoopField, OrientedLoopMatchesBiotSavartQuadrature) {
  const Eigen::Vector3d c(0.001, -0.002, 0.035);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.015, 0.015, 0.0),
        Eigen::Vector3d(0.03, -0.01, 0.04)}) {
    const Eigen::Vector3d expected = biot_savart_quadrature(c, r, 0.02, 3978.9, p);
    EXPECT_LT(relative(oriented_loop_field_at(c, r, 0.02, 3978.9, p), expected), 1e-9);
  }
}

TEST(LoopField, AgmAgreesWithStdCompEllint) {
  // Over the region the reference is well conditioned in (ρ ≥ 0.05a, m < 0.999).
  const double a = 0.01, current = 1000.0;
  double worst = 0.0;
  for (double rho = 0.0005; rho < 0.05; rho += 0.0011) {
    for (double z = -0.04; z < 0.05; z += 0.0013) {
      const double m = 4 * a * rho / ((a + rho) * (a + rho) + z * z);
      if (m > 0.999) continue;
      const CylindricalField fast = loop_field_agm(a, current, rho, z);
      const CylindricalField ref = loop_field_reference(a, current, rho, z);
      const double scale = std::hypot(ref.b_rho_t, ref.b_z_t);
      worst =
          std::max(worst, std::hypot(fast.b_rho_t - ref.b_rho_t, fast.b_z_t - ref.b_z_t) / scale);
    }
  }
  EXPECT_LT(worst, 1e-12);
}

// K(m), E(m) by a long-double AGM run to convergence (A&S 17.6), the accuracy reference.
std::pair<long double, long double> long_double_k_e(long double kc) {
  const long double m = 1.0L - kc * kc;
  long double a = 1.0L, b = kc, sum = m / 2, weight = 0.5L;
  for (int i = 0; i < 40; ++i) {
    const long double c = (a - b) / 2;
    const long double a_next = (a + b) / 2;
    b = std::sqrt(a * b);
    a = a_next;
    weight *= 2;
    sum += weight * c * c;
  }
  const long double k = 3.14159265358979323846264338327950288L / (2 * a);
  return {k, k * (1 - sum)};
}

TEST(LoopField, EllipticIntegralsMatchALongDoubleAgm) {
  // m from 0 to 1 − 1e-12 (kc from 1 down to 1e-6), kAgmSteps = 6.
  for (const double kc : {1.0, 0.999, 0.9, 0.7, 0.5, 0.3, 0.1, 0.0316, 0.01, 1e-3, 1e-4, 1e-6}) {
    const double m = (1 - kc) * (1 + kc);
    const auto [k, e] = long_double_k_e((1.0L - static_cast<long double>(m)) >= 0
                                            ? std::sqrt(1.0L - static_cast<long double>(m))
                                            : 0.0L);
    const EllipticIntegrals agm = elliptic_integrals_agm(m);
    EXPECT_NEAR(static_cast<double>(agm.k / k), 1.0, 1e-14) << "kc = " << kc;
    EXPECT_NEAR(static_cast<double>(agm.e / e), 1.0, 1e-14) << "kc = " << kc;
  }
}

TEST(LoopField, EllipticIntegralsMatchStdCompEllint) {
  for (double m = 0.0; m < 0.9995; m += 0.0037) {
    const EllipticIntegrals e = elliptic_integrals_agm(m);
    EXPECT_NEAR(e.k / std::comp_ellint_1(std::sqrt(m)), 1.0, 2e-14) << "m = " << m;
    // libstdc++'s comp_ellint_2 is itself off by up to ~5e-13 for m in 0.9 … 0.9999
    // (against the long-double AGM above, which the AGM matches to 1e-15).
    EXPECT_NEAR(e.e / std::comp_ellint_2(std::sqrt(m)), 1.0, 1e-12) << "m = " << m;
  }
  const EllipticIntegrals zero = elliptic_integrals_agm(0.0);
  EXPECT_DOUBLE_EQ(zero.b, kPi / 4);
  EXPECT_DOUBLE_EQ(zero.d, kPi / 4);
  EXPECT_DOUBLE_EQ(zero.g, 3 * kPi / 16);
}

TEST(LoopField, RadialFieldIsSmoothThroughTheAxis) {
  // B_ρ → 3μ0·I·a²·z·ρ/(4(a²+z²)^{5/2}) as ρ → 0, with no 0/0 at ρ = 0.
  const double a = 0.02, current = 3000.0, z = 0.03;
  for (const double rho : {1e-300, 1e-200, 1e-12, 1e-8}) {
    const double expected =
        3 * kMu0 * current * a * a * z * rho / (4 * std::pow(a * a + z * z, 2.5));
    const CylindricalField f = loop_field_agm(a, current, rho, z);
    EXPECT_TRUE(std::isfinite(f.b_rho_t));
    EXPECT_NEAR(f.b_rho_t / expected, 1.0, 1e-12) << "rho = " << rho;
  }
  const Eigen::Vector3d on_axis =
      loop_field_at(LoopSource{Eigen::Vector3d::Zero(), a}, current, Eigen::Vector3d(0, 0, z));
  EXPECT_EQ(on_axis.x(), 0.0);
  EXPECT_EQ(on_axis.y(), 0.0);
}

TEST(LoopField, VectorPotentialCurlIsTheField) {
  // B_ρ = −∂A_φ/∂z, B_z = (1/ρ)·∂(ρA_φ)/∂ρ, by central differences.
  const double a = 0.00925, current = 500.0, h = 1e-7;
  for (const auto& [rho, z] :
       {std::pair{0.004, 0.02}, std::pair{0.015, -0.01}, std::pair{0.03, 0.002}}) {
    const CylindricalField b = loop_field_agm(a, current, rho, z);
    const double b_rho = -(loop_vector_potential_agm(a, current, rho, z + h) -
                           loop_vector_potential_agm(a, current, rho, z - h)) /
                         (2 * h);
    const double b_z = ((rho + h) * loop_vector_potential_agm(a, current, rho + h, z) -
                        (rho - h) * loop_vector_potential_agm(a, current, rho - h, z)) /
                       (2 * h * rho);
    EXPECT_NEAR(b_rho / b.b_rho_t, 1.0, 1e-7);
    EXPECT_NEAR(b_z / b.b_z_t, 1.0, 1e-7);
    EXPECT_NEAR(loop_vector_potential_agm(a, current, rho, z) /
                    loop_vector_potential_reference(a, current, rho, z),
                1.0, 1e-12);
  }
}

TEST(LoopField, BatchMatchesPointwise) {
  const LoopSource loop{Eigen::Vector3d(-0.02, 0.0, 0.006), 0.00925};
  PointBatch points;
  points.resize(37);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points.x[i] = 0.02 * std::cos(0.17 * static_cast<double>(i));
    points.y[i] = 0.02 * std::sin(0.17 * static_cast<double>(i));
    points.z[i] = 0.03 + 0.001 * static_cast<double>(i);
  }
  points.x[5] = -0.02;  // exactly on the loop's axis
  points.y[5] = 0.0;
  VectorBatch field, potential, ref;
  field.resize(points.size());
  potential.resize(points.size());
  ref.resize(points.size());
  field.set_zero();
  potential.set_zero();
  ref.set_zero();
  add_loop_field_and_potential(loop, 960.0, points, field, potential);
  add_loop_field_reference(loop, 960.0, points, ref);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p(points.x[i], points.y[i], points.z[i]);
    const Eigen::Vector3d b = loop_field_at(loop, 960.0, p);
    const Eigen::Vector3d a = loop_vector_potential_at(loop, 960.0, p);
    EXPECT_LT((Eigen::Vector3d(field.x[i], field.y[i], field.z[i]) - b).norm(), 1e-14 * b.norm());
    EXPECT_LT((Eigen::Vector3d(ref.x[i], ref.y[i], ref.z[i]) - b).norm(), 1e-12 * b.norm());
    EXPECT_LT((Eigen::Vector3d(potential.x[i], potential.y[i], potential.z[i]) - a).norm(),
              1e-14 * a.norm() + 1e-30);
  }
}

}  // namespace
}  // namespace maglev::maggy
