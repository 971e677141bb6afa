/* LIGGGHTS-Unsat -- tables of exact (Young-Laplace) liquid bridges: reading
 * and interpolation.  Pure C++ (no LIGGGHTS); GPL-2.0-or-later.
 *
 * A table is made offline by `unsatpost bridge-table` (the solver
 * unsatpost.young_laplace; format in post/unsatpost/bridge_table.py and
 * docs/model.md Sec. 9).  It is dimensionless: lengths in R2 (the smaller
 * radius), forces in gamma R2, suction in gamma / R2, angles in radians.
 * Axes: theta; p = sqrt(1 - q) with q = R2/R1 (nodes that crowd towards
 * equal spheres, where large bridges change fastest with q; every quantity
 * is even in p, a bridge being smooth in q through q = 1); ln(V/R2^3); and
 * one gap coordinate on each side of contact (where the lens of an overlap
 * makes the bridges' second derivatives jump): w in [0, 1] for separated
 * spheres, h = h_r x(w) with x = eps ((1 + 1/eps)^(1 - w^2) - 1) and
 * eps = kappa sqrt(V) / h_r (w = 0 at rupture, 1 at contact; nodes
 * regular in ln(1 + x / eps) between: unsatpost.young_laplace.gap_at), and
 * u in [0, 1] with h = u h_min(V) for overlapping ones,
 * h_min(V) = -a sqrt(V) / sqrt(1 + (a/b)^2 V).  The theta, p and lnV
 * axes are regular or at listed nodes (a 'nodes' header line: the shipped
 * table's lnV axis is regular with its last two intervals halved, where
 * large bridges change fastest, and its p axis has a node added at
 * q = 0.9816, halving the third interval).
 *
 * Interpolation: cubic Lagrange on the four nearest nodes of each axis,
 * quintic on the six nearest of the w axis (W_STENCIL; the stencil moved
 * inwards at the ends, except at p = 0, where it reaches
 * the nodes' mirror images f(-p) = f(p)), of quantities scaled by their
 * small-volume power of V so that they vary slowly along ln V
 * (h_r / V^(1/3) [L93 eq. 24]; suction V^(1/2), alpha V^(-1/4) and
 * neck V^(-1/4) [W00, the small-volume limit]; alpha1, on the larger
 * sphere, also over q: both contact circles lie near the neck, so
 * R1 alpha1 ~ R2 alpha2, and alpha1 itself changes by 2 p dp / q, 0.67 per
 * node at the shipped table's smallest q, where the cubic in p erred by
 * 1.5e-4), and of ln F for the force
 * (positive for every pendular bridge the table holds; it falls from
 * contact roughly as a power of 1 + h / sqrt(V) [W00 eq. 12], so its
 * logarithm is nearly linear in the w coordinate).  A run uses one contact
 * angle: at_theta() interpolates the theta axis once.
 */
#ifndef LIGGGHTS_UNSAT_BRIDGE_TABLE_H
#define LIGGGHTS_UNSAT_BRIDGE_TABLE_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "unsat_bridge.h"  // rad2deg: the one conversion

