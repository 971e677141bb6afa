/* LIGGGHTS-Unsat -- the wet bond: its state and its state machine.
 *
 * Pure C++, no LIGGGHTS dependency (tested alone in tests/kernel).  A wet
 * bond is one pair of particles that holds (or is about to hold) a liquid
 * bridge.  Its state is a BondHistory, stored with the particle of the
 * smaller tag (the bond's owner, fix unsat/bonds); the LIGGGHTS adapter
 * (cohesion model capillary/unsat) finds the partner, computes the gap and
 * calls the functions below, which are the whole life of a bond:
 *
 *   wet_bond       [P] Sec. 2.2 step 1: the bridge of a wetting pass
 *   follow_bond    [P] Sec. 2.2 step 4, Fig. 3: constant volume, neck
 *                  re-solved by secant (between solves: the line through
 *                  the last two, unsat::BridgeLine, inside the bond's
 *                  adaptive window, record), rupture to the films
 *   form_from_films a new bridge from the particles' films at a new contact
 *   bond_force     [P] Sec. 2.2 step 3: gorge force (meniscus water) or the
 *                  boundary method [H74] (bulk water)
 *
 * Conventions: the owner is particle "a" (smaller tag), its partner "b".
 * The kernel's sphere 1 is the larger particle, ties broken by the owner
 * (owner_is_1 = R_a >= R_b), so the result never depends on which rank or
 * which atom index sees the bond.  SI units (m, m^3, Pa, N, rad).
 * Sources as in unsat_bridge.h; the choices are in docs/model.md.
 * GPL-2.0-or-later, like LIGGGHTS.
 */
#ifndef LIGGGHTS_UNSAT_BOND_H
#define LIGGGHTS_UNSAT_BOND_H

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>

#include "unsat_bridge.h"
#include "unsat_bridge_table.h"

