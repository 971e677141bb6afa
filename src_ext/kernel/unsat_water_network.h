/* LIGGGHTS-Unsat -- bulk / meniscus classification of wet bonds.
 *
 * Pure functions, no LIGGGHTS dependency (tested in tests/kernel).
 *
 * [P] Sec. 2.2 step 2: three particles A, B, C with wet bonds AB, AC, BC
 * whose water overlaps form a triangle of bulk water; every other wet bond
 * holds meniscus water.  [PH] Sec. 2: two bridges on the same particle
 * overlap when their wetted caps on it intersect: the angle between the two
 * branch vectors is less than the sum of their half-filling angles there.
 */
#ifndef LIGGGHTS_UNSAT_WATER_NETWORK_H
#define LIGGGHTS_UNSAT_WATER_NETWORK_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "unsat_constants.h"

namespace unsat {

/** Do two wetted caps on one particle intersect?  u, v: branch vectors from
 *  the particle's centre to the two partners (any length); a1, a2: the two
 *  half-filling angles on this particle [rad].  angle(u, v) < a1 + a2, tested
 *  on cosines (no acos): a1 + a2 >= pi always overlaps. */
inline bool caps_overlap(const double *u, const double *v, double a1, double a2) {
  const double s = a1 + a2;
  if (s >= kPi) return true;
  const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  // cos(angle) > cos(s)  <=>  uv > cos(s) |u||v|
  return uv > std::cos(s) * std::sqrt(uu * vv);
}

/** The branch vectors at the corners of triangle (a, b, c): ab, ac at a,
 *  ba, bc at b, ca, cb at c. */
struct TriangleBranches {
  double ab[3], ac[3], bc[3], ba[3], ca[3], cb[3];
  TriangleBranches(const double *xa, const double *xb, const double *xc) {
    for (int k = 0; k < 3; ++k) {
      ab[k] = xb[k] - xa[k];
      ac[k] = xc[k] - xa[k];
      bc[k] = xc[k] - xb[k];
      ba[k] = -ab[k];
      ca[k] = -ac[k];
      cb[k] = -bc[k];
    }
  }
};

/** Is triangle (a, b, c) bulk water?  x*: centres; alpha_xy: half-filling
 *  angle on x of the bridge between x and y [rad].  All three bonds must be
 *  wet (the caller checks); the water must overlap pairwise at every corner. */
inline bool bulk_triangle(const double *xa, const double *xb, const double *xc, double alpha_ab, double alpha_ac,
                          double alpha_ba, double alpha_bc, double alpha_ca, double alpha_cb) {
  const TriangleBranches t(xa, xb, xc);
  const double *ab = t.ab, *ac = t.ac, *ba = t.ba, *bc = t.bc, *ca = t.ca, *cb = t.cb;
  return caps_overlap(ab, ac, alpha_ab, alpha_ac) && caps_overlap(ba, bc, alpha_ba, alpha_bc) &&
         caps_overlap(ca, cb, alpha_ca, alpha_cb);
}

/** The bulk test of a candidate triangle with what it takes to change its
 *  result: bulk as bulk_triangle (the same floating-point test, corner by
 *  corner in the same order, stopping at the first corner whose water does
 *  not overlap), margin the distance of the deciding corners from their
 *  threshold, edge the triangle's shortest side [m].  A corner's margin is
 *  |cos theta - cos s| (theta the angle between its branches, s = a1 + a2),
 *  or s - pi where s >= pi (overlap whatever theta); the triangle's margin
 *  is the smallest corner margin when it is bulk (all three must stay), the
 *  margin of its first corner without overlap otherwise (that one must
 *  stay). */
struct TriangleTest {
  bool bulk;
  double margin;  // [-] (cosines and radians)
  double edge;    // [m]
};

/** One corner of triangle_test: overlap as caps_overlap, and the margin. */
inline double corner_margin(const double *u, const double *v, double a1, double a2, bool &overlap) {
  const double s = a1 + a2;
  if (s >= kPi) {
    overlap = true;
    return s - kPi;
  }
  const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double c = std::cos(s), n = std::sqrt(uu * vv);
  overlap = uv > c * n;  // caps_overlap's expression, evaluated the same way
  return std::fabs(uv / n - c);
}

inline TriangleTest triangle_test(const double *xa, const double *xb, const double *xc, double alpha_ab, double alpha_ac,
                                  double alpha_ba, double alpha_bc, double alpha_ca, double alpha_cb) {
  const TriangleBranches br(xa, xb, xc);
  const double *ab = br.ab, *ac = br.ac, *ba = br.ba, *bc = br.bc, *ca = br.ca, *cb = br.cb;
  const double l2 = std::min({ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2], ac[0] * ac[0] + ac[1] * ac[1] + ac[2] * ac[2],
                              bc[0] * bc[0] + bc[1] * bc[1] + bc[2] * bc[2]});
  TriangleTest t{true, 1e300, std::sqrt(l2)};
  const double *const u[3] = {ab, ba, ca}, *const v[3] = {ac, bc, cb};
  const double a1[3] = {alpha_ab, alpha_ba, alpha_ca}, a2[3] = {alpha_ac, alpha_bc, alpha_cb};
  for (int k = 0; k < 3; ++k) {
    bool overlap;
    const double m = corner_margin(u[k], v[k], a1[k], a2[k], overlap);
    if (!overlap) return TriangleTest{false, m, t.edge};
    t.margin = std::min(t.margin, m);
  }
  return t;
}