namespace unsat {

/** An axis: n nodes from lo to hi, regular (nodes empty; one node: lo = hi)
 *  or at the listed, rising values (a table's 'nodes NAME ...' line, at least 2). */
struct TableAxis {
  double lo = 0.0, hi = 0.0;
  int n = 0;
  std::vector<double> nodes;  // explicit node values, lo .. hi (empty: regular)
  TableAxis() = default;
  TableAxis(double lo_, double hi_, int n_) : lo(lo_), hi(hi_), n(n_) {}  // regular
  double node(int k) const { return !nodes.empty() ? nodes[k] : n == 1 ? lo : lo + k * (hi - lo) / (n - 1); }
  /** The node below x: node(k) <= x < node(k + 1), -1 below lo, n - 1 from hi up
   *  (n >= 2; regular: floor((x - lo) / dx)). */
  int cell(double x) const {
    if (nodes.empty()) return static_cast<int>(std::floor((x - lo) / ((hi - lo) / (n - 1))));
    return static_cast<int>(std::upper_bound(nodes.begin(), nodes.end(), x) - nodes.begin()) - 1;
  }
  /** Whether x lies on the axis (within a relative 1e-9 of its ends). */
  bool covers(double x) const {
    const double tol = 1e-9 * std::max(1.0, std::max(std::fabs(lo), std::fabs(hi)));
    return x >= lo - tol && x <= hi + tol;
  }
};

/** The nodes and weights of one axis' interpolation at x: Lagrange
 *  polynomials on the m = width nearest nodes (4, cubic, or 6, quintic; at
 *  most the axis' nodes), the stencil moved inwards at the axis' ends.
 *  With mirror, the axis' values are even about its first node (the p axis
 *  at q = 1): the stencil there reaches the nodes' images below it,
 *  node(-k) = node(k) at 2 lo - node(k). */
struct Stencil {
  static constexpr int MAXW = 6;
  int i0 = 0, m = 1;
  double w[MAXW] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  Stencil() = default;
  Stencil(const TableAxis &a, double x, bool mirror = false, int width = 4) {
    if (a.n == 1) return;  // a single node: its value
    m = std::min(width, a.n);
    i0 = std::min(std::max(a.cell(x) - (m / 2 - 1), mirror ? -(m / 2 - 1) : 0), a.n - m);
    if (m == 4 && a.nodes.empty()) {  // cubic on a regular axis: in the node spacing, t in [0, 3] inside the axis
      const double t = (x - a.lo) / ((a.hi - a.lo) / (a.n - 1)) - i0;
      w[0] = -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0;
      w[1] = t * (t - 2.0) * (t - 3.0) / 2.0;
      w[2] = -t * (t - 1.0) * (t - 3.0) / 2.0;
      w[3] = t * (t - 1.0) * (t - 2.0) / 6.0;
      return;
    }
    double xs[MAXW];
    for (int e = 0; e < m; ++e) xs[e] = i0 + e < 0 ? 2.0 * a.lo - a.node(-(i0 + e)) : a.node(i0 + e);
    for (int e = 0; e < m; ++e) {
      double l = 1.0;
      for (int f = 0; f < m; ++f)
        if (f != e) l *= (x - xs[f]) / (xs[e] - xs[f]);
      w[e] = l;
    }
  }
  /** The node of the stencil's e-th weight (a mirrored image is its node). */
  int node(int e) const { return std::abs(i0 + e); }
};

/** The cell of x on axis a over which Stencil(a, x, false, width) is one
 *  polynomial: [node k, node k + 1] inside the axis, the first and the last
 *  m/2 + 1 nodes' span at its ends (where the stencil stays clamped); edge:
 *  the cell touches an end of the axis. */
struct AxisCell {
  double lo, hi;
  bool at_lo, at_hi;
};
inline AxisCell stencil_cell(const TableAxis &a, double x, int width = 4) {
  const int m = std::min(width, a.n), half = m / 2 - 1;
  if (a.n <= m) return AxisCell{a.lo, a.hi, true, true};
  const int k = a.cell(x);
  const int i0 = std::min(std::max(k - half, 0), a.n - m);
  const int klo = i0 == 0 ? 0 : i0 == a.n - m ? a.n - m + half : k;
  const int khi = i0 == 0 ? half + 1 : i0 == a.n - m ? a.n - 1 : k + 1;
  return AxisCell{a.node(klo), a.node(khi), klo == 0, khi == a.n - 1};
}

/** Where a table's bridge of one volume is one smooth function of the gap
 *  (dimensionless, as the table): gaps lo <= h < hi.  smooth is false in the
 *  w axis' end cell at rupture (w = 0), where every quantity varies as
 *  sqrt(h_r - h); next to contact the w map is linear in the gap. */
struct GapPiece {
  double lo, hi;
  bool smooth;
};

/** An exact bridge read from a table (dimensionless, as the table). */
struct TableBridge {
  bool exists = false;     // false: past the rupture gap
  double force = 0.0;      // attractive axial force / (gamma R2): the same at the neck and the contact lines
  double suction = 0.0;    // (p_gas - p_liquid) R2 / gamma
  double alpha1 = 0.0;     // half-filling angle on the larger sphere [rad]
  double alpha2 = 0.0;     // half-filling angle on the smaller sphere [rad]
  double neck = 0.0;       // narrowest section's radius / R2
  double rupture_gap = 0.0;  // h_r / R2 for this volume
  bool clamped = false;    // the gap was below h_min(V) and read there
};

class BridgeTable {
 public:
  enum Field { FORCE, SUCTION, ALPHA1, ALPHA2, NECK, NFIELD };
  /** Nodes of the w axis' stencil: quintic in w (separated spheres).  Near
   *  contact a small bridge changes over gaps of about sqrt(V) [W00], and the
   *  cubic in w erred there by up to 1.1e-4 in force and suction at the
   *  table's smallest volumes and radius ratios (V/R2^3 1.2e-8, q 0.3; the
   *  quintic on the same nodes, 8e-6: docs/model.md Sec. 9).  The other axes
   *  are cubic. */
  static constexpr int W_STENCIL = 6;

