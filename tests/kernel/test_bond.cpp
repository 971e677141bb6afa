// Unit tests of the wet bond's state machine (src_ext/kernel/unsat_bond.h), with no
// LIGGGHTS dependency.  The references are the bridge kernel's own exact
// functions (unsat_bridge.h, tested against independent numbers in
// test_bridge.cpp) and closed forms (Lian et al. 1993 rupture gap, the
// R^2 split of docs/model.md); tolerances are stated at each test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "unsat_bond.h"

using namespace unsat;

namespace {

BondParams params(bool lian = true) {
  BondParams p;
  p.liquid = make_liquid(0.0728, deg2rad(10.0));
  p.neck_ratio = 0.5;
  p.formation_gap = 2e-5;
  p.rupture_lian = lian;
  p.range_factor = 3.0;  // wide: the physical rule decides
  return p;
}

// a bond wetted at gap h0 between radii Ra (owner) and Rb
BondHistory wetted(const BondParams &p, double Ra, double Rb, double h0) {
  BondHistory b;
  BondStep st;
  EXPECT_TRUE(wet_bond(b, BondGeometry{Ra, Rb, h0}, p.neck_ratio, p, st));
  return b;
}

// equal spheres R wetted at contact: still wet at gap `below`, ruptured at `above`
void expect_rupture_between(const BondParams &p, double R, double below, double above) {
  BondHistory b = wetted(p, R, R, 0.0);
  BondStep st;
  follow_bond(b, BondGeometry{R, R, below}, p, st);
  EXPECT_TRUE(b.wet()) << "gap " << below;
  follow_bond(b, BondGeometry{R, R, above}, p, st);
  EXPECT_TRUE(st.ruptured) << "gap " << above;
}

}  // namespace

// Every parameter is checked in one place, and the message names the keyword.
TEST(Bond, ValidateParamsNamesKeyword) {
  BondParams p = params();
  EXPECT_EQ(validate_params(p, 10.0), "");
  struct Case {
    const char *key;
    std::function<void(BondParams &, double &)> set;
  };
  const std::vector<Case> cases = {
      {"unsatSurfaceTension", [](BondParams &q, double &) { q.liquid.gamma = 0.0; }},
      {"unsatContactAngle", [](BondParams &, double &t) { t = 90.0; }},
      {"unsatNeckRatio", [](BondParams &q, double &) { q.neck_ratio = 1.2; }},
      {"exactly one", [](BondParams &q, double &) { q.bridge_volume = 1e-12; }},
      {"unsatBridgeVolume", [](BondParams &q, double &) { q.neck_ratio = 0.0; q.bridge_volume = -1.0; }},
      {"unsatFormationGap", [](BondParams &q, double &) { q.formation_gap = -1e-6; }},
      {"resolve_gap", [](BondParams &q, double &) { q.resolve_gap = 0.5; }},
      {"resolve_tol", [](BondParams &q, double &) { q.resolve_tol = -1e-5; }},
      {"unsatMaxBondsPerParticle", [](BondParams &q, double &) { q.max_bonds = 2; }},
  };
  for (const Case &c : cases) {
    BondParams q = params();
    double theta = 10.0;
    c.set(q, theta);
    const std::string m = validate_params(q, theta);
    EXPECT_NE(m.find(c.key), std::string::npos) << c.key << ": " << m;
  }
}

// A Bond moves through LIGGGHTS' double buffers as its bytes.
TEST(Bond, PacksIntoDoubles) {
  const BondParams p = params();
  Bond b;
  b.partner = 123456789;
  b.h = wetted(p, 1e-3, 0.7e-3, 1e-5);
  std::vector<double> buf(kBondDoubles);
  std::memcpy(buf.data(), &b, sizeof(Bond));
  Bond c;
  std::memcpy(static_cast<void *>(&c), buf.data(), sizeof(Bond));
  EXPECT_EQ(c.partner, b.partner);
  EXPECT_EQ(c.h.volume, b.h.volume);
  EXPECT_EQ(c.h.now().neck, b.h.now().neck);
  EXPECT_EQ(c.h.state, BOND_BRIDGE);
  EXPECT_TRUE(c.h.now().exists());
}