namespace unsat {

/** Life of a bond. */
enum BondState : int { BOND_NONE = 0, BOND_BRIDGE = 1, BOND_PENDING = 2, BOND_SATURATED = 3 };

/** Water type of a wet bond after classification. */
enum WaterType : int { WATER_MENISCUS = 1, WATER_BULK = 2 };

/** Model parameters: read once (cohesion model capillary/unsat), validated
 *  once (validate_params), shared by the pair style and the fixes. */
struct BondParams {
  Liquid liquid;               // surface tension [N/m], contact angle [rad]
  double neck_ratio = 0.0;     // N = Y_b / R2 at wetting [-] (0: volume mode)
  double bridge_volume = 0.0;  // V at wetting [m^3] (0: neck-ratio mode)
  double formation_gap = 0.0;  // surface gap below which wetting forms a bridge [m]
  bool rupture_lian = true;    // rupture at Lian et al.'s gap [L93] eq. 24 (default) or the toroidal limit
  double resolve_gap = kDefaultResolveGap;  // window of the line [-]: fixed (resolve_tol 0) or starting, x neck
  double resolve_tol = kDefaultResolveTol;  // accuracy the adaptive window keeps [-] (0: fixed window)
  bool bulk = true;            // classify bulk water (off: all meniscus)
  int max_bonds = 32;          // wet bonds a particle may hold [-]
  double range_factor = 1.0;   // bond range: a bridge ruptures at the latest at
                               // (range_factor - 1) (R1 + R2) / kRangeMargin [-]
  const BridgeTable *exact = nullptr;  // young_laplace on: the exact bridges (a table at theta);
                                       // nullptr: the toroidal bridge of unsat_bridge.h
};

/** Bond range / largest rupture gap [-]: the margin between the gap at
 *  which every bridge has ruptured and the range the partners are kept at. */
constexpr double kRangeMargin = 1.05;

/** Adaptive window of the line (resolve_tol > 0).  A line through solves
 *  at hp and h0 errs at h by about c |h - h0| |h - hp|, c = |Q''| / 2
 *  (BridgeLine).  At each exact solve at h, c is estimated twice: from the
 *  three solves hp, h0, h (unsat::line_curvature) and from the old line's
 *  error there, e / (|h - h0| |h - hp|); the larger stands.  The new line
 *  (spacing d = |h - h0|) then keeps kWindowSafety tol out to the window r
 *  with c r (r + d) = kWindowSafety tol.  The window grows at most by
 *  kWindowGrow per solve and is never wider than kWindowMaxNeck neck radii
 *  (so that a change of state -- saturation, the toroidal limit -- is found
 *  within that). */
constexpr double kWindowSafety = 0.5;
constexpr double kWindowGrow = 2.0;
constexpr double kWindowMaxNeck = 1e-2;

/** The window r [m] at which a line of spacing d [m] errs by target, for
 *  the error constant c (error / m^2), as above; c = 0: unbounded. */
inline double window_for(double c, double d, double target) {
  if (!(c > 0.0)) return std::numeric_limits<double>::infinity();
  const double q = target / c;  // r (r + d) = q
  return 2.0 * q / (d + std::sqrt(d * d + 4.0 * q));
}

/** An empty string if p is valid, else the message naming the keyword and
 *  what it expects (the adapter passes it to LIGGGHTS' error->all). */
inline std::string validate_params(const BondParams &p, double theta_deg) {
  char msg[320];
  auto bad = [&](const char *key, const char *expected, double got) {
    snprintf(msg, sizeof msg, "%s expects %s, got %g", key, expected, got);
    return std::string(msg);
  };
  if (!(p.liquid.gamma > 0.0))
    return bad("unsatSurfaceTension", "a surface tension > 0 in N/m (water at 20 C: 0.0728)", p.liquid.gamma);
  if (!(theta_deg >= 0.0 && theta_deg < 90.0))
    return bad("unsatContactAngle", "a contact angle in degrees, 0 <= theta < 90", theta_deg);
  if ((p.neck_ratio != 0.0) == (p.bridge_volume != 0.0))
    return "define exactly one of fix property/global unsatNeckRatio (neck radius / smaller radius, 0 < N < 1) "
           "or unsatBridgeVolume (water volume per bridge, m^3)";
  if (p.neck_ratio != 0.0 && !(p.neck_ratio > 0.0 && p.neck_ratio < 1.0))
    return bad("unsatNeckRatio", "a neck ratio N with 0 < N < 1", p.neck_ratio);
  if (p.bridge_volume != 0.0 && !(p.bridge_volume > 0.0))
    return bad("unsatBridgeVolume", "a bridge water volume > 0 in m^3", p.bridge_volume);
  if (!(p.formation_gap >= 0.0)) return bad("unsatFormationGap", "a surface gap >= 0 in m", p.formation_gap);
  if (!(p.resolve_gap >= 0.0 && p.resolve_gap <= 1e-2))
    return bad("resolve_gap", "a gap change per neck radius 0 <= g <= 0.01 (0: solve every step)", p.resolve_gap);
  if (!(p.resolve_tol >= 0.0 && p.resolve_tol <= 1e-2))
    return bad("resolve_tol", "a relative accuracy 0 <= t <= 0.01 (0: the fixed window resolve_gap)", p.resolve_tol);
  if (!(p.max_bonds >= 4 && p.max_bonds <= 1000))
    return bad("unsatMaxBondsPerParticle", "a whole number of wet bonds per particle from 4 to 1000", p.max_bonds);
  return std::string();
}

/** The state of one wet bond.  Trivially copyable and a whole number of
 *  doubles, so that it moves through LIGGGHTS' double buffers (exchange,
 *  restart) as its bytes. */
struct BondHistory {
  uint8_t state = BOND_NONE;      // BondState
  uint8_t type = WATER_MENISCUS;  // WaterType of the last classification
  uint8_t on_line = 0;     // 1: the bridge this step is the line's at h_now; 0: the last exact one, line.b0
  uint8_t line_ok = 0;     // 1: the line may stand in for a solve
  uint8_t owner_is_1 = 1;  // the owner is the kernel's sphere 1
  uint8_t gap_exact = 0;   // 1: h_rupture is the table's (young_laplace on); 0: Lian's
  uint8_t fresh = 0;       // 1: made in this pass, before the bonds are advanced (not advanced in it)
  int64_t pstep = 0;       // step at which a pending bond was marked
  double volume = 0.0;     // bridge water [m^3], constant from formation to rupture
  double h_rupture = 0.0;  // rupture gap [m] (V and radii are constant): Lian et al.'s (1 + theta/2) V^(1/3)
                           // [L93] eq. 24, or with young_laplace on the table's (gap_exact)
  double reach = 0.0;      // window of the line: it stands in while |h - line.h0| <= reach [m]
  double piece_lo = 0.0, piece_hi = 0.0;  // the piece of gaps [m] of the last exact bridge (bridge_piece):
                                          // the line stands in only inside it
  double h_now = 0.0;      // the gap of the last step, if it followed the line [m]
  BridgeLine line;         // the line through the last exact solve(s); line.b0 is the last exact bridge
  /** The bridge this step (sphere 1: the larger; ties: the owner), made
   *  when it is read rather than stored: on the line its value at h_now
   *  (bridge_on_line, the same evaluation a stored copy would hold), else
   *  the last exact bridge; of the bond's volume, saturated (reason
   *  VolumeTooLarge) in that state. */
  Bridge now() const {
    Bridge n = on_line ? bridge_on_line(line, h_now, volume) : line.bridge0(volume);
    if (state == BOND_SATURATED) n.reason = NoBridge::VolumeTooLarge;
    return n;
  }
  double alpha_a(const Bridge &n) const { return owner_is_1 ? n.alpha1 : n.alpha2; }  // on the owner [rad]
  double alpha_b(const Bridge &n) const { return owner_is_1 ? n.alpha2 : n.alpha1; }  // on the partner [rad]
  static double f_boundary(const Bridge &n) { return 0.5 * (n.force_boundary1 + n.force_boundary2); }  // [H74], mean [N]
  double alpha_a() const { return alpha_a(now()); }
  double alpha_b() const { return alpha_b(now()); }
  double f_boundary() const { return f_boundary(now()); }
  bool wet() const { return state == BOND_BRIDGE || state == BOND_SATURATED; }
};

/** A bond as stored with its owner: the partner's tag and the state. */
struct Bond {
  int64_t partner = 0;
  BondHistory h;
};
static_assert(std::is_trivially_copyable<Bond>::value, "a Bond is copied as bytes");
static_assert(sizeof(Bond) % sizeof(double) == 0, "a Bond packs into whole doubles");
constexpr int kBondDoubles = static_cast<int>(sizeof(Bond) / sizeof(double));
// the store's size per bond (docs/performance.md, "Memory"): three cache lines
static_assert(sizeof(Bond) == 192, "a Bond is 192 bytes: partner, flags, pstep, 7 doubles, a 15-double line");

/** The geometry of one bond this step: radii of owner and partner [m],
 *  surface gap [m]. */
struct BondGeometry {
  double Ra, Rb, h;
  bool owner_is_1() const { return Ra >= Rb; }
  double R1() const { return owner_is_1() ? Ra : Rb; }
  double R2() const { return owner_is_1() ? Rb : Ra; }
};

/** What one step did to a bond, for the adapter and the tallies. */
struct BondStep {
  int solves = 0, iterations = 0;  // exact neck solves and their volume evaluations
  bool on_line = false;            // followed the line, no solve
  bool ruptured = false, formed = false;
  double water_a = 0.0, water_b = 0.0;  // water given to (+) or taken from (-) the films [m^3]
};

/** The exact bridge of volume V [m^3] at this geometry, from the table
 *  (young_laplace on), as a Bridge: its gorge and both boundary forces are
 *  the one exact force (docs/model.md Sec. 9); Ra is the meridian's radius
 *  of curvature at the neck, from the Young-Laplace equation there,
 *  s = gamma (1/Ra - 1/Y) (docs/model.md Sec. 9, "Between table reads"), the scale of the
 *  suction in bridge_error as for the toroid; past the table's rupture gap
 *  the reason is GapTooLarge.  The caller has checked that the table holds
 *  the radii and the volume (exact_rupture_gap, when the bridge got its
 *  water: both stay constant). */
inline Bridge exact_bridge_of(const BondGeometry &g, double V, const BondParams &p) {
  const ExactBridgeSI e = exact_bridge(*p.exact, g.R1(), g.R2(), g.h, V, p.liquid.gamma);
  Bridge br;
  br.volume = V;
  if (!e.exists) {
    br.reason = NoBridge::GapTooLarge;
    return br;
  }
  br.reason = NoBridge::None;
  br.neck = e.neck;
  br.Ra = 1.0 / std::fabs(e.suction / p.liquid.gamma + 1.0 / e.neck);  // [m]; a flat meridian: infinity
  br.alpha1 = e.alpha1;
  br.alpha2 = e.alpha2;
  br.suction = e.suction;
  br.force_gorge = br.force_boundary1 = br.force_boundary2 = e.force;
  return br;
}

/** The exact rupture gap [m] of volume V between radii R1 >= R2
 *  (young_laplace on).  Throws, naming the table and the value, if the
 *  table does not hold the radii and the volume (check_covers): taken when
 *  a bridge gets its water, it is where the coverage of that bridge is
 *  checked (volume and radii stay constant). */
inline double exact_rupture_gap(const BondParams &p, double R1, double R2, double V) {
  check_covers(*p.exact, R1, R2, V);
  return exact_bridge(*p.exact, R1, R2, std::numeric_limits<double>::infinity(), V, p.liquid.gamma).rupture_gap;
}

/** The largest volume [m^3] whose exact bridge ruptures before gap hcap
 *  [m] (young_laplace on; the rupture gap grows with the volume): bisection
 *  in ln V over the table's volumes (to 1e-12 in ln V). */
inline double exact_volume_for_rupture(const BondParams &p, double R1, double R2, double hcap) {
  const double r3 = R2 * R2 * R2;
  double lo = p.exact->lnv_axis().lo, hi = p.exact->lnv_axis().hi;
  if (exact_rupture_gap(p, R1, R2, std::exp(hi) * r3) <= hcap) return std::exp(hi) * r3;
  if (exact_rupture_gap(p, R1, R2, std::exp(lo) * r3) > hcap) return 0.0;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (exact_rupture_gap(p, R1, R2, std::exp(mid) * r3) <= hcap ? lo : hi) = mid;
  }
  return std::exp(lo) * r3;
}