  /** Read a table; throws std::runtime_error naming the file and the problem. */
  static BridgeTable read(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open the bridge table");
    BridgeTable t;
    t.path_ = path;
    std::string line;
    int lineno = 0;
    bool magic = false, fields = false, end = false, hmin = false, wmap = false;
    bool have[5] = {false, false, false, false, false};
    while (std::getline(in, line)) {
      ++lineno;
      if (lineno == 1) {
        magic = line == "unsat-bridge-table 3";
        if (line == "unsat-bridge-table 1" || line == "unsat-bridge-table 2")
          throw std::runtime_error(path + ":1: a version " + line.substr(19) + " bridge table (" +
                                   (line.back() == '1' ? "nodes regular in q" : "the gap map h = h_r (1 - w^2)^2") +
                                   "): make it again with 'unsatpost bridge-table' (unsat-bridge-table 3)");
        if (!magic) throw std::runtime_error(path + ":1: not a bridge table (expected 'unsat-bridge-table 3')");
        continue;
      }
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      std::string key;
      ss >> key;
      if (key == "end_header") {
        end = true;
        break;
      } else if (key == "axis") {
        std::string name;
        TableAxis a;
        if (!(ss >> name >> a.lo >> a.hi >> a.n) || a.n < 1 || !(a.hi >= a.lo))
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'axis NAME LO HI N', got '" + line + "'");
        const char *names[5] = {"theta", "p", "lnV", "w", "u"};
        int k = 0;
        while (k < 5 && name != names[k]) ++k;
        if (k == 5) throw std::runtime_error(path + ":" + std::to_string(lineno) + ": unknown axis '" + name + "'");
        (k == 0 ? t.theta_ : k == 1 ? t.p_ : k == 2 ? t.lnv_ : k == 3 ? t.w_ : t.u_) = a;
        have[k] = true;
      } else if (key == "nodes") {  // an axis at listed values: 'nodes NAME x0 x1 ...', rising (theta, p, lnV)
        std::string name;
        TableAxis a;
        double x;
        ss >> name;
        while (ss >> x) a.nodes.push_back(x);
        const char *names[3] = {"theta", "p", "lnV"};
        int k = 0;
        while (k < 3 && name != names[k]) ++k;
        bool rising = a.nodes.size() >= 2 && ss.eof();
        for (size_t i = 1; rising && i < a.nodes.size(); ++i) rising = a.nodes[i] > a.nodes[i - 1];
        if (k == 3 || !rising)
          throw std::runtime_error(path + ":" + std::to_string(lineno) +
                                   ": expected 'nodes NAME x0 x1 ...' with NAME theta, p or lnV and at least 2 rising values, got '" + line + "'");
        a.n = static_cast<int>(a.nodes.size());
        a.lo = a.nodes.front();
        a.hi = a.nodes.back();
        (k == 0 ? t.theta_ : k == 1 ? t.p_ : t.lnv_) = a;
        have[k] = true;
      } else if (key == "h_min") {
        if (!(ss >> t.a_ >> t.b_) || !(t.a_ > 0.0) || !(t.b_ > 0.0))
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'h_min A B' with A, B > 0, got '" + line + "'");
        hmin = true;
      } else if (key == "w_map") {
        if (!(ss >> t.kappa_) || !(t.kappa_ > 0.0))
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'w_map KAPPA' with KAPPA > 0, got '" + line + "'");
        wmap = true;
      } else if (key == "fields") {
        fields = line == "fields force suction alpha1 alpha2 neck";
        if (!fields)
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'fields force suction alpha1 alpha2 neck'");
      } else {
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": unexpected header line '" + line + "'");
      }
    }
    if (!end || !fields || !hmin || !wmap || !have[0] || !have[1] || !have[2] || !have[3] || !have[4])
      throw std::runtime_error(path + ": incomplete header (axis theta, p, lnV, w, u, h_min, w_map, fields, end_header)");
    if (!(t.p_.lo >= 0.0 && t.p_.hi < 1.0))
      throw std::runtime_error(path + ": the p axis (p = sqrt(1 - R2/R1)) must lie in [0, 1)");
    for (const TableAxis *a : {&t.p_, &t.lnv_, &t.theta_})
      if (a->n > 1 && a->n < 4) throw std::runtime_error(path + ": an axis needs 1 or at least 4 nodes");
    if (t.w_.n < 4 || t.w_.lo != 0.0 || t.w_.hi != 1.0 || t.u_.n < 4 || t.u_.lo != 0.0 || t.u_.hi != 1.0 || t.lnv_.n < 4)
      throw std::runtime_error(path + ": the lnV, w and u axes need at least 4 nodes, w and u from 0 to 1");
    const size_t nhr = static_cast<size_t>(t.theta_.n) * t.p_.n * t.lnv_.n;
    t.hr_.resize(nhr);
    t.val_.resize(nhr * t.rows() * NFIELD);
    in.read(reinterpret_cast<char *>(t.hr_.data()), static_cast<std::streamsize>(nhr * sizeof(double)));
    in.read(reinterpret_cast<char *>(t.val_.data()), static_cast<std::streamsize>(t.val_.size() * sizeof(double)));
    if (!in || in.peek() != std::char_traits<char>::eof())
      throw std::runtime_error(path + ": the data do not match the header's axes (" + std::to_string(nhr * (1 + t.rows() * NFIELD)) +
                               " numbers expected)");
    for (double v : t.hr_)
      if (!std::isfinite(v)) throw std::runtime_error(path + ": a rupture gap is not finite");
    for (double v : t.val_)
      if (!std::isfinite(v)) throw std::runtime_error(path + ": a bridge value is not finite");
    t.scale_in();
    return t;
  }

