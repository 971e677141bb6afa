// Unit tests of the rig helpers (src_ext/unsat_rig.h).  References: the
// AASHTO T307 subgrade table as quoted in physics.md Sec. 3, closed forms
// for the haversine, a synthetic linear-elastic cycle with a set modulus,
// and the exact volume of a polygonal prism.
#include <gtest/gtest.h>

#include <cmath>

#include "unsat_rig.h"

using namespace unsat::rig;

TEST(Rig, T307Table) {
  const Sequence c = t307_sequence(0);
  EXPECT_DOUBLE_EQ(c.confining, 41.4e3);
  EXPECT_DOUBLE_EQ(c.max_axial, 27.6e3);
  EXPECT_EQ(c.cycles, 500);
  // the paper's conditions are sequences 6, 8, 10: 27.6 kPa confining and
  // maximum axial stress 13.8, 41.4, 68.9 kPa
  EXPECT_DOUBLE_EQ(t307_sequence(6).confining, 27.6e3);
  EXPECT_DOUBLE_EQ(t307_sequence(6).max_axial, 13.8e3);
  EXPECT_DOUBLE_EQ(t307_sequence(8).max_axial, 41.4e3);
  EXPECT_DOUBLE_EQ(t307_sequence(10).max_axial, 68.9e3);
  EXPECT_DOUBLE_EQ(t307_sequence(1).confining, 41.4e3);
  EXPECT_DOUBLE_EQ(t307_sequence(15).confining, 13.8e3);
  EXPECT_DOUBLE_EQ(t307_sequence(15).max_axial, 68.9e3);
  for (int k = 0; k <= 15; ++k) {
    const Sequence s = t307_sequence(k);
    EXPECT_NEAR(s.contact + s.cyclic, s.max_axial, 1e-9);
    EXPECT_NEAR(s.contact, 0.1 * s.max_axial, 1e-9);
  }
  EXPECT_THROW(t307_sequence(16), std::invalid_argument);
}

TEST(Rig, Haversine) {
  const double tl = 0.1, tr = 0.9, c0 = 1e3, cy = 9e3;
  EXPECT_DOUBLE_EQ(haversine_stress(0.0, tl, tr, c0, cy), c0);
  EXPECT_NEAR(haversine_stress(0.05, tl, tr, c0, cy), c0 + cy, 1e-9);         // peak at mid-pulse
  EXPECT_NEAR(haversine_stress(0.025, tl, tr, c0, cy), c0 + 0.5 * cy, 1e-9);  // half way up
  EXPECT_DOUBLE_EQ(haversine_stress(0.5, tl, tr, c0, cy), c0);                // rest
  EXPECT_NEAR(haversine_stress(3.05, tl, tr, c0, cy), c0 + cy, 1e-9);         // fourth cycle's peak
}

// A linear-elastic specimen of modulus E with a permanent drift: the
// recorder returns Mr = E exactly and the drift as the permanent strain.
TEST(Rig, CycleModulus) {
  const double E = 4.0e6, tl = 0.1, tr = 0.9, c0 = 1.38e3, cy = 12.42e3, drift = 2e-5;
  CycleRecorder rec;
  rec.start(c0 / E);
  const int n = 1000;
  for (int k = 1; k <= n; ++k) {
    const double t = k * (tl + tr) / n;
    const double s = haversine_stress(t, tl, tr, c0, cy);
    rec.add(s, s / E + drift * k / n);
  }
  const CycleResult r = rec.finish();
  EXPECT_NEAR(r.stress_max - r.stress_min, cy, 1e-6 * cy);
  EXPECT_NEAR(r.permanent_increment, drift, 1e-12);
  // the drift adds drift/2 to the peak strain (peak at mid-pulse, t = 0.05 s)
  EXPECT_NEAR(r.recoverable, cy / E - drift * (1 - 0.05), 1e-9);
  const CycleRecorder none;
  EXPECT_EQ(none.samples(), 0);
}

// Closed cylinder (polygonal prism with fan caps): vector areas sum to zero
// (no net pressure force) and the volume is the prism's exactly.
TEST(Rig, MembraneGeometry) {
  const int n = 64;
  const double R = 5e-3, H = 20e-3;
  std::vector<Vec3> x;
  std::vector<std::array<int, 3>> tri;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    x.push_back({R * std::cos(a), R * std::sin(a), 0.0});
    x.push_back({R * std::cos(a), R * std::sin(a), H});
  }
  const int bot = static_cast<int>(x.size()), top = bot + 1;
  x.push_back({0, 0, 0});
  x.push_back({0, 0, H});
  for (int k = 0; k < n; ++k) {
    const int b0 = 2 * k, t0 = 2 * k + 1, b1 = 2 * ((k + 1) % n), t1 = b1 + 1;
    tri.push_back({b0, b1, t1});  // outward
    tri.push_back({b0, t1, t0});
    tri.push_back({bot, b1, b0});  // bottom faces -z
    tri.push_back({top, t0, t1});  // top faces +z
  }
  const std::vector<Vec3> A = vertex_vector_areas(x, tri);
  double sum[3] = {0, 0, 0}, lateral_x = 0, total = 0;
  for (size_t k = 0; k < A.size(); ++k)
    for (int c = 0; c < 3; ++c) { sum[c] += A[k][c]; total += std::fabs(A[k][c]); }
  // zero up to rounding: a few ulp of the summed magnitudes
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], 0.0, 1e-14 * total);
  for (int k = 0; k < n; ++k) lateral_x += std::fabs(A[2 * k][0]) + std::fabs(A[2 * k + 1][0]);
  EXPECT_GT(lateral_x, 0.0);
  const double prism = 0.5 * n * R * R * std::sin(2 * M_PI / n) * H;
  EXPECT_NEAR(enclosed_volume(x, tri) / prism, 1.0, 1e-12);
  // and tends to the cylinder: relative error (2 pi / n)^2 / 6
  const double cyl = M_PI * R * R * H;
  EXPECT_NEAR(enclosed_volume(x, tri) / cyl, 1.0, std::pow(2 * M_PI / n, 2) / 6 * 1.01);
}