/** The gaps [m] lo <= h < hi over which the bridge of a bond is one smooth
 *  function of the gap, the piece a line may span: a side of contact for
 *  the toroid; with young_laplace on a cell of the table
 *  (BridgeTable::piece), where smooth is false in the cells at rupture and
 *  next to contact (no line there: a read every step). */
inline GapPiece bridge_piece(const BondGeometry &g, double V, double h_exact, const BondParams &p) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!p.exact) return g.h < 0.0 ? GapPiece{-inf, 0.0, true} : GapPiece{0.0, inf, true};
  const double R2 = g.R2();
  const GapPiece c = p.exact->piece(V / (R2 * R2 * R2), h_exact / R2, g.h / R2);
  return GapPiece{c.lo * R2, c.hi * R2, c.smooth};
}

/** Gap h [m] in the bond's piece (that of its last exact bridge). */
inline bool in_piece(const BondHistory &b, double h) { return h >= b.piece_lo && h < b.piece_hi; }

namespace detail {

inline Bridge solve_counted(const BondGeometry &g, double V, double y_guess, const Liquid &L, BondStep &st) {
  const NeckSolve ns = neck_from_volume(g.R1(), g.R2(), g.h, V, L, y_guess);
  st.solves += 1;
  st.iterations += ns.iterations;
  return ns.bridge;
}

/** Store an exact bridge in the bond (a bridge on the line is stored by
 *  follow_bond itself).  It renews the line, through the previous solve if
 *  the bond kept its state
 *  in the same piece of gaps (bridge_piece: a side of contact, or a cell
 *  of the table with young_laplace on), else from a flat start, and the window:
 *  fixed, resolve_gap necks (resolve_tol 0; the line is used only if both
 *  solves lie within 4 windows), or adapted to the curvature and the error
 *  of the old line at this gap (kWindowSafety, kWindowGrow, kWindowMaxNeck);
 *  in a piece that is not smooth, no line. */
inline void record(BondHistory &b, const Bridge &br, int entry_state, const BondGeometry &g, const BondParams &p) {
  b.on_line = 0;  // the bridge of this step is br: line.b0 below
  b.owner_is_1 = g.owner_is_1() ? 1 : 0;
  b.pstep = 0;
  if (!(p.resolve_gap > 0.0)) {  // no line: a solve every step, from the last neck (follow_bond)
    b.line.b0 = BridgePoint::of(br);
    return;
  }
  const double y0 = b.line.b0.neck, h0 = b.line.h0;
  const bool along = y0 > 0.0 && b.state == entry_state && g.h != h0 && in_piece(b, g.h);
  const GapPiece piece = bridge_piece(g, b.volume, b.h_rupture, p);
  b.piece_lo = piece.lo;
  b.piece_hi = piece.hi;
  if (!along) {
    b.line = BridgeLine::at(g.h, br);
    b.line_ok = 0;
    b.reach = p.resolve_gap * br.neck;  // a new start: the window grows again from resolve_gap
    return;
  }
  const BridgeLine nw = bridge_line(h0, b.line.b0, g.h, br);
  if (!(p.resolve_tol > 0.0)) {
    b.reach = p.resolve_gap * br.neck;
    b.line_ok = line_reaches(g.h, h0, 4.0 * b.reach) ? 1 : 0;
  } else {
    if (b.line_ok) {  // an old line through two solves: its curvature and its error here
      const double d = std::fabs(g.h - h0), dp = std::fabs(g.h - b.line.hp);
      const double e = bridge_error(bridge_on_line(b.line, g.h, b.volume), br, p.liquid);
      const double c = std::fmax(line_curvature(b.line, nw, p.liquid), e / (d * std::fmax(dp, 1e-3 * d)));
      // a solve back near the old line's first one (a vibration) sees the
      // curvature over a span of dp only: both estimates lose it, so the
      // window may shrink but not grow
      const double grow = dp >= 0.5 * std::fabs(h0 - b.line.hp) ? kWindowGrow : 1.0;
      b.reach = std::fmin(std::fmin(window_for(c, d, kWindowSafety * p.resolve_tol), grow * b.reach),
                          kWindowMaxNeck * br.neck);
    }
    b.line_ok = 1;
  }
  if (!piece.smooth) b.line_ok = 0;
  b.line = nw;
}

/** Existence after a solve or the line: bridge, saturated, or none. */
inline int state_of(const Bridge &br) {
  if (br.exists()) return BOND_BRIDGE;
  if (br.reason == NoBridge::VolumeTooLarge && br.neck > 0.0) return BOND_SATURATED;
  return BOND_NONE;
}

}  // namespace detail

