// Unit tests of the rig helpers (src_ext/kernel/unsat_rig.h).  References: the
// AASHTO T307 subgrade table as quoted in physics.md Sec. 3, closed forms
// for the haversine, a synthetic linear-elastic cycle with a set modulus,
// and the exact volume of a polygonal prism.
#include <gtest/gtest.h>

#include <cmath>

#include "unsat_rig.h"

using namespace unsat::rig;
using unsat::kPi;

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

// The membrane grid: every ball off the end rings has six neighbours, each
// link is seen from both ends, and the closed surface is oriented outwards.
TEST(Rig, MembraneGridTopology) {
  const MembraneGrid g = MembraneGrid::for_cylinder(5.15e-3, 0.0, 20e-3, 0.3e-3);
  EXPECT_EQ(g.nt, static_cast<int>(std::lround(2 * kPi * 5.15e-3 / 0.3e-3)));
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nt; ++i) {
      const std::array<int, 6> n = g.neighbours(i, j);
      for (int k = 0; k < 6; ++k) {
        if (n[k] < 0) {
          EXPECT_TRUE(j == 0 || j == g.nz - 1);
          continue;
        }
        // symmetric: (i, j) is among the neighbours of n[k]
        const std::array<int, 6> m = g.neighbours(n[k] % g.nt, n[k] / g.nt);
        EXPECT_NE(std::find(m.begin(), m.end(), g.index(i, j)), m.end());
      }
    }
  // Euler characteristic of the closed surface: V - E + F = 2
  const std::vector<std::array<int, 3>> t = g.closed();
  const long V = g.nt * g.nz + 2, F = static_cast<long>(t.size());
  EXPECT_EQ(3 * F % 2, 0);
  EXPECT_EQ(V - 3 * F / 2 + F, 2);
}

// Enclosed volume of the ideal staggered membrane.  Independent reference:
// each band between two rings is a prismatoid (all vertices in two parallel
// planes), whose volume is exactly h/6 (A_bottom + A_top + 4 A_mid); both
// rings are regular nt-gons of circumradius r and the mid-section a regular
// 2nt-gon of circumradius r cos(delta/4), delta = 2 pi / nt.
TEST(Rig, MembraneVolumeOnPerfectCylinder) {
  const double r = 5.15e-3, z0 = 1e-3, z1 = 21e-3, xc = 0.3e-3, yc = -0.2e-3;
  const MembraneGrid g = MembraneGrid::for_cylinder(r, z0, z1, 0.3e-3);
  const std::vector<Vec3> x = g.positions(xc, yc, r, z0, z1);
  const double V = enclosed_volume(x, g.closed());
  const double d = 2 * kPi / g.nt, h = (z1 - z0) / (g.nz - 1);
  const double a_ring = 0.5 * g.nt * r * r * std::sin(d);
  const double a_mid = g.nt * std::pow(r * std::cos(d / 4), 2) * std::sin(d / 2);
  const double Vref = (g.nz - 1) * h / 6 * (2 * a_ring + 4 * a_mid);
  EXPECT_NEAR(V / Vref - 1, 0.0, 1e-12);
  // and it is the cylinder's volume to the polygon's discretisation error
  EXPECT_NEAR(V / (kPi * r * r * (z1 - z0)) - 1, 0.0, 2 * d * d);
  // vertex vector areas: the closed surface's sum vanishes, the tube's
  // balls point outwards, and the tube's magnitudes sum to the lateral area
  const std::vector<Vec3> A = vertex_vector_areas(x, g.closed());
  double s[3] = {0, 0, 0};
  for (const Vec3 &a : A)
    for (int c = 0; c < 3; ++c) s[c] += a[c];
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s[c], 0.0, 1e-18);
  for (int j = 1; j + 1 < g.nz; ++j)
    for (int i = 0; i < g.nt; ++i) {
      const int k = g.index(i, j);
      EXPECT_GT(A[k][0] * (x[k][0] - xc) + A[k][1] * (x[k][1] - yc), 0.0);
    }
  const std::vector<Vec3> At = vertex_vector_areas(x, g.tube());
  const double lateral = vector_area_magnitude_sum(At, static_cast<size_t>(g.nt * g.nz));
  EXPECT_NEAR(lateral / (2 * kPi * r * (z1 - z0)) - 1, 0.0, 2 * d * d);
}

