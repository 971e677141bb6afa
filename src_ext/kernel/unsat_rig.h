/* LIGGGHTS-Unsat -- resilient-modulus rig: pure functions (no LIGGGHTS).
 *
 * For the membrane, servo-platen and damping fixes:
 *   - AASHTO T307 loading: haversine pulse, subgrade sequence table;
 *   - per-cycle resilient modulus Mr = sigma_cyclic / epsilon_r (Seed et al.
 *     1962; paper Eq. 3);
 *   - membrane geometry: vector areas of a closed triangulated surface
 *     shared out to its vertices, and the enclosed volume;
 *   - PFC's local damping of a ball's force and moment.
 *
 * Units: stresses in Pa, times in s, lengths in m, strains dimensionless.
 * Sources: [T307] AASHTO T 307-99 (2017), Sec. 8 and Table 1 (subgrade);
 * [PH] shared/reference/physics.md Sec. 3; [L17] Li et al. (2017) flexible
 * membrane: pressure force on each membrane ball = p x its share of the
 * surface's vector area; [C87] Cundall (1987), Distinct element models of
 * rock and soil structure, in Analytical and Computational Methods in
 * Engineering Rock Mechanics, Allen & Unwin, 129-163 (local damping);
 * [PFC-LD] Itasca (2014), PFC 5.0 documentation, "Local damping".
 */
#ifndef LIGGGHTS_UNSAT_RIG_H
#define LIGGGHTS_UNSAT_RIG_H

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "unsat_constants.h"

namespace unsat {
namespace rig {

constexpr double kKPa = 1000.0;  // Pa per kPa

/** One T307 loading sequence ([T307] Table 1, subgrade soils; [PH] Sec. 3). */
struct Sequence {
  int id;                // 0 = conditioning, 1..15
  double confining;      // Pa
  double max_axial;      // Pa
  double cyclic;         // Pa, 0.9 max_axial
  double contact;        // Pa, 0.1 max_axial
  int cycles;            // load repetitions
};

/** The subgrade table: conditioning 41.4 / 27.6 kPa (500 cycles), then
 *  sequences 1-5 at 41.4 kPa confining, 6-10 at 27.6, 11-15 at 13.8, each
 *  with maximum axial stress 13.8, 27.6, 41.4, 55.2, 68.9 kPa (100 cycles). */
inline Sequence t307_sequence(int id) {
  if (id < 0 || id > 15) throw std::invalid_argument("T307 sequence must be 0 (conditioning) to 15");
  static const double confining[3] = {41.4, 27.6, 13.8};
  static const double axial[5] = {13.8, 27.6, 41.4, 55.2, 68.9};
  Sequence s;
  s.id = id;
  if (id == 0) {
    s.confining = 41.4 * kKPa;
    s.max_axial = 27.6 * kKPa;
    s.cycles = 500;
  } else {
    s.confining = confining[(id - 1) / 5] * kKPa;
    s.max_axial = axial[(id - 1) % 5] * kKPa;
    s.cycles = 100;
  }
  s.cyclic = 0.9 * s.max_axial;
  s.contact = 0.1 * s.max_axial;
  return s;
}

/** Target axial (deviator) stress at time t [s] for haversine pulses:
 *  contact + cyclic (1 - cos(2 pi tau / t_load)) / 2 during the loading part
 *  tau < t_load of each period t_load + t_rest, contact during the rest
 *  ([T307] Sec. 8: 0.1 s load, 0.9 s rest). */
inline double haversine_stress(double t, double t_load, double t_rest, double contact, double cyclic) {
  const double period = t_load + t_rest;
  double tau = std::fmod(t, period);
  if (tau < 0.0) tau += period;
  if (tau >= t_load) return contact;
  return contact + cyclic * 0.5 * (1.0 - std::cos(2.0 * kPi * tau / t_load));
}

/** Where a loading programme is at time t: a hold at the contact stress
 *  before each sequence (the target ramps smoothly, haversine-shaped, from
 *  the previous level to the new contact stress over the first half of the
 *  hold), then `cycles` haversine cycles of t_load + t_rest each.  After the
 *  last cycle the target stays at the last contact stress. */
struct LoadPoint {
  int seq = 0;        // index into the programme's sequences
  int cycle = 0;      // 1-based cycle in the sequence, 0 during a hold
  bool done = false;  // past the end of the programme
  double target = 0;  // target deviator stress [Pa]
  double rate = 0;    // its time derivative [Pa/s]
};

struct Programme {
  std::vector<Sequence> seqs;
  std::vector<int> cycles;  // cycles per sequence
  double t_load = 0.1, t_rest = 0.9, hold = 0.9;  // s
  double q_start = 0.0;     // deviator at the start of the first hold [Pa]

