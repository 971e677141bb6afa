// Unit tests of the exact-bridge table reader and interpolation
// (src_ext/kernel/unsat_bridge_table.h), on synthetic tables written here:
// Lagrange interpolation on m nodes reproduces polynomials of degree m - 1
// exactly (to round-off), so a table filled from cubics (quintics in w)
// must give them back between the nodes; malformed files stop with a message naming the file.  (The
// interpolation error on real tables, against the solver, is tested in
// tests/post/test_bridge_table.py.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "unsat_bridge_table.h"

using namespace unsat;

namespace {

struct Spec {
  TableAxis theta{0.0, 0.6, 4}, p{0.0, std::sqrt(0.75), 5}, lnv{std::log(1e-3), std::log(1.0), 6}, w{0.0, 1.0, 7}, u{0.0, 1.0, 4};
  double a = 0.1, b = 0.05, kappa = 0.25;
};

// h_r(q, V) / V^(1/3) and each scaled field (header comment of the table;
// for the force, ln F): cubic polynomials in (theta, lnV), quintic in w
// (BridgeTable::W_STENCIL) and linear in q = 1 - p^2 (an even quadratic in
// p, which the stencil mirrored at p = 0 holds too), which the
// interpolation must reproduce.
double hr_scaled(double th, double q, double lv) { return 1.0 + 0.1 * th + 0.05 * q - 0.01 * lv * lv; }
double field_scaled(int f, double th, double q, double lv, double w) {  // separated: w
  return 1.0 + f + 0.3 * th * th * th + 0.2 * q - 0.02 * lv * lv * lv + 0.4 * w * w * w + 0.3 * std::pow(w, 5) - 0.2 * w * w * w * w - 0.1 * q * w * lv;
}
double field_overlap(int f, double th, double q, double lv, double u) {  // overlapping: u (0 at contact)
  return field_scaled(f, th, q, lv, 1.0) + 0.7 * u - 0.2 * u * u * u + 0.05 * u * q;
}

std::string write_table(const Spec &s, const std::string &name, const std::string &header_extra = "",
                        long drop_numbers = 0, int version = 3) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path, std::ios::binary);
  out << "unsat-bridge-table " << version << "\n# synthetic (tests/kernel/test_bridge_table.cpp)\n";
  auto ax = [&](const char *n, const TableAxis &a) {
    char m[160];
    if (a.nodes.empty()) {
      std::snprintf(m, sizeof m, "axis %s %.17g %.17g %d\n", n, a.lo, a.hi, a.n);
      out << m;
      return;
    }
    out << "nodes " << n;
    for (double x : a.nodes) {
      std::snprintf(m, sizeof m, " %.17g", x);
      out << m;
    }
    out << "\n";
  };
  ax("theta", s.theta);
  ax("p", s.p);
  ax("lnV", s.lnv);
  ax("w", s.w);
  ax("u", s.u);
  out << "h_min " << s.a << " " << s.b << "\nw_map " << s.kappa << "\n" << header_extra << "fields force suction alpha1 alpha2 neck\nend_header\n";
  std::vector<double> data;
  for (int i = 0; i < s.theta.n; ++i)
    for (int j = 0; j < s.p.n; ++j)
      for (int k = 0; k < s.lnv.n; ++k)
        data.push_back(hr_scaled(s.theta.node(i), 1.0 - s.p.node(j) * s.p.node(j), s.lnv.node(k)) * std::cbrt(std::exp(s.lnv.node(k))));
  for (int i = 0; i < s.theta.n; ++i)
    for (int j = 0; j < s.p.n; ++j)
      for (int k = 0; k < s.lnv.n; ++k)
        for (int e = 0; e < s.w.n + s.u.n; ++e) {  // the w rows, then the u rows
          const double V = std::exp(s.lnv.node(k)), v4 = std::sqrt(std::sqrt(V));
          const double th = s.theta.node(i), q = 1.0 - s.p.node(j) * s.p.node(j), lv = s.lnv.node(k);
          const double unscale[5] = {1.0, 1.0 / std::sqrt(V), v4 * q, v4, v4};  // stored unscaled, as the solver gives them
          for (int f = 0; f < 5; ++f) {
            const double g = e < s.w.n ? field_scaled(f, th, q, lv, s.w.node(e)) : field_overlap(f, th, q, lv, s.u.node(e - s.w.n));
            data.push_back(f == 0 ? std::exp(g) : g * unscale[f]);  // the force: ln F is the cubic
          }
        }
  data.resize(data.size() - drop_numbers);
  out.write(reinterpret_cast<const char *>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(double)));
  return path;
}

}  // namespace

