/* LIGGGHTS-Unsat -- water counted once where bridges overlap.
 *
 * Bridges whose water overlaps (bulk water above all) occupy part of the
 * same space; summing their volumes counts that part twice, or more.  The
 * volume of the union of the liquid regions is estimated bond by bond:
 *
 *   V_union = sum_b V_b * < w >_b,   w(p) = 0 inside a third particle,
 *                                           1 / m(p) otherwise,
 *
 * where < . >_b averages over points p uniformly distributed in bond b's
 * liquid region and m(p) is the number of liquid regions that contain p
 * (b's own included).  A point in the overlap of m regions then counts
 * 1/m times in each, once in total; water inside a neighbouring particle
 * (a toroid cutting through a third sphere) does not count.  The average
 * uses the first points of a 3-D Halton sequence in b's own frame
 * (deterministic, so the same on every MPI decomposition).  The region is
 * split by the neck plane into the halves on the two particles; the points
 * on particle i's half are tested against the bridges attached to i and
 * against i's other wet neighbours (the third particles), which the rank
 * that owns i always has.  Not seen: a bridge reaching past another's neck
 * plane into the half on the far particle, and overlaps of bridges with no
 * particle in common (docs/model.md).
 *
 * Pure functions (LIGGGHTS-free); tested in tests/kernel/test_union.cpp.
 */
#ifndef LIGGGHTS_UNSAT_WATER_UNION_H
#define LIGGGHTS_UNSAT_WATER_UNION_H

#include <cmath>

#include "unsat_bridge.h"

namespace unsat {

/** A bridge's liquid region in space: sphere 1 at c1 (radius R1), sphere 2
 *  at c1 + d e (radius R2), meridian circle (zm, Y + Ra, Ra) in the axial
 *  frame of sphere 1, contact planes z1 < z2. */
struct BridgeShape {
  bool ok = false;
  double c1[3], e[3], u[3], v[3];  // axis e and two unit vectors normal to it
  double R1, R2, d, Y, Ra, zm, z1, z2, ymax;
};

inline BridgeShape bridge_shape(const double *x1, double R1, const double *x2, double R2, double Y, const Liquid &L) {
  BridgeShape s;
  double e[3] = {x2[0] - x1[0], x2[1] - x1[1], x2[2] - x1[2]};
  const double d = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (!(d > 0.0)) return s;
  for (int k = 0; k < 3; ++k) { e[k] /= d; s.e[k] = e[k]; s.c1[k] = x1[k]; }
  const detail::Meridian m = detail::meridian(R1, R2, d - R1 - R2, Y, L);
  if (m.reason != NoBridge::None) return s;
  // a unit vector normal to e: cross e with the coordinate axis least aligned with it
  int a = 0;
  if (std::fabs(e[1]) < std::fabs(e[a])) a = 1;
  if (std::fabs(e[2]) < std::fabs(e[a])) a = 2;
  double t[3] = {0, 0, 0};
  t[a] = 1.0;
  double u[3] = {e[1] * t[2] - e[2] * t[1], e[2] * t[0] - e[0] * t[2], e[0] * t[1] - e[1] * t[0]};
  const double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (int k = 0; k < 3; ++k) s.u[k] = u[k] / un;
  s.v[0] = e[1] * s.u[2] - e[2] * s.u[1];
  s.v[1] = e[2] * s.u[0] - e[0] * s.u[2];
  s.v[2] = e[0] * s.u[1] - e[1] * s.u[0];
  s.R1 = R1; s.R2 = R2; s.d = d; s.Y = Y; s.Ra = m.Ra; s.zm = m.zm;
  s.z1 = R1 * m.ca1;
  s.z2 = d - R2 * m.ca2;
  s.ymax = std::max(R1 * m.sa1, R2 * m.sa2);  // the meridian is highest at the contact lines
  s.ok = true;
  return s;
}

/** Is p in the bridge's liquid: between the contact planes, under the
 *  meridian, and outside both spheres? */
inline bool in_liquid(const BridgeShape &s, const double *p) {
  const double w[3] = {p[0] - s.c1[0], p[1] - s.c1[1], p[2] - s.c1[2]};
  const double z = w[0] * s.e[0] + w[1] * s.e[1] + w[2] * s.e[2];
  if (z < s.z1 || z > s.z2) return false;
  const double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double rr = ww - z * z;
  const double dz = z - s.zm;
  const double y = s.Y + s.Ra - std::sqrt(std::max(s.Ra * s.Ra - dz * dz, 0.0));
  if (rr >= y * y) return false;
  if (ww < s.R1 * s.R1) return false;
  const double z2 = z - s.d;
  return rr + z2 * z2 >= s.R2 * s.R2;
}

/** Radical inverse of i in the given base (Halton sequence). */
inline double halton(int i, int base) {
  double f = 1.0, r = 0.0;
  while (i > 0) {
    f /= base;
    r += f * (i % base);
    i /= base;
  }
  return r;
}

/** A third particle (centre and radius). */
struct Ball {
  double x[3];
  double r;
};

/** Contribution of one half of bridge b to < w >_b: the sum of w over the
 *  accepted points on sphere 1's side of the neck plane (side1 = true) or
 *  sphere 2's side, divided by all accepted points of b.  The two halves
 *  add up to < w >_b. */
inline double union_weight_half(const BridgeShape &b, bool side1, const BridgeShape *others, int n_others,
                                const Ball *balls, int n_balls, int samples) {
  if (!b.ok) return 0.5;  // no shape: count the half as it is
  double sum = 0.0;
  int accepted = 0;
  const double twopi = 2.0 * kPi;
  for (int k = 1; k <= 16 * samples && accepted < samples; ++k) {
    const double z = b.z1 + halton(k, 2) * (b.z2 - b.z1);
    const double r = b.ymax * std::sqrt(halton(k, 3));
    const double phi = twopi * halton(k, 5);
    const double cr = r * std::cos(phi), sr = r * std::sin(phi);
    double p[3];
    for (int c = 0; c < 3; ++c) p[c] = b.c1[c] + z * b.e[c] + cr * b.u[c] + sr * b.v[c];
    if (!in_liquid(b, p)) continue;
    ++accepted;
    if ((z < b.zm) != side1) continue;
    bool solid = false;
    for (int q = 0; q < n_balls && !solid; ++q) {
      const double dx = p[0] - balls[q].x[0], dy = p[1] - balls[q].x[1], dz = p[2] - balls[q].x[2];
      solid = dx * dx + dy * dy + dz * dz < balls[q].r * balls[q].r;
    }
    if (solid) continue;
    int m = 1;
    for (int q = 0; q < n_others; ++q)
      if (others[q].ok && in_liquid(others[q], p)) ++m;
    sum += 1.0 / m;
  }
  return accepted > 0 ? sum / accepted : 0.5;
}

/** < w >_b with the same candidates on both halves (for tests). */
inline double union_weight(const BridgeShape &b, const BridgeShape *others, int n_others, const Ball *balls, int n_balls,
                           int samples) {
  return union_weight_half(b, true, others, n_others, balls, n_balls, samples) +
         union_weight_half(b, false, others, n_others, balls, n_balls, samples);
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_WATER_UNION_H