  const std::string &path() const { return path_; }
  const TableAxis &theta_axis() const { return theta_; }
  const TableAxis &p_axis() const { return p_; }
  /** The radius ratios q = R2/R1 the table holds, lo to hi. */
  double q_lo() const { return 1.0 - p_.hi * p_.hi; }
  double q_hi() const { return 1.0 - p_.lo * p_.lo; }
  /** The p coordinate of a radius ratio q = R2/R1. */
  static double p_of_q(double q) { return std::sqrt(std::max(0.0, 1.0 - q)); }
  const TableAxis &lnv_axis() const { return lnv_; }

  /** The table at one contact angle [rad] (cubic in theta); throws when
   *  theta is outside the table's range. */
  BridgeTable at_theta(double theta) const {
    if (!theta_.covers(theta)) {
      char m[256];
      std::snprintf(m, sizeof m, ": does not cover the contact angle %.6g deg (the table has %.6g to %.6g deg)",
                    rad2deg(theta), rad2deg(theta_.lo), rad2deg(theta_.hi));
      throw std::runtime_error(path_ + m);
    }
    BridgeTable t(*this);
    t.theta_ = TableAxis{theta, theta, 1};
    const Stencil s(theta_, theta);
    const size_t nhr = static_cast<size_t>(p_.n) * lnv_.n, nval = nhr * rows() * NFIELD;
    t.hr_.assign(nhr, 0.0);
    t.val_.assign(nval, 0.0);
    for (int k = 0; k < s.m; ++k) {
      for (size_t i = 0; i < nhr; ++i) t.hr_[i] += s.w[k] * hr_[s.node(k) * nhr + i];
      for (size_t i = 0; i < nval; ++i) t.val_[i] += s.w[k] * val_[s.node(k) * nval + i];
    }
    return t;
  }

