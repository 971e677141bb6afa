/* LIGGGHTS-Unsat -- the floor of the water model's cost per bridge (issue 6).
 *
 * Times the pure kernel (src_ext/kernel/unsat_bridge.h, unsat_water_network.h), no
 * LIGGGHTS: whatever program computes these bridges -- inside LIGGGHTS'
 * neighbour lists or outside them -- does at least this work for each bridge
 * in each time step.  Together with the plain-Hertz step measured by
 * bench/run_bench.py it bounds the ratio any implementation of this physics
 * can reach (docs/performance.md, "The floor of the physics").
 *
 * Population: n bridges between spheres of radii 0.45 / 0.50 / 0.55 mm (the
 * three classes of bench/packing.in), water of neck ratio N = 0.6 formed at
 * a gap drawn in [0, 0.02 R] (the formation range of bench/cost.in), moved to
 * a gap drawn between a 1e-4 R overlap and 60 % of the rupture gap (where
 * the bridges of a settled packing lie).  Water 0.0728 N/m, theta 0.
 *
 * Timed per bridge (median of --repeat sweeps over the population):
 *   line   the bridge on its line between solves (unsat::bridge_on_line)
 *   solve  a warm-started neck solve after the gap moved by 4 resolve_gap
 *          times the neck (the pair style's solve: unsat::neck_from_volume
 *          from the line's neck), 1e-12 relative
 *   eval   one bridge from a given neck (meridian, volume, forces)
 *   tri    one bulk-triangle test (three cap-overlap tests, unsat::bulk_triangle)
 * and the line's largest relative force error at resolve_gap 2e-5, 2e-4 and
 * 1e-3 (the pair style's worst case: solves 4 g necks apart, used g necks on).
 *
 * Usage: kernel_floor [n_bridges] [repeats]   (default 50000 5); prints JSON.
 */
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "unsat_bridge.h"
#include "unsat_water_network.h"