// Between the nodes of every axis at once, on both sides of contact; the
// gaps of separated spheres from the w map (BridgeTable::gap_of_w).
void expect_cubics_between_the_nodes(const Spec &s, const std::string &name, const std::vector<double> &volumes) {
  const BridgeTable all = BridgeTable::read(write_table(s, name));
  const double th = 0.37;  // between theta nodes
  const BridgeTable t = all.at_theta(th);
  for (double q : {0.3, 0.61, 0.97, 0.995, 1.0})
    for (double V : volumes) {
      const double lv = std::log(V), hr = hr_scaled(th, q, lv) * std::cbrt(V);
      const double hm = t.h_min(V);
      EXPECT_DOUBLE_EQ(hm, -0.1 * std::sqrt(V) / std::sqrt(1.0 + 4.0 * V));  // a = 0.1, b = 0.05
      for (double w : {0.05, 0.33, 0.49, 0.61, 0.8, 0.97}) {
        const double h = hr * BridgeTable::gap_of_w(w, 0.25 * std::sqrt(V) / hr);
        const TableBridge b = t.bridge(q, V, h);
        ASSERT_TRUE(b.exists);
        EXPECT_NEAR(b.rupture_gap, hr, 1e-12 * hr);
        const double v4 = std::sqrt(std::sqrt(V));
        EXPECT_NEAR(std::log(b.force), field_scaled(0, th, q, lv, w), 1e-11);
        EXPECT_NEAR(b.suction * std::sqrt(V), field_scaled(1, th, q, lv, w), 1e-11);
        EXPECT_NEAR(b.alpha1 / (v4 * q), field_scaled(2, th, q, lv, w), 1e-11);
        EXPECT_NEAR(b.alpha2 / v4, field_scaled(3, th, q, lv, w), 1e-11);
        EXPECT_NEAR(b.neck / v4, field_scaled(4, th, q, lv, w), 1e-11);
      }
      for (double u : {0.1, 0.45, 0.93}) {  // overlapping: the u rows
        const TableBridge b = t.bridge(q, V, u * hm);
        ASSERT_TRUE(b.exists);
        EXPECT_NEAR(std::log(b.force), field_overlap(0, th, q, lv, u), 1e-11);
        EXPECT_NEAR(b.neck / std::sqrt(std::sqrt(V)), field_overlap(4, th, q, lv, u), 1e-11);
      }
      EXPECT_FALSE(t.bridge(q, V, hr * (1 + 1e-9) + 1e-15).exists);  // past the rupture gap
      const TableBridge c = t.bridge(q, V, hm - 0.01);                 // below h_min: read at h_min
      EXPECT_TRUE(c.clamped);
      EXPECT_NEAR(std::log(c.force), field_overlap(0, th, q, lv, 1.0), 1e-11);
    }
}

// stencil_cell is the span of x over which the stencil keeps its nodes
// (one polynomial), for cubic and quintic stencils, regular and listed
// axes: inside it every x has the stencil of x; just outside, another
// (1e-12 from its ends: at a node itself a regular axis' cell may round
// either way, where both polynomials give the node's value).
TEST(BridgeTable, StencilCellIsWhereTheStencilKeepsItsNodes) {
  TableAxis listed;
  listed.nodes = {0.0, 0.1, 0.15, 0.3, 0.5, 0.55, 0.7, 0.9, 1.0};
  listed.n = 9;
  listed.lo = 0.0;
  listed.hi = 1.0;
  for (const TableAxis &a : {TableAxis(0.0, 1.0, 11), listed})
    for (int width : {4, 6})
      for (int i = 0; i < 400; ++i) {
        const double x = (i + 0.5) / 400.0;
        const AxisCell c = stencil_cell(a, x, width);
        const int i0 = Stencil(a, x, false, width).i0;
        ASSERT_TRUE(c.lo <= x && x < c.hi);
        EXPECT_EQ(c.at_lo, c.lo == a.lo);
        EXPECT_EQ(c.at_hi, c.hi == a.hi);
        for (double y : {c.lo + 1e-12, 0.5 * (c.lo + c.hi), c.hi - 1e-12}) EXPECT_EQ(Stencil(a, y, false, width).i0, i0) << x;
        if (!c.at_lo) {
          EXPECT_NE(Stencil(a, c.lo - 1e-12, false, width).i0, i0) << x;
        }
        if (!c.at_hi) {
          EXPECT_NE(Stencil(a, c.hi + 1e-12, false, width).i0, i0) << x;
        }
      }
}

