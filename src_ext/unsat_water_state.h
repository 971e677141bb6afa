/* LIGGGHTS-Unsat -- state shared by the cohesion model capillary/unsat and
 * the fix unsat/water of one LIGGGHTS instance.
 *
 * The cohesion model lives inside the granular pair style, which LIGGGHTS
 * does not expose; the fix finds it through this registry, keyed by the
 * LAMMPS instance.  The model writes per-pass tallies here; the fix reads
 * them (and sums them over ranks) and posts wetting requests.
 * Pure data, no LIGGGHTS headers.
 */
#ifndef LIGGGHTS_UNSAT_WATER_STATE_H
#define LIGGGHTS_UNSAT_WATER_STATE_H

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "unsat_bridge.h"
#include "unsat_exact_sum.h"
#include "unsat_region_volume.h"

namespace unsat {

/** Bond states stored in the contact history (value H_STATE). */
enum BondState : int { BOND_NONE = 0, BOND_BRIDGE = 1, BOND_PENDING = 2, BOND_SATURATED = 3 };

/** Layout of the per-bond contact history (offsets from the model's first value). */
enum HistoryIndex : int {
  H_VOLUME = 0,    // bridge water volume [m^3], constant between formation and rupture
  H_NECK = 1,      // neck radius Y_b [m] (secant warm start)
  H_SUCTION = 2,   // suction s [Pa]
  H_FORCE = 3,     // capillary force applied, attractive [N]: gorge (meniscus) or boundary >= 0 (bulk)
  H_STATE = 4,     // BondState
  H_PSTEP = 5,     // timestep at which a pending bond was marked
  H_TYPE = 6,      // WaterType of the last pass
  H_CLUSTER = 7,   // bulk cluster id (0: none or not computed this step)
  H_ALPHA_LO = 8,  // half-filling angle on the atom with the smaller tag [rad]
  H_ALPHA_HI = 9,  // half-filling angle on the atom with the larger tag [rad]
  H_FGORGE = 10,   // gorge force [N]
  H_FBOUND = 11,   // boundary-method force, mean of the two contact lines [N]
  // the line through the last two exact neck solves (unsat::BridgeLine),
  // used between solves while |h - h0| <= resolve_gap * neck0, and as the
  // warm start of the next solve (docs/performance.md);
  // sphere 1 is the larger particle (ties: the smaller tag), as in the kernel
  H_H0 = 12,       // gap of the last exact solve [m]
  H_NECK0 = 13,    // neck there [m] (0: no solve recorded yet)
  H_DNECK = 14,    // d neck / dh [-]
  H_S0 = 15,       // suction [Pa]
  H_DS = 16,       // d suction / dh [Pa/m]
  H_A10 = 17,      // half-filling angle on sphere 1 [rad]
  H_DA1 = 18,      // its d/dh [rad/m]
  H_A20 = 19,      // half-filling angle on sphere 2 [rad]
  H_DA2 = 20,      // its d/dh [rad/m]
  H_FG0 = 21,      // gorge force [N]
  H_DFG = 22,      // its d/dh [N/m]
  H_FB0 = 23,      // boundary-method force (mean) [N]
  H_DFB = 24,      // its d/dh [N/m]
  H_LINE = 25,     // 1: the line may stand in for a solve (the two solves within 4 resolve_gap * neck)
  H_COUNT = 26
};

/** Water type of a wet bond (history value H_TYPE). */
enum WaterType : int { WATER_NONE = 0, WATER_MENISCUS = 1, WATER_BULK = 2 };

/** Layout of the per-atom auxiliary array (fix property/atom unsatAtomAux). */
enum AuxIndex : int {
  A_W0 = 0,        // particle-held water at the start of the pass [m^3] (ghost copy)
  A_CCUR = 1,      // pending bonds marked at step A_CCUR_STEP
  A_CCUR_STEP = 2,
  A_CPREV = 3,     // pending bonds marked at step A_CPREV_STEP (formed now)
  A_CPREV_STEP = 4,
  A_COUNT = 5
};

/** Sums over the bonds this rank counts (each bond on exactly one rank). */
struct PassTally {
  ExactSum v_bridge;    // bridge water [m^3]
  ExactSum vs_bridge;   // sum of volume x suction [m^3 Pa]
  ExactSum v_meniscus;  // water of meniscus bonds [m^3]
  ExactSum v_bulk;      // water of bulk bonds [m^3]
  double n_bridge = 0, n_saturated = 0, n_pending = 0;
  double n_meniscus = 0, n_bulk = 0;
  double n_solves = 0, n_iterations = 0;
  double n_line = 0;  // bridges updated on their line, without a neck solve
  double n_ruptured = 0, n_formed = 0;
  void clear() {
    v_bridge.clear(); vs_bridge.clear(); v_meniscus.clear(); v_bulk.clear();
    n_bridge = n_saturated = n_pending = n_meniscus = n_bulk = 0;
    n_solves = n_iterations = n_line = n_ruptured = n_formed = 0;
  }
};

struct WaterState {
  // model configuration (from fix property/global, read at init)
  Liquid liquid;
  double neck_ratio = 0.0;     // N at wetting [-], 0 in volume mode
  double bridge_volume = 0.0;  // V at wetting [m^3], 0 in neck-ratio mode
  double formation_gap = 0.0;  // surface gap below which wetting forms a bridge [m]
  double range_factor = 1.0;   // contact distance factor registered with the neighbor list [-]

  int max_bonds = 32;          // wet bonds per particle that the bond rows hold

  // bulk triangles (tags a < b < c) of the last pass, collected only when
  // collect_triangles is set (fix unsat/water computes clusters from them)
  bool collect_triangles = false;
  std::vector<int64_t> triangles;
  // wet bonds of the last pass counted on this rank: history pointer and
  // key (smaller tag << 32 | larger tag), for writing cluster ids back
  std::vector<double *> bond_hist;
  std::vector<int64_t> bond_key;
  // per local atom: half the water of each of its bridges [m^3] (last pass)
  std::vector<double> bridge_share;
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
};

/** Registry: one WaterState per LIGGGHTS instance. */
inline std::map<const void *, WaterState *> &water_state_registry() {
  static std::map<const void *, WaterState *> reg;
  return reg;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_WATER_STATE_H
