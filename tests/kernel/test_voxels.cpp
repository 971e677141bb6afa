// Unit tests of the voxel degree of saturation (src_ext/kernel/unsat_water_voxels.h).
// References: the kernel's closed-form bridge and sphere volumes (midpoint
// rule convergence), a brute-force count that tests every voxel centre
// against every object (exact integer equality), and a split of the grid
// into pieces as MPI ranks would own them (exact integer equality).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "unsat_bridge.h"
#include "unsat_water_voxels.h"

using namespace unsat;

namespace {
const Liquid L = make_liquid(0.0728, 0.0);

VoxelRange grid(const double *lo, const double *hi, double h) {
  VoxelRange g;
  g.h = h;
  for (int d = 0; d < 3; ++d) {
    g.lo[d] = lo[d];
    g.k0[d] = 0;
    g.k1[d] = static_cast<int64_t>(std::ceil((hi[d] - lo[d]) / h));
  }
  return g;
}

struct Everywhere {
  bool operator()(const double *) const { return true; }
};

// two equal spheres (R = 1 mm) 20 um apart along x, a bridge of neck ratio 0.5
struct Pair {
  Ball balls[2];
  BridgeShape shape;
  double volume;
  Pair() {
    const double R = 1e-3, gap = 2e-5;
    const double x1[3] = {0, 0, 0}, x2[3] = {2 * R + gap, 0, 0};
    for (int k = 0; k < 3; ++k) { balls[0].x[k] = x1[k]; balls[1].x[k] = x2[k]; }
    balls[0].r = balls[1].r = R;
    const Bridge br = bridge_from_neck_ratio(R, R, gap, 0.5, L);
    volume = br.volume;
    shape = bridge_shape(x1, R, x2, R, br.neck, L);
  }
};
}  // namespace

// The wet count times h^3 approaches the closed-form bridge volume, and the
// solid count the two spheres' volume (midpoint rule on a lattice: the error
// is bounded by O(h/R) at the surfaces but in practice far smaller and of
// either sign; measured for the bridge +0.05 %, +0.18 %, -0.01 % at h = R/40,
// R/80, R/160, for the spheres below 0.02 %).  Tolerance 0.5 % and 0.1 %.
TEST(Voxels, OneBridgeConvergesToItsVolume) {
  Pair p;
  const double lo[3] = {-1.2e-3, -1.2e-3, -1.2e-3}, hi[3] = {3.3e-3, 1.2e-3, 1.2e-3};
  std::vector<unsigned char> marks;
  for (double div : {40.0, 80.0, 160.0}) {
    const double h = 1e-3 / div;
    const VoxelCount c = count_voxels(grid(lo, hi, h), Everywhere(), p.balls, 2, &p.shape, 1, marks);
    const double vw = c.wet * h * h * h, vs = c.solid * h * h * h;
    const double err = std::fabs(vw / p.volume - 1.0);
    EXPECT_LT(err, 0.005) << "h = R/" << div;
    EXPECT_NEAR(vs / (2 * 4.0 / 3.0 * kPi * 1e-9), 1.0, 0.001) << "h = R/" << div;
    std::printf("h = R/%g: bridge %.4e, solids %.4e (relative errors)\n", div, vw / p.volume - 1.0,
                vs / (2 * 4.0 / 3.0 * kPi * 1e-9) - 1.0);
  }
}

