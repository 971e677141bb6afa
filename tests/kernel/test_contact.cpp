// Unit tests of the paper's contact law (src_ext/kernel/unsat_contact_linear.h)
// and of the Hertz normal force fix membrane/flexible computes with LIGGGHTS'
// tables (src_ext/kernel/unsat_contact_hertz.h).
// References: stiffnesses worked by hand from PFC's deformability method,
// kn = E* pi min(R1,R2)^2 / (R1 + R2) (E* pi R at a wall), ks = kn / kappa;
// the critical time step against a direct simulation of a damped linear
// oscillator with the integrator LIGGGHTS' nve/sphere uses.
#include <gtest/gtest.h>

#include <cmath>

#include "unsat_contact_hertz.h"
#include "unsat_contact_linear.h"

using namespace unsat::contact;

namespace {
constexpr double kPiT = 3.14159265358979323846;  // written out: an independent reference
}

TEST(ContactLinear, NormalStiffnessByHand) {
  // E* 6 MPa (the paper's specimen), R1 1 mm, R2 0.5 mm: r = 0.5 mm,
  // L = 1.5 mm, kn = 6e6 pi 0.25e-6 / 1.5e-3 = 1000 pi N/m
  EXPECT_NEAR(normal_stiffness(6e6, 1e-3, 0.5e-3), 1000.0 * kPiT, 1e-9);
  EXPECT_NEAR(normal_stiffness(6e6, 0.5e-3, 1e-3), 1000.0 * kPiT, 1e-9);  // symmetric
  // equal balls of 0.35 mm: 6e6 pi 0.1225e-6 / 0.7e-3 = 1050 pi N/m
  EXPECT_NEAR(normal_stiffness(6e6, 0.35e-3, 0.35e-3), 1050.0 * kPiT, 1e-9);
  // a 1 mm ball on a wall: 6e6 pi 1e-3 = 6000 pi N/m
  EXPECT_NEAR(normal_stiffness_wall(6e6, 1e-3), 6000.0 * kPiT, 1e-9);
  // the membrane's own contacts, E* 0.6 MPa: a tenth of the specimen's
  EXPECT_NEAR(normal_stiffness(0.6e6, 1e-3, 0.5e-3), 100.0 * kPiT, 1e-10);
}

TEST(ContactLinear, ShearStiffnessAndDashpot) {
  const double kn = 1000.0 * kPiT;
  EXPECT_NEAR(shear_stiffness(kn, 1.2), 2617.9938779914945, 1e-9);  // 1000 pi / 1.2
  EXPECT_EQ(shear_stiffness(kn, 0.0), 0.0);                          // Table 1's 0: no shear stiffness
  // c = 2 beta sqrt(m k): beta 0.7, m 1e-6 kg, k 1000 pi N/m
  EXPECT_NEAR(dashpot(0.7, 1e-6, kn), 1.4 * std::sqrt(1e-6 * 1000.0 * kPiT), 1e-15);
  EXPECT_NEAR(dashpot(0.7, 1e-6, kn), 0.078469877, 1e-9);  // 1.4 x 0.05604991
  EXPECT_EQ(dashpot(0.7, 1e-6, 0.0), 0.0);
}

TEST(ContactLinear, MaxFrequencyIsTheSmallestEqualPair) {
  const double E = 6e6, rho = 2690.0, r = 0.16e-3;
  auto mass = [&](double R) { return 4.0 / 3.0 * kPiT * R * R * R * rho; };
  auto omega2 = [&](double R) {  // kn / m_c of a ball r with a ball R
    const double m1 = mass(r), m2 = mass(R);
    return normal_stiffness(E, r, R) / (m1 * m2 / (m1 + m2));
  };
  EXPECT_NEAR(max_frequency(E, r, rho), std::sqrt(omega2(r)), 1e-9 * std::sqrt(omega2(r)));
  for (double f : {1.01, 1.5, 2.0, 5.0, 10.0}) EXPECT_LT(omega2(f * r), omega2(r)) << "R/r = " << f;
}

// LIGGGHTS' nve/sphere: v += F dt / 2m; x += v dt; F(x, v_half); v += F dt / 2m.
// A damped oscillator m x'' = -k x - c x' with c = 2 beta sqrt(m k):
// bounded below the critical step, growing above it.
static double amplitude_after(double dt, double beta, int steps) {
  const double m = 1.0, k = 1.0, c = 2.0 * beta * std::sqrt(m * k);
  double x = 1.0, v = 0.0, f = -k * x;
  double peak = 0.0;
  for (int n = 0; n < steps; ++n) {
    v += 0.5 * dt * f / m;
    x += dt * v;
    f = -k * x - c * v;
    v += 0.5 * dt * f / m;
    if (!std::isfinite(x)) return HUGE_VAL;
    if (n >= steps - 50) peak = std::max(peak, std::fabs(x));
  }
  return peak;
}