namespace {

struct Sample {
  double R1, R2, V, h;     // radii [m], volume [m^3], gap of the last solve [m]
  unsat::BridgeLine line;  // through the solves at h - 4 resolve_gap neck and h (line.b0: the bridge at h)
};

template <class F>
double median_ns_per_item(int repeats, int n, F &&sweep) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    sweep();
    const auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char **argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 50000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  if (n < 1 || repeats < 1) {
    std::fprintf(stderr, "usage: kernel_floor [n_bridges >= 1] [repeats >= 1]\n");
    return 2;
  }
  const unsat::Liquid L = unsat::make_liquid(0.0728, 0.0);
  const double resolve_gap = unsat::kDefaultResolveGap;  // the pair style's default [-]
  std::mt19937_64 rng(20261215);
  std::uniform_int_distribution<int> cls(0, 2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double radii[3] = {0.45e-3, 0.50e-3, 0.55e-3};  // m

  std::vector<Sample> s;
  s.reserve(n);
  while (static_cast<int>(s.size()) < n) {
    Sample a;
    a.R1 = radii[cls(rng)];
    a.R2 = radii[cls(rng)];
    if (a.R2 > a.R1) std::swap(a.R1, a.R2);  // the kernel's convention: R2 the smaller
    const double hf = 0.02 * a.R2 * u01(rng);
    const unsat::Bridge b0 = unsat::bridge_from_neck_ratio(a.R1, a.R2, hf, 0.6, L);
    if (!b0.exists()) continue;
    a.V = b0.volume;
    const double hr = unsat::rupture_gap(a.R1, a.R2, a.V, L, 1e-6);
    a.h = -1e-4 * a.R2 + u01(rng) * (0.6 * hr + 1e-4 * a.R2);
    const unsat::NeckSolve at = unsat::neck_from_volume(a.R1, a.R2, a.h, a.V, L);
    if (!at.bridge.exists()) continue;
    // the previous solve, 4 resolve_gap necks closer, on the same side of contact
    const double hp = a.h - 4.0 * resolve_gap * at.bridge.neck;
    if (!unsat::same_side_of_contact(hp, a.h)) continue;
    const unsat::NeckSolve prev = unsat::neck_from_volume(a.R1, a.R2, hp, a.V, L);
    if (!prev.bridge.exists()) continue;
    a.line = unsat::bridge_line(hp, prev.bridge, a.h, at.bridge);
    s.push_back(a);
  }

  // the next step's gap: moved by 4 resolve_gap necks again (beyond the line)
  std::vector<double> hnext(n), hline(n);
  for (int k = 0; k < n; ++k) {
    const double dn = s[k].line.b0.neck * resolve_gap;
    hnext[k] = s[k].h + 4.0 * dn;
    hline[k] = s[k].h + 0.5 * dn;
  }

  double sink = 0.0;
  long iterations = 0;
  const double t_line = median_ns_per_item(repeats, n, [&] {
    for (int k = 0; k < n; ++k) {
      const unsat::Bridge b = unsat::bridge_on_line(s[k].line, hline[k], s[k].V);
      sink += b.force_gorge + b.force_boundary1 + b.suction * 1e-12;
    }
  });
  const double t_solve = median_ns_per_item(repeats, n, [&] {
    iterations = 0;
    for (int k = 0; k < n; ++k) {
      // the warm start the pair style uses: the line's neck at the next gap
      const double yl = s[k].line.b0.neck + (hnext[k] - s[k].h) * s[k].line.d_neck;
      const unsat::NeckSolve ns = unsat::neck_from_volume(s[k].R1, s[k].R2, hnext[k], s[k].V, L, yl);
      iterations += ns.iterations;
      sink += ns.bridge.force_gorge;
    }
  });
  const double t_eval = median_ns_per_item(repeats, n, [&] {
    for (int k = 0; k < n; ++k) {
      const unsat::Bridge b = unsat::bridge_from_neck(s[k].R1, s[k].R2, hnext[k], s[k].line.b0.neck, L);
      sink += b.force_gorge;
    }
  });

  // bulk-triangle tests: three centres at mutual gaps near contact, caps of
  // the population's half-filling angles
  std::vector<double> xs(9 * static_cast<size_t>(n)), al(6 * static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double d = 2.0 * radii[1] * (1.0 + 0.02 * u01(rng));
    double *x = &xs[9 * static_cast<size_t>(k)];
    x[0] = 0.0; x[1] = 0.0; x[2] = 0.0;
    x[3] = d; x[4] = 0.0; x[5] = 0.0;
    x[6] = 0.5 * d; x[7] = 0.866 * d * (1.0 + 0.05 * u01(rng)); x[8] = 0.1 * d * u01(rng);
    for (int m = 0; m < 6; ++m) al[6 * static_cast<size_t>(k) + m] = s[(k + m) % n].line.b0.alpha1;
  }
  long nbulk = 0;
  const double t_tri = median_ns_per_item(repeats, n, [&] {
    nbulk = 0;
    for (int k = 0; k < n; ++k) {
      const double *x = &xs[9 * static_cast<size_t>(k)];
      const double *a = &al[6 * static_cast<size_t>(k)];
      nbulk += unsat::bulk_triangle(x, x + 3, x + 6, a[0], a[1], a[2], a[3], a[4], a[5]);
    }
  });

  // the line's error against resolve_gap g: the pair style's worst case, the
  // line through solves 4 g necks apart used g necks beyond the last one;
  // largest error of the gorge and boundary forces over the population,
  // relative to the gorge force (the bridge's force scale: the boundary force
  // passes through zero near Lian's gap, docs/model.md Sec. 5)
  const double gs[3] = {2e-5, 2e-4, 1e-3};
  double err[3] = {0.0, 0.0, 0.0};
  for (int m = 0; m < 3; ++m) {
    for (int k = 0; k < n; ++k) {
      const Sample &a = s[k];
      const double y = a.line.b0.neck, h0 = a.h, hp = h0 - 4.0 * gs[m] * y, h = h0 + gs[m] * y;
      if (!unsat::same_side_of_contact(hp, h) || !unsat::same_side_of_contact(h0, h)) continue;
      const unsat::NeckSolve sp = unsat::neck_from_volume(a.R1, a.R2, hp, a.V, L, y);
      const unsat::NeckSolve s0 = unsat::neck_from_volume(a.R1, a.R2, h0, a.V, L, y);
      const unsat::NeckSolve se = unsat::neck_from_volume(a.R1, a.R2, h, a.V, L, y);
      if (!sp.bridge.exists() || !s0.bridge.exists() || !se.bridge.exists()) continue;
      const unsat::Bridge bl = unsat::bridge_on_line(unsat::bridge_line(hp, sp.bridge, h0, s0.bridge), h, a.V);
      const double fb = 0.5 * (se.bridge.force_boundary1 + se.bridge.force_boundary2);
      err[m] = std::max(err[m], std::fabs(bl.force_gorge - se.bridge.force_gorge) / std::fabs(se.bridge.force_gorge));
      err[m] = std::max(err[m], std::fabs(bl.force_boundary1 - fb) / std::fabs(se.bridge.force_gorge));
    }
  }

  std::printf("{\"bridges\": %d, \"repeats\": %d, \"ns_line\": %.2f, \"ns_solve\": %.2f, "
              "\"evaluations_per_solve\": %.3f, \"ns_eval\": %.2f, \"ns_triangle\": %.2f, "
              "\"bulk_triangle_share\": %.3f, \"line_error_2e-5\": %.3g, \"line_error_2e-4\": %.3g, "
              "\"line_error_1e-3\": %.3g, \"sink\": %.6g}\n",
              n, repeats, t_line, t_solve, static_cast<double>(iterations) / n, t_eval, t_tri,
              static_cast<double>(nbulk) / n, err[0], err[1], err[2], sink);
  return 0;
}