// [P] step 1: the bond's volume is the kernel's for Y_b = N R2 at the wetting
// gap (exact: the same function), and the owner's half-filling angle is the
// kernel's on the owner's sphere, whichever sphere is the larger.
TEST(Bond, WetBondIsTheKernelsBridge) {
  const BondParams p = params();
  for (const bool owner_larger : {true, false}) {
    const double Ra = owner_larger ? 1e-3 : 0.6e-3, Rb = owner_larger ? 0.6e-3 : 1e-3, h = 1e-5;
    const BondHistory b = wetted(p, Ra, Rb, h);
    const Bridge ref = bridge_from_neck_ratio(1e-3, 0.6e-3, h, 0.5, p.liquid);
    EXPECT_EQ(b.volume, ref.volume);
    EXPECT_EQ(b.alpha_a(), owner_larger ? ref.alpha1 : ref.alpha2);
    EXPECT_EQ(b.alpha_b(), owner_larger ? ref.alpha2 : ref.alpha1);
    EXPECT_EQ(b.now().force_gorge, ref.force_gorge);
  }
  // beyond the existence of a bridge at that neck: no bond
  BondHistory b;
  BondStep st;
  EXPECT_FALSE(wet_bond(b, BondGeometry{1e-3, 1e-3, -0.9e-3}, 0.1, params(), st));
}

// Wetting never makes a bridge past its own rupture gap: with rupture_lian
// a pair is wetted only where h <= (1 + theta/2) V^(1/3) ([L93] eq. 24, V
// the volume of the neck-N bridge at h); the toroidal rule (lian off) keeps
// every bridge that exists.  0.7 mm grains at N = 0.02 and the formation gap
// 35 um: the neck-N bridge there holds V = 1.4e-14 m^3, whose Lian gap is
// 24 um, so it is not made.
TEST(Bond, WettingSkipsBridgesPastRupture) {
  const double R = 0.35e-3, N = 0.02;
  for (const bool lian : {true, false}) {
    BondParams p = params(lian);
    p.neck_ratio = N;
    p.formation_gap = 35e-6;
    for (const double h : {0.0, 1e-6, 3e-6, 6e-6, 35e-6}) {
      const Bridge ref = bridge_from_neck_ratio(R, R, h, N, p.liquid);
      ASSERT_TRUE(ref.exists()) << h;
      const double hl = (1.0 + 0.5 * p.liquid.theta) * std::cbrt(ref.volume);
      BondHistory b;
      BondStep st;
      const bool wet = wet_bond(b, BondGeometry{R, R, h}, N, p, st);
      EXPECT_EQ(wet, !lian || h <= hl) << "lian " << lian << " gap " << h << " Lian gap " << hl;
      if (wet) {
        EXPECT_EQ(b.volume, ref.volume);
      }
    }
  }
  const Bridge far = bridge_from_neck_ratio(R, R, 35e-6, N, make_liquid(0.0728, 0.0));
  EXPECT_NEAR(far.volume, 1.408e-14, 0.001e-14);  // the numbers of the comment above
  EXPECT_NEAR(std::cbrt(far.volume), 24.15e-6, 0.01e-6);
}

