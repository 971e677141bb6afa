// Unit tests of the union-of-bridges water count (src_ext/kernel/unsat_water_union.h).
// Reference: plain Monte Carlo in a bounding box with a different random
// generator (std::mt19937_64), and the kernel's closed-form volumes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "unsat_bridge.h"
#include "unsat_water_union.h"

using namespace unsat;

namespace {
const double R = 1.0, G = 0.002;
const Liquid L = make_liquid(1.0, 0.0);

// box Monte Carlo of the volume of the union of shapes (outside extra balls)
double box_mc(const std::vector<BridgeShape> &shapes, const double *lo, const double *hi, long n,
              std::vector<double> *single = nullptr) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(0, 1);
  const double vol = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  long in_union = 0;
  std::vector<long> in_one(shapes.size(), 0);
  for (long s = 0; s < n; ++s) {
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = lo[k] + U(rng) * (hi[k] - lo[k]);
    bool any = false;
    for (size_t b = 0; b < shapes.size(); ++b)
      if (in_liquid(shapes[b], p)) { any = true; ++in_one[b]; }
    in_union += any;
  }
  if (single)
    for (size_t b = 0; b < shapes.size(); ++b) single->push_back(vol * in_one[b] / n);
  return vol * in_union / n;
}
}  // namespace

// The liquid region of a shape has the kernel's closed-form volume.
TEST(Union, ShapeVolumeMatchesKernel) {
  const double N = 0.6;
  const Bridge br = bridge_from_neck(R, R, G, N * R, L);
  ASSERT_TRUE(br.exists());
  const double a[3] = {0, 0, 0}, b[3] = {2 * R + G, 0, 0};
  const BridgeShape s = bridge_shape(a, R, b, R, br.neck, L);
  ASSERT_TRUE(s.ok);
  const double lo[3] = {0, -R, -R}, hi[3] = {2 * R + G, R, R};
  std::vector<double> one;
  box_mc({s}, lo, hi, 2000000, &one);
  // 2e6 points: relative standard error ~ sqrt((1-f)/(f n)), f = V/box ~ 0.02 -> ~0.5 %
  EXPECT_NEAR(one[0] / br.volume, 1.0, 0.02);
}

// Two bridges on one sphere at an angle: the union from the bond-by-bond
// weights equals the union by box Monte Carlo; without overlap the weight is 1.
TEST(Union, TwoBridgesOnOneSphere) {
  const double N = 0.8;
  const Bridge br = bridge_from_neck(R, R, G, N * R, L);
  ASSERT_TRUE(br.exists());
  const double d = 2 * R + G;
  const double c[3] = {0, 0, 0};
  for (double angle_deg : {60.0, 90.0, 180.0}) {
    const double t = angle_deg * kPi / 180.0;
    const double p1[3] = {d, 0, 0}, p2[3] = {d * std::cos(t), d * std::sin(t), 0};
    const BridgeShape s1 = bridge_shape(c, R, p1, R, br.neck, L), s2 = bridge_shape(c, R, p2, R, br.neck, L);
    ASSERT_TRUE(s1.ok && s2.ok);
    // the third spheres: each bridge's far sphere is a third particle for the other bond
    const Ball b1{{p1[0], p1[1], p1[2]}, R}, b2{{p2[0], p2[1], p2[2]}, R};
    const double w1 = union_weight(s1, &s2, 1, &b2, 1, 4096);
    const double w2 = union_weight(s2, &s1, 1, &b1, 1, 4096);
    const double est = br.volume * (w1 + w2);
    const double lo[3] = {-2.5 * R, -2.5 * R, -R}, hi[3] = {2.5 * R, 2.5 * R, R};
    const double ref = box_mc({s1, s2}, lo, hi, 4000000);
    SCOPED_TRACE(angle_deg);
    if (angle_deg == 180.0) {
      EXPECT_DOUBLE_EQ(w1, 1.0);  // collinear: the caps do not meet
      EXPECT_DOUBLE_EQ(w2, 1.0);
    } else {
      EXPECT_LT(w1, 1.0);
    }
    // box MC: 4e6 points, union fraction ~ 1e-2 of the box -> ~0.5 % standard error
    EXPECT_NEAR(est / ref, 1.0, 0.03);
  }
}

// A toroid reaching into a third sphere does not count there.
TEST(Union, ThirdSphereExcluded) {
  const Bridge br = bridge_from_neck(R, R, G, 0.9 * R, L);
  const double a[3] = {0, 0, 0}, b[3] = {2 * R + G, 0, 0};
  const BridgeShape s = bridge_shape(a, R, b, R, br.neck, L);
  const Ball on_neck{{R + G / 2, 0.0, 0.0}, 1.0};  // a ball swallowing the whole neck region
  EXPECT_LT(union_weight(s, nullptr, 0, &on_neck, 1, 1024), 0.9);
  const Ball far{{0.0, 10.0, 0.0}, 1.0};
  EXPECT_DOUBLE_EQ(union_weight(s, nullptr, 0, &far, 1, 1024), 1.0);
}