// The per-ball formula the fix uses equals the surface's vertex share at
// every interior vertex, also on a distorted (bulged, sheared) membrane.
TEST(Rig, VertexAreaFromRingMatchesSurface) {
  const MembraneGrid g = MembraneGrid::for_cylinder(2e-3, 0.0, 4e-3, 0.4e-3);
  std::vector<Vec3> x = g.positions(0.0, 0.0, 2e-3, 0.0, 4e-3);
  for (size_t k = 0; k < x.size(); ++k) {  // bulge and twist
    const double z = x[k][2], b = 1.0 + 0.1 * std::sin(kPi * z / 4e-3), t = 0.2 * z / 4e-3;
    const double X = b * x[k][0], Y = b * x[k][1];
    x[k][0] = X * std::cos(t) - Y * std::sin(t);
    x[k][1] = X * std::sin(t) + Y * std::cos(t);
  }
  const std::vector<Vec3> A = vertex_vector_areas(x, g.tube());
  for (int j = 0; j < g.nz; ++j)  // end rings included (three triangles there)
    for (int i = 0; i < g.nt; ++i) {
      const std::array<int, 6> n = g.neighbours(i, j);
      Vec3 ring[6];
      bool present[6];
      for (int k = 0; k < 6; ++k) {
        present[k] = n[k] >= 0;
        ring[k] = present[k] ? x[n[k]] : Vec3{0, 0, 0};
      }
      const Vec3 a = vertex_area_from_ring(x[g.index(i, j)], ring, present);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], A[g.index(i, j)][c], 1e-20);
    }
}

TEST(Rig, LinkForce) {
  const Vec3 a{0, 0, 0}, b{3e-3, 4e-3, 0};  // L = 5 mm
  const Vec3 f = link_force(a, b, 4e-3, 100.0, false);  // stretched by 1 mm: 0.1 N towards b
  EXPECT_NEAR(f[0], 0.1 * 0.6, 1e-15);
  EXPECT_NEAR(f[1], 0.1 * 0.8, 1e-15);
  const Vec3 s = link_force(a, b, 6e-3, 100.0, false);  // shorter than rest: slack
  EXPECT_EQ(s[0], 0.0);
  const Vec3 c = link_force(a, b, 6e-3, 100.0, true);   // compressed link pushes a away
  EXPECT_NEAR(c[0], -0.1 * 0.6, 1e-15);
  // stop at 4.5 mm, 1000 N/m: 100 (1 mm) + 1000 (0.5 mm) = 0.6 N towards b
  const Vec3 st = link_force(a, b, 4e-3, 100.0, false, 4.5e-3, 1000.0);
  EXPECT_NEAR(st[0], 0.6 * 0.6, 1e-15);
  EXPECT_NEAR(st[1], 0.6 * 0.8, 1e-15);
  // below the stop length the stop adds nothing
  const Vec3 ns = link_force(a, b, 4e-3, 100.0, false, 5.5e-3, 1000.0);
  EXPECT_NEAR(ns[0], 0.1 * 0.6, 1e-15);
}

// Peak control: the gain moves by 0.8 of the relative amplitude error and
// stays in [0.5, 2]; a cycle without a real amplitude leaves it alone.
TEST(Rig, PeakGainUpdate) {
  EXPECT_DOUBLE_EQ(peak_gain_update(1.0, 10e3, 10e3), 1.0);
  EXPECT_NEAR(peak_gain_update(1.0, 10e3, 8e3), 1.0 + 0.8 * 0.25, 1e-15);   // undershoot: g up
  EXPECT_NEAR(peak_gain_update(1.2, 10e3, 12.5e3), 1.2 * (1.0 - 0.8 * 0.2), 1e-15);  // overshoot: g down
  EXPECT_DOUBLE_EQ(peak_gain_update(1.0, 10e3, 2.1e3), 2.0);  // clamped
  EXPECT_DOUBLE_EQ(peak_gain_update(1.3, 10e3, 1e3), 1.3);    // no real amplitude
  EXPECT_DOUBLE_EQ(peak_gain_update(1.3, 0.0, 1e3), 1.3);     // no cyclic stress
  // on a linear plant (achieved = g x target) one update with relax 1 is exact,
  // and the default relax converges geometrically (factor 0.2 per cycle)
  const double plant = 0.9;  // the loop delivers 90 % of the command amplitude
  EXPECT_NEAR(peak_gain_update(1.0, 1.0, plant * 1.0, 1.0) * plant, 1.0, 1e-15);
  double g = 1.0;
  for (int k = 0; k < 4; ++k) g = peak_gain_update(g, 1.0, plant * g);
  EXPECT_NEAR(plant * g, 1.0, 1e-3);
}

