/* LIGGGHTS-Unsat -- degree of saturation on a voxel grid (never above 1).
 *
 * Summed bridge volumes can exceed the pore space once bridges overlap each
 * other or cut through third particles (pendular bridges near saturation,
 * and large bridges between large grains of a wide grading).  The sampled
 * union of unsat_water_union.h removes overlaps between bridges that share
 * a particle, but not between bridges without a common particle nor the
 * water inside particles that are not bonded to the bridge; so it can still
 * report Sr > 1 near N = 1 (measured: 1.34 on the gap-graded packing at
 * N = 0.98, docs/model.md Sec. 5).
 *
 * Here the specimen region is cut into cubic voxels of edge h; a voxel
 * whose centre lies in the region is
 *   solid  if its centre is inside any sphere,
 *   void   otherwise,
 *   wet    if it is void and its centre is in the liquid region of any
 *          bridge (unsat::in_liquid).
 * Sr_vox = wet / void.  Numerator and denominator are counts on the same
 * points, and every wet point is a void point, so 0 <= Sr_vox <= 1 holds
 * by construction, for every geometry.  The count is a midpoint-rule volume
 * with error O(h / d) at the grain and meniscus surfaces: choose h a small
 * fraction of the smallest grain (tests/kernel/test_voxels.cpp measures the
 * convergence on one bridge).
 *
 * Every voxel is counted by exactly one MPI rank (the one whose subdomain
 * holds its centre, by index ranges computed the same way on both sides of
 * a subdomain boundary), and the counts are integers: the result does not
 * depend on the number of ranks.  Marking a voxel twice is harmless, so a
 * bridge or sphere seen twice (periodic images, both ends of a bond) needs
 * no deduplication.
 *
 * Pure functions, no LIGGGHTS dependency.
 */
#ifndef LIGGGHTS_UNSAT_WATER_VOXELS_H
#define LIGGGHTS_UNSAT_WATER_VOXELS_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "unsat_water_union.h"

namespace unsat {

/** A block of voxels: centres lo + (k + 1/2) h for k in [k0, k1) per axis. */
struct VoxelRange {
  double lo[3] = {0, 0, 0};  // grid origin (corner of voxel 0) [m]
  double h = 0.0;            // voxel edge [m]
  int64_t k0[3] = {0, 0, 0}, k1[3] = {0, 0, 0};
  int64_t size() const {
    int64_t n = 1;
    for (int d = 0; d < 3; ++d) n *= std::max<int64_t>(k1[d] - k0[d], 0);
    return n;
  }
};

/** First voxel index whose centre is >= x (voxel centres lo + (k + 1/2) h). */
inline int64_t voxel_index_from(double x, double lo, double h) {
  return static_cast<int64_t>(std::ceil((x - lo) / h - 0.5));
}

struct VoxelCount {
  int64_t region = 0;  // voxel centres in the region
  int64_t solid = 0;   // ... inside a sphere
  int64_t wet = 0;     // ... not in a sphere, in a bridge's liquid
  int64_t void_count() const { return region - solid; }
};

namespace voxel_detail {

inline void clip_range(const VoxelRange &g, const double *bmin, const double *bmax, int64_t *a, int64_t *b) {
  for (int d = 0; d < 3; ++d) {
    a[d] = std::max(g.k0[d], voxel_index_from(bmin[d], g.lo[d], g.h));
    b[d] = std::min(g.k1[d], voxel_index_from(bmax[d], g.lo[d], g.h) + 1);
  }
}

}  // namespace voxel_detail

/** Count the voxels of range g whose centre satisfies inside(p) (the
 *  region), and among them the solid and the wet ones.  marks: scratch
 *  buffer (resized as needed; keep it between calls to avoid allocation). */
template <class InRegion>
VoxelCount count_voxels(const VoxelRange &g, InRegion inside, const Ball *balls, int n_balls,
                        const BridgeShape *shapes, int n_shapes, std::vector<unsigned char> &marks) {
  VoxelCount out;
  const int64_t n = g.size();
  if (n <= 0) return out;
  const int64_t nx = g.k1[0] - g.k0[0], ny = g.k1[1] - g.k0[1];
  marks.assign(static_cast<size_t>(n), 0);
  auto centre = [&](int64_t i, int64_t j, int64_t k, double *p) {
    p[0] = g.lo[0] + (static_cast<double>(i) + 0.5) * g.h;
    p[1] = g.lo[1] + (static_cast<double>(j) + 0.5) * g.h;
    p[2] = g.lo[2] + (static_cast<double>(k) + 0.5) * g.h;
  };
  auto at = [&](int64_t i, int64_t j, int64_t k) -> unsigned char & {
    return marks[static_cast<size_t>((k - g.k0[2]) * ny * nx + (j - g.k0[1]) * nx + (i - g.k0[0]))];
  };
  const unsigned char SOLID = 1, WET = 2;
  int64_t a[3], b[3];
  double p[3];
  for (int q = 0; q < n_balls; ++q) {
    const Ball &s = balls[q];
    const double bmin[3] = {s.x[0] - s.r, s.x[1] - s.r, s.x[2] - s.r};
    const double bmax[3] = {s.x[0] + s.r, s.x[1] + s.r, s.x[2] + s.r};
    voxel_detail::clip_range(g, bmin, bmax, a, b);
    const double r2 = s.r * s.r;
    for (int64_t k = a[2]; k < b[2]; ++k)
      for (int64_t j = a[1]; j < b[1]; ++j)
        for (int64_t i = a[0]; i < b[0]; ++i) {
          centre(i, j, k, p);
          const double dx = p[0] - s.x[0], dy = p[1] - s.x[1], dz = p[2] - s.x[2];
          if (dx * dx + dy * dy + dz * dz < r2) at(i, j, k) |= SOLID;
        }
  }
  for (int q = 0; q < n_shapes; ++q) {
    const BridgeShape &s = shapes[q];
    if (!s.ok) continue;
    // the liquid lies within ymax of the axis segment between the contact planes
    double bmin[3], bmax[3];
    for (int d = 0; d < 3; ++d) {
      const double e1 = s.c1[d] + s.z1 * s.e[d], e2 = s.c1[d] + s.z2 * s.e[d];
      bmin[d] = std::min(e1, e2) - s.ymax;
      bmax[d] = std::max(e1, e2) + s.ymax;
    }
    voxel_detail::clip_range(g, bmin, bmax, a, b);
    for (int64_t k = a[2]; k < b[2]; ++k)
      for (int64_t j = a[1]; j < b[1]; ++j)
        for (int64_t i = a[0]; i < b[0]; ++i) {
          unsigned char &m = at(i, j, k);
          if (m) continue;  // solid, or already wet
          centre(i, j, k, p);
          if (in_liquid(s, p)) m = WET;
        }
  }
  for (int64_t k = g.k0[2]; k < g.k1[2]; ++k)
    for (int64_t j = g.k0[1]; j < g.k1[1]; ++j)
      for (int64_t i = g.k0[0]; i < g.k1[0]; ++i) {
        centre(i, j, k, p);
        if (!inside(p)) continue;
        ++out.region;
        const unsigned char m = at(i, j, k);
        if (m & SOLID) ++out.solid;
        else if (m & WET) ++out.wet;
      }
  return out;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_WATER_VOXELS_H