// [P] step 4: at each new gap the bond keeps its volume; the bridge it
// carries is the exact solve at that gap to the secant's tolerance (1e-9 of
// the neck: the solve converges to 1e-12), or, on its line, within
// resolve_tol (1e-5) of it in the accuracy measure unsat::bridge_error.
TEST(Bond, FollowKeepsVolume) {
  const BondParams p = params();
  const double Ra = 0.8e-3, Rb = 1e-3;
  BondHistory b = wetted(p, Ra, Rb, 5e-6);
  const double V = b.volume;
  int lines = 0, solves = 0;
  for (int k = 1; k <= 400; ++k) {
    const double h = 5e-6 + 2e-9 * k;  // pulled apart, 2 nm per step
    BondStep st;
    follow_bond(b, BondGeometry{Ra, Rb, h}, p, st);
    ASSERT_TRUE(b.wet()) << "h " << h;
    EXPECT_EQ(b.volume, V);
    const NeckSolve ex = neck_from_volume(1e-3, 0.8e-3, h, V, p.liquid);
    ASSERT_TRUE(ex.bridge.exists());
    EXPECT_LE(bridge_error(b.now(), ex.bridge, p.liquid), p.resolve_tol);
    if (st.on_line) ++lines;
    else {
      ++solves;
      EXPECT_NEAR(b.now().neck, ex.bridge.neck, 1e-9 * ex.bridge.neck);
    }
  }
  EXPECT_GT(solves, 0);
  EXPECT_GT(lines, 0);  // the line stood in for some steps
}

// The adaptive window keeps its accuracy target (issue: forces and suction
// within 1e-5 relative of the exact secant solve at the same gap) along
// whole trajectories through follow_bond itself, over a grid of radius
// ratios R2/R1 (1, 0.5, 0.2), neck ratios at wetting (0.05 ... 0.9), contact
// angles (0, 20, 40 deg), starting gaps (a slight overlap, just off contact,
// mid-range), speeds per step (1e-6 to 3e-3 of the neck radius, both ways)
// and a vibration (amplitude 1e-3 neck, period 40 steps): at every step the
// bond's bridge against the exact constant-volume solve there, in the
// measure unsat::bridge_error.  Asserted: worst error <= resolve_tol
// (measured 5.0e-6), no more exact solves than the fixed window
// resolve_gap 5e-5 (measured 89,000 against 139,000; at 1e-3 neck per step
// and faster both solve nearly every step), and at the quasi-static speeds
// (1e-6 and 3e-5 neck per step) at most a third of them (measured 6,600
// against 37,300).
TEST(Bond, AdaptiveWindowKeepsAccuracyTarget) {
  double worst[2] = {0, 0};
  long solves[2] = {0, 0}, slow[2] = {0, 0}, steps = 0;
  const double R1 = 1e-3;
  for (double ratio : {1.0, 0.5, 0.2})
    for (double N : {0.05, 0.1, 0.3, 0.6, 0.9})
      for (double th : {0.0, 20.0, 40.0}) {
        BondParams p = params();
        p.liquid = make_liquid(0.0728, deg2rad(th));
        const double R2 = R1 * ratio;
        const Bridge b0 = bridge_from_neck_ratio(R1, R2, 0.0, N, p.liquid);
        if (!b0.exists()) continue;
        const double V = b0.volume, Y = b0.neck;
        const double hr = std::min(rupture_gap_lian(V, p.liquid), rupture_gap(R1, R2, V, p.liquid, 1e-6));
        for (double start : {-0.002 * R2, 0.0005 * hr, 0.3 * hr})
          for (double v : {1e-6, -1e-6, 3e-5, -3e-5, 1e-3, -1e-3, 3e-3, -3e-3, 0.0}) {
            for (int mode = 0; mode < 2; ++mode) {  // 0: adaptive (the default), 1: fixed window
              BondParams q = p;
              if (mode == 1) q.resolve_tol = 0.0;
              BondHistory b;
              b.volume = V;
              b.h_rupture = rupture_gap_lian(V, q.liquid);
              b.state = BOND_BRIDGE;
              const Bridge bs = neck_from_volume(R1, R2, start, V, q.liquid).bridge;
              if (!bs.exists()) break;
              detail::record(b, bs, BOND_NONE, BondGeometry{R1, R2, start}, q);
              double yprev = bs.neck;
              for (int k = 1; k <= 300; ++k) {
                const double h = start + (v != 0.0 ? v * Y * k : 1e-3 * Y * std::sin(2 * kPi * k / 40.0));
                if (!same_side_of_contact(h, start) || h > 0.97 * hr) break;
                BondStep st;
                follow_bond(b, BondGeometry{R1, R2, h}, q, st);
                if (!b.wet()) break;
                const Bridge ex = neck_from_volume(R1, R2, h, V, q.liquid, yprev).bridge;
                // the reference must hold the volume (not a bridge at its contact-line limit)
                if (!ex.exists() || std::fabs(ex.volume / V - 1.0) > 1e-9) break;
                yprev = ex.neck;
                worst[mode] = std::max(worst[mode], bridge_error(b.now(), ex, q.liquid));
                solves[mode] += st.solves;
                if (v != 0.0 && std::fabs(v) <= 3e-5) slow[mode] += st.solves;
                steps += mode == 0;
              }
            }
          }
      }
  std::printf("adaptive window: worst error %.3e, %ld solves in %ld steps (%ld at the slow speeds); fixed window %g: "
              "%.3e, %ld solves (%ld)\n", worst[0], solves[0], steps, slow[0], kDefaultResolveGap, worst[1], solves[1], slow[1]);
  EXPECT_LE(worst[0], kDefaultResolveTol);
  EXPECT_LE(solves[0], solves[1]);
  EXPECT_LE(3 * slow[0], slow[1]);  // the quasi-static regime (3e-5 neck per step and slower)
}