  /** The piece of gaps holding h (all in R2) for volume V/R2^3 whose
   *  rupture gap is h_r (TableBridge::rupture_gap), 0 <= ... < h_r: below
   *  h_min(V) the bridge is constant (read at h_min); the u and w cells
   *  (stencil_cell) map to gaps by h = u h_min(V) and h = h_r x(w) (gap_of_w). */
  GapPiece piece(double V, double h_r, double h) const {
    const double inf = std::numeric_limits<double>::infinity(), hm = h_min(V);
    if (h < hm) return GapPiece{-inf, hm, true};
    if (h < 0.0) {
      const AxisCell c = stencil_cell(u_, h / hm);
      return GapPiece{c.hi * hm, c.lo * hm, true};
    }
    const double e = eps(V, h_r);
    const AxisCell c = stencil_cell(w_, w_of_gap(h / h_r, e), W_STENCIL);
    return GapPiece{c.at_hi ? 0.0 : h_r * gap_of_w(c.hi, e), c.at_lo ? inf : h_r * gap_of_w(c.lo, e), !c.at_lo};
  }

  /** The w axis' map (unsatpost.young_laplace.gap_at): the gap over the
   *  rupture gap x = h / h_r = eps ((1 + 1/eps)^(1 - w^2) - 1) at
   *  crowding scale eps (eps()), and its inverse. */
  static double gap_of_w(double w, double eps) { return eps * std::expm1((1.0 - w * w) * std::log1p(1.0 / eps)); }
  static double w_of_gap(double x, double eps) {
    return std::sqrt(std::max(0.0, 1.0 - std::log1p(std::max(0.0, x) / eps) / std::log1p(1.0 / eps)));
  }
  /** The w map's crowding scale for volume V/R2^3 of rupture gap h_r/R2:
   *  eps = kappa sqrt(V) / h_r (the force falls from contact over gaps of
   *  about sqrt(V) [W00]). */
  double eps(double V, double h_r) const { return kappa_ * std::sqrt(V) / h_r; }

  /** h_min(V) [R2] of the table. */
  double h_min(double V) const { return -a_ * std::sqrt(V) / std::sqrt(1.0 + (a_ / b_) * (a_ / b_) * V); }

  /** Whether the table (at one theta) holds this radius ratio q = R2/R1 and volume V/R2^3. */
  bool covers(double q, double V) const { return p_.covers(p_of_q(q)) && V > 0.0 && lnv_.covers(std::log(V)); }

  /** The exact bridge of volume V/R2^3 at gap h/R2 between spheres of
   *  radius ratio q = R2/R1 (a table at one theta; the caller checks covers()). */
  TableBridge bridge(double q, double V, double h) const {
    TableBridge b;
    const double lnv = std::log(V), v3 = std::cbrt(V);
    const Stencil sq(p_, p_of_q(q), p_.lo == 0.0), sv(lnv_, lnv);
    double hr = 0.0;
    for (int a = 0; a < sq.m; ++a)
      for (int c = 0; c < sv.m; ++c) hr += sq.w[a] * sv.w[c] * hr_[sq.node(a) * lnv_.n + sv.node(c)];
    b.rupture_gap = hr * v3;
    if (h > b.rupture_gap) return b;  // ruptured
    // the side of contact: w rows (separated), or u rows after them (overlap)
    const double hm = h_min(V);
    if (h < hm) {
      h = hm;
      b.clamped = true;
    }
    const bool apart = h >= 0.0;
    const Stencil sw = apart ? Stencil(w_, w_of_gap(h / b.rupture_gap, eps(V, b.rupture_gap)), false, W_STENCIL) : Stencil(u_, h / hm);
    const int row0 = apart ? 0 : w_.n;
    double f[NFIELD] = {0, 0, 0, 0, 0};
    for (int a = 0; a < sq.m; ++a)
      for (int c = 0; c < sv.m; ++c) {
        const double wac = sq.w[a] * sv.w[c];
        const double *row = &val_[((static_cast<size_t>(sq.node(a)) * lnv_.n + sv.node(c)) * rows() + row0) * NFIELD];
        for (int e = 0; e < sw.m; ++e) {
          const double wt = wac * sw.w[e];
          const double *p = row + sw.node(e) * NFIELD;
          for (int k = 0; k < NFIELD; ++k) f[k] += wt * p[k];
        }
      }
    const double v4 = std::sqrt(std::sqrt(V));
    b.exists = true;
    b.force = std::exp(f[FORCE]);
    b.suction = f[SUCTION] / std::sqrt(V);
    b.alpha1 = f[ALPHA1] * v4 * q;
    b.alpha2 = f[ALPHA2] * v4;
    b.neck = f[NECK] * v4;
    return b;
  }