/** The largest gap a bond may reach before it ruptures at the bond range
 *  (the safety net behind the physical rupture rule) [m]. */
inline double range_gap(const BondGeometry &g, const BondParams &p) {
  return (p.range_factor - 1.0) * (g.Ra + g.Rb) / kRangeMargin;
}

/** young_laplace on: a volume V [m^3] below the table's smallest at a gap
 *  beyond that volume's rupture gap, where no exact bridge of V can exist
 *  (the rupture gap grows with the volume, [L93] eq. 24): a thin thread
 *  that wetting by neck ratio makes at a gap near the formation gap, left
 *  unwetted instead of stopping the run for want of a table that holds it. */
inline bool beyond_smallest_exact(const BondGeometry &g, double V, const BondParams &p) {
  const double R2 = g.R2(), vmin = std::exp(p.exact->lnv_axis().lo) * R2 * R2 * R2;
  if (!(V < vmin) || !p.exact->p_axis().covers(BridgeTable::p_of_q(R2 / g.R1()))) return false;
  return g.h > exact_rupture_gap(p, g.R1(), R2, vmin);
}

/** [P] Sec. 2.2 step 1: wet a pair at gap g.h (<= the formation gap): the
 *  bridge whose neck is N R2 (neck_ratio N) or whose volume is the given
 *  one.  Returns false (b untouched) if no bridge exists there, or if the
 *  bridge would already be past its rupture gap (rupture_lian: h > Lian's
 *  (1 + theta/2) V^(1/3), [L93] eq. 24; young_laplace on: the table's,
 *  beyond_smallest_exact for a volume below the table) -- a thin thread
 *  that the model's own rupture rule breaks at the next step
 *  (docs/model.md Sec. 5, "Negative suctions"). */