// The loading programme: holds, cycles and the end, against the haversine.
TEST(Rig, Programme) {
  Programme p;
  p.seqs = {t307_sequence(6), t307_sequence(8)};
  p.cycles = {2, 3};
  p.t_load = 0.1; p.t_rest = 0.9; p.hold = 0.5; p.q_start = 0.0;
  EXPECT_DOUBLE_EQ(p.duration(), 0.5 + 2 + 0.5 + 3);
  const LoadPoint h = p.at(0.125);  // half-way up the ramp to 1.38 kPa
  EXPECT_EQ(h.cycle, 0);
  EXPECT_NEAR(h.target, 0.5 * 1.38e3, 1e-9);
  EXPECT_NEAR(h.rate, 1.38e3 * 0.5 * kPi / 0.25, 1e-6);
  EXPECT_DOUBLE_EQ(p.at(0.4).target, 1.38e3);
  const LoadPoint c = p.at(0.5 + 1.05);  // second cycle's peak
  EXPECT_EQ(c.seq, 0);
  EXPECT_EQ(c.cycle, 2);
  EXPECT_NEAR(c.target, 13.8e3, 1e-6);
  EXPECT_NEAR(c.rate, 0.0, 1e-6);
  const LoadPoint r = p.at(0.5 + 2 + 0.5 + 2 + 0.025);  // sequence 8, cycle 3, quarter pulse
  EXPECT_EQ(r.seq, 1);
  EXPECT_EQ(r.cycle, 3);
  EXPECT_NEAR(r.target, 4.14e3 + 0.5 * 37.26e3, 1e-6);
  // rate = derivative of the target (central difference)
  for (double t : {0.1, 0.55, 0.52, 3.56, 4.02}) {
    const double e = 1e-7;
    EXPECT_NEAR(p.at(t).rate, (p.at(t + e).target - p.at(t - e).target) / (2 * e), 1e-3 * 37.26e3);
  }
  EXPECT_TRUE(p.at(6.1).done);
  EXPECT_DOUBLE_EQ(p.at(6.1).target, 4.14e3);
}

// Servo law: a linear spring specimen (stress = M strain) follows the target
// when the law is integrated with the exact stiffness -- the error decays
// from its initial value as exp(-w t) -- and the velocity limit holds.
TEST(Rig, ServoOnLinearSpring) {
  const double H = 0.02, M = 5e6, w = 300.0, wi = w * w / 8, dt = 1e-5;
  Programme p;
  p.seqs = {t307_sequence(10)};
  p.cycles = {3};
  p.t_load = 0.1; p.t_rest = 0.2; p.hold = 0.1;
  double strain = 0.0, integ = 0.0, worst = 0.0;
  for (int k = 0; k * dt < p.duration(); ++k) {
    const LoadPoint lp = p.at(k * dt);
    const double e = lp.target - M * strain;
    integ += e * dt;
    const double u = servo_velocity(H, M, M, lp.rate, e, integ, w, wi, 1.0);
    strain += u * dt / H;
    if (k * dt > 0.05) worst = std::max(worst, std::fabs(e));
  }
  EXPECT_LT(worst, 0.01 * p.seqs[0].cyclic);  // explicit-step lag only
  // a softer loading branch (plastic strain): the feed-forward on the
  // loading modulus alone makes u exactly H rate / M_load
  EXPECT_DOUBLE_EQ(servo_velocity(H, 0.5 * M, M, 1e5, 0, 0, w, wi, 1.0), H * 1e5 / (0.5 * M));
  EXPECT_DOUBLE_EQ(servo_velocity(H, M, M, 1e12, 0, 0, w, wi, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(servo_velocity(H, M, M, -1e12, 0, 0, w, wi, 0.3), -0.3);
}

TEST(Rig, ServoGainCap) {
  // H = 20 mm, rho = 1600 kg/m^3, M = 4 MPa: wave time 0.4 ms, cap 750 1/s
  EXPECT_NEAR(servo_gain_cap(6000.0, 0.02, 1600.0, 4e6), 0.3 / (0.02 * std::sqrt(1600.0 / 4e6)), 1e-9);
  EXPECT_DOUBLE_EQ(servo_gain_cap(100.0, 0.02, 1600.0, 4e6), 100.0);  // below the cap: unchanged
  EXPECT_DOUBLE_EQ(servo_gain_cap(6000.0, 0.02, 0.0, 4e6), 6000.0);   // no specimen: no cap
}

// PFC local damping: the force loses alpha of its magnitude against the
// motion and gains it with it; no velocity, no damping.
TEST(Rig, LocalDamping) {
  EXPECT_DOUBLE_EQ(local_damping(-10.0, -1.0, 0.7), -3.0);  // falling under gravity: (1 - alpha) m g
  EXPECT_DOUBLE_EQ(local_damping(-10.0, 1.0, 0.7), -17.0);  // rising: (1 + alpha) m g
  EXPECT_DOUBLE_EQ(local_damping(10.0, 1.0, 0.7), 3.0);
  EXPECT_DOUBLE_EQ(local_damping(10.0, 0.0, 0.7), 10.0);
  EXPECT_DOUBLE_EQ(local_damping(10.0, -1.0, 0.0), 10.0);
}