TEST(ContactLinear, CriticalTimeStepOfTheIntegrator) {
  EXPECT_NEAR(critical_time_step(1.0, 0.0), 2.0, 1e-15);
  EXPECT_NEAR(critical_time_step(1.0, 0.7), 2.0 * (std::sqrt(1.49) - 0.7), 1e-15);  // 1.0413
  for (double beta : {0.0, 0.3, 0.7, 1.0}) {
    const double dc = critical_time_step(1.0, beta);
    EXPECT_LT(amplitude_after(0.98 * dc, beta, 2000), 10.0) << "beta " << beta;
    EXPECT_GT(amplitude_after(1.02 * dc, beta, 2000), 1e3) << "beta " << beta;
  }
}

TEST(ContactLinear, ValidatePairNamesTheProperty) {
  LinearPair p;
  p.modulus = 6e6;
  p.kratio = 1.2;
  p.damping = 0.7;
  EXPECT_TRUE(validate_pair(p, 1, 1).empty());
  p.kratio = 0.0;  // no shear stiffness: valid
  EXPECT_TRUE(validate_pair(p, 1, 4).empty());
  LinearPair b = p;
  b.modulus = 0.0;
  EXPECT_NE(validate_pair(b, 1, 2).find("effectiveModulus (types 1 2)"), std::string::npos);
  b = p;
  b.kratio = -1.0;
  EXPECT_NE(validate_pair(b, 1, 1).find("stiffnessRatio"), std::string::npos);
  b = p;
  b.damping = -0.1;
  EXPECT_NE(validate_pair(b, 1, 1).find("dampingRatio"), std::string::npos);
  b = p;
  b.modulus = std::nan("");
  EXPECT_FALSE(validate_pair(b, 1, 1).empty());
}

TEST(ContactLinear, NormalForceSignConvention) {
  // kn 1000 N/m, c_n 0.05 N s/m, overlap 1 um: 1 mN elastic; approaching at
  // 0.01 m/s (vn < 0 in LIGGGHTS' convention) the dashpot adds 0.5 mN, and
  // separating at that speed takes it off
  EXPECT_NEAR(normal_force(1000.0, 0.05, 1e-6, -0.01), 1.5e-3, 1e-18);
  EXPECT_NEAR(normal_force(1000.0, 0.05, 1e-6, 0.01), 0.5e-3, 1e-18);
  EXPECT_NEAR(normal_force(1000.0, 0.05, 1e-6, 0.03), -0.5e-3, 1e-18);  // no limit: attractive (limitForce off)
}

TEST(ContactHertz, ElasticPartIsHertz) {
  // Y* = E / (2 (1 - nu^2)) for two equal balls, E 1e8 Pa, nu 0.3:
  // 5.494505494505495e7 Pa; R* = 1e-4 m (two 0.2 mm balls), overlap 1 um:
  // Fn = 4/3 Y* sqrt(R*) delta^1.5 = 4/3 x 5.4945e7 x 1e-2 x 1e-9 = 7.326007326e-4 N
  const double ystar = 1e8 / (2.0 * (1.0 - 0.09));
  EXPECT_NEAR(hertz_normal_force(ystar, -0.3578, 1e-4, 1e-7, 1e-6, 0.0), 7.326007326007326e-4, 1e-15);
  // the 3/2 power: 4 times the overlap, 8 times the force
  EXPECT_NEAR(hertz_normal_force(ystar, -0.3578, 1e-4, 1e-7, 4e-6, 0.0), 8.0 * 7.326007326007326e-4, 1e-14);
}

TEST(ContactHertz, DampingOfTsujiWithLiggghtsBeta) {
  // restitution 0.3: beta = ln 0.3 / sqrt(ln^2 0.3 + pi^2) = -0.357857 (LIGGGHTS' createBetaEff);
  // Sn = 2 Y* sqrt(R* delta) = 1098.901 N/m; gamma_n = 2 sqrt(5/6) |beta| sqrt(Sn m*) with
  // m* 1e-7 kg: 2 x 0.912871 x 0.357857 x sqrt(1.098901e-4 kg N/m) = 2 x 0.912871 x 0.357857 x
  // 0.0104829 = 6.8490e-3 N s/m; approaching at 0.01 m/s adds 6.849e-5 N to the elastic 7.326e-4 N
  const double ystar = 1e8 / (2.0 * (1.0 - 0.09));
  const double beta = std::log(0.3) / std::sqrt(std::log(0.3) * std::log(0.3) + kPiT * kPiT);
  EXPECT_NEAR(beta, -0.357857, 1e-6);
  const double gamma = 2.0 * std::sqrt(5.0 / 6.0) * 0.357857 * std::sqrt(2.0 * ystar * 1e-5 * 1e-7);
  EXPECT_NEAR(gamma, 6.8490e-3, 1e-7);
  const double f0 = hertz_normal_force(ystar, beta, 1e-4, 1e-7, 1e-6, 0.0);
  EXPECT_NEAR(hertz_normal_force(ystar, beta, 1e-4, 1e-7, 1e-6, -0.01) - f0, 0.01 * gamma, 1e-10);
  EXPECT_NEAR(hertz_normal_force(ystar, beta, 1e-4, 1e-7, 1e-6, 0.01) - f0, -0.01 * gamma, 1e-10);
}