  double duration() const {
    double t = 0.0;
    for (size_t k = 0; k < seqs.size(); ++k) t += hold + cycles[k] * (t_load + t_rest);
    return t;
  }

  LoadPoint at(double t) const {
    LoadPoint p;
    double t0 = 0.0, prev = q_start;
    for (size_t k = 0; k < seqs.size(); ++k) {
      const double c = seqs[k].contact, cy = seqs[k].cyclic;
      p.seq = static_cast<int>(k);
      if (t < t0 + hold) {  // hold: ramp from prev to the new contact stress
        const double th = 0.5 * hold, tau = t - t0;
        if (tau < th) {
          p.target = prev + (c - prev) * 0.5 * (1.0 - std::cos(kPi * tau / th));
          p.rate = (c - prev) * 0.5 * kPi / th * std::sin(kPi * tau / th);
        } else {
          p.target = c;
        }
        return p;
      }
      t0 += hold;
      const double period = t_load + t_rest, tend = t0 + cycles[k] * period;
      if (t < tend) {
        const int n = static_cast<int>((t - t0) / period);
        const double tau = (t - t0) - n * period;
        p.cycle = n + 1;
        p.target = haversine_stress(tau, t_load, t_rest, c, cy);
        p.rate = tau < t_load ? cy * 0.5 * (2.0 * kPi / t_load) * std::sin(2.0 * kPi * tau / t_load) : 0.0;
        return p;
      }
      t0 = tend;
      prev = c;
    }
    p.done = true;
    p.target = prev;
    return p;
  }
};

/** Feedback gains that the specimen can follow: the error cannot be
 *  corrected faster than a stress wave crosses the specimen, T = H sqrt(rho /
 *  M) (H height [m], rho bulk density [kg/m^3], M axial modulus [Pa]), so the
 *  proportional gain is capped at 0.3 / T [1/s] (docs/rig.md); the integral
 *  gain follows as w^2 / 8 unless given.  rho <= 0: no cap. */
inline double servo_gain_cap(double w, double H, double rho, double M) {
  if (!(rho > 0.0) || !(M > 0.0) || !(H > 0.0)) return w;
  const double T = H * std::sqrt(rho / M);
  return std::min(w, 0.3 / T);
}

/** The platen's compression velocity [m/s] (positive shortens the
 *  specimen): feed-forward of the target's rate through the specimen's
 *  stiffness on the current branch, plus proportional-integral feedback,
 *    u = H (rate / M_ff + (w e + wi integral of e dt) / M_fb),  |u| <= vmax,
 *  H the specimen height [m], M_ff the axial modulus of the branch the
 *  target is on (loading or unloading) and M_fb the one the feedback is
 *  scaled with [Pa], e the stress error target - measured [Pa], w [1/s] and
 *  wi [1/s^2] the gains (docs/rig.md).  With exact moduli the error decays
 *  as exp(-w t). */
inline double servo_velocity(double H, double M_ff, double M_fb, double rate, double e, double integ, double w,
                             double wi, double vmax) {
  const double u = H * (rate / M_ff + (w * e + wi * integ) / M_fb);
  return std::max(-vmax, std::min(vmax, u));
}

/** Peak (amplitude) compensation, as servo-hydraulic testers do it ("peak
 *  control"): the feedback loop follows the command
 *    q_cmd = contact + g (q* - contact),
 *  and after each cycle the gain g [-] is corrected by the ratio of the
 *  target cyclic amplitude to the achieved one (peak - contact stress) [Pa]:
 *    g' = g (1 + relax (target / achieved - 1)),  0.5 <= g' <= 2.
 *  On a repeatable (linear) specimen the peak error shrinks by the factor
 *  1 - relax per cycle (docs/rig.md, "Peak control").  A cycle whose
 *  achieved amplitude is below a fifth of the target (lost contact,
 *  failure) leaves g as it is. */
inline double peak_gain_update(double g, double target_amp, double achieved_amp, double relax = 0.8) {
  if (!(target_amp > 0.0) || !(achieved_amp > 0.2 * target_amp) || !std::isfinite(achieved_amp)) return g;
  const double gn = g * (1.0 + relax * (target_amp / achieved_amp - 1.0));
  return std::max(0.5, std::min(2.0, gn));
}

/** What one loading cycle gives ([T307] Sec. 10; [PH] Sec. 3). */
struct CycleResult {
  double stress_max, stress_min;  // measured axial stress, Pa
  double strain_max;              // peak axial strain in the cycle
  double strain_end;              // strain at the end of the rest (permanent)
  double strain_start;            // strain at the start of the cycle
  double recoverable;             // strain_max - strain_end
  double permanent_increment;     // strain_end - strain_start
  double mr;                      // (stress_max - stress_min) / recoverable, Pa
};

/** Records (stress, strain) samples of one cycle and evaluates it. */
class CycleRecorder {
 public:
  void start(double strain) {
    n_ = 0;
    strain_start_ = strain;
  }
  void add(double stress, double strain) {
    if (n_ == 0) { smax_ = smin_ = stress; emax_ = strain; }
    smax_ = std::max(smax_, stress);
    smin_ = std::min(smin_, stress);
    emax_ = std::max(emax_, strain);
    eend_ = strain;
    ++n_;
  }
  int samples() const { return n_; }
  /** Everything the recorder holds (for restart files), and back. */
  std::array<double, 6> state() const { return {double(n_), smax_, smin_, emax_, eend_, strain_start_}; }
  void set_state(const std::array<double, 6> &s) {
    n_ = static_cast<int>(s[0]); smax_ = s[1]; smin_ = s[2]; emax_ = s[3]; eend_ = s[4]; strain_start_ = s[5];
  }
  CycleResult finish() const {
    CycleResult r;
    r.stress_max = smax_;
    r.stress_min = smin_;
    r.strain_max = emax_;
    r.strain_end = eend_;
    r.strain_start = strain_start_;
    r.recoverable = emax_ - eend_;
    r.permanent_increment = eend_ - strain_start_;
    r.mr = r.recoverable > 0.0 ? (smax_ - smin_) / r.recoverable : 0.0;
    return r;
  }