// Rupture (default): at Lian et al.'s gap (1 + theta/2) V^(1/3) [L93] eq. 24,
// within one step of 1e-7 m; the water goes to the films in proportion to
// R^2 (docs/model.md), summing to V exactly (to round-off, 1e-15).
TEST(Bond, RupturesAtLianGapToFilms) {
  const BondParams p = params(true);
  const double Ra = 1e-3, Rb = 0.5e-3;
  BondHistory b = wetted(p, Ra, Rb, 0.0);
  const double V = b.volume, hl = rupture_gap_lian(V, p.liquid);
  double h = 0.0, wa = 0, wb = 0;
  BondStep st;
  while (!st.ruptured) {
    h += 1e-7;
    st = BondStep();
    follow_bond(b, BondGeometry{Ra, Rb, h}, p, st);
    wa = st.water_a;
    wb = st.water_b;
    ASSERT_LT(h, 2 * hl);
  }
  EXPECT_GT(h, hl);
  EXPECT_LE(h - 1e-7, hl);
  EXPECT_EQ(b.state, BOND_NONE);
  EXPECT_NEAR(wa + wb, V, 1e-15 * V);
  EXPECT_NEAR(wa / wb, (Ra * Ra) / (Rb * Rb), 1e-12);
}

// Rupture with rupture_lian off: at the toroidal existence limit
// (unsat::rupture_gap, bisection to 1e-9 of the gap), within one step.
TEST(Bond, RupturesAtToroidalLimitWhenAsked) {
  const BondParams p = params(false);
  const double R = 1e-3, V = wetted(p, R, R, 0.0).volume;
  const double hr = rupture_gap(R, R, V, p.liquid, 1e-9);
  EXPECT_GT(hr, rupture_gap_lian(V, p.liquid));  // the toroid outlives Lian's gap
  expect_rupture_between(p, R, 0.999 * hr, 1.001 * hr);
}

// The bond range is the safety net: a bridge ruptures there even where its
// own rule would keep it.
TEST(Bond, RupturesAtTheBondRange) {
  BondParams p = params(false);
  p.range_factor = 1.01;
  const double R = 1e-3;
  const double hcap = range_gap(BondGeometry{R, R, 0.0}, p);
  EXPECT_NEAR(hcap, 0.01 * 2 * R / kRangeMargin, 1e-18);
  expect_rupture_between(p, R, 0.99 * hcap, 1.01 * hcap);
}