TEST(BridgeTable, ReproducesCubicsBetweenTheNodes) { expect_cubics_between_the_nodes(Spec(), "cubic.table", {1.3e-3, 0.02, 0.7}); }

// Axes at listed nodes ('nodes NAME ...'): lnV crowding to its top and p
// uneven, including the stencil mirrored at p = 0 (the images of uneven
// nodes); the same cubics come back, in every lnV interval.
TEST(BridgeTable, ReproducesCubicsOnListedNodes) {
  Spec s;
  s.lnv.nodes = {std::log(1e-3), std::log(0.01), std::log(0.05), std::log(0.2), std::log(0.5), std::log(0.75), std::log(1.0)};
  s.lnv.n = 7;
  s.p.nodes = {0.0, 0.1, 0.25, 0.5, 0.7, std::sqrt(0.75)};
  s.p.n = 6;
  expect_cubics_between_the_nodes(s, "listed.table", {1.3e-3, 0.02, 0.1, 0.3, 0.6, 0.9, 0.999});
  const BridgeTable t = BridgeTable::read(write_table(s, "listed.table"));
  EXPECT_EQ(t.lnv_axis().n, 7);
  EXPECT_DOUBLE_EQ(t.lnv_axis().node(5), std::log(0.75));
  EXPECT_DOUBLE_EQ(std::exp(t.lnv_axis().hi), 1.0);
  EXPECT_EQ(t.lnv_axis().cell(std::log(0.6)), 4);
  EXPECT_EQ(t.lnv_axis().cell(std::log(1.0)), 6);
  EXPECT_EQ(t.lnv_axis().cell(std::log(1e-4)), -1);
}

// The w map: x = eps ((1 + 1/eps)^(1 - w^2) - 1) runs from rupture (w = 0,
// x = 1) to contact (w = 1, x = 0), is regular in ln(1 + x / eps) (w^2
// steps of 0.25 are steps of ln(1 + 1/eps) / 4 in it), and w_of_gap inverts it.
TEST(BridgeTable, TheWMapCrowdsOnTheScaleEps) {
  for (double eps : {0.01, 0.2, 3.0}) {
    EXPECT_NEAR(BridgeTable::gap_of_w(0.0, eps), 1.0, 1e-14);
    EXPECT_EQ(BridgeTable::gap_of_w(1.0, eps), 0.0);
    for (int k = 0; k < 4; ++k) {
      const double w0 = std::sqrt(0.25 * k), w1 = std::sqrt(0.25 * (k + 1));
      const double d = std::log1p(BridgeTable::gap_of_w(w0, eps) / eps) - std::log1p(BridgeTable::gap_of_w(w1, eps) / eps);
      EXPECT_NEAR(d, 0.25 * std::log1p(1.0 / eps), 1e-13);
    }
    for (double w : {0.0, 0.1, 0.5, 0.9, 1.0}) EXPECT_NEAR(BridgeTable::w_of_gap(BridgeTable::gap_of_w(w, eps), eps), w, 1e-7);
  }
}

TEST(BridgeTable, SiUnitsScaleBySmallerRadius) {
  const Spec s;
  const BridgeTable t = BridgeTable::read(write_table(s, "si.table")).at_theta(0.2);
  const double R1 = 2e-3, R2 = 1e-3, gamma = 0.0728, V = 0.05 * R2 * R2 * R2, h = 0.01 * R2;
  check_covers(t, R1, R2, V);
  const TableBridge d = t.bridge(0.5, 0.05, 0.01);
  const ExactBridgeSI e = exact_bridge(t, R1, R2, h, V, gamma);
  EXPECT_NEAR(e.force, d.force * gamma * R2, 1e-15);
  EXPECT_NEAR(e.suction, d.suction * gamma / R2, 1e-9);
  EXPECT_NEAR(e.neck, d.neck * R2, 1e-15);
  EXPECT_NEAR(e.rupture_gap, d.rupture_gap * R2, 1e-15);
  EXPECT_DOUBLE_EQ(e.alpha1, d.alpha1);
}

