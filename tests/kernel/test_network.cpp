// Unit tests of the bulk/meniscus classification helpers (src_ext/kernel/unsat_water_network.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "unsat_water_network.h"

using namespace unsat;

// Two caps on a sphere overlap when the angle between the branch vectors is
// below the sum of the half-filling angles (physics.md Sec. 2).
TEST(Network, CapsOverlap) {
  const double u[3] = {1, 0, 0};
  const double v60[3] = {0.5, std::sqrt(3.0) / 2, 0};  // 60 degrees from u
  const double d = 3.14159265358979323846 / 180.0;
  EXPECT_TRUE(caps_overlap(u, v60, 30.1 * d, 30.0 * d));
  EXPECT_FALSE(caps_overlap(u, v60, 29.9 * d, 30.0 * d));
  const double v180[3] = {-2, 0, 0};  // lengths do not matter
  EXPECT_FALSE(caps_overlap(u, v180, 89 * d, 90 * d));
  EXPECT_TRUE(caps_overlap(u, v180, 90.5 * d, 90 * d));
}

// Equilateral triangle: every corner is 60 degrees.
TEST(Network, BulkTriangle) {
  const double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {1, std::sqrt(3.0), 0};
  const double d = 3.14159265358979323846 / 180.0;
  EXPECT_TRUE(bulk_triangle(a, b, c, 31 * d, 31 * d, 31 * d, 31 * d, 31 * d, 31 * d));
  // one corner's caps apart: not bulk
  EXPECT_FALSE(bulk_triangle(a, b, c, 31 * d, 31 * d, 31 * d, 31 * d, 29 * d, 30 * d));
}

// Clusters: triangles sharing a bond join; numbering by smallest bond key,
// independent of the input order.
TEST(Network, Clusters) {
  // triangles (1,2,3) and (2,3,4) share bond 2-3; (10,11,12) is alone
  std::vector<int64_t> t = {1, 2, 3, 10, 11, 12, 2, 3, 4};
  const Clusters c = bulk_clusters(t);
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.largest, 5);  // bonds 1-2, 1-3, 2-3, 2-4, 3-4
  EXPECT_EQ(c.keys.size(), 8u);
  auto id = [&](int64_t a, int64_t b) {
    for (size_t k = 0; k < c.keys.size(); ++k)
      if (c.keys[k] == bond_key(a, b)) return c.id[k];
    return -1;
  };
  EXPECT_EQ(id(1, 2), 1);
  EXPECT_EQ(id(3, 4), 1);
  EXPECT_EQ(id(11, 12), 2);
  std::vector<int64_t> shuffled = {10, 11, 12, 2, 3, 4, 1, 2, 3};
  const Clusters d = bulk_clusters(shuffled);
  EXPECT_EQ(d.keys, c.keys);
  EXPECT_EQ(d.id, c.id);
  // two triangles sharing only a particle (not a bond) stay apart
  const Clusters e = bulk_clusters({1, 2, 3, 3, 4, 5});
  EXPECT_EQ(e.count, 2);
}

// triangle_test decides as bulk_triangle, and triangle_holds is a proof:
// random triangles of unit-scale spheres (edges 0.9-2.2, half-filling
// angles 0-100 degrees, so that a tenth of the corners sit within 0.05 of
// their threshold and some sums pass pi), tested, then every particle moved
// by at most dd and every angle changed by at most da (random directions,
// the largest steps half the time); wherever triangle_holds says the result
// holds, bulk_triangle on the moved triangle agrees.  It also has to keep
// most results at small steps (a bound that never holds would be useless).
TEST(Network, TriangleMarginBoundsTheChange) {
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double deg = 3.14159265358979323846 / 180.0;
  long held = 0, tests = 0, flips = 0;
  for (int n = 0; n < 200000; ++n) {
    double x[3][3];
    for (int p = 0; p < 3; ++p)
      for (int k = 0; k < 3; ++k) x[p][k] = (p == 1 && k == 0 ? 1.6 : p == 2 && k == 1 ? 1.4 : 0.0) + 0.6 * (U(rng) - 0.5);
    double al[6];
    for (double &a : al) a = 100.0 * deg * U(rng);
    const TriangleTest t = triangle_test(x[0], x[1], x[2], al[0], al[1], al[2], al[3], al[4], al[5]);
    ASSERT_EQ(t.bulk, bulk_triangle(x[0], x[1], x[2], al[0], al[1], al[2], al[3], al[4], al[5]));
    const double scale = std::pow(10.0, -1.0 - 5.0 * U(rng));  // steps from 1e-6 to 0.1 of the sizes
    const double dd = scale, da = scale * U(rng);
    double y[3][3], b[6];
    for (int p = 0; p < 3; ++p) {
      double d[3], nd = 0.0;
      for (int k = 0; k < 3; ++k) { d[k] = U(rng) - 0.5; nd += d[k] * d[k]; }
      const double len = (U(rng) < 0.5 ? 1.0 : U(rng)) * dd / std::sqrt(nd);
      for (int k = 0; k < 3; ++k) y[p][k] = x[p][k] + len * d[k];
    }
    for (int e = 0; e < 6; ++e) b[e] = al[e] + (U(rng) < 0.5 ? (U(rng) < 0.5 ? -da : da) : da * (2 * U(rng) - 1));
    ++tests;
    if (!triangle_holds(t, dd, da)) continue;
    ++held;
    if (bulk_triangle(y[0], y[1], y[2], b[0], b[1], b[2], b[3], b[4], b[5]) != t.bulk) ++flips;
  }
  EXPECT_EQ(flips, 0);
  EXPECT_GT(held, tests / 2);
}

// At its threshold a result is re-tested; with nothing moved it holds
// unless the margin is below the floor.
TEST(Network, TriangleHoldsNothingAtTheThreshold) {
  const double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {1, std::sqrt(3.0), 0};
  const double d = 3.14159265358979323846 / 180.0;
  const TriangleTest far = triangle_test(a, b, c, 40 * d, 40 * d, 40 * d, 40 * d, 40 * d, 40 * d);
  EXPECT_TRUE(far.bulk);
  EXPECT_NEAR(far.margin, 0.5 - std::cos(80 * d), 1e-15);
  EXPECT_NEAR(far.edge, 2.0, 1e-15);
  EXPECT_TRUE(triangle_holds(far, 0.0, 0.0));
  EXPECT_TRUE(triangle_holds(far, 1e-3, 1e-3));
  EXPECT_FALSE(triangle_holds(far, 0.0, 0.2));   // 2 da > margin 0.33
  EXPECT_FALSE(triangle_holds(far, 1.0, 0.0));   // 2 dd not below the edge
  const TriangleTest at = triangle_test(a, b, c, 30 * d, 30 * d, 30 * d, 30 * d, 30 * d, 30 * d);
  EXPECT_LT(at.margin, 1e-12);
  EXPECT_FALSE(triangle_holds(at, 0.0, 0.0));
  // s >= pi: overlap whatever the angle, margin s - pi
  const TriangleTest wide = triangle_test(a, b, c, 100 * d, 100 * d, 100 * d, 100 * d, 100 * d, 100 * d);
  EXPECT_TRUE(wide.bulk);
  EXPECT_NEAR(wide.margin, 20 * d, 1e-14);
  // a candidate not tested yet is always tested, even with nothing moved
  EXPECT_FALSE(triangle_holds(kUntested, 0.0, 0.0));
}
