/* LIGGGHTS-Unsat -- exact volume of a sphere inside a block or a z-cylinder.
 *
 * For the degree of saturation of a specimen region (issue 3): solids are
 * counted exactly inside the region, spheres cut by its boundary by their
 * share.  Pure functions, no LIGGGHTS dependency (tests/kernel/test_region.cpp).
 *
 * Method: the sphere is sliced normal to z; each slice is a disc whose area
 * inside the region's cross-section has a closed form (disc x rectangle:
 * piecewise integral of the chord length; disc x disc: lens area), and the
 * slices are integrated over z by adaptive Gauss-Kronrod (7-15) on the
 * pieces between the z values where the slice disc becomes tangent to an
 * edge or passes a corner (where the area has kinks).  Converged to 1e-13
 * of the sphere's volume.
 */
#ifndef LIGGGHTS_UNSAT_REGION_VOLUME_H
#define LIGGGHTS_UNSAT_REGION_VOLUME_H

#include <algorithm>
#include <cmath>
#include <vector>

#include "unsat_constants.h"
#include "unsat_quadrature.h"

namespace unsat {

namespace region_detail {


/** Antiderivative of sqrt(rho^2 - x^2) on [-rho, rho]. */
inline double G(double x, double rho) {
  x = std::max(-rho, std::min(rho, x));
  return 0.5 * (x * std::sqrt(std::max(rho * rho - x * x, 0.0)) + rho * rho * std::asin(x / rho));
}

/** Area of the disc x^2 + y^2 < rho^2 inside x1 < x < x2, y1 < y < y2. */
inline double disc_rect_area(double rho, double x1, double x2, double y1, double y2) {
  if (rho <= 0.0) return 0.0;
  x1 = std::max(x1, -rho);
  x2 = std::min(x2, rho);
  if (!(x2 > x1) || !(y2 > y1)) return 0.0;
  // chord length at x: clip(min(y2, s) - max(y1, -s), 0), s = sqrt(rho^2 - x^2);
  // its form changes where s = |y1| or s = |y2|.
  std::vector<double> cuts = {x1, x2};
  for (double y : {y1, y2}) {
    if (std::fabs(y) < rho) {
      const double c = std::sqrt(rho * rho - y * y);
      for (double x : {-c, c})
        if (x > x1 && x < x2) cuts.push_back(x);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double area = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    const double xm = 0.5 * (a + b), sm = std::sqrt(std::max(rho * rho - xm * xm, 0.0));
    const bool top_is_s = sm < y2, bot_is_s = -sm > y1;
    const double top = top_is_s ? sm : y2, bot = bot_is_s ? -sm : y1;
    if (top <= bot) continue;  // the slice misses the band here
    // integral of (top - bot) over [a, b]
    const double S = G(b, rho) - G(a, rho);
    area += (top_is_s ? S : y2 * (b - a)) - (bot_is_s ? -S : y1 * (b - a));
  }
  return area;
}

/** Area of the intersection of two discs (radii r1, r2, centres d apart). */
inline double disc_disc_area(double r1, double r2, double d) {
  if (r1 <= 0.0 || r2 <= 0.0) return 0.0;
  if (d >= r1 + r2) return 0.0;
  if (d <= std::fabs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return kPi * r * r;
  }
  const double c1 = std::max(-1.0, std::min(1.0, (d * d + r1 * r1 - r2 * r2) / (2 * d * r1)));
  const double c2 = std::max(-1.0, std::min(1.0, (d * d + r2 * r2 - r1 * r1) / (2 * d * r2)));
  const double k = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2);
  return r1 * r1 * std::acos(c1) + r2 * r2 * std::acos(c2) - 0.5 * std::sqrt(std::max(k, 0.0));
}

/** Integrate slice areas over z in [za, zb], split at the given kinks. */
template <class F>
double integrate_slices(const F &area, double za, double zb, std::vector<double> kinks, double tol) {
  kinks.push_back(za);
  kinks.push_back(zb);
  std::sort(kinks.begin(), kinks.end());
  double v = 0.0;
  for (size_t k = 0; k + 1 < kinks.size(); ++k) {
    const double a = std::max(za, kinks[k]), b = std::min(zb, kinks[k + 1]);
    if (b > a) v += integrate_de(area, a, b, tol);
  }
  return v;
}

}  // namespace region_detail

/** Volume [m^3] of the sphere (centre c, radius r) inside the box lo..hi. */
inline double sphere_in_block(const double *c, double r, const double *lo, const double *hi) {
  using namespace region_detail;
  const double full = 4.0 / 3.0 * kPi * r * r * r;
  const double x1 = lo[0] - c[0], x2 = hi[0] - c[0], y1 = lo[1] - c[1], y2 = hi[1] - c[1];
  const double za = std::max(lo[2] - c[2], -r), zb = std::min(hi[2] - c[2], r);
  if (!(zb > za)) return 0.0;
  if (x1 <= -r && x2 >= r && y1 <= -r && y2 >= r) {
    // not cut sideways: a slab of the sphere, in closed form
    auto cap_int = [&](double z) { return kPi * (r * r * z - z * z * z / 3.0); };
    return std::min(full, cap_int(zb) - cap_int(za));
  }
  auto area = [&](double z) { return disc_rect_area(std::sqrt(std::max(r * r - z * z, 0.0)), x1, x2, y1, y2); };
  // kinks: the slice radius equals the distance to an edge line or a corner
  std::vector<double> kinks;
  const double ex[2] = {x1, x2}, ey[2] = {y1, y2};
  std::vector<double> dist;
  for (double x : ex) dist.push_back(std::fabs(x));
  for (double y : ey) dist.push_back(std::fabs(y));
  for (double x : ex)
    for (double y : ey) dist.push_back(std::sqrt(x * x + y * y));
  for (double d : dist)
    if (d < r) {
      const double z = std::sqrt(r * r - d * d);
      kinks.push_back(-z);
      kinks.push_back(z);
    }
  return integrate_slices(area, za, zb, kinks, 1e-13 * full);
}

/** Volume [m^3] of the sphere (centre c, radius r) inside the cylinder with
 *  axis along z through (xc, yc), radius R, between zlo and zhi. */
inline double sphere_in_zcylinder(const double *c, double r, double xc, double yc, double R, double zlo, double zhi) {
  using namespace region_detail;
  const double full = 4.0 / 3.0 * kPi * r * r * r;
  const double d = std::hypot(c[0] - xc, c[1] - yc);
  const double za = std::max(zlo - c[2], -r), zb = std::min(zhi - c[2], r);
  if (!(zb > za) || d >= R + r) return 0.0;
  if (d + r <= R) {
    auto cap_int = [&](double z) { return kPi * (r * r * z - z * z * z / 3.0); };
    return std::min(full, cap_int(zb) - cap_int(za));
  }
  auto area = [&](double z) { return disc_disc_area(std::sqrt(std::max(r * r - z * z, 0.0)), R, d); };
  std::vector<double> kinks;
  for (double rho : {std::fabs(R - d), R + d})
    if (rho < r) {
      const double z = std::sqrt(r * r - rho * rho);
      kinks.push_back(-z);
      kinks.push_back(z);
    }
  return integrate_slices(area, za, zb, kinks, 1e-13 * full);
}

/** A specimen region for the degree of saturation. */
struct SrRegion {
  enum Kind { NONE, BLOCK, ZCYLINDER } kind = NONE;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // block
  double xc = 0, yc = 0, R = 0, zlo = 0, zhi = 0;  // cylinder
  bool inside(const double *x) const {
    if (kind == BLOCK)
      return x[0] >= lo[0] && x[0] < hi[0] && x[1] >= lo[1] && x[1] < hi[1] && x[2] >= lo[2] && x[2] < hi[2];
    if (kind == ZCYLINDER) return std::hypot(x[0] - xc, x[1] - yc) < R && x[2] >= zlo && x[2] < zhi;
    return false;
  }
  double volume() const {
    if (kind == BLOCK) return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    if (kind == ZCYLINDER) return kPi * R * R * (zhi - zlo);
    return 0.0;
  }
  double solid(const double *c, double r) const {
    if (kind == BLOCK) return sphere_in_block(c, r, lo, hi);
    if (kind == ZCYLINDER) return sphere_in_zcylinder(c, r, xc, yc, R, zlo, zhi);
    return 0.0;
  }
};

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_REGION_VOLUME_H