 private:
  /** Scale the stored quantities by their small-volume powers of V (header comment). */
  void scale_in() {
    const size_t nqv = static_cast<size_t>(theta_.n) * p_.n;
    for (size_t i = 0; i < nqv; ++i)
      for (int c = 0; c < lnv_.n; ++c) {
        const double V = std::exp(lnv_.node(c)), v4 = std::sqrt(std::sqrt(V));
        const double q = 1.0 - p_.node(static_cast<int>(i % p_.n)) * p_.node(static_cast<int>(i % p_.n));  // R2/R1
        hr_[i * lnv_.n + c] /= std::cbrt(V);
        double *row = &val_[(i * lnv_.n + c) * rows() * NFIELD];
        for (int e = 0; e < rows(); ++e) {
          double *p = row + e * NFIELD;
          if (!(p[FORCE] > 0.0))
            throw std::runtime_error(path_ + ": a bridge force is not positive (the table interpolates ln F)");
          p[FORCE] = std::log(p[FORCE]);
          p[SUCTION] *= std::sqrt(V);
          p[ALPHA1] /= v4 * q;
          p[ALPHA2] /= v4;
          p[NECK] /= v4;
        }
      }
  }

  int rows() const { return w_.n + u_.n; }  // gap nodes per (theta, q, V): w, then u

  TableAxis theta_, p_, lnv_, w_, u_;
  double a_ = 0.0, b_ = 0.0, kappa_ = 0.0;
  std::vector<double> hr_, val_;
  std::string path_;
};

/** An exact bridge in SI units (R1 >= R2; alpha1 on R1). */
struct ExactBridgeSI {
  bool exists = false;     // false: past the rupture gap
  double force = 0.0;        // attractive axial force [N]
  double suction = 0.0;      // [Pa]
  double alpha1 = 0.0, alpha2 = 0.0;  // half-filling angles [rad]
  double neck = 0.0;         // narrowest section's radius [m]
  double rupture_gap = 0.0;  // [m]
  bool clamped = false;      // the gap was below the table's h_min(V) and read there
};

/** Throws std::runtime_error naming the table and the value when the table
 *  (at one theta) does not hold radii R1 >= R2 [m] and volume V [m^3]. */
inline void check_covers(const BridgeTable &t, double R1, double R2, double V) {
  const double q = R2 / R1, Vs = V / (R2 * R2 * R2);
  char m[320];
  if (!t.p_axis().covers(BridgeTable::p_of_q(q))) {
    std::snprintf(m, sizeof m, ": does not cover the radius ratio R2/R1 = %.6g (the table has %.6g to %.6g)", q,
                  t.q_lo(), t.q_hi());
    throw std::runtime_error(t.path() + m);
  }
  if (!(Vs > 0.0) || !t.lnv_axis().covers(std::log(Vs))) {
    std::snprintf(m, sizeof m, ": does not cover the volume V/R2^3 = %.6g (the table has %.6g to %.6g)", Vs,
                  std::exp(t.lnv_axis().lo), std::exp(t.lnv_axis().hi));
    throw std::runtime_error(t.path() + m);
  }
}

/** The exact bridge of volume V [m^3] at gap h [m] between spheres of
 *  radii R1 >= R2 [m], surface tension gamma [N/m], from a table at one
 *  theta (check_covers() first). */
inline ExactBridgeSI exact_bridge(const BridgeTable &t, double R1, double R2, double h, double V, double gamma) {
  const TableBridge b = t.bridge(R2 / R1, V / (R2 * R2 * R2), h / R2);
  ExactBridgeSI e;
  e.exists = b.exists;
  e.rupture_gap = b.rupture_gap * R2;
  e.clamped = b.clamped;
  if (!b.exists) return e;
  e.force = b.force * gamma * R2;
  e.suction = b.suction * gamma / R2;
  e.alpha1 = b.alpha1;
  e.alpha2 = b.alpha2;
  e.neck = b.neck * R2;
  return e;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_BRIDGE_TABLE_H
