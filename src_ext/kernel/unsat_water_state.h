/* LIGGGHTS-Unsat -- state shared by the cohesion model capillary/unsat and
 * the fixes unsat/water and unsat/bonds of one LIGGGHTS instance.
 *
 * The cohesion model lives inside the granular pair style, which LIGGGHTS
 * does not expose; the fix finds it through this registry, keyed by the
 * LAMMPS instance.  The model writes per-pass tallies here; the fix reads
 * them (and sums them over ranks) and posts wetting requests.
 * Pure data, no LIGGGHTS headers.
 */
#ifndef LIGGGHTS_UNSAT_WATER_STATE_H
#define LIGGGHTS_UNSAT_WATER_STATE_H

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "unsat_bond.h"
#include "unsat_exact_sum.h"
#include "unsat_region_volume.h"

namespace unsat {

/** Layout of the per-atom auxiliary array (fix property/atom unsatAtomAux). */
enum AuxIndex : int {
  A_W0 = 0,        // particle-held water at the start of the pass [m^3] (ghost copy)
  A_CCUR = 1,      // pending bonds marked at step A_CCUR_STEP
  A_CCUR_STEP = 2,
  A_CPREV = 3,     // pending bonds marked at step A_CPREV_STEP (formed now)
  A_CPREV_STEP = 4,
  A_COUNT = 5
};

/** Sums over the bonds this rank owns (each bond on exactly one rank).
 *  The events are counted during the pass; the water sums are made from the
 *  stored bonds only when they are read (WaterState::compute_tallies), not
 *  every step. */
struct PassTally {
  // counted during the pass
  double n_pending = 0;
  double n_solves = 0, n_iterations = 0;
  double n_line = 0;  // bridges updated on their line, without a neck solve
  double n_ruptured = 0, n_formed = 0;
  // from the bonds, by compute_tallies
  ExactSum v_bridge;    // bridge water [m^3]
  ExactSum vs_bridge;   // sum of volume x suction [m^3 Pa]
  ExactSum v_meniscus;  // water of meniscus bonds [m^3]
  ExactSum v_bulk;      // water of bulk bonds [m^3]
  double n_bridge = 0, n_saturated = 0;
  double n_meniscus = 0, n_bulk = 0;
  void clear_events() { n_pending = n_solves = n_iterations = n_line = n_ruptured = n_formed = 0; }
  void clear_water() {
    v_bridge.clear(); vs_bridge.clear(); v_meniscus.clear(); v_bulk.clear();
    n_bridge = n_saturated = n_meniscus = n_bulk = 0;
  }
};

struct WaterState {
  // model configuration (from fix property/global and the pair style's
  // keywords, read and validated at init: unsat::validate_params)
  BondParams params;

  // bulk triangles (tags a < b < c) of the last pass, collected only when
  // collect_triangles is set (fix unsat/water computes clusters from them)
  bool collect_triangles = false;
  std::vector<int64_t> triangles;
  // keys (smaller tag << 32 | larger tag) of the wet bonds this rank owned
  // at the last collecting pass, and the bulk cluster ids of those in a
  // cluster then (sorted by key; fix unsat/water, compute_clusters)
  std::vector<int64_t> bond_key;
  std::vector<std::pair<int64_t, int>> bond_cluster;
  /** The cluster id of the bond of key k at the last cluster step (0: in none). */
  int cluster_of(int64_t k) const {
    const auto it = std::lower_bound(bond_cluster.begin(), bond_cluster.end(), std::make_pair(k, 0),
                                     [](const std::pair<int64_t, int> &a, const std::pair<int64_t, int> &b) { return a.first < b.first; });
    return it != bond_cluster.end() && it->first == k ? it->second : 0;
  }
  // per local atom: half the water of each of its bridges [m^3] (last pass)
  std::vector<double> bridge_share;
  // fills the water sums of `pass` and bridge_share from the bonds of the
  // last pass (local, no communication); called by fix unsat/water before
  // it reads them
  std::function<void()> compute_tallies;
  // water counted once where bridges overlap (unsat_water_union.h), filled
  // by compute_union(samples) for the last pass: per local atom (halves of
  // its bridges) and the sum over the bonds this rank counts
  std::function<void(int)> compute_union;
  // voxel count of the last pass in a region (unsat_water_voxels.h): fills
  // counts[3] = {region, solid, wet} voxels owned by this rank, edge h [m]
  std::function<void(const SrRegion &, double, int64_t *)> compute_voxels;
  std::vector<double> union_share;
  ExactSum union_bridge;

  // wetting request, posted by fix unsat/water, served by the next pass;
  // wet_neck_ratio > 0 overrides neck_ratio for it (target-Sr wetting)
  bool wet_request = false;
  double wet_neck_ratio = 0.0;
  double last_wet_neck_ratio = 0.0;  // N used by the last wetting [-]

  // tallies of the last pass, and running totals since the model was created
  PassTally pass;
  double cum_ruptured = 0, cum_formed = 0;
  double graph_builds = 0;  // passes that rebuilt the bond graph (ends, candidate triangles) [-], the same on every rank
};

/** Registry: one WaterState per LIGGGHTS instance. */
inline std::map<const void *, WaterState *> &water_state_registry() {
  static std::map<const void *, WaterState *> reg;
  return reg;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_WATER_STATE_H