/** Does a candidate triangle keep the result of its last exact test t when,
 *  since that test, no corner particle moved by more than dd [m] and no
 *  half-filling angle changed by more than da [rad]?  A branch of length
 *  >= edge whose two ends move by <= dd turns by at most
 *  asin(2 dd / edge) <= pi dd / edge (while 2 dd < edge), so the angle
 *  between a corner's two branches changes by at most 2 pi dd / edge, its
 *  cosine by no more, and s = a1 + a2 and cos s by at most 2 da: the result
 *  holds while that sum stays below the margin (where the threshold s = pi
 *  is crossed the same bound holds: a corner without overlap and s < pi
 *  has a margin of at most pi - s).  kMarginFloor keeps a candidate at its
 *  threshold to round-off re-tested. */
constexpr double kMarginFloor = 1e-12;
inline bool triangle_holds(const TriangleTest &t, double dd, double da) {
  return 2.0 * dd < t.edge && 2.0 * kPi * dd / t.edge + 2.0 * da + kMarginFloor < t.margin;
}

/** A candidate not tested yet: its edge 0 never holds (2 dd < 0 is false). */
constexpr TriangleTest kUntested{false, 0.0, 0.0};

/** One end of a wet bond as a particle sees it: the partner's tag and where
 *  the bond's values are in the caller's buffer of bond rows (the entry's
 *  number, and which of the bond's two particles this one is, which picks
 *  its half-filling angle there), so that ends built once stay valid while
 *  the rows are refilled in the same layout.  A particle's ends are kept
 *  sorted by tag.  8 bytes (LIGGGHTS' tags are ints). */
struct WetEnd {
  int32_t tag;
  uint32_t entry : 31;  // the bond's row entry (its number in the row buffer)
  uint32_t on_b : 1;    // 1: this particle is the bond's partner b; 0: its owner a
};
static_assert(sizeof(WetEnd) == 8, "a WetEnd is 8 bytes");

/** Key of the bond between two particle tags, independent of their order. */
inline int64_t bond_key(int64_t ta, int64_t tb) {
  return ta < tb ? ((ta << 32) | tb) : ((tb << 32) | ta);
}

/** Bulk clusters: triangles that share a bond join ([P] Fig. 11; issue 3).
 *  Input: triangles as tag triples (a, b, c).  Output: the bulk bonds,
 *  sorted by key, with their cluster ids 1..n, numbered in the order of each
 *  cluster's smallest bond key (so the numbering does not depend on the
 *  order of the input, nor on the MPI decomposition that produced it). */
struct Clusters {
  std::vector<int64_t> keys;  // sorted bond keys
  std::vector<int> id;        // cluster id of keys[k]
  int count = 0;              // number of clusters
  int largest = 0;            // bonds in the largest cluster
};

inline Clusters bulk_clusters(const std::vector<int64_t> &triangles) {
  Clusters out;
  const size_t nt = triangles.size() / 3;
  std::vector<int64_t> keys;
  keys.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t) {
    const int64_t a = triangles[3 * t], b = triangles[3 * t + 1], c = triangles[3 * t + 2];
    keys.push_back(bond_key(a, b));
    keys.push_back(bond_key(a, c));
    keys.push_back(bond_key(b, c));
  }
  std::vector<int64_t> uniq(keys);
  std::sort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  auto index = [&](int64_t k) { return static_cast<int>(std::lower_bound(uniq.begin(), uniq.end(), k) - uniq.begin()); };
  std::vector<int> parent(uniq.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) { parent[x] = parent[parent[x]]; x = parent[x]; }
    return x;
  };
  auto unite = [&](int x, int y) {
    x = find(x); y = find(y);
    if (x != y) { if (x < y) parent[y] = x; else parent[x] = y; }  // root = smallest key
  };
  for (size_t t = 0; t < nt; ++t) {
    const int i0 = index(keys[3 * t]), i1 = index(keys[3 * t + 1]), i2 = index(keys[3 * t + 2]);
    unite(i0, i1);
    unite(i0, i2);
  }
  // roots are the clusters' smallest keys; number them in key order
  std::vector<int> number(uniq.size(), 0), size;
  out.keys = uniq;
  out.id.resize(uniq.size());
  for (size_t k = 0; k < uniq.size(); ++k) {
    const int r = find(static_cast<int>(k));
    if (number[r] == 0) { number[r] = ++out.count; size.push_back(0); }
    out.id[k] = number[r];
    ++size[number[r] - 1];
  }
  for (int s : size) out.largest = std::max(out.largest, s);
  return out;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_WATER_NETWORK_H