// New bridge from films: each particle gives w / n (its film over its
// pending bonds); the volume is capped so that the bridge ruptures inside the
// bond range (Lian: V_cap = (h_cap / (1 + theta/2))^3); the water taken equals
// the bridge's volume (conservation, to round-off).
TEST(Bond, FormsFromFilmsConservingWater) {
  const BondParams p = params(true);
  const double Ra = 1e-3, Rb = 0.9e-3;
  const BondGeometry g{Ra, Rb, -1e-7};
  BondHistory b;
  BondStep st;
  form_from_films(b, g, Films{3e-12, 1e-12, 3.0, 2.0}, p, st);
  ASSERT_TRUE(st.formed);
  EXPECT_TRUE(b.wet());
  EXPECT_NEAR(b.volume, 1e-12 + 0.5e-12, 1e-27);
  EXPECT_EQ(-(st.water_a + st.water_b), b.volume);
  EXPECT_NEAR(st.water_a, -1e-12, 1e-27);
  // a film too large: capped at the range
  BondParams q = p;
  q.range_factor = 1.02;
  const double vcap = std::pow(range_gap(g, q) / (1.0 + 0.5 * q.liquid.theta), 3);
  BondHistory c;
  BondStep sc;
  form_from_films(c, g, Films{1e-9, 1e-9, 1.0, 1.0}, q, sc);
  ASSERT_TRUE(sc.formed);
  EXPECT_NEAR(c.volume, vcap, 1e-12 * vcap);
  EXPECT_NEAR(sc.water_a, -0.5 * vcap, 1e-12 * vcap);
  // no water: no bridge, nothing taken
  BondHistory d;
  BondStep sd;
  form_from_films(d, g, Films{0.0, 0.0, 1.0, 1.0}, p, sd);
  EXPECT_FALSE(sd.formed);
  EXPECT_EQ(d.state, BOND_NONE);
  EXPECT_EQ(sd.water_a + sd.water_b, 0.0);
}

// [P] step 3: gorge force for meniscus water; the mean boundary force
// [H74], floored at zero, for bulk water.
TEST(Bond, ForceByWaterType) {
  const BondParams p = params();
  const BondHistory b = wetted(p, 1e-3, 1e-3, 1e-5);
  EXPECT_EQ(bond_force(b, false), b.now().force_gorge);
  EXPECT_EQ(bond_force(b, true), bulk_water_force(0.5 * (b.now().force_boundary1 + b.now().force_boundary2)));
  EXPECT_GT(bond_force(b, true), 0.0);
}

// Too much water for a concave bridge at the gap: a saturated bond, which
// keeps its water (docs/model.md, "Saturated bridges"), and follows its gap.
TEST(Bond, SaturatedKeepsWater) {
  const BondParams p = params();  // range factor 3: no cap on these films
  const double R = 1e-3;
  const NeckSolve big = neck_from_volume(R, R, -1e-6, 2e-8, p.liquid);
  ASSERT_EQ(big.bridge.reason, NoBridge::VolumeTooLarge);  // 2e-8 m^3 exceeds every concave bridge here
  BondHistory c;
  BondStep sc;
  form_from_films(c, BondGeometry{R, R, -1e-6}, Films{1e-8, 1e-8, 1.0, 1.0}, p, sc);
  ASSERT_TRUE(sc.formed);
  EXPECT_EQ(c.state, BOND_SATURATED);
  EXPECT_EQ(c.volume, 2e-8);
  EXPECT_EQ(-(sc.water_a + sc.water_b), c.volume);
  // pressed further together it stays saturated (the largest concave bridge shrinks)
  ASSERT_EQ(neck_from_volume(R, R, -2e-6, 2e-8, p.liquid).bridge.reason, NoBridge::VolumeTooLarge);
  BondStep sf;
  follow_bond(c, BondGeometry{R, R, -2e-6}, p, sf);
  EXPECT_EQ(c.state, BOND_SATURATED);
  EXPECT_EQ(c.volume, 2e-8);
}

