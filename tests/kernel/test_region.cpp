// Unit tests of the sphere-in-region volumes (src_ext/kernel/unsat_region_volume.h).
// References are closed forms: sphere, caps, and the sphere with a
// cylindrical hole, (4/3) pi (r^2 - a^2)^(3/2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <random>

#include "unsat_region_volume.h"

using namespace unsat;

namespace {
const double PI = 3.14159265358979323846;
double full(double r) { return 4.0 / 3.0 * PI * r * r * r; }
double cap(double r, double h) { return PI * h * h * (3 * r - h) / 3.0; }  // cap of height h
}  // namespace

TEST(Region, BlockSymmetricCuts) {
  const double r = 0.7, c[3] = {0, 0, 0};
  const double big = 10;
  const double lo_all[3] = {-big, -big, -big}, hi_all[3] = {big, big, big};
  EXPECT_NEAR(sphere_in_block(c, r, lo_all, hi_all) / full(r), 1.0, 1e-14);
  const double lo_half[3] = {0, -big, -big};
  EXPECT_NEAR(sphere_in_block(c, r, lo_half, hi_all) / full(r), 0.5, 1e-12);     // face
  const double lo_q[3] = {0, 0, -big};
  EXPECT_NEAR(sphere_in_block(c, r, lo_q, hi_all) / full(r), 0.25, 1e-12);       // edge
  const double lo_o[3] = {0, 0, 0};
  EXPECT_NEAR(sphere_in_block(c, r, lo_o, hi_all) / full(r), 0.125, 1e-12);      // corner
  const double lo_z[3] = {-big, -big, 0.3};
  EXPECT_NEAR(sphere_in_block(c, r, lo_z, hi_all), cap(r, r - 0.3), 1e-13);      // slab (closed form)
  const double lo_x[3] = {0.3, -big, -big};
  EXPECT_NEAR(sphere_in_block(c, r, lo_x, hi_all), cap(r, r - 0.3), 1e-13);      // cut sideways (quadrature)
  const double lo_far[3] = {0.8, -big, -big};
  EXPECT_EQ(sphere_in_block(c, r, lo_far, hi_all), 0.0);
}

// The eight octant pieces of a sphere cut at an arbitrary interior point add
// up to the sphere, and each piece agrees with a Monte Carlo estimate.
TEST(Region, BlockOctantsPartition) {
  const double r = 1.0, c[3] = {0.1, -0.2, 0.05}, p[3] = {0.3, 0.15, -0.4}, big = 5;
  double sum = 0;
  for (int m = 0; m < 8; ++m) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const bool upper = (m >> k) & 1;
      lo[k] = upper ? p[k] : -big;
      hi[k] = upper ? big : p[k];
    }
    sum += sphere_in_block(c, r, lo, hi);
  }
  EXPECT_NEAR(sum / full(r), 1.0, 1e-12);
  // one piece against Monte Carlo (1e6 points: 3 sigma ~ 0.2 %)
  const double lo[3] = {p[0], p[1], p[2]}, hi[3] = {big, big, big};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  long in = 0, n = 1000000;
  for (long s = 0; s < n; ++s) {
    const double x = u(rng), y = u(rng), z = u(rng);
    if (x * x + y * y + z * z < 1 && x + c[0] >= lo[0] && y + c[1] >= lo[1] && z + c[2] >= lo[2]) ++in;
  }
  EXPECT_NEAR(sphere_in_block(c, r, lo, hi), 8.0 * in / n, 0.003);
}

TEST(Region, CylinderClosedForms) {
  const double r = 1.0, c[3] = {0, 0, 0};
  // coaxial cylinder of radius a through the sphere: sphere minus the holed sphere
  for (double a : {0.2, 0.5, 0.9}) {
    const double ref = full(r) - 4.0 / 3.0 * PI * std::pow(r * r - a * a, 1.5);
    EXPECT_NEAR(sphere_in_zcylinder(c, r, 0, 0, a, -5, 5) / ref, 1.0, 1e-11) << a;
  }
  EXPECT_NEAR(sphere_in_zcylinder(c, r, 0, 0, 2.0, -5, 5) / full(r), 1.0, 1e-14);  // inside
  EXPECT_NEAR(sphere_in_zcylinder(c, r, 0, 0, 2.0, 0.25, 5), cap(r, 0.75), 1e-13);  // cut by the end plane
  EXPECT_EQ(sphere_in_zcylinder(c, r, 3.0, 0, 1.5, -5, 5), 0.0);
  // a large cylinder whose wall passes through the centre takes about half the sphere
  EXPECT_NEAR(sphere_in_zcylinder(c, r, 100, 0, 100, -5, 5) / full(r), 0.5, 2e-3);  // curvature 1/100
}

// Spheres across a specimen's lateral wall and its end plane, the cases the
// Sr region meets: the tanh-sinh volumes against the same slice integrals by
// adaptive Gauss-Kronrod at 1e-15 (unsat_quadrature.h; an independent rule),
// within 1e-12 of the sphere's volume (the region's tolerance is 1e-13 per piece).
TEST(Region, CylinderWallMatchesGaussKronrod) {
  using namespace unsat::region_detail;
  const double R = 5e-3;
  double worst = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double r = 0.2e-3 + 0.7e-3 * (k % 97) / 97.0, d = R - r + 2 * r * ((k * 37) % 101) / 101.0;
    const double zlo = (k % 5 == 0) ? -0.5 * r : -1.0, c[3] = {d, 0, 0};
    const double za = std::max(zlo, -r), zb = r;
    auto area = [&](double z) { return disc_disc_area(std::sqrt(std::max(r * r - z * z, 0.0)), R, d); };
    std::vector<double> cuts = {za, zb};
    for (double rho : {std::fabs(R - d), R + d})
      if (rho < r) {
        cuts.push_back(-std::sqrt(r * r - rho * rho));
        cuts.push_back(std::sqrt(r * r - rho * rho));
      }
    std::sort(cuts.begin(), cuts.end());
    double ref = 0.0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double a = std::max(za, cuts[i]), b = std::min(zb, cuts[i + 1]);
      if (b > a) ref += integrate_gk(area, a, b, 1e-15 * full(r));
    }
    worst = std::max(worst, std::fabs(sphere_in_zcylinder(c, r, 0, 0, R, zlo, 1.0) - ref) / full(r));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Region, SrRegion) {
  SrRegion b;
  b.kind = SrRegion::BLOCK;
  b.lo[0] = b.lo[1] = b.lo[2] = 0;
  b.hi[0] = 1; b.hi[1] = 2; b.hi[2] = 3;
  EXPECT_DOUBLE_EQ(b.volume(), 6.0);
  const double in[3] = {0.5, 1, 1}, out[3] = {1.5, 1, 1};
  EXPECT_TRUE(b.inside(in));
  EXPECT_FALSE(b.inside(out));
  SrRegion z;
  z.kind = SrRegion::ZCYLINDER;
  z.R = 1; z.zlo = 0; z.zhi = 2;
  EXPECT_NEAR(z.volume(), 2 * PI, 1e-15);
}
