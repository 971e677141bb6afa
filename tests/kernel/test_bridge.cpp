// Unit tests of the liquid-bridge kernel (src_ext/kernel/unsat_bridge.h), with no
// LIGGGHTS dependency.  Reference numbers and tolerances are stated at each
// test; "independent" numbers are computed here by a different route
// (2-D Newton solve of the contact-angle conditions, circle-circle
// intersection, adaptive Gauss-Kronrod quadrature), not by the kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "unsat_bridge.h"
#include "unsat_quadrature.h"

using namespace unsat;

namespace {

// Quadrature: the adaptive Gauss-Kronrod of src_ext/kernel/unsat_quadrature.h (a
// numerical tool, not physics; the kernel's volume uses closed forms).
double integrate(const std::function<double(double)> &f, double a, double b, double tol) {
  return unsat::integrate_gk(f, a, b, tol);
}

// ------------------------------------------------- independent toroid volume
// Meridian circle centre (zc, Y + Ra) from the two contact-angle conditions
//   |C - c_i|^2 = R_i^2 + Ra^2 + 2 R_i Ra cos(theta)  (physics.md Sec. 1)
// by Newton iteration in (zc, Ra); contact points as circle-circle
// intersections; volume by quadrature of pi (y_meniscus^2 - y_solid^2).
struct Independent {
  bool ok = false;
  double Ra = 0, volume = 0, alpha1 = 0, alpha2 = 0;
};

Independent independent_bridge(double R1, double R2, double h, double Y, double theta) {
  Independent out;
  const double d = R1 + R2 + h, ct = std::cos(theta);
  double zc = 0.5 * (d + (R1 * R1 - R2 * R2) / d);
  double Ra = 0.5 * std::fabs(zc * zc + Y * Y - R1 * R1) / std::max(R1 * ct - Y, 1e-3 * R1) + 1e-3 * R2;
  for (int it = 0; it < 200; ++it) {
    const double g1 = zc * zc + (Y + Ra) * (Y + Ra) - R1 * R1 - Ra * Ra - 2 * R1 * Ra * ct;
    const double g2 = (d - zc) * (d - zc) + (Y + Ra) * (Y + Ra) - R2 * R2 - Ra * Ra - 2 * R2 * Ra * ct;
    const double a11 = 2 * zc, a12 = 2 * Y - 2 * R1 * ct;
    const double a21 = -2 * (d - zc), a22 = 2 * Y - 2 * R2 * ct;
    const double det = a11 * a22 - a12 * a21;
    if (det == 0) return out;
    double dz = (g1 * a22 - g2 * a12) / det, dr = (a11 * g2 - a21 * g1) / det;
    // damped: keep Ra positive
    double lam = 1.0;
    while (Ra - lam * dr <= 0 && lam > 1e-12) lam *= 0.5;
    zc -= lam * dz;
    Ra -= lam * dr;
    if (std::fabs(dz) + std::fabs(dr) < 1e-15 * (R1 + R2)) break;
  }
  if (!(Ra > 0)) return out;
  const double yc = Y + Ra;
  // contact point on sphere centred at (cz, 0) with radius R, nearest the neck
  auto contact = [&](double cz, double R, double &zp, double &yp) {
    const double dx = zc - cz, dy = yc, D = std::sqrt(dx * dx + dy * dy);
    const double a = (R * R - Ra * Ra + D * D) / (2 * D);
    // theta = 0: the circles are tangent and the contact point lies on the
    // line of centres (the intersection formula is ill-conditioned there)
    const double hh = theta == 0.0 ? 0.0 : std::sqrt(std::max(R * R - a * a, 0.0));
    const double px = cz + a * dx / D, py = a * dy / D;
    double best = 1e300;
    zp = px;
    yp = py;
    for (int s = -1; s <= 1; s += 2) {
      const double qx = px + s * hh * (-dy) / D, qy = py + s * hh * dx / D;
      // angle of the point around the meridian centre, 0 at the neck (straight below)
      const double ang = std::fabs(std::atan2(qx - zc, yc - qy));
      if (ang < best) { best = ang; zp = qx; yp = qy; }
    }
  };
  double z1, y1, z2, y2;
  contact(0.0, R1, z1, y1);
  contact(d, R2, z2, y2);
  if (!(z1 < zc && zc < z2)) return out;
  out.alpha1 = std::atan2(y1, z1);
  out.alpha2 = std::atan2(y2, d - z2);
  auto integrand = [&](double z) {
    const double u = z - zc;
    const double ym = yc - std::sqrt(std::max(Ra * Ra - u * u, 0.0));
    const double s1 = R1 * R1 - z * z, s2 = R2 * R2 - (z - d) * (z - d);
    const double ys2 = std::max(std::max(s1, s2), 0.0);
    return kPi * (ym * ym - ys2);
  };
  // split where the solid profile has kinks: sphere tips and the chord plane
  std::vector<double> cuts = {z1, z2};
  const double A = (d * d + R1 * R1 - R2 * R2) / (2 * d);
  for (double c : {R1, d - R2, A})
    if (c > z1 && c < z2) cuts.push_back(c);
  std::sort(cuts.begin(), cuts.end());
  double V = 0.0;
  const double scale = kPi * Y * Y * (z2 - z1);
  for (size_t k = 0; k + 1 < cuts.size(); ++k) V += integrate(integrand, cuts[k], cuts[k + 1], 1e-14 * scale);
  out.Ra = Ra;
  out.volume = V;
  out.ok = true;
  return out;
}

// Agreement with a printed reference number: within one unit of its last
// printed digit.  (physics.md's table is printed to 4-5 significant figures;
// two of its entries, s = 12.565 at theta = 0, h = 0.05 and Lian's 0.2531,
// are the values 12.56449 and 0.253045 rounded twice, so half a unit is too
// strict for them: docs/model.md, "Reference numbers".)
::testing::AssertionResult Printed(double value, const char *ref_text) {
  const double ref = std::atof(ref_text);
  const char *dot = std::strchr(ref_text, '.');
  const int decimals = dot ? static_cast<int>(std::strlen(dot + 1)) : 0;
  const double unit = std::pow(10.0, -decimals);
  if (std::fabs(value - ref) <= unit * (1 + 1e-9)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << value << " differs from " << ref_text << " by more than " << unit;
}

struct GridPoint {
  double R1, R2, h, N, theta;
};

std::vector<GridPoint> grid() {
  std::vector<GridPoint> g;
  const double R1 = 1.0;
  for (double q : {1.0, 0.7, 0.3})
    for (double hr : {-0.02, 0.0, 0.02, 0.1})
      for (double N : {0.1, 0.3, 0.62, 0.9})
        for (double th : {0.0, 20.0, 40.0}) g.push_back({R1, q * R1, hr * q * R1, N, deg2rad(th)});
  return g;
}

}  // namespace

// physics.md Sec. 1 reference table: equal spheres R = 1, gamma = 1, V = 0.01,
// "computed independently by two derivations"; the kernel must reproduce
// them to five significant figures.
TEST(BridgeKernel, ReferenceTable) {
  struct Row { double theta, h; const char *alpha, *Yb, *Ra, *s, *Fg, *Fb; };
  const Row rows[] = {
      {0, 0.00, "18.078", "0.27449", "0.05193", "15.615", "5.4208", "5.3286"},
      {0, 0.05, "14.141", "0.20121", "0.05703", "12.565", "2.8623", "2.7310"},
      {0, 0.10, "12.330", "0.15473", "0.07479", "6.9073", "1.4917", "1.2761"},
      {20, 0.00, "17.343", "0.27559", "0.05718", "13.859", "5.0385", "5.0049"},
      {20, 0.05, "13.325", "0.20248", "0.06214", "11.153", "2.7088", "2.6570"},
  };
  for (const Row &r : rows) {
    const Liquid L = make_liquid(1.0, deg2rad(r.theta));
    const NeckSolve ns = neck_from_volume(1.0, 1.0, r.h, 0.01, L);
    const Bridge &b = ns.bridge;
    SCOPED_TRACE("theta=" + std::to_string(r.theta) + " h=" + std::to_string(r.h));
    ASSERT_TRUE(b.exists());
    EXPECT_NEAR(b.volume, 0.01, 1e-13);
    EXPECT_TRUE(Printed(rad2deg(b.alpha1), r.alpha));
    EXPECT_TRUE(Printed(rad2deg(b.alpha2), r.alpha));
    EXPECT_TRUE(Printed(b.neck, r.Yb));
    EXPECT_TRUE(Printed(b.Ra, r.Ra));
    EXPECT_TRUE(Printed(b.suction, r.s));
    EXPECT_TRUE(Printed(b.force_gorge, r.Fg));
    EXPECT_TRUE(Printed(b.force_boundary1, r.Fb));
    EXPECT_TRUE(Printed(b.force_boundary2, r.Fb));
    // five significant figures for all but the double-rounded suction entry
    EXPECT_NEAR(b.force_gorge / std::atof(r.Fg), 1.0, 5e-5);
    EXPECT_NEAR(b.neck / std::atof(r.Yb), 1.0, 5e-5);
  }
}

// Volume against the independent quadrature, 1e-9 relative (issue 2), over a
// grid of radius ratios, gaps (overlap, contact, separated), N and theta.
TEST(BridgeKernel, VolumeMatchesQuadrature) {
  int checked = 0, skipped = 0;
  for (const GridPoint &p : grid()) {
    const Liquid L = make_liquid(1.0, p.theta);
    const double Y = p.N * p.R2;
    const Bridge b = bridge_from_neck(p.R1, p.R2, p.h, Y, L);
    if (!b.exists()) { ++skipped; continue; }
    const Independent ind = independent_bridge(p.R1, p.R2, p.h, Y, p.theta);
    SCOPED_TRACE("q=" + std::to_string(p.R2 / p.R1) + " h=" + std::to_string(p.h) + " N=" + std::to_string(p.N) +
                 " theta=" + std::to_string(rad2deg(p.theta)));
    ASSERT_TRUE(ind.ok);
    EXPECT_NEAR(b.volume / ind.volume, 1.0, 1e-9);
    EXPECT_NEAR(b.Ra / ind.Ra, 1.0, 1e-9);
    EXPECT_NEAR(b.alpha1, ind.alpha1, 1e-9);
    EXPECT_NEAR(b.alpha2, ind.alpha2, 1e-9);
    ++checked;
  }
  // the grid must mostly consist of real bridges, or this test proves little
  EXPECT_GE(checked, 110);
  std::printf("  volume checked on %d grid points (%d without a bridge)\n", checked, skipped);
}

// The paper's case (c): overlapping spheres whose common-chord radius R0 is
// at least the neck radius hold no water.
TEST(BridgeKernel, OverlapCaseC) {
  const Liquid L = make_liquid(0.0728, 0.0);
  const double R = 1e-3, h = -0.1e-3;  // overlap 0.1 mm
  const double A = 0.5 * (2 * R + h);
  const double R0 = std::sqrt(R * R - A * A);
  EXPECT_EQ(bridge_from_neck(R, R, h, 0.99 * R0, L).reason, NoBridge::NeckInsideChord);
  EXPECT_EQ(bridge_from_neck(R, R, h, R0 * (1 - 1e-12), L).reason, NoBridge::NeckInsideChord);
  const Bridge b = bridge_from_neck(R, R, h, 1.5 * R0, L);
  EXPECT_TRUE(b.exists());
  EXPECT_GT(b.volume, 0.0);
  // case (b): V -> 0 as Y_b -> R0 from above
  const Bridge b0 = bridge_from_neck(R, R, h, R0 * (1 + 1e-6), L);
  ASSERT_TRUE(b0.exists());
  EXPECT_LT(b0.volume, 1e-6 * b.volume);
}

// Swapping the spheres mirrors the bridge: same volume, meridian, suction
// and gorge force; filling angles and boundary forces exchange.
TEST(BridgeKernel, SwapSymmetry) {
  int n = 0;
  for (const GridPoint &p : grid()) {
    const Liquid L = make_liquid(0.0728, p.theta);
    const double Y = p.N * p.R2;
    const Bridge a = bridge_from_neck(p.R1, p.R2, p.h, Y, L);
    const Bridge b = bridge_from_neck(p.R2, p.R1, p.h, Y, L);
    ASSERT_EQ(a.exists(), b.exists());
    if (!a.exists()) continue;
    EXPECT_NEAR(a.volume / b.volume, 1.0, 1e-12);
    EXPECT_NEAR(a.Ra / b.Ra, 1.0, 1e-12);
    EXPECT_NEAR(a.force_gorge / b.force_gorge, 1.0, 1e-12);
    EXPECT_NEAR(a.alpha1, b.alpha2, 1e-12);
    EXPECT_NEAR(a.force_boundary1 / b.force_boundary2, 1.0, 1e-11);
    if (p.R1 == p.R2) {
      EXPECT_NEAR(a.alpha1, a.alpha2, 1e-13);
      EXPECT_NEAR(a.force_boundary1 / a.force_boundary2, 1.0, 1e-12);
    }
    ++n;
  }
  EXPECT_GE(n, 110);
}

// Secant solve: cold start recovers the neck that made the volume; warm
// starts after a small move converge in few iterations, to 1e-12.
TEST(BridgeKernel, SecantConvergence) {
  int cold_max = 0, warm_max = 0, n = 0;
  for (const GridPoint &p : grid()) {
    const Liquid L = make_liquid(0.0728, p.theta);
    const double Y = p.N * p.R2;
    const Bridge b = bridge_from_neck(p.R1, p.R2, p.h, Y, L);
    if (!b.exists()) continue;
    const NeckSolve cold = neck_from_volume(p.R1, p.R2, p.h, b.volume, L);
    ASSERT_TRUE(cold.bridge.exists());
    EXPECT_NEAR(cold.bridge.neck / Y, 1.0, 1e-11);
    EXPECT_NEAR(cold.bridge.volume / b.volume, 1.0, 1e-12);
    cold_max = std::max(cold_max, cold.iterations);
    // a step's worth of motion: gap + 1e-4 R2, warm start at the old neck
    const double h2 = p.h + 1e-4 * p.R2;
    const NeckSolve warm = neck_from_volume(p.R1, p.R2, h2, b.volume, L, Y);
    const NeckSolve ref = neck_from_volume(p.R1, p.R2, h2, b.volume, L);
    ASSERT_EQ(warm.bridge.exists(), ref.bridge.exists());
    if (!warm.bridge.exists()) continue;
    EXPECT_NEAR(warm.bridge.neck / ref.bridge.neck, 1.0, 1e-11);
    EXPECT_NEAR(warm.bridge.volume / b.volume, 1.0, 1e-12);
    EXPECT_LE(warm.iterations, 8);
    warm_max = std::max(warm_max, warm.iterations);
    ++n;
  }
  EXPECT_GE(n, 100);
  EXPECT_LE(cold_max, 120);
  std::printf("  max iterations: cold %d, warm %d (over %d bridges)\n", cold_max, warm_max, n);
}

// Rupture gap: the largest gap at which the bridge exists; it coincides with
// the gap where the smallest bridge (neck -> 0) holds exactly V.
TEST(BridgeKernel, RuptureGap) {
  for (double th : {0.0, 20.0, 40.0})
    for (double q : {1.0, 0.5}) {
      const Liquid L = make_liquid(1.0, deg2rad(th));
      const double V = 0.01 * q * q * q;
      const double hr = rupture_gap(1.0, q, V, L);
      ASSERT_TRUE(std::isfinite(hr));
      EXPECT_NEAR(min_volume_at_gap(1.0, q, hr, L) / V, 1.0, 1e-9);
      EXPECT_TRUE(neck_from_volume(1.0, q, hr * (1 - 1e-6), V, L).bridge.exists());
      const NeckSolve beyond = neck_from_volume(1.0, q, hr * (1 + 1e-6), V, L);
      EXPECT_FALSE(beyond.bridge.exists());
      EXPECT_EQ(beyond.bridge.reason, NoBridge::GapTooLarge);
      // the toroidal model holds the bridge longer than the criteria fitted
      // to exact (Young-Laplace) bridges: docs/model.md, "Rupture".
      EXPECT_GT(hr, rupture_gap_lian(V, L));
      EXPECT_GT(hr, rupture_gap_willett(1.0, q, V, L));
    }
}

// physics.md Sec. 1: Lian rupture gap for V = 0.01 (R = 1): 0.2154 (theta 0),
// 0.2531 (theta 20 deg); Willett's closed-form force at contact 6.2832 for
// theta = 0, above the toroidal gorge force (exact bridge lies between).
TEST(BridgeKernel, ClosedFormCriteria) {
  EXPECT_NEAR(rupture_gap_lian(0.01, make_liquid(1.0, 0.0)), 0.2154, 0.5e-4);
  // (1 + 0.174533) * 0.215443 = 0.253045; physics.md prints 0.2531 (see Printed)
  EXPECT_TRUE(Printed(rupture_gap_lian(0.01, make_liquid(1.0, deg2rad(20.0))), "0.2531"));
  EXPECT_NEAR(rupture_gap_lian(0.01, make_liquid(1.0, deg2rad(20.0))), 0.2530455, 1e-7);
  // Willett eq. 9 by hand: (1 + 0)(0.01^(1/3) + 0.1 * 0.01^(2/3)) = 0.220085
  EXPECT_NEAR(rupture_gap_willett(1.0, 1.0, 0.01, make_liquid(1.0, 0.0)), 0.2200851, 1e-7);
  const double willett_contact = 2 * kPi * 1.0 * 1.0 * std::cos(0.0);  // S = 0
  EXPECT_NEAR(willett_contact, 6.2832, 0.5e-4);
  const Bridge b = neck_from_volume(1.0, 1.0, 0.0, 0.01, make_liquid(1.0, 0.0)).bridge;
  EXPECT_LT(b.force_gorge, willett_contact);
}

// The force of a bulk bond (unsat::bulk_water_force): the boundary-method
// force, floored at zero (docs/model.md Sec. 5, "Bulk force floor").
// Equal spheres R = 1, gamma = 1, V = 0.01, theta = 0.  Reference numbers:
// physics.md's table at h = 0.1 (F_boundary 1.2761); at h = 0.3 R (beyond
// Lian's 0.2154) the boundary force from the independent geometry above
// (Newton solve for the meridian, circle intersections) with eq. (5):
// repulsive, so the applied force is zero, while the gorge force stays
// positive; near the toroidal pinch-off the raw boundary force diverges.
TEST(BridgeKernel, BulkForceFloor) {
  const Liquid L = make_liquid(1.0, 0.0);
  const Bridge a = neck_from_volume(1.0, 1.0, 0.1, 0.01, L).bridge;
  ASSERT_TRUE(a.exists());
  EXPECT_TRUE(Printed(a.force_boundary1, "1.2761"));
  EXPECT_EQ(bulk_water_force(a.force_boundary1), a.force_boundary1);

  const Bridge b = neck_from_volume(1.0, 1.0, 0.3, 0.01, L).bridge;
  ASSERT_TRUE(b.exists());
  const Independent ind = independent_bridge(1.0, 1.0, 0.3, b.neck, 0.0);
  ASSERT_TRUE(ind.ok);
  const double rc = std::sin(ind.alpha1);  // contact-line radius R sin(alpha)
  const double fb_ind = 2 * kPi * rc * std::sin(ind.alpha1) + kPi * rc * rc * (1.0 / ind.Ra - 1.0 / b.neck);
  EXPECT_NEAR(b.force_boundary1, fb_ind, 1e-9 * std::fabs(fb_ind));
  EXPECT_LT(fb_ind, -0.9);  // -0.9365: repulsive
  EXPECT_EQ(bulk_water_force(b.force_boundary1), 0.0);
  EXPECT_GT(b.force_gorge, 0.0);

  const double hr = rupture_gap(1.0, 1.0, 0.01, L);
  const Bridge c = neck_from_volume(1.0, 1.0, hr * (1.0 - 1e-4), 0.01, L).bridge;
  ASSERT_TRUE(c.exists());
  EXPECT_LT(c.force_boundary1, -10.0);
  EXPECT_GT(c.force_gorge, 0.0);
  EXPECT_LT(c.force_gorge, 0.01);
  EXPECT_EQ(bulk_water_force(c.force_boundary1), 0.0);
}

// Overlapping spheres (docs/model.md Sec. 1, "Forces of overlapping
// spheres"): the liquid pressure acts outside the contact disc (radius R0 of
// the common chord).  As the volume vanishes (Y_b -> R0) the suction
// diverges, but the force tends to the closed-form contact value
// 2 pi gamma R cos(theta), R = 2 R1 R2 / (R1 + R2) ([W00] eq. 12 at S = 0;
// physics.md Sec. 1 quotes it, 6.2832 for R = 1, theta = 0), and never
// exceeds it.  R0 by hand from the chord plane; at Y_b = R0 (1 + 1e-5),
// tolerance |h| / R2 + 1e-5 relative (the finite overlap and neck offsets).
// (With the pressure on the whole neck disc the force was 1190 at
// Y_b = 1.0026 R0 for equal unit spheres at h = -0.001.)
TEST(BridgeKernel, OverlapForceTendsToContactValue) {
  for (double q : {1.0, 0.5})
    for (double th : {0.0, 20.0, 40.0}) {
      const Liquid L = make_liquid(1.0, deg2rad(th));
      for (double h : {-1e-3, -1e-5}) {
      const double R1 = 1.0, R2 = q, d = R1 + R2 + h;
      const double A = (d * d + R1 * R1 - R2 * R2) / (2 * d), R0 = std::sqrt(R1 * R1 - A * A);
      const double Fc = 2 * kPi * (2 * R1 * R2 / (R1 + R2)) * std::cos(deg2rad(th));
      EXPECT_FALSE(bridge_from_neck(R1, R2, h, R0 * (1 - 1e-9), L).exists());  // case (c)
      const Bridge b = bridge_from_neck(R1, R2, h, R0 * (1 + 1e-5), L);
      ASSERT_TRUE(b.exists()) << q << " " << th << " " << h;
      EXPECT_GT(b.suction, 1e3);
      // the limit at a finite overlap differs from the h -> 0 value by O(|h|/R)
      // (1.7e-4 for R2 = 0.5 at h = -1e-3; 1e-6 for equal spheres)
      const double tol = std::fabs(h) / R2 + 1e-5;
      EXPECT_NEAR(b.force_gorge / Fc, 1.0, tol) << q << " " << th << " " << h;
      EXPECT_NEAR(b.force_boundary1 / Fc, 1.0, tol);
      EXPECT_NEAR(b.force_boundary2 / Fc, 1.0, tol);
      for (double Y = R0 * 1.0001; Y < 0.6 * R2; Y *= 1.3) {
        const Bridge c = bridge_from_neck(R1, R2, h, Y, L);
        if (!c.exists()) continue;
        EXPECT_LT(c.force_gorge, Fc * (1 + 1e-9)) << q << " " << th << " " << Y;
        EXPECT_GT(c.force_gorge, 0.0);
      }
      }
    }
}

// Suction and forces follow their defining equations (physics.md Sec. 1) and
// scale with gamma: s, F linear in gamma; geometry independent of gamma.
TEST(BridgeKernel, GammaScaling) {
  const Bridge a = bridge_from_neck(1e-3, 0.6e-3, 1e-5, 0.3e-3, make_liquid(0.0728, deg2rad(10)));
  const Bridge b = bridge_from_neck(1e-3, 0.6e-3, 1e-5, 0.3e-3, make_liquid(2 * 0.0728, deg2rad(10)));
  ASSERT_TRUE(a.exists());
  EXPECT_DOUBLE_EQ(a.volume, b.volume);
  EXPECT_NEAR(b.suction / a.suction, 2.0, 1e-14);
  EXPECT_NEAR(b.force_gorge / a.force_gorge, 2.0, 1e-14);
  EXPECT_NEAR(a.suction, 0.0728 * (1 / a.Ra - 1 / a.neck), 1e-12 * a.suction);
  EXPECT_NEAR(a.force_gorge, 2 * kPi * 0.0728 * a.neck + kPi * a.neck * a.neck * a.suction, 1e-15);
}

// A volume larger than any concave bridge at the gap is reported as such,
// with the largest admissible bridge (used for saturated bonds).
TEST(BridgeKernel, VolumeTooLarge) {
  const Liquid L = make_liquid(1.0, 0.0);
  const NeckSolve ns = neck_from_volume(1.0, 1.0, 0.0, 50.0, L);
  EXPECT_EQ(ns.bridge.reason, NoBridge::VolumeTooLarge);
  EXPECT_GT(ns.bridge.neck, 0.9);
  EXPECT_LT(ns.bridge.volume, 50.0);
}

// Every invalid input is rejected with a message naming the argument.
TEST(BridgeKernel, InvalidInput) {
  auto message = [](const std::function<void()> &f) {
    try { f(); } catch (const std::invalid_argument &e) { return std::string(e.what()); }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { check_radii(0.0, 1.0); }).find("r1"), std::string::npos);
  EXPECT_NE(message([] { check_radii(1.0, -1.0); }).find("r2"), std::string::npos);
  EXPECT_NE(message([] { check_radii(NAN, 1.0); }).find("r1"), std::string::npos);
  EXPECT_NE(message([] { check_neck_ratio(0.0); }).find("neck-ratio"), std::string::npos);
  EXPECT_NE(message([] { check_neck_ratio(1.0); }).find("neck-ratio"), std::string::npos);
  EXPECT_NE(message([] { check_neck_ratio(-0.2); }).find("neck-ratio"), std::string::npos);
  EXPECT_NE(message([] { check_volume(0.0); }).find("volume"), std::string::npos);
  EXPECT_NE(message([] { check_volume(-1e-12); }).find("volume"), std::string::npos);
  EXPECT_NE(message([] { make_liquid(0.0, 0.0); }).find("gamma"), std::string::npos);
  EXPECT_NE(message([] { make_liquid(-0.07, 0.0); }).find("gamma"), std::string::npos);
  EXPECT_NE(message([] { make_liquid(0.07, deg2rad(90.0)); }).find("theta"), std::string::npos);
  EXPECT_NE(message([] { make_liquid(0.07, deg2rad(-1.0)); }).find("theta"), std::string::npos);
  EXPECT_NE(message([] { check_gap(-3.0, 1.0, 1.0); }).find("gap"), std::string::npos);
  EXPECT_EQ(message([] { check_radii(1.0, 1.0); check_neck_ratio(0.5); check_volume(1.0); make_liquid(0.07, 0.5); }),
            "no exception");
}

