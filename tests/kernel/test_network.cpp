// Unit tests of the bulk/meniscus classification helpers (src_ext/unsat_water_network.h).
#include <gtest/gtest.h>

#include <cmath>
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