 private:
  int n_ = 0;
  double smax_ = 0, smin_ = 0, emax_ = 0, eend_ = 0, strain_start_ = 0;
};

typedef std::array<double, 3> Vec3;

/** Vector areas of a closed triangulated surface shared out to its
 *  vertices: each triangle's (1/2)(b - a) x (c - a) goes one third to each
 *  corner ([L17]).  Triangles are oriented outwards (counter-clockwise seen
 *  from outside).  The pressure force on vertex k is -p A_k (pushing
 *  inwards) -- summed over a closed surface the A_k vanish exactly, so the
 *  net pressure force is zero. */
inline std::vector<Vec3> vertex_vector_areas(const std::vector<Vec3> &x, const std::vector<std::array<int, 3>> &tri) {
  std::vector<Vec3> A(x.size(), Vec3{0.0, 0.0, 0.0});
  for (const std::array<int, 3> &t : tri) {
    const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    for (int k = 0; k < 3; ++k)
      for (int c3 = 0; c3 < 3; ++c3) A[t[k]][c3] += n[c3] / 6.0;  // (1/2) n / 3
  }
  return A;
}

/** Volume enclosed by a closed, outward-oriented triangulated surface:
 *  sum over triangles of a . (b x c) / 6 (divergence theorem). */
inline double enclosed_volume(const std::vector<Vec3> &x, const std::vector<std::array<int, 3>> &tri) {
  double v = 0.0;
  for (const std::array<int, 3> &t : tri) {
    const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

/** The membrane's ball lattice ([L17]; paper Fig. 8): nz rings of nt balls
 *  on a cylinder, odd rings turned by half a step so that the balls sit in
 *  a close-packed (triangular) net.  Ball (i, j) -- i around, j along the
 *  axis -- has index k = j nt + i.  Triangles are oriented outwards; closed()
 *  adds two cap fans to centre vertices nt nz (bottom) and nt nz + 1 (top). */
struct MembraneGrid {
  int nt = 0, nz = 0;

  int index(int i, int j) const { return j * nt + ((i % nt) + nt) % nt; }
  /** Angular position of ball (i, j) in units of the step 2 pi / nt. */
  double phase(int i, int j) const { return i + 0.5 * (j % 2); }

  /** The up-to-6 neighbours of ball (i, j), counter-clockwise seen from
   *  outside (E, NE, NW, W, SW, SE); -1 beyond the end rings. */
  std::array<int, 6> neighbours(int i, int j) const {
    std::array<int, 6> n;
    const int o = j % 2;  // row j+-1 neighbours at i-1+o, i+o
    n[0] = index(i + 1, j);
    n[1] = j + 1 < nz ? index(i + o, j + 1) : -1;
    n[2] = j + 1 < nz ? index(i - 1 + o, j + 1) : -1;
    n[3] = index(i - 1, j);
    n[4] = j > 0 ? index(i - 1 + o, j - 1) : -1;
    n[5] = j > 0 ? index(i + o, j - 1) : -1;
    return n;
  }

  /** Triangles of the tube between rings, 2 nt per band, outward. */
  std::vector<std::array<int, 3>> tube() const {
    std::vector<std::array<int, 3>> t;
    t.reserve(2 * nt * (nz - 1));
    for (int j = 0; j + 1 < nz; ++j)
      for (int i = 0; i < nt; ++i) {
        if (j % 2 == 0) {
          t.push_back({index(i, j), index(i + 1, j), index(i, j + 1)});
          t.push_back({index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
        } else {
          t.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
          t.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
        }
      }
    return t;
  }

  /** tube() closed by the two end caps (fans to vertices nt nz, nt nz + 1). */
  std::vector<std::array<int, 3>> closed() const {
    std::vector<std::array<int, 3>> t = tube();
    const int c0 = nt * nz, c1 = nt * nz + 1;
    for (int i = 0; i < nt; ++i) {
      t.push_back({c0, index(i + 1, 0), index(i, 0)});
      t.push_back({c1, index(i, nz - 1), index(i + 1, nz - 1)});
    }
    return t;
  }

  /** Ideal ball centres on a cylinder of radius r about (xc, yc), rings
   *  from z0 to z1 (nz >= 2), followed by the two cap centres. */
  std::vector<Vec3> positions(double xc, double yc, double r, double z0, double z1) const {
    std::vector<Vec3> x(nt * nz + 2);
    const double step = 2.0 * kPi / nt, dz = (z1 - z0) / (nz - 1);
    for (int j = 0; j < nz; ++j)
      for (int i = 0; i < nt; ++i) {
        const double a = phase(i, j) * step;
        x[index(i, j)] = Vec3{xc + r * std::cos(a), yc + r * std::sin(a), z0 + j * dz};
      }
    x[nt * nz] = Vec3{xc, yc, z0};
    x[nt * nz + 1] = Vec3{xc, yc, z0 + (nz - 1) * dz};
    return x;
  }

  /** A grid of balls of diameter d on a cylinder of radius r between z0 and
   *  z1: nt = round(2 pi r / d) balls per ring (at least 6); ring spacing as
   *  close as possible to the close-packed d sqrt(3)/2 with the end rings on
   *  z0 and z1. */
  static MembraneGrid for_cylinder(double r, double z0, double z1, double d) {
    MembraneGrid g;
    g.nt = std::max(6, static_cast<int>(std::lround(2.0 * kPi * r / d)));
    g.nz = std::max(2, static_cast<int>(std::lround((z1 - z0) / (d * std::sqrt(3.0) / 2.0))) + 1);
    return g;
  }
};

/** Vector area of one vertex v from its ring of neighbours n[0..5]
 *  (counter-clockwise seen from outside): one third of each triangle
 *  (v, n_k, n_k+1), i.e. sum_k (n_k - v) x (n_k+1 - v) / 6 ([L17]), over the
 *  triangles whose two neighbours are present (all six inside the tube, three
 *  on an end ring).  Equal to vertex_vector_areas() of MembraneGrid::tube(). */
inline Vec3 vertex_area_from_ring(const Vec3 &v, const Vec3 *n, const bool *present = nullptr) {
  Vec3 A{0.0, 0.0, 0.0};
  for (int k = 0; k < 6; ++k) {
    if (present && !(present[k] && present[(k + 1) % 6])) continue;  // no triangle beyond an end ring
    const Vec3 &b = n[k], &c = n[(k + 1) % 6];
    const double u[3] = {b[0] - v[0], b[1] - v[1], b[2] - v[2]};
    const double w[3] = {c[0] - v[0], c[1] - v[1], c[2] - v[2]};
    A[0] += (u[1] * w[2] - u[2] * w[1]) / 6.0;
    A[1] += (u[2] * w[0] - u[0] * w[2]) / 6.0;
    A[2] += (u[0] * w[1] - u[1] * w[0]) / 6.0;
  }
  return A;
}

/** Force on ball a from an elastic link to ball b: k (L - L0) along a->b
 *  (stiffness k [N/m], rest length L0 [m]); with compression = false the
 *  link is slack when shorter than L0 (a rubber membrane buckles rather
 *  than carry hoop compression; docs/rig.md).  Beyond the stop length
 *  L_stop [m] a second, stiff spring k_stop [N/m] adds k_stop (L - L_stop):
 *  the net stays soft for the specimen's bulging but no grain can push two
 *  balls apart and slip through (docs/rig.md, "Link stop"). */
inline Vec3 link_force(const Vec3 &a, const Vec3 &b, double L0, double k, bool compression, double L_stop = 0.0,
                       double k_stop = 0.0) {
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double L = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(L > 0.0) || (!compression && L <= L0)) return Vec3{0.0, 0.0, 0.0};
  double F = k * (L - L0);
  if (k_stop > 0.0 && L > L_stop) F += k_stop * (L - L_stop);
  const double s = F / L;
  return Vec3{s * d[0], s * d[1], s * d[2]};
}

/** The membrane's balls carry the pressure on the surface through their
 *  centres, radius Rbar, but the specimen's surface is the balls' inner
 *  envelope, radius Rbar - d/2: for a cylinder the lateral areas are in the
 *  ratio (Rbar - d/2) / Rbar.  Scaling every ball's vector area by this one
 *  factor loads the specimen with the pressure itself and keeps the net
 *  force on the closed surface zero (docs/rig.md; without it the specimen
 *  carries p (1 + d / (2 (Rbar - d/2))), the error Qu et al. 2019 relate to
 *  the diameter ratio). */
inline double inner_envelope_factor(double Rbar, double d) {
  if (!(Rbar > 0.5 * d)) return 1.0;
  return (Rbar - 0.5 * d) / Rbar;
}

/** Sum of the vertex vector areas' magnitudes: the surface area the
 *  pressure acts on ([L17]). */
inline double vector_area_magnitude_sum(const std::vector<Vec3> &A, size_t n) {
  double s = 0.0;
  for (size_t k = 0; k < n; ++k) s += std::sqrt(A[k][0] * A[k][0] + A[k][1] * A[k][1] + A[k][2] * A[k][2]);
  return s;
}

/** PFC's local (non-viscous) damping of one force or moment component
 *  [C87][PFC-LD]: F - alpha |F| sign(v), with v the matching velocity or
 *  angular velocity component (F unchanged where v = 0). */
inline double local_damping(double force, double velocity, double alpha) {
  if (velocity == 0.0) return force;
  return force - alpha * std::fabs(force) * (velocity > 0.0 ? 1.0 : -1.0);
}

}  // namespace rig
}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_RIG_H