// The first-order line between exact neck solves (unsat::bridge_line, used
// by the pair style between re-solves): through the exact bridges at
// hp = h0 - 4 delta and h0, evaluated at h0 + delta and h0 - delta, against
// the exact constant-volume solve there (the reference).  The error is
// second order in delta relative to the neck, so the pair style takes
// delta = resolve_gap * neck (default 2e-5).  Asserted: below 1e-7 at that
// delta (measured worst 1.8e-8, the smallest bridge), and second order: at
// delta / 4 at least 8 times smaller (16 in exact arithmetic).
TEST(BridgeKernel, LineBetweenSolvesIsSecondOrder) {
  const Liquid L = make_liquid(0.0728, deg2rad(10.0));
  struct Case { double R1, R2, N, h; };
  // gaps on one side of contact (the line never spans h = 0: below)
  const Case cases[] = {{1e-3, 1e-3, 0.1, 1e-7},   {1e-3, 1e-3, 0.5, 2e-5},  {1e-3, 1e-3, 0.9, -1e-6},
                        {1e-3, 0.3e-3, 0.3, 1e-5}, {1e-3, 0.3e-3, 0.8, 1e-7}, {1e-3, 0.2e-3, 0.05, 5e-6}};
  double worst = 0.0;
  for (const Case &c : cases) {
    const Bridge b = bridge_from_neck_ratio(c.R1, c.R2, c.h, c.N, L);
    ASSERT_TRUE(b.exists());
    double err[2] = {0, 0};
    int k = 0;
    for (double delta : {2e-5 * b.neck, 0.5e-5 * b.neck}) {
      const double hp = c.h - 4 * delta;
      const Bridge bp = neck_from_volume(c.R1, c.R2, hp, b.volume, L, b.neck).bridge;
      ASSERT_TRUE(bp.exists());
      const BridgeLine ln = bridge_line(hp, bp, c.h, b);
      for (double sgn : {1.0, -1.0}) {
        const double h = c.h + sgn * delta;
        const Bridge ex = neck_from_volume(c.R1, c.R2, h, b.volume, L, b.neck).bridge;
        ASSERT_TRUE(ex.exists());
        const Bridge on = bridge_on_line(ln, h, b.volume);
        const double fb = 0.5 * (ex.force_boundary1 + ex.force_boundary2);
        const double e = std::max({std::fabs(on.force_gorge / ex.force_gorge - 1.0),
                                   std::fabs(on.force_boundary1 / fb - 1.0), std::fabs(on.neck / ex.neck - 1.0),
                                   std::fabs(on.alpha1 / ex.alpha1 - 1.0), std::fabs(on.alpha2 / ex.alpha2 - 1.0)});
        err[k] = std::max(err[k], e);
      }
      ++k;
    }
    std::printf("R1 %g R2 %g N %g h %g: line error %.3e at 2e-5 Y, %.3e at 5e-6 Y\n", c.R1, c.R2, c.N, c.h,
                err[0], err[1]);
    worst = std::max(worst, err[0]);
    EXPECT_LT(err[0], 1e-7);
    if (err[0] > 1e-11) {  // above the solver's round-off
      EXPECT_GT(err[0] / err[1], 8.0);
    }
  }
  std::printf("worst: %.3e\n", worst);
  // At contact the forces have a kink (the contact disc of an overlap): a
  // line spanning h = 0 is first-order wrong (1.8e-4 for N = 0.1 above), so
  // the pair style does not use one there.
  EXPECT_TRUE(same_side_of_contact(0.0, 1e-9));
  EXPECT_TRUE(same_side_of_contact(-2e-9, -1e-9));
  EXPECT_FALSE(same_side_of_contact(-1e-12, 0.0));
  EXPECT_FALSE(same_side_of_contact(1e-9, -1e-9));
  // the pair style's two uses: within the reach and on one side only
  EXPECT_TRUE(line_reaches(1.0e-6, 1.1e-6, 1.0e-7 + 1e-20));
  EXPECT_FALSE(line_reaches(1.0e-6, 1.2e-6, 1.0e-7));
  EXPECT_FALSE(line_reaches(2e-9, -2e-9, 1.0e-7));  // within reach, across contact
  EXPECT_TRUE(line_reaches(-2e-9, -4e-9, 1.0e-8));
}