// young_laplace on (docs/model.md Sec. 9) with the shipped table: between
// table reads a bond follows the line through its last two reads within its
// adaptive window, as a toroidal bond follows its neck solves.  Whole
// trajectories through follow_bond over radius ratios R2/R1 1, 0.5, 0.2,
// neck ratios at wetting 0.12, 0.25, 0.4 (volumes the table holds), starting
// gaps (a slight overlap, just off contact, mid-range) and speeds per step
// (3e-6 to 3e-3 neck radii, both ways, and a vibration of 1e-3 neck radii),
// on to rupture: at every step the bond's bridge against a table read at
// that gap, in the measure unsat::bridge_error (the suction over
// gamma (1/R_a + 1/Y), R_a the exact meridian's radius at the neck).
// Asserted: worst error <= resolve_tol; the bond ruptures at the first
// step past the table's rupture gap, with all its water on the films; at
// the quasi-static speeds (3e-6 and 3e-5 neck per step) at most a tenth of
// the steps read the table.
#ifndef UNSAT_SOURCE_DIR
#define UNSAT_SOURCE_DIR "."
#endif
TEST(Bond, ExactBridgesFollowTheirLineBetweenTableReads) {
  const BridgeTable table =
      BridgeTable::read(UNSAT_SOURCE_DIR "/inputs/bridge_tables/exact_theta0.table").at_theta(0.0);
  double worst = 0.0;
  long reads = 0, steps = 0, slow_reads = 0, slow_steps = 0, ruptures = 0;
  const double R1 = 1e-3;
  for (double ratio : {1.0, 0.5, 0.2})
    for (double N : {0.12, 0.25, 0.4}) {
      BondParams p = params();
      p.liquid = make_liquid(0.0728, 0.0);
      p.exact = &table;
      const double R2 = R1 * ratio;
      const double V = bridge_from_neck_ratio(R1, R2, 0.0, N, p.liquid).volume;
      ASSERT_TRUE(table.covers(ratio, V / (R2 * R2 * R2))) << ratio << " " << N;
      const double hr = exact_rupture_gap(p, R1, R2, V);
      const double Y = exact_bridge_of(BondGeometry{R1, R2, 0.0}, V, p).neck;
      for (double start : {-0.002 * R2, 0.0005 * hr, 0.3 * hr})
        for (double v : {3e-6, -3e-6, 3e-5, -3e-5, 1e-3, -1e-3, 3e-3, -3e-3, 0.0}) {
          BondHistory b;
          b.volume = V;
          b.state = BOND_BRIDGE;
          b.h_rupture = hr;
          b.gap_exact = 1;
          detail::record(b, exact_bridge_of(BondGeometry{R1, R2, start}, V, p), BOND_NONE,
                         BondGeometry{R1, R2, start}, p);
          const int n = std::fabs(v) < 1e-4 ? 3000 : 300;
          for (int k = 1; k <= n; ++k) {
            const double h = start + (v != 0.0 ? v * Y * k : 1e-3 * Y * std::sin(2 * kPi * k / 40.0));
            if (!same_side_of_contact(h, start) || h < -0.003 * R2) break;
            BondStep st;
            follow_bond(b, BondGeometry{R1, R2, h}, p, st);
            const Bridge ex = exact_bridge_of(BondGeometry{R1, R2, h}, V, p);
            if (st.ruptured) {
              EXPECT_GT(h, hr);
              EXPECT_LE(h - v * Y, hr);
              EXPECT_FALSE(ex.exists());
              EXPECT_EQ(st.water_a + st.water_b, V);
              ++ruptures;
              break;
            }
            ASSERT_TRUE(ex.exists()) << "h " << h << " hr " << hr;
            const double e = bridge_error(b.now(), ex, p.liquid);
            worst = std::max(worst, e);
            reads += st.solves;
            ++steps;
            if (v != 0.0 && std::fabs(v) <= 3e-5) {
              slow_reads += st.solves;
              ++slow_steps;
            }
          }
        }
    }
  std::printf("exact bridges on their line: worst error %.3e, %ld table reads in %ld steps (%ld in %ld at the "
              "slow speeds), %ld ruptures\n", worst, reads, steps, slow_reads, slow_steps, ruptures);
  EXPECT_LE(worst, kDefaultResolveTol);
  EXPECT_LE(10 * slow_reads, slow_steps);
  EXPECT_GT(ruptures, 9);
}

