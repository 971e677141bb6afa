/* LIGGGHTS-Unsat -- liquid bridge kernel (toroidal approximation)
 *
 * Pure functions, no LIGGGHTS dependency: geometry, volume, neck solve,
 * suction and capillary forces of one pendular liquid bridge between two
 * spheres.  The LIGGGHTS cohesion model, the unsat-bridge calculator and
 * the unit tests all call these functions; nothing else implements them.
 *
 * Conventions (docs/model.md):
 *   SI units: lengths in m, volumes in m^3, surface tension in N/m,
 *   suction in Pa, forces in N.  Angles inside the kernel are radians;
 *   the single degree -> radian conversion is deg2rad() below.
 *   Sphere 1 is the larger one (R1 >= R2); callers canonicalise.
 *   h = d - R1 - R2 is the surface gap (negative when spheres overlap).
 *   Suction s = u_air - u_water > 0 for a concave (pendular) bridge.
 *
 * Sources:
 *   [P]   Seed paper, "Prediction of resilient modulus on unsaturated
 *         geomaterials via DEM modeling", Sec. 2.2 and Fig. 1.
 *   [PH]  shared/reference/physics.md, Sec. 1 (toroidal model, reference
 *         numbers).
 *   [L93] Lian, Thornton, Adams (1993) J. Colloid Interface Sci. 161:138,
 *         toroidal geometry (their eqs. 3-5) and rupture criterion (eq. 24).
 *   [W00] Willett, Adams, Johnson, Seville (2000) Langmuir 16:9396,
 *         rupture distance (eq. 9) and closed-form force (eq. 12).
 *   [H74] Hotta, Takeda, Iinoya (1974) Powder Technol. 10:231,
 *         boundary method for the capillary force.
 *
 * GPL-2.0-or-later, like LIGGGHTS.
 */
#ifndef LIGGGHTS_UNSAT_BRIDGE_H
#define LIGGGHTS_UNSAT_BRIDGE_H

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "unsat_constants.h"

