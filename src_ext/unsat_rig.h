/* LIGGGHTS-Unsat -- resilient-modulus rig: pure functions (no LIGGGHTS).
 *
 * For the membrane and servo-platen fixes of issue 4 (work in progress):
 *   - AASHTO T307 loading: haversine pulse, subgrade sequence table;
 *   - per-cycle resilient modulus Mr = sigma_cyclic / epsilon_r (Seed et al.
 *     1962; paper Eq. 3);
 *   - membrane geometry: vector areas of a closed triangulated surface
 *     shared out to its vertices, and the enclosed volume.
 *
 * Units: stresses in Pa, times in s, lengths in m, strains dimensionless.
 * Sources: [T307] AASHTO T 307-99 (2017), Sec. 8 and Table 1 (subgrade);
 * [PH] shared/reference/physics.md Sec. 3; [L17] Li et al. (2017) flexible
 * membrane: pressure force on each membrane ball = p x its share of the
 * surface's vector area.
 */
#ifndef LIGGGHTS_UNSAT_RIG_H
#define LIGGGHTS_UNSAT_RIG_H

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace unsat {
namespace rig {

constexpr double kPiRig = 3.14159265358979323846;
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
  return contact + cyclic * 0.5 * (1.0 - std::cos(2.0 * kPiRig * tau / t_load));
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

}  // namespace rig
}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_RIG_H