// A bond restored into a run of the other bridge model (a restart continued
// with young_laplace switched): it takes the table's rupture gap and starts
// its line again; a volume the table does not hold stops with the table's
// message; switched back, the exact gap is dropped.
TEST(Bond, RestoredBondAdoptsTheBridgeModel) {
  const BridgeTable table =
      BridgeTable::read(UNSAT_SOURCE_DIR "/inputs/bridge_tables/exact_theta0.table").at_theta(0.0);
  BondParams tor = params();
  tor.liquid = make_liquid(0.0728, 0.0);
  tor.neck_ratio = 0.3;
  BondParams ex = tor;
  ex.exact = &table;
  const double R = 1e-3;
  BondHistory b = wetted(tor, R, R, 0.0);
  ASSERT_EQ(b.gap_exact, 0);
  ASSERT_EQ(b.h_rupture, rupture_gap_lian(b.volume, tor.liquid));
  BondStep st;
  follow_bond(b, BondGeometry{R, R, 1e-7}, ex, st);
  EXPECT_EQ(b.gap_exact, 1);
  EXPECT_EQ(b.h_rupture, exact_rupture_gap(ex, R, R, b.volume));
  EXPECT_EQ(st.solves, 1);  // a table read, not the toroidal line
  EXPECT_EQ(b.now().force_gorge, exact_bridge_of(BondGeometry{R, R, 1e-7}, b.volume, ex).force_gorge);
  follow_bond(b, BondGeometry{R, R, 2e-7}, tor, st);
  EXPECT_EQ(b.gap_exact, 0);
  EXPECT_EQ(b.h_rupture, rupture_gap_lian(b.volume, tor.liquid));
  EXPECT_NEAR(b.now().force_gorge, neck_from_volume(R, R, 2e-7, b.volume, tor.liquid).bridge.force_gorge,
              1e-12 * b.now().force_gorge);
  BondHistory big = b;
  big.volume = 3.0 * R * R * R;  // beyond the table's V/R2^3 <= 1.5
  try {
    follow_bond(big, BondGeometry{R, R, 0.0}, ex, st);
    FAIL() << "no error";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("does not cover the volume V/R2^3 = 3"), std::string::npos) << e.what();
  }
}

// young_laplace on: wetting a pair with a bridge smaller than the table's
// smallest volume at a gap beyond that volume's rupture gap leaves it dry
// (no exact bridge of less water reaches as far); the same bridge at contact
// stops with the table's message.
TEST(Bond, WettingBelowTheTableAtAGapLeavesThePairDry) {
  const BridgeTable table =
      BridgeTable::read(UNSAT_SOURCE_DIR "/inputs/bridge_tables/exact_theta0.table").at_theta(0.0);
  BondParams p = params();
  p.liquid = make_liquid(0.0728, 0.0);
  p.exact = &table;
  const double R = 1e-3, vmin = std::exp(table.lnv_axis().lo) * R * R * R;
  const double far = 1.2 * exact_rupture_gap(p, R, R, vmin);
  // neck ratios whose toroidal bridges hold less than the table's smallest
  // volume (1e-8 R^3) at that gap and at contact
  const double n_far = 0.0005, n_contact = 0.005;
  const Bridge thread = bridge_from_neck_ratio(R, R, far, n_far, p.liquid);
  ASSERT_TRUE(thread.exists());
  ASSERT_LT(thread.volume, vmin);
  BondHistory b;
  BondStep st;
  EXPECT_FALSE(wet_bond(b, BondGeometry{R, R, far}, n_far, p, st));
  EXPECT_EQ(b.state, BOND_NONE);
  ASSERT_LT(bridge_from_neck_ratio(R, R, 0.0, n_contact, p.liquid).volume, vmin);
  EXPECT_THROW(wet_bond(b, BondGeometry{R, R, 0.0}, n_contact, p, st), std::runtime_error);
}