inline bool wet_bond(BondHistory &b, const BondGeometry &g, double N, const BondParams &p, BondStep &st) {
  Bridge br = p.neck_ratio > 0.0 ? bridge_from_neck_ratio(g.R1(), g.R2(), g.h, N, p.liquid)
                                 : detail::solve_counted(g, p.bridge_volume, 0.0, p.liquid, st);
  if (!br.exists()) return false;
  double h_exact = 0.0;
  if (p.exact) {  // the same water (N defines it through the toroid), the exact bridge of it
    if (beyond_smallest_exact(g, br.volume, p)) return false;
    h_exact = exact_rupture_gap(p, g.R1(), g.R2(), br.volume);  // throws, naming the table and the value
    br = exact_bridge_of(g, br.volume, p);
    if (!br.exists()) return false;
  } else if (p.rupture_lian && g.h > rupture_gap_lian(br.volume, p.liquid)) {
    return false;
  }
  b = BondHistory();
  b.volume = br.volume;
  b.h_rupture = p.exact ? h_exact : rupture_gap_lian(b.volume, p.liquid);
  b.gap_exact = p.exact ? 1 : 0;
  b.fresh = 1;
  detail::record(b, br, BOND_NONE, g, p);
  b.state = BOND_BRIDGE;
  return true;
}