// The window of the line between solves, chosen by accuracy (issue: forces
// and suction within 1e-5 relative of the exact solve at the same gap).  The
// pair style's worst case, over a grid of radius ratios R2/R1 (1, 0.5, 0.2),
// neck ratios at wetting (0.05 ... 0.9), contact angles (0, 20, 40 deg) and
// gaps (a slight overlap, then 0.05 % to 95 % of the rupture gap): the line
// through exact solves at h0 - 4 delta and h0, used at h0 +- delta, delta =
// resolve_gap * neck, against the exact constant-volume solve at that gap.
// Errors: unsat::bridge_error (forces, suction, neck and half-filling
// angles, each in its scale).  Measured worst (the smallest bridges just
// off contact): 1.0e-6 at 2e-5, 6.8e-6 at 5e-5, 2.6e-5 at 1e-4, 2.7e-3 at
// 1e-3 -- second order, so 5e-5 is the widest round window within 1e-5.
double line_window_error(double rg) {
  const double R1 = 1e-3;
  double worst = 0.0;
  for (double ratio : {1.0, 0.5, 0.2})
    for (double N : {0.05, 0.1, 0.3, 0.6, 0.9})
      for (double th : {0.0, 20.0, 40.0}) {
        const Liquid L = make_liquid(0.0728, deg2rad(th));
        const double R2 = R1 * ratio;
        const Bridge b0 = bridge_from_neck_ratio(R1, R2, 0.0, N, L);
        if (!b0.exists()) continue;
        const double V = b0.volume;
        const double hr = std::min(rupture_gap_lian(V, L), rupture_gap(R1, R2, V, L, 1e-6));
        for (double fr : {-0.002, 0.0005, 0.05, 0.2, 0.5, 0.8, 0.95}) {
          const double h0 = fr < 0 ? fr * R2 : fr * hr;
          const Bridge b = neck_from_volume(R1, R2, h0, V, L).bridge;
          if (!b.exists()) continue;
          const double d = rg * b.neck, hp = h0 - 4 * d;
          if (!same_side_of_contact(hp, h0)) continue;
          const Bridge bp = neck_from_volume(R1, R2, hp, V, L, b.neck).bridge;
          if (!bp.exists()) continue;
          const BridgeLine ln = bridge_line(hp, bp, h0, b);
          for (double sg : {1.0, -1.0}) {
            const double h = h0 + sg * d;
            if (!same_side_of_contact(h, h0)) continue;
            const Bridge ex = neck_from_volume(R1, R2, h, V, L, b.neck).bridge;
            if (!ex.exists()) continue;
            worst = std::max(worst, bridge_error(bridge_on_line(ln, h, V), ex, L));
          }
        }
      }
  return worst;
}

TEST(BridgeKernel, DefaultLineWindowWithinAccuracyTarget) {
  const double at_default = line_window_error(kDefaultResolveGap);
  const double at_double = line_window_error(2.0 * kDefaultResolveGap);
  std::printf("line window: worst error %.3e at resolve_gap %g, %.3e at twice that\n", at_default,
              kDefaultResolveGap, at_double);
  EXPECT_LE(at_default, 1e-5);
  EXPECT_GT(at_double, 1e-5);  // the default is the widest such window (to a factor 2)
  EXPECT_GT(at_double / at_default, 3.0);  // second order: 4 in exact arithmetic
}
