// Unit tests of the order-independent exact summation (src_ext/kernel/unsat_exact_sum.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "unsat_exact_sum.h"

using unsat::ExactSum;

// Exact on values whose true sum is known: 1 + 1e-12 - 1 = 1e-12, while the
// naive sum (1 + 1e-12) - 1 gives 1.000088900582341e-12 in double.
TEST(ExactSum, Cancellation) {
  ExactSum s;
  s.add(1.0);
  s.add(1e-12);
  s.add(-1.0);
  EXPECT_EQ(s.value(), 1e-12);
  EXPECT_NE((1.0 + 1e-12) - 1.0, 1e-12);  // the naive sum is wrong here
}

// The result does not depend on the order of the terms or on how they are
// split into partial sums (as MPI ranks do): bitwise equality.
TEST(ExactSum, OrderAndPartitionIndependent) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  std::uniform_int_distribution<int> ex(-70, -20);
  std::vector<double> v(20000);
  for (double &x : v) x = std::ldexp(mant(rng), ex(rng)) * ((rng() & 1) ? 1 : -1);
  ExactSum a;
  for (double x : v) a.add(x);
  std::shuffle(v.begin(), v.end(), rng);
  ExactSum parts[4], b;
  for (size_t k = 0; k < v.size(); ++k) parts[k % 4].add(v[k]);
  for (int p = 3; p >= 0; --p) b.add(parts[p]);
  EXPECT_EQ(a.value(), b.value());
  for (int i = 0; i < ExactSum::NLIMB; ++i) EXPECT_EQ(a.limb[i], b.limb[i]);
  // and equals a long-double reference to double precision
  long double ref = 0;
  std::sort(v.begin(), v.end(), [](double x, double y) { return std::fabs(x) < std::fabs(y); });
  for (double x : v) ref += x;
  EXPECT_NEAR(a.value(), static_cast<double>(ref), 1e-15 * std::fabs(static_cast<double>(ref)) + 1e-300);
}

// Integers and simple fractions come out exactly; the range limits are counted.
TEST(ExactSum, ExactValuesAndRange) {
  ExactSum s;
  for (int k = 0; k < 1000; ++k) s.add(0.1);
  EXPECT_NEAR(s.value(), 100.0, 1e-12);  // 1000 x double(0.1), exactly summed
  ExactSum t;
  t.add(3.0); t.add(-5.5); t.add(0.25);
  EXPECT_EQ(t.value(), -2.25);
  EXPECT_EQ(t.lost, 0);
  ExactSum u;
  u.add(1e-90);
  u.add(1e100);
  EXPECT_EQ(u.lost, 2);
  EXPECT_EQ(u.value(), 0.0);
}