/** Water of a ruptured bridge to the films, in proportion to the particles'
 *  surface areas R^2 (docs/model.md, "Rupture"). */
inline void rupture_to_films(BondHistory &b, const BondGeometry &g, BondStep &st) {
  const double ra2 = g.Ra * g.Ra, rb2 = g.Rb * g.Rb;
  st.water_a = b.volume * ra2 / (ra2 + rb2);
  st.water_b = b.volume - st.water_a;
  st.ruptured = true;
  b = BondHistory();
}

/** The bond's model changed under it (a restart continued with the other
 *  bridge model): the exact rupture gap taken from the table (it throws if
 *  the table does not hold the bridge, naming the table and the value), or
 *  dropped; the line starts again from the next solve. */
inline void adopt_model(BondHistory &b, const BondGeometry &g, const BondParams &p) {
  if ((p.exact != nullptr) == (b.gap_exact != 0)) return;
  b.h_rupture = p.exact ? exact_rupture_gap(p, g.R1(), g.R2(), b.volume) : rupture_gap_lian(b.volume, p.liquid);
  b.gap_exact = p.exact ? 1 : 0;
  const Bridge last = b.now();
  b.line = BridgeLine();  // at gap 0 with no slopes: not along it (the piece below is empty)
  b.line.b0 = BridgePoint::of(last);  // the bridge of the last step stays readable, and the next solve starts from its neck
  b.on_line = 0;
  b.line_ok = 0;
  b.piece_lo = b.piece_hi = 0.0;
}

/** [P] Sec. 2.2 step 4 / Fig. 3: a wet bond at its new gap, at constant
 *  volume.  The bridge breaks beyond Lian's gap (rupture_lian), where no
 *  neck gives its volume (the toroidal limit), or beyond the table's
 *  rupture gap (young_laplace on), and at the latest at the bond range; its
 *  water then goes to the films (st.water_a, water_b).  Between exact
 *  bridges -- neck solves, or table reads with young_laplace on -- the bond
 *  follows the line through the last two within its window (record). */