// Rasterized counts equal a brute-force test of every centre against every
// object, for overlapping bridges and a third sphere inside a bridge; and
// wet <= void always.
TEST(Voxels, EqualsBruteForceAndNeverAboveVoid) {
  const double R = 1e-3;
  // a triangle of spheres, all three pairs bridged at N = 0.9 (overlapping
  // water), and a small fourth sphere sitting in one bridge's liquid
  const double xs[3][3] = {{0, 0, 0}, {2.01e-3, 0, 0}, {1.005e-3, 1.74e-3, 0}};
  std::vector<Ball> balls;
  for (int a = 0; a < 3; ++a) {
    Ball b;
    for (int k = 0; k < 3; ++k) b.x[k] = xs[a][k];
    b.r = R;
    balls.push_back(b);
  }
  std::vector<BridgeShape> shapes;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += (xs[b][k] - xs[a][k]) * (xs[b][k] - xs[a][k]);
      const double gap = std::sqrt(d) - 2 * R;
      const Bridge br = bridge_from_neck_ratio(R, R, gap, 0.9, L);
      ASSERT_TRUE(br.exists());
      shapes.push_back(bridge_shape(xs[a], R, xs[b], R, br.neck, L));
    }
  Ball small;
  small.x[0] = 1.005e-3; small.x[1] = 0.5e-3; small.x[2] = 0.0; small.r = 0.15e-3;
  balls.push_back(small);
  const double lo[3] = {-1.1e-3, -1.1e-3, -1.1e-3}, hi[3] = {3.2e-3, 2.9e-3, 1.1e-3};
  const double h = R / 25;
  const VoxelRange g = grid(lo, hi, h);
  std::vector<unsigned char> marks;
  auto in_region = [](const double *p) { return p[2] < 0.8e-3; };  // cuts the spheres
  const VoxelCount c = count_voxels(g, in_region, balls.data(), 4, shapes.data(), 3, marks);
  VoxelCount ref;
  for (int64_t k = g.k0[2]; k < g.k1[2]; ++k)
    for (int64_t j = g.k0[1]; j < g.k1[1]; ++j)
      for (int64_t i = g.k0[0]; i < g.k1[0]; ++i) {
        const double p[3] = {lo[0] + (i + 0.5) * h, lo[1] + (j + 0.5) * h, lo[2] + (k + 0.5) * h};
        if (!in_region(p)) continue;
        ++ref.region;
        bool solid = false, wet = false;
        for (const Ball &b : balls) {
          const double dx = p[0] - b.x[0], dy = p[1] - b.x[1], dz = p[2] - b.x[2];
          solid = solid || dx * dx + dy * dy + dz * dz < b.r * b.r;
        }
        for (const BridgeShape &s : shapes) wet = wet || in_liquid(s, p);
        if (solid) ++ref.solid;
        else if (wet) ++ref.wet;
      }
  EXPECT_EQ(c.region, ref.region);
  EXPECT_EQ(c.solid, ref.solid);
  EXPECT_EQ(c.wet, ref.wet);
  EXPECT_GT(c.wet, 0);
  EXPECT_LE(c.wet, c.void_count());
  // the summed bridge volumes exceed the union here (the test is not trivial)
  double vsum = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += (xs[b][k] - xs[a][k]) * (xs[b][k] - xs[a][k]);
      vsum += bridge_from_neck_ratio(R, R, std::sqrt(d) - 2 * R, 0.9, L).volume;
    }
  const VoxelCount all = count_voxels(g, Everywhere(), balls.data(), 4, shapes.data(), 3, marks);
  EXPECT_LT(all.wet * h * h * h, 0.97 * vsum);
}

// Ranks own the voxels whose centres lie in their subdomain; index ranges
// from voxel_index_from on both sides of a cut are complementary, so the
// pieces add up to the whole, exactly, for any cut position.
TEST(Voxels, PiecesAddUpToTheWhole) {
  Pair p;
  const double lo[3] = {-1.2e-3, -1.2e-3, -1.2e-3}, hi[3] = {3.3e-3, 1.2e-3, 1.2e-3};
  const double h = 1e-3 / 30;
  const VoxelRange whole = grid(lo, hi, h);
  std::vector<unsigned char> marks;
  const VoxelCount w = count_voxels(whole, Everywhere(), p.balls, 2, &p.shape, 1, marks);
  for (double cut : {0.3e-3, 1.01e-3, 1.0e-3 + 0.5 * h, 2.7777e-3}) {
    VoxelRange a = whole, b = whole;
    a.k1[0] = voxel_index_from(cut, lo[0], h);
    b.k0[0] = a.k1[0];
    for (double cy : {-0.2e-3, 0.41e-3}) {
      VoxelRange a1 = a, a2 = a;
      a1.k1[1] = a2.k0[1] = voxel_index_from(cy, lo[1], h);
      const VoxelCount c1 = count_voxels(a1, Everywhere(), p.balls, 2, &p.shape, 1, marks);
      const VoxelCount c2 = count_voxels(a2, Everywhere(), p.balls, 2, &p.shape, 1, marks);
      const VoxelCount cb = count_voxels(b, Everywhere(), p.balls, 2, &p.shape, 1, marks);
      EXPECT_EQ(c1.region + c2.region + cb.region, w.region);
      EXPECT_EQ(c1.solid + c2.solid + cb.solid, w.solid);
      EXPECT_EQ(c1.wet + c2.wet + cb.wet, w.wet);
    }
  }
}