namespace unsat {

/** The one place where degrees become radians. */
inline double deg2rad(double deg) { return deg * (kPi / 180.0); }
inline double rad2deg(double rad) { return rad * (180.0 / kPi); }

/** Liquid properties: surface tension gamma [N/m], contact angle theta [rad]. */
struct Liquid {
  double gamma = 0.0728;  // N/m (water, 20 C)
  double theta = 0.0;     // rad
  double cos_t = 1.0;
  double sin_t = 0.0;
};

/** Validates and builds a Liquid; throws std::invalid_argument naming the argument. */
inline Liquid make_liquid(double gamma, double theta_rad) {
  if (!(gamma > 0.0) || !std::isfinite(gamma))
    throw std::invalid_argument("gamma (surface tension) must be > 0 N/m, got " + std::to_string(gamma));
  if (!(theta_rad >= 0.0 && theta_rad < 0.5 * kPi))
    throw std::invalid_argument("theta (contact angle) must be in [0, 90) degrees, got " +
                                std::to_string(rad2deg(theta_rad)) + " degrees");
  Liquid L;
  L.gamma = gamma;
  L.theta = theta_rad;
  L.cos_t = std::cos(theta_rad);
  L.sin_t = std::sin(theta_rad);
  return L;
}

/** Argument checks shared by every entry point that takes user input. */
inline void check_radii(double R1, double R2) {
  if (!(R1 > 0.0) || !std::isfinite(R1))
    throw std::invalid_argument("r1 (radius of sphere 1) must be > 0 m, got " + std::to_string(R1));
  if (!(R2 > 0.0) || !std::isfinite(R2))
    throw std::invalid_argument("r2 (radius of sphere 2) must be > 0 m, got " + std::to_string(R2));
}
inline void check_neck_ratio(double N) {
  if (!(N > 0.0 && N < 1.0))
    throw std::invalid_argument("neck-ratio N must be in (0, 1), got " + std::to_string(N));
}
inline void check_volume(double V) {
  if (!(V > 0.0) || !std::isfinite(V))
    throw std::invalid_argument("volume must be > 0 m^3, got " + std::to_string(V));
}
inline void check_gap(double h, double R1, double R2) {
  if (!std::isfinite(h) || !(R1 + R2 + h > 0.0))
    throw std::invalid_argument("gap must be finite and > -(r1 + r2) m, got " + std::to_string(h));
}

/** Why a bridge does not exist (0 = it exists). */
enum class NoBridge : int {
  None = 0,
  NeckInsideChord,     // [P] case (c): overlapping spheres with R0 >= Y_b
  NoConcaveMeniscus,   // no circle with R_a > 0 meets both spheres at theta
  ContactLineInvalid,  // contact line not between the neck and the pole, or inside the other sphere
  NeckTooLarge,        // Y_b >= R2
  GapTooLarge,         // volume below the smallest bridge at this gap: ruptured
  VolumeTooLarge,      // volume above the largest concave bridge at this gap
};

inline const char *reason_text(NoBridge r) {
  switch (r) {
    case NoBridge::None: return "";
    case NoBridge::NeckInsideChord: return "spheres overlap with common-chord radius R0 >= neck radius (paper case c)";
    case NoBridge::NoConcaveMeniscus: return "no concave toroidal meniscus meets both spheres at this neck radius";
    case NoBridge::ContactLineInvalid: return "contact line would lie beyond the neck or inside the other sphere";
    case NoBridge::NeckTooLarge: return "neck radius must be smaller than the smaller sphere radius";
    case NoBridge::GapTooLarge: return "gap exceeds the rupture gap for this volume";
    case NoBridge::VolumeTooLarge: return "volume exceeds the largest concave bridge at this gap";
  }
  return "unknown";
}

/** Full state of one bridge. */
struct Bridge {
  NoBridge reason = NoBridge::NoConcaveMeniscus;
  double neck = 0.0;        // Y_b, neck radius [m]
  double Ra = 0.0;          // meridional ("air") radius [m]
  double volume = 0.0;      // liquid volume [m^3]
  double alpha1 = 0.0;      // half-filling angle on sphere 1 [rad]
  double alpha2 = 0.0;      // half-filling angle on sphere 2 [rad]
  double suction = 0.0;     // s [Pa]
  double force_gorge = 0.0;      // attractive, along the line of centres [N]
  double force_boundary1 = 0.0;  // boundary method at sphere 1's contact line [N]
  double force_boundary2 = 0.0;  // boundary method at sphere 2's contact line [N]
  bool exists() const { return reason == NoBridge::None; }
};

namespace detail {

/** Meridian circle and contact lines for a neck radius Y: [PH] Sec. 1, [L93] eqs. 3-5. */
struct Meridian {
  double d, A, Ra, zm;
  double R0sq;                // squared common-chord radius [m^2] (0 unless the spheres overlap)
  double ca1, sa1, ca2, sa2;  // cos/sin of the half-filling angles
  NoBridge reason;
};

/** cos and sin of the half-filling angle on a sphere of radius R whose
 *  centre sees the meridian centre at axial distance z (towards the other
 *  sphere) and height rc. */
inline void contact_line(double z, double rc, double R, double Ra, const Liquid &L, double &ca, double &sa) {
  const double D = std::sqrt(z * z + rc * rc);
  const double cb = z / D, sb = rc / D;
  const double E = std::sqrt(R * R + Ra * Ra + 2.0 * R * Ra * L.cos_t);
  const double cd = (R + Ra * L.cos_t) / E, sd = Ra * L.sin_t / E;
  ca = cb * cd + sb * sd;  // cos(beta - delta)
  sa = sb * cd - cb * sd;  // sin(beta - delta)
}

inline Meridian meridian(double R1, double R2, double h, double Y, const Liquid &L) {
  Meridian m{};
  m.reason = NoBridge::None;
  const double d = R1 + R2 + h;
  m.d = d;
  // Axial position of the common-chord plane (and of the neck's centre for
  // theta=0 equal spheres) from sphere 1's centre.
  const double A = (d * d + R1 * R1 - R2 * R2) / (2.0 * d);
  m.A = A;
  // [P] Fig. 1(b): common-chord radius R0 of overlapping spheres,
  // R0^2 = R1^2 - A^2 with R1 - A = -h (R2 + d - R1) / (2 d) (no cancellation
  // at small overlaps); case (c) R0 >= Y_b holds no water.
  m.R0sq = h < 0.0 ? (-h) * (R2 + d - R1) / (2.0 * d) * (R1 + A) : 0.0;
  if (h < 0.0 && m.R0sq >= Y * Y) { m.reason = NoBridge::NeckInsideChord; return m; }
  // Circle centre (zm, Y + Ra) meets sphere i at angle theta:
  //   |C - c_i|^2 = R_i^2 + Ra^2 + 2 R_i Ra cos(theta)      [PH] Sec. 1
  // Subtracting the two conditions gives zm = A + B Ra; substituting gives
  //   a Ra^2 + b Ra + c = 0.
  const double B = (R1 - R2) * L.cos_t / d;
  const double a = B * B;
  const double b = 2.0 * (A * B - (R1 * L.cos_t - Y));
  const double c = A * A + Y * Y - R1 * R1;
  double Ra;
  if (a == 0.0) {
    if (!(b < 0.0)) { m.reason = NoBridge::NoConcaveMeniscus; return m; }
    Ra = -c / b;  // equal spheres: [PH] closed form
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (!(disc >= 0.0)) { m.reason = NoBridge::NoConcaveMeniscus; return m; }
    // Root continuous with the equal-sphere limit (the smaller circle that
    // sits in the crevice); numerically stable form.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) { m.reason = NoBridge::NoConcaveMeniscus; return m; }
    Ra = c / q;
  }
  if (!(Ra > 0.0) || !std::isfinite(Ra)) { m.reason = NoBridge::NoConcaveMeniscus; return m; }
  m.Ra = Ra;
  const double zm = A + B * Ra;
  m.zm = zm;
  const double rc = Y + Ra;
  // Contact line on sphere i: C = c_i + R_i u(alpha_i) + Ra u(alpha_i + theta)
  // ([L93] eq. 3), so alpha_i = beta_i - delta_i with beta_i the polar angle of
  // C seen from c_i and tan(delta_i) = Ra sin(theta) / (R_i + Ra cos(theta)).
  contact_line(zm, rc, R1, Ra, L, m.ca1, m.sa1);
  contact_line(d - zm, rc, R2, Ra, L, m.ca2, m.sa2);
  // The contact line must lie between the pole and the neck:
  // 0 < alpha_i and alpha_i + theta < 90 deg (meridian single-valued, neck inside).
  const double cat1 = m.ca1 * L.cos_t - m.sa1 * L.sin_t;  // cos(alpha1 + theta)
  const double cat2 = m.ca2 * L.cos_t - m.sa2 * L.sin_t;
  if (!(m.sa1 > 0.0 && m.sa2 > 0.0 && cat1 > 0.0 && cat2 > 0.0)) {
    m.reason = NoBridge::ContactLineInvalid;
    return m;
  }
  if (h < 0.0) {
    // Each contact line must lie outside the other sphere: on the own side of
    // the common-chord plane z = A.
    if (!(R1 * m.ca1 < A && d - R2 * m.ca2 > A)) { m.reason = NoBridge::ContactLineInvalid; return m; }
  }
  return m;
}

/** Volume of a spherical cap of a sphere of radius R with polar half-angle a,
 *  given 1 - cos(a) computed stably: V = pi R^3 (1-c)^2 (2+c) / 3. */
inline double cap_volume(double R, double one_minus_c) {
  return kPi * R * R * R * one_minus_c * one_minus_c * (3.0 - one_minus_c) / 3.0;
}

/** Liquid volume for a valid meridian: [PH] Sec. 1, [P] Fig. 1.
 *  V = (solid of revolution under the meridian between the contact planes)
 *      - cap1 - cap2 + lens (overlap counted once). */
inline double volume(double R1, double R2, double h, double Y, const Liquid &L, const Meridian &m) {
  const double Ra = m.Ra, aa = Y + Ra;
  // u = axial coordinate from the neck; contact lines at u1 < 0 < u2.
  const double cat1 = m.ca1 * L.cos_t - m.sa1 * L.sin_t;  // cos(alpha1 + theta)
  const double sat1 = m.sa1 * L.cos_t + m.ca1 * L.sin_t;  // sin(alpha1 + theta)
  const double cat2 = m.ca2 * L.cos_t - m.sa2 * L.sin_t;
  const double sat2 = m.sa2 * L.cos_t + m.ca2 * L.sin_t;
  const double u1 = -Ra * cat1, w1 = Ra * sat1;
  const double u2 = Ra * cat2, w2 = Ra * sat2;
  // asin(u/Ra) at the contact lines: -(pi/2 - (alpha1+theta)) and +(pi/2 - (alpha2+theta)).
  const double as1 = -std::atan2(cat1, sat1);
  const double as2 = std::atan2(cat2, sat2);
  // pi * int (aa - sqrt(Ra^2 - u^2))^2 du, antiderivative F(u):
  //   (aa^2 + Ra^2) u - u^3/3 - aa (u sqrt(Ra^2-u^2) + Ra^2 asin(u/Ra))
  const double k = aa * aa + Ra * Ra;
  const double F2 = k * u2 - u2 * u2 * u2 / 3.0 - aa * (u2 * w2 + Ra * Ra * as2);
  const double F1 = k * u1 - u1 * u1 * u1 / 3.0 - aa * (u1 * w1 + Ra * Ra * as1);
  const double Vrev = kPi * (F2 - F1);
  // Caps cut off by the contact planes; 1 - cos(a) = sin^2(a) / (1 + cos(a)).
  double Vsolid = cap_volume(R1, m.sa1 * m.sa1 / (1.0 + m.ca1)) + cap_volume(R2, m.sa2 * m.sa2 / (1.0 + m.ca2));
  if (h < 0.0) {
    // Lens of intersection, subtracted twice above: add it back once.
    // Lens = cap of sphere 1 beyond the chord plane + cap of sphere 2 beyond it.
    const double t1 = R1 - m.A;            // height of sphere 1's part beyond the plane
    const double t2 = R2 - (m.d - m.A);    // height of sphere 2's part beyond the plane
    Vsolid -= kPi * t1 * t1 * (3.0 * R1 - t1) / 3.0 + kPi * t2 * t2 * (3.0 * R2 - t2) / 3.0;
  }
  return Vrev - Vsolid;
}

}  // namespace detail

/** Volume only (cheap path of the neck solve); returns false if no bridge exists. */
inline bool volume_from_neck(double R1, double R2, double h, double Y, const Liquid &L, double &V) {
  if (!(Y > 0.0) || !(Y < R2)) return false;
  const detail::Meridian m = detail::meridian(R1, R2, h, Y, L);
  if (m.reason != NoBridge::None) return false;
  V = detail::volume(R1, R2, h, Y, L, m);
  return V > 0.0;
}

/** Complete bridge state for a given neck radius Y [m] at gap h [m]. */
inline Bridge bridge_from_neck(double R1, double R2, double h, double Y, const Liquid &L) {
  Bridge br;
  br.neck = Y;
  if (!(Y > 0.0)) { br.reason = NoBridge::NoConcaveMeniscus; return br; }
  if (!(Y < R2)) { br.reason = NoBridge::NeckTooLarge; return br; }
  const detail::Meridian m = detail::meridian(R1, R2, h, Y, L);
  if (m.reason != NoBridge::None) { br.reason = m.reason; return br; }
  br.Ra = m.Ra;
  br.volume = detail::volume(R1, R2, h, Y, L, m);
  if (!(br.volume > 0.0)) { br.reason = NoBridge::ContactLineInvalid; return br; }
  br.reason = NoBridge::None;
  br.alpha1 = std::atan2(m.sa1, m.ca1);
  br.alpha2 = std::atan2(m.sa2, m.ca2);
  // Laplace equation with the two principal radii: s = gamma (1/Ra - 1/Y_b)   [PH] Sec. 1
  br.suction = L.gamma * (1.0 / m.Ra - 1.0 / Y);
  // Overlapping spheres ([P] Fig. 1(b)): the contact disc inside the common
  // chord (radius R0) is solid on solid and carries the contact force of the
  // normal model, not the liquid's pressure; the pressure deficit acts on the
  // liquid's part of each section, the annulus R0 < r (docs/model.md Sec. 1,
  // "Forces of overlapping spheres"); R0 from the meridian.
  const double R0sq = m.R0sq;
  // Gorge (neck) force: F = 2 pi gamma Y_b + pi (Y_b^2 - R0^2) s               [PH] Sec. 1, [P] Fig. 2
  br.force_gorge = 2.0 * kPi * L.gamma * Y + kPi * (Y * Y - R0sq) * br.suction;
  // Boundary method at the contact line of sphere i                           [H74], [PH] Sec. 1
  //   F = 2 pi gamma R_i sin(a_i) sin(a_i + theta) + pi ((R_i sin(a_i))^2 - R0^2) s
  const double sat1 = m.sa1 * L.cos_t + m.ca1 * L.sin_t;
  const double sat2 = m.sa2 * L.cos_t + m.ca2 * L.sin_t;
  const double r1 = R1 * m.sa1, r2 = R2 * m.sa2;
  br.force_boundary1 = 2.0 * kPi * L.gamma * r1 * sat1 + kPi * (r1 * r1 - R0sq) * br.suction;
  br.force_boundary2 = 2.0 * kPi * L.gamma * r2 * sat2 + kPi * (r2 * r2 - R0sq) * br.suction;
  return br;
}

/** Bridge at wetting time: neck Y_b = N * R2 ([P] Sec. 2.2, step 1). */
inline Bridge bridge_from_neck_ratio(double R1, double R2, double h, double N, const Liquid &L) {
  return bridge_from_neck(R1, R2, h, N * R2, L);
}

/** Result of a neck solve. */
struct NeckSolve {
  Bridge bridge;       // state at the converged neck (bridge.exists() false if none)
  int iterations = 0;  // volume evaluations used
};

/** Neck radius from a volume at a gap: [P] Sec. 2.2 step 4, secant method
 *  (warm-started from y_guess when y_guess > 0), safeguarded by a bracket
 *  (Illinois regula falsi with bisection on invalid trial points) so that it
 *  converges for every valid input.  V(Y) increases with Y at fixed gap;
 *  the smallest bridge (Y -> 0 for h >= 0, Y -> R0 for h < 0) has volume
 *  V_min(h), and the largest concave bridge bounds V from above.
 *  Converged when the relative change of Y is below rel_tol. */
inline NeckSolve neck_from_volume(double R1, double R2, double h, double V, const Liquid &L,
                                  double y_guess = 0.0, double rel_tol = 1e-12) {
  NeckSolve out;
  int &it = out.iterations;
  auto f = [&](double Y, bool &ok) {
    double v = 0.0;
    ++it;
    ok = volume_from_neck(R1, R2, h, Y, L, v);
    return v - V;
  };
  auto finish = [&](double Y) {
    out.bridge = bridge_from_neck(R1, R2, h, Y, L);
    return out;
  };

  // --- 1. secant from the warm start -------------------------------------
  if (y_guess > 0.0 && y_guess < R2) {
    bool ok0 = false, ok1 = false;
    double y0 = y_guess, f0 = f(y0, ok0);
    if (ok0) {
      double y1 = y0 * (f0 > 0.0 ? 1.0 - 1e-6 : 1.0 + 1e-6);
      double f1 = f(y1, ok1);
      for (int k = 0; ok1 && k < 30; ++k) {
        if (f1 == 0.0) return finish(y1);
        const double df = f1 - f0;
        if (df == 0.0) break;
        const double y2 = y1 - f1 * (y1 - y0) / df;
        if (!(y2 > 0.0 && y2 < R2)) break;
        if (std::fabs(y2 - y1) <= rel_tol * y2) {
          // finish() evaluates the bridge at y2 (valid or not) once
          ++it;
          const NeckSolve done = finish(y2);
          if (done.bridge.exists()) return done;
          out.bridge = Bridge();
          break;
        }
        y0 = y1; f0 = f1;
        y1 = y2; f1 = f(y1, ok1);
      }
    }
  }

  // --- 2. bracketed solve on the whole admissible range ------------------
  double lo, flo;
  bool lo_valid = true;  // (lo, flo) usable for regula falsi
  if (h < 0.0) {
    const double d = R1 + R2 + h;
    const double A = (d * d + R1 * R1 - R2 * R2) / (2.0 * d);
    lo = std::sqrt(std::max(R1 * R1 - A * A, 0.0));  // V -> 0 as Y -> R0+
    flo = -V;
  } else {
    lo = 0.0;
    // Smallest bridge at this gap: the limit Y -> 0 of the toroid.
    const detail::Meridian m = detail::meridian(R1, R2, h, 0.0, L);
    ++it;
    if (m.reason != NoBridge::None) {
      // Degenerate thread not admissible (theta close to 90 deg): bisect
      // from below; if nothing is admissible the bridge does not exist.
      flo = -V;
      lo_valid = false;
    } else {
      flo = detail::volume(R1, R2, h, 0.0, L, m) - V;
      if (flo > 0.0) { out.bridge.reason = NoBridge::GapTooLarge; return out; }
    }
  }
  double hi = R2, fhi = std::numeric_limits<double>::infinity();
  bool hi_valid = false;  // hi is an admissible point with f >= 0
  bool side_lo_last = false, side_hi_last = false;
  for (int k = 0; k < 400; ++k) {
    double y;
    if (lo_valid && hi_valid) {
      y = hi - fhi * (hi - lo) / (fhi - flo);  // regula falsi
      if (!(y > lo && y < hi)) y = 0.5 * (lo + hi);
    } else {
      y = 0.5 * (lo + hi);
    }
    bool ok = false;
    const double fy = f(y, ok);
    if (!ok) {
      // Inadmissible trial point: beyond the largest concave bridge.
      hi = y; fhi = std::numeric_limits<double>::infinity(); hi_valid = false;
    } else if (fy < 0.0) {
      lo = y; flo = fy; lo_valid = true;
      if (side_lo_last && hi_valid) fhi *= 0.5;  // Illinois modification
      side_lo_last = true; side_hi_last = false;
    } else if (fy > 0.0) {
      hi = y; fhi = fy; hi_valid = true;
      if (side_hi_last && lo_valid) flo *= 0.5;
      side_hi_last = true; side_lo_last = false;
    } else {
      return finish(y);
    }
    if (hi - lo <= rel_tol * hi) {
      if (hi_valid && lo_valid) return finish(std::fabs(fhi) < std::fabs(flo) ? hi : lo);
      if (hi_valid) return finish(hi);
      if (lo_valid && lo > 0.0) {
        // Saturated: V exceeds the largest concave bridge at this gap.  Report
        // the largest admissible bridge (its force and neck) with the reason.
        finish(lo);
        out.bridge.reason = NoBridge::VolumeTooLarge;
        return out;
      }
      out.bridge.reason = NoBridge::NoConcaveMeniscus;
      return out;
    }
  }
  out.bridge.reason = NoBridge::NoConcaveMeniscus;
  return out;
}

/** Volume of the smallest bridge at gap h >= 0 [m^3]: the toroid in the
 *  limit Y_b -> 0.  V(h, Y_b) increases with Y_b, so a bridge of volume V
 *  exists at h only if V >= min_volume_at_gap(h); this closed form is the
 *  cheap rupture test used in the hot path.  Returns +inf if not admissible. */
inline double min_volume_at_gap(double R1, double R2, double h, const Liquid &L) {
  if (!(h > 0.0)) return 0.0;
  const detail::Meridian m = detail::meridian(R1, R2, h, 0.0, L);
  if (m.reason != NoBridge::None) return std::numeric_limits<double>::infinity();
  return detail::volume(R1, R2, h, 0.0, L, m);
}

/** Rupture gap [m]: the largest gap at which a bridge of volume V exists
 *  (found by bisection on existence, to rel_tol of the gap).  Returns NaN
 *  if no gap in [0, 10 (R1+R2)] admits the volume.  Compare with
 *  rupture_gap_lian() and rupture_gap_willett() (docs/model.md). */
inline double rupture_gap(double R1, double R2, double V, const Liquid &L, double rel_tol = 1e-12) {
  double y = 0.0;
  auto exists = [&](double h) {
    NeckSolve ns = neck_from_volume(R1, R2, h, V, L, y);
    if (ns.bridge.exists()) y = ns.bridge.neck;
    return ns.bridge.exists();
  };
  const double scale = std::cbrt(V);
  double lo = -1.0;
  for (int k = 0; k <= 40; ++k) {  // first gap >= 0 where the bridge exists
    const double h = 0.05 * k * scale;
    if (exists(h)) { lo = h; break; }
  }
  if (lo < 0.0) return std::numeric_limits<double>::quiet_NaN();
  double hi = std::max(lo, scale);
  while (exists(hi)) {
    lo = hi;
    hi *= 2.0;
    if (hi > 10.0 * (R1 + R2)) return std::numeric_limits<double>::quiet_NaN();
  }
  while (hi - lo > rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    if (exists(mid)) lo = mid; else hi = mid;
  }
  return lo;
}

/** First-order model of a constant-volume bridge between exact neck
 *  solves, for the steps in between (docs/performance.md): the line through
 *  the exact bridges at the last two solves,
 *      Q(h) = Q0 + (h - h0) (Q0 - Qp) / (h0 - hp),
 *  for the neck, suction, half-filling angles and forces.  At constant V the
 *  bridge is a smooth function of the gap alone (the radii are fixed) on
 *  either side of contact, so the error at h is Q''/2 |(h - h0)(h - hp)|:
 *  with |h - h0| <= delta and |h0 - hp| <= 4 delta (the pair style keeps no
 *  line otherwise) it is at most 2.5 delta^2 max|Q''| (measured in
 *  tests/kernel/test_bridge.cpp).  At contact (h = 0) the forces have a
 *  kink (the contact disc's area, pi R0^2, grows linearly with the overlap),
 *  so a line never spans it (same_side_of_contact).
 *  The boundary force is the mean of the two contact lines' forces. */
/** An exact bridge as a line keeps it (BridgeLine::b0): what the line and
 *  the bond read of it.  No volume (the bond holds its water, constant
 *  along the line), no reason (a line is made through bridges that exist,
 *  or saturated ones, which the bond's state tells), and the boundary
 *  force as the mean of its two contact lines, the only way it is read. */
struct BridgePoint {
  double neck = 0.0;            // Y_b [m]
  double Ra = 0.0;              // meridional radius [m]
  double alpha1 = 0.0, alpha2 = 0.0;  // half-filling angles on spheres 1 and 2 [rad]
  double suction = 0.0;         // s [Pa]
  double force_gorge = 0.0;     // [N]
  double force_boundary = 0.0;  // boundary method, mean of the two contact lines [N] ([H74])
  static BridgePoint of(const Bridge &b) {
    return BridgePoint{b.neck, b.Ra, b.alpha1, b.alpha2, b.suction, b.force_gorge,
                       0.5 * (b.force_boundary1 + b.force_boundary2)};
  }
};

struct BridgeLine {
  double h0 = 0.0;               // gap of the last exact solve [m]
  double hp = 0.0;               // gap of the solve before it [m] (= h0: a flat start)
  BridgePoint b0;                // the exact bridge at h0 (what the line and the bond read of it)
  double d_neck = 0.0, d_suction = 0.0, d_alpha1 = 0.0, d_alpha2 = 0.0;  // d/dh [-], [Pa/m], [rad/m]
  double d_force_gorge = 0.0, d_force_boundary = 0.0;                     // d/dh [N/m]
  /** The exact bridge at h0 as a Bridge of volume V [m^3] (every bridge of
   *  the line holds the same water): an existing bridge (reason None) whose
   *  two boundary forces are their mean. */
  Bridge bridge0(double V) const {
    Bridge b;
    b.reason = NoBridge::None;
    b.neck = b0.neck;
    b.Ra = b0.Ra;
    b.volume = V;
    b.alpha1 = b0.alpha1;
    b.alpha2 = b0.alpha2;
    b.suction = b0.suction;
    b.force_gorge = b0.force_gorge;
    b.force_boundary1 = b.force_boundary2 = b0.force_boundary;
    return b;
  }
  /** Start a line at the exact bridge b at gap h: no slopes (hp = h). */
  static BridgeLine at(double h, const Bridge &b) {
    BridgeLine ln;
    ln.h0 = ln.hp = h;
    ln.b0 = BridgePoint::of(b);
    return ln;
  }
};

/** Default window of the line, resolve_gap [-]: the line stands in for an
 *  exact solve while the gap is within this many neck radii of the last
 *  solve (a fixed window with resolve_tol 0; the starting window of a new
 *  bond otherwise).  Chosen by accuracy: the widest fixed window (to a
 *  factor 2) whose worst error over the grid of tests/kernel/test_bridge.cpp
 *  (DefaultLineWindowWithinAccuracyTarget: radius ratios, neck ratios,
 *  contact angles, gaps) stays within 1e-5 of the exact solve for forces,
 *  suction and half-filling angles (measured 6.8e-6). */
constexpr double kDefaultResolveGap = 5e-5;

/** Default accuracy of the line, resolve_tol [-]: each bond's window grows
 *  or shrinks so that the line's error (bridge_error) at the window's edge,
 *  measured at every exact solve, stays below this (docs/performance.md,
 *  "Adaptive window").  1e-5: 2,500 times below the toroidal model's own
 *  error against Young-Laplace (2.5 % or more in the gorge force,
 *  shared/reference/physics.md). */
constexpr double kDefaultResolveTol = 1e-5;

/** The largest of six changes of a bridge's quantities, each over its
 *  scale at the reference bridge ref [-]: the gorge force over itself; the
 *  boundary force (mean of the two contact lines) over the larger of itself
 *  and the gorge force (it crosses zero near Lian's gap); the suction over
 *  gamma (1/R_a + 1/Y_b), the size of its two curvature terms (it crosses
 *  zero where the meridian turns convex); the neck and the half-filling
 *  angles over themselves.  The scales of bridge_error and line_curvature. */
inline double scaled_max(const BridgePoint &ref, const Liquid &L, double d_gorge, double d_boundary, double d_suction,
                         double d_neck, double d_alpha1, double d_alpha2) {
  const double fb = ref.force_boundary;
  double e = std::fabs(d_gorge) / ref.force_gorge;
  e = std::fmax(e, std::fabs(d_boundary) / std::fmax(std::fabs(fb), ref.force_gorge));
  e = std::fmax(e, std::fabs(d_suction) / (L.gamma * (1.0 / ref.Ra + 1.0 / ref.neck)));
  e = std::fmax(e, std::fabs(d_neck) / ref.neck);
  e = std::fmax(e, std::fabs(d_alpha1) / ref.alpha1);
  return std::fmax(e, std::fabs(d_alpha2) / ref.alpha2);
}

/** The accuracy measure of an approximate bridge a against the exact one
 *  ex at the same gap and volume [-]: their differences in the scales of
 *  scaled_max at ex. */
inline double bridge_error(const Bridge &a, const Bridge &ex, const Liquid &L) {
  const double fa = 0.5 * (a.force_boundary1 + a.force_boundary2);
  const double fb = 0.5 * (ex.force_boundary1 + ex.force_boundary2);
  return scaled_max(BridgePoint::of(ex), L, a.force_gorge - ex.force_gorge, fa - fb, a.suction - ex.suction, a.neck - ex.neck,
                    a.alpha1 - ex.alpha1, a.alpha2 - ex.alpha2);
}

/** Gaps a and b [m] on the same side of contact (both separated, h >= 0,
 *  or both overlapping): the condition for a line between them. */
inline bool same_side_of_contact(double a, double b) { return (a < 0.0) == (b < 0.0); }

/** May a line through an exact solve at gap h0 [m] stand in at gap h [m]
 *  (or, with reach 4 resolve_gap neck, may two solves at h0 and h make a
 *  line)?  |h - h0| <= reach [m], and h, h0 on the same side of contact. */
inline bool line_reaches(double h, double h0, double reach) {
  return std::fabs(h - h0) <= reach && same_side_of_contact(h, h0);
}

/** The line through exact bridges bp at gap hp and b at gap h (hp != h,
 *  same volume and kind of bridge). */
inline BridgeLine bridge_line(double hp, const BridgePoint &bp, double h, const Bridge &b) {
  BridgeLine ln;
  ln.h0 = h;
  ln.hp = hp;
  ln.b0 = BridgePoint::of(b);
  const double inv = 1.0 / (h - hp);
  ln.d_neck = (b.neck - bp.neck) * inv;
  ln.d_suction = (b.suction - bp.suction) * inv;
  ln.d_alpha1 = (b.alpha1 - bp.alpha1) * inv;
  ln.d_alpha2 = (b.alpha2 - bp.alpha2) * inv;
  ln.d_force_gorge = (b.force_gorge - bp.force_gorge) * inv;
  ln.d_force_boundary = (0.5 * (b.force_boundary1 + b.force_boundary2) - bp.force_boundary) * inv;
  return ln;
}
inline BridgeLine bridge_line(double hp, const Bridge &bp, double h, const Bridge &b) {
  return bridge_line(hp, BridgePoint::of(bp), h, b);
}

/** Half the second derivative of the bridge in the gap, c = |Q''| / 2, from
 *  two successive lines (old through solves at hp and h0, nw through h0 and
 *  h): the second divided difference (Q[h0, h] - Q[hp, h0]) / (h - hp) of
 *  each quantity, in the scales of scaled_max, the largest [1/m^2].  A
 *  line of spacing d then errs by about c r (r + d) at distance r beyond
 *  its last solve. */
inline double line_curvature(const BridgeLine &old, const BridgeLine &nw, const Liquid &L) {
  return scaled_max(nw.b0, L, nw.d_force_gorge - old.d_force_gorge, nw.d_force_boundary - old.d_force_boundary,
                    nw.d_suction - old.d_suction, nw.d_neck - old.d_neck, nw.d_alpha1 - old.d_alpha1,
                    nw.d_alpha2 - old.d_alpha2) /
         std::fabs(nw.h0 - old.hp);
}

/** The bridge on the line at gap h, of the line's volume V [m^3] (an
 *  existing bridge). */
inline Bridge bridge_on_line(const BridgeLine &ln, double h, double V) {
  Bridge b = ln.bridge0(V);
  const double dh = h - ln.h0;
  b.neck += dh * ln.d_neck;
  b.suction += dh * ln.d_suction;
  b.alpha1 += dh * ln.d_alpha1;
  b.alpha2 += dh * ln.d_alpha2;
  b.force_gorge += dh * ln.d_force_gorge;
  b.force_boundary1 = b.force_boundary2 = ln.b0.force_boundary + dh * ln.d_force_boundary;
  return b;
}

/** Capillary force a bond of bulk water applies [N], attractive positive:
 *  the boundary-method force (5) of docs/model.md (the mean of the two
 *  contact lines' values, f_boundary) [H74], [P] Sec. 2.2 step 3, floored at
 *  zero.  The exact (Young-Laplace) bridge between wetting spheres
 *  (theta < 90 deg, which the model requires) attracts them over its whole
 *  range [L93], [W00] eq. 12; the toroidal boundary force instead turns
 *  repulsive near Lian's rupture gap (equal spheres, V = 0.01 R^3: +0.041 at
 *  h = 0.2 R, -0.94 at 0.3 R) and diverges as the neck pinches off (the
 *  pressure term pi r_c^2 s with s -> -gamma/Y_b), where the gorge force (4)
 *  goes to zero.  Without the floor a stretched bulk bond pushes its grains
 *  apart ever harder (docs/model.md Sec. 5, "Bulk force floor"). */
inline double bulk_water_force(double f_boundary) { return f_boundary > 0.0 ? f_boundary : 0.0; }

/** Lian et al. (1993) rupture criterion [L93] eq. 24: h = (1 + theta/2) V^(1/3). */
inline double rupture_gap_lian(double V, const Liquid &L) { return (1.0 + 0.5 * L.theta) * std::cbrt(V); }

/** Willett et al. (2000) rupture distance [W00] eq. 9:
 *  h = (1 + theta/2) (V*^(1/3) + 0.1 V*^(2/3)) R, V* = V/R^3, R = 2 R1 R2/(R1+R2). */
inline double rupture_gap_willett(double R1, double R2, double V, const Liquid &L) {
  const double R = 2.0 * R1 * R2 / (R1 + R2);
  const double vs = V / (R * R * R);
  return (1.0 + 0.5 * L.theta) * (std::cbrt(vs) + 0.1 * std::cbrt(vs * vs)) * R;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_BRIDGE_H