inline void follow_bond(BondHistory &b, const BondGeometry &g, const BondParams &p, BondStep &st) {
  adopt_model(b, g, p);
  // (range_gap >= 0: a bond in contact, most of them, skips its division)
  const bool intact = !((p.exact || p.rupture_lian) && g.h > b.h_rupture) && !(g.h > 0.0 && g.h > range_gap(g, p));
  if (intact && b.line_ok && std::fabs(g.h - b.line.h0) <= b.reach && in_piece(b, g.h)) {
    // on the line (the common case): same state, same owner convention;
    // the bridge itself is evaluated where it is read (BondHistory::now)
    b.h_now = g.h;
    b.on_line = 1;
    st.on_line = true;
    return;
  }
  const int entry = b.state;
  Bridge br;  // "no bridge" unless solved below
  if (intact && p.exact) {
    br = exact_bridge_of(g, b.volume, p);
    st.solves += 1;  // a table read stands in for the neck solve
  } else if (intact) {
    // warm start: the line's neck at h (the last two solves), else the last neck
    const double y0 = b.line.b0.neck, yl = y0 + (g.h - b.line.h0) * b.line.d_neck;
    br = detail::solve_counted(g, b.volume, y0 > 0.0 && yl > 0.0 ? yl : b.now().neck, p.liquid, st);
  }
  const int s = detail::state_of(br);
  if (s == BOND_NONE) {
    rupture_to_films(b, g, st);
    return;
  }
  b.state = static_cast<uint8_t>(s);
  detail::record(b, br, entry, g, p);
}

/** The particles' films at the start of the pass [m^3] and the number of
 *  pending bonds marked on each at the step the bond was marked. */
struct Films {
  double w_a, w_b;
  double n_a, n_b;
};

/** A pending bond (marked at a new contact in the previous step) forms from
 *  the films: each particle gives an equal share of its film to each bond
 *  marked on it then, capped so that the bridge ruptures inside the bond
 *  range (docs/model.md, "New bridges").  No bridge possible: the bond is
 *  dropped and the water stays on the particles. */
inline void form_from_films(BondHistory &b, const BondGeometry &g, const Films &f, const BondParams &p,
                            BondStep &st) {
  double take_a = f.w_a / f.n_a, take_b = f.w_b / f.n_b;
  double V = take_a + take_b;
  const double hcap = range_gap(g, p);  // rupture must come before this gap
  const double vcap = p.exact          ? exact_volume_for_rupture(p, g.R1(), g.R2(), hcap)
                      : p.rupture_lian ? std::pow(hcap / (1.0 + 0.5 * p.liquid.theta), 3)
                                       : min_volume_at_gap(g.R1(), g.R2(), hcap, p.liquid);
  if (V > vcap) {
    const double s = vcap / V;
    take_a *= s;
    take_b *= s;
    V = take_a + take_b;
  }
  b = BondHistory();
  if (!(V > 0.0)) return;
  const double h_exact = p.exact ? exact_rupture_gap(p, g.R1(), g.R2(), V) : 0.0;  // throws, naming the table
  const Bridge nb = p.exact ? exact_bridge_of(g, V, p) : detail::solve_counted(g, V, 0.0, p.liquid, st);
  const int s = detail::state_of(nb);
  if (s == BOND_NONE) return;
  st.water_a = -take_a;
  st.water_b = -take_b;
  st.formed = true;
  b.volume = V;
  b.h_rupture = p.exact ? h_exact : rupture_gap_lian(V, p.liquid);
  b.gap_exact = p.exact ? 1 : 0;
  detail::record(b, nb, BOND_NONE, g, p);
  b.state = static_cast<uint8_t>(s);
}

/** [P] Sec. 2.2 step 3: the capillary force of a wet bond, attractive [N]:
 *  the gorge force for meniscus water, the boundary method [H74] (mean of
 *  the two contact lines, floored at zero: unsat::bulk_water_force) for
 *  bulk water. */
inline double bond_force(double f_gorge, double f_boundary, bool bulk) {
  return bulk ? bulk_water_force(f_boundary) : f_gorge;
}
inline double bond_force(const BondHistory &b, bool bulk) {
  const Bridge n = b.now();
  return bond_force(n.force_gorge, BondHistory::f_boundary(n), bulk);
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_BOND_H