TEST(BridgeTable, BadFilesAndUncoveredValuesNameTheFile) {
  const Spec s;
  auto message = [](const std::function<void()> &f) {
    try {
      f();
    } catch (const std::runtime_error &e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = ::testing::TempDir() + "nosuch.table";
  EXPECT_NE(message([&] { BridgeTable::read(missing); }).find(missing + ": cannot open"), std::string::npos);
  const std::string shortp = write_table(s, "short.table", "", 3);
  EXPECT_NE(message([&] { BridgeTable::read(shortp); }).find(shortp + ": the data do not match"), std::string::npos);
  const std::string v1 = write_table(s, "v1.table", "", 0, 1);
  EXPECT_NE(message([&] { BridgeTable::read(v1); }).find(v1 + ":1: a version 1 bridge table (nodes regular in q): make it again"),
            std::string::npos);
  const std::string v2 = write_table(s, "v2.table", "", 0, 2);
  EXPECT_NE(message([&] { BridgeTable::read(v2); })
                .find(v2 + ":1: a version 2 bridge table (the gap map h = h_r (1 - w^2)^2): make it again"),
            std::string::npos);
  const std::string badk = write_table(s, "badkappa.table", "w_map -1\n");
  EXPECT_NE(message([&] { BridgeTable::read(badk); }).find(badk + ":10: expected 'w_map KAPPA' with KAPPA > 0, got 'w_map -1'"),
            std::string::npos);
  const std::string badh = write_table(s, "badheader.table", "colour blue\n");
  EXPECT_NE(message([&] { BridgeTable::read(badh); }).find(badh + ":10: unexpected header line 'colour blue'"),
            std::string::npos);
  for (const char *bad : {"nodes lnV -3 -4 -2 -1\n", "nodes w 0 0.5 1\n", "nodes lnV -3 -2 x\n", "nodes p 0\n"}) {
    const std::string badn = write_table(s, "badnodes.table", bad);
    EXPECT_NE(message([&] { BridgeTable::read(badn); })
                  .find(badn + ":10: expected 'nodes NAME x0 x1 ...' with NAME theta, p or lnV and at least 2 rising values"),
              std::string::npos)
        << bad;
  }
  const BridgeTable all = BridgeTable::read(write_table(s, "cover.table"));
  EXPECT_NE(message([&] { all.at_theta(0.7); }).find("does not cover the contact angle 40.107"), std::string::npos);
  const BridgeTable t = all.at_theta(0.3);
  EXPECT_NE(message([&] { check_covers(t, 5e-3, 1e-3, 1e-11); }).find("does not cover the radius ratio R2/R1 = 0.2 "),
            std::string::npos);
  EXPECT_NE(message([&] { check_covers(t, 1e-3, 1e-3, 2e-9); }).find("does not cover the volume V/R2^3 = 2 "),
            std::string::npos);
  EXPECT_EQ(message([&] { check_covers(t, 1e-3, 1e-3, 1e-11); }), "no error");
}

// The p axis' stencil next to q = 1 (p = 0) reaches the nodes' mirror
// images: on nodes -1, 0, 1, 2 (images of 1, 0, 1, 2) it is centred, so
// an even function (cos p) is interpolated with the error of cubic Lagrange
// on those nodes, f''''(xi) |prod (x - x_k)| / 24 = cos(xi) 2.344e-6 at
// x = 0.05, xi in (-0.1, 0.2), while the clamped stencil (nodes 0-3) errs
// by cos(xi) 3.906e-6.
TEST(BridgeTable, TheStencilMirrorsAtEqualSpheres) {
  const TableAxis a{0.0, 0.9, 10};  // dx = 0.1
  const Stencil m(a, 0.05, true), c(a, 0.05, false);
  EXPECT_EQ(m.i0, -1);
  EXPECT_EQ(m.node(0), 1);
  EXPECT_EQ(m.node(1), 0);
  EXPECT_EQ(c.i0, 0);
  double fm = 0.0, fc = 0.0;
  for (int e = 0; e < 4; ++e) {
    fm += m.w[e] * std::cos(a.node(m.node(e)));
    fc += c.w[e] * std::cos(a.node(c.node(e)));
  }
  const double em = std::fabs(fm - std::cos(0.05)), ec = std::fabs(fc - std::cos(0.05));
  EXPECT_GT(em, std::cos(0.2) * 2.344e-6);
  EXPECT_LT(em, 2.344e-6);
  EXPECT_GT(ec, std::cos(0.3) * 3.906e-6);
  EXPECT_LT(ec, 3.906e-6);
  const Stencil interior(a, 0.45, true);  // away from p = 0 the mirror changes nothing
  EXPECT_EQ(interior.i0, 3);
}
