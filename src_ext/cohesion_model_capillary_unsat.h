/* LIGGGHTS-Unsat -- cohesion model capillary/unsat
 *
 * Pendular liquid bridges with a water volume per bond, kept constant as
 * the grains move by re-solving the neck (secant method), and the gorge
 * capillary force along the line of centres ([P] Sec. 2.2; docs/model.md).
 * The physics is in unsat_bridge.h; this class is the LIGGGHTS plumbing:
 * contact history, per-atom water, MPI-consistent formation and rupture.
 *
 *   pair_style gran model hertz tangential history cohesion capillary/unsat
 *   fix ... property/global unsatSurfaceTension scalar 0.0728   # N/m
 *   fix ... property/global unsatContactAngle   scalar 0        # degrees
 *   fix ... property/global unsatNeckRatio      scalar 0.3      # N = Y_b/R2, or:
 *   fix ... property/global unsatBridgeVolume   scalar 1e-12    # m^3 per bridge
 *   fix ... property/global unsatFormationGap   scalar 0        # m (optional)
 *   fix water all unsat/water wet yes                           # wets, reports
 *
 * Walls are dry: the model does nothing for particle-wall contacts.
 * Drop-in: copy into a LIGGGHTS-PUBLIC src/ with unsat_*.h (docs/install.md).
 * GPL-2.0-or-later, like LIGGGHTS.
 */
#ifdef COHESION_MODEL
// id 21: unused by LIGGGHTS-PUBLIC 3.8 (it uses 1, 2, 7, 8)
COHESION_MODEL(COHESION_CAPILLARY_UNSAT,capillary/unsat,21)
#else

#ifndef COHESION_MODEL_CAPILLARY_UNSAT_H_
#define COHESION_MODEL_CAPILLARY_UNSAT_H_

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "atom.h"
#include "cohesion_model_base.h"
#include "comm.h"
#include "domain.h"
#include "contact_models.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"

#include "unsat_bridge.h"
#include "unsat_water_network.h"
#include "unsat_water_state.h"
#include "unsat_water_union.h"
#include "unsat_water_voxels.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class CohesionModel<COHESION_CAPILLARY_UNSAT> : public CohesionModelBase {
 public:
  CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb)
      : CohesionModelBase(lmp, hsetup, cmb), is_wall_(cmb->is_wall()) {
    static const char *names[unsat::H_COUNT] = {
        "unsatVolume", "unsatNeck",    "unsatSuction", "unsatForce",   "unsatState",       "unsatPendingStep",
        "unsatType",   "unsatCluster", "unsatAlphaLo", "unsatAlphaHi", "unsatForceGorge", "unsatForceBoundary",
        "unsatLineGap", "unsatLineNeck", "unsatLineDNeck", "unsatLineSuction", "unsatLineDSuction",
        "unsatLineAlpha1", "unsatLineDAlpha1", "unsatLineAlpha2", "unsatLineDAlpha2", "unsatLineForceGorge",
        "unsatLineDForceGorge", "unsatLineForceBoundary", "unsatLineDForceBoundary", "unsatLineValid"};
    history_offset_ = hsetup->add_history_value(names[0], "0");
    for (int k = 1; k < unsat::H_COUNT; ++k) {
      const int off = hsetup->add_history_value(names[k], "0");
      if (off != history_offset_ + k) error->all(FLERR, "cohesion model capillary/unsat: history values not contiguous");
    }
    if (!is_wall_) {
      unsat::water_state_registry()[lmp] = &state_;
      state_.compute_union = [this](int samples) { compute_union(samples); };
      state_.compute_voxels = [this](const unsat::SrRegion &reg, double hv, int64_t *c) { compute_voxels(reg, hv, c); };
    }
  }

  ~CohesionModel() {
    std::map<const void *, unsat::WaterState *> &reg = unsat::water_state_registry();
    std::map<const void *, unsat::WaterState *>::iterator it = reg.find(lmp);
    if (it != reg.end() && it->second == &state_) reg.erase(it);
  }

  // pair_style ... cohesion capillary/unsat [rupture_lian on|off]: rupture at
  // Lian et al.'s (1993) gap (1 + theta/2) V^(1/3) instead of the toroidal
  // existence limit (docs/model.md, "Rupture"); default off (the paper's rule)
  //   ... [resolve_gap g]: between exact neck solves a bridge follows the line
  // through its last solve while the gap moved by at most g * neck (default
  // 2e-5; 0: solve every step), docs/performance.md
  //   ... [bulk on|off]: off: every wet bond is meniscus water (no triangle
  // search; for comparisons and benchmarks), default on
  void registerSettings(Settings &settings) {
    settings.registerOnOff("rupture_lian", rupture_lian_, false);
    settings.registerDoubleSetting("resolve_gap", resolve_gap_, 2e-5);
    settings.registerOnOff("bulk", bulk_on_, true);
  }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {
    if (!(resolve_gap_ >= 0.0 && resolve_gap_ <= 1e-2)) {
      char msg[256];
      snprintf(msg, sizeof msg, "cohesion model capillary/unsat: keyword 'resolve_gap' expects a gap change per neck "
               "radius 0 <= g <= 0.01 (0: solve every step; default 2e-5), got %g", resolve_gap_);
      error->all(FLERR, msg);
    }
  }

  void connectToProperties(PropertyRegistry &) {
    if (is_wall_) return;
    static const char *who = "cohesion model capillary/unsat";
    // bulk water needs the third particle of a triangle by its tag
    if (atom->map_style == 0)
      error->all(FLERR, "cohesion model capillary/unsat requires 'atom_modify map array' (or 'map hash') before the "
                        "box is created (or before read_restart)");
    bool found = false;
    const double gamma = scalar_property("unsatSurfaceTension", true, found);
    if (!(gamma > 0.0))
      fail("unsatSurfaceTension", "a surface tension > 0 in N/m (water at 20 C: 0.0728)", gamma);
    const double theta_deg = scalar_property("unsatContactAngle", true, found);
    if (!(theta_deg >= 0.0 && theta_deg < 90.0))
      fail("unsatContactAngle", "a contact angle in degrees, 0 <= theta < 90", theta_deg);
    state_.liquid = unsat::make_liquid(gamma, unsat::deg2rad(theta_deg));

    bool has_n = false, has_v = false;
    const double N = scalar_property("unsatNeckRatio", false, has_n);
    const double V = scalar_property("unsatBridgeVolume", false, has_v);
    if (has_n == has_v)
      error->all(FLERR, "cohesion model capillary/unsat: define exactly one of fix property/global "
                        "unsatNeckRatio (neck radius / smaller radius, 0 < N < 1) or unsatBridgeVolume "
                        "(water volume per bridge, m^3)");
    if (has_n && !(N > 0.0 && N < 1.0)) fail("unsatNeckRatio", "a neck ratio N with 0 < N < 1", N);
    if (has_v && !(V > 0.0)) fail("unsatBridgeVolume", "a bridge water volume > 0 in m^3", V);
    state_.neck_ratio = has_n ? N : 0.0;
    state_.bridge_volume = has_v ? V : 0.0;
    bool has_gap = false;
    const double hf = scalar_property("unsatFormationGap", false, has_gap);
    if (has_gap && !(hf >= 0.0)) fail("unsatFormationGap", "a surface gap >= 0 in m", hf);
    state_.formation_gap = has_gap ? hf : 0.0;

    bool has_mb = false;
    const double mb = scalar_property("unsatMaxBondsPerParticle", false, has_mb);
    if (has_mb && !(mb >= 4 && mb <= 1000 && mb == std::floor(mb)))
      fail("unsatMaxBondsPerParticle", "a whole number of wet bonds per particle from 4 to 1000", mb);
    if (has_mb && fix_bonds_ && static_cast<int>(mb) != state_.max_bonds)
      error->all(FLERR, "cohesion model capillary/unsat: unsatMaxBondsPerParticle cannot change after the first run");
    if (has_mb) state_.max_bonds = static_cast<int>(mb);

    // dry atom types (platens, membrane balls): optional unsatWettable
    // peratomtype 1|0; a pair with a dry type is never wetted and never
    // forms a bridge (docs/capillary_unsat.md)
    wettable_.assign(atom->ntypes + 1, 1);
    Fix *fw = modify->find_fix_property("unsatWettable", "property/global", "peratomtype", atom->ntypes, 0, who, false);
    if (fw)
      for (int t = 1; t <= atom->ntypes; ++t) {
        const double v = static_cast<FixPropertyGlobal *>(fw)->compute_vector(t - 1);
        if (v != 0.0 && v != 1.0) fail("unsatWettable", "1 (wettable) or 0 (dry) per atom type", v);
        wettable_[t] = v == 1.0;
      }

    // per-atom water and bookkeeping (restart and ghost communication on);
    // per-atom rows of wet bonds, rebuilt every pass (ghost communication only)
    fix_water_ = ensure_property_atom("unsatWater", 1, true);
    fix_aux_ = ensure_property_atom("unsatAtomAux", unsat::A_COUNT, true);
    fix_bonds_ = ensure_property_atom("unsatBondRows", 1 + unsat::BondRow::STRIDE * state_.max_bonds, false);

    // contact range: every bridge must rupture inside the neighbor range,
    // or its water would be dropped with the contact history.
    double rmin, rmax;
    radius_range(rmin, rmax);
    state_.range_factor = required_range_factor(rmin, rmax);
    // optional cap (unsatContactRangeFactor): a smaller factor keeps the
    // neighbour lists of a wide grading at a high N affordable; bridges then
    // rupture at the cap if their own rupture gap lies beyond it (bond()),
    // so no water is lost with a dropped contact (docs/capillary_unsat.md)
    bool has_rf = false;
    const double rf = scalar_property("unsatContactRangeFactor", false, has_rf);
    range_capped_ = false;
    if (has_rf) {
      const double rf_min = 1.0 + kRangeMargin * state_.formation_gap / (2.0 * rmin) + 1e-3;
      if (!(rf >= rf_min)) {
        char msg[256];
        snprintf(msg, sizeof msg, "a contact distance factor >= %.6g (1 + the formation gap over the smallest "
                 "diameter, with a margin)", rf_min);
        fail("unsatContactRangeFactor", msg, rf);
      }
      range_capped_ = rf < state_.range_factor;
      state_.range_factor = std::min(rf, state_.range_factor);
    }
    neighbor->register_contact_dist_factor(state_.range_factor);
    if (comm->me == 0) {
      char msg[256];
      snprintf(msg, sizeof msg,
               "%s: gamma %g N/m, theta %g deg, %s %g, formation gap %g m, rupture %s; contact distance factor %.4f%s\n",
               who, gamma, theta_deg, has_n ? "neck ratio" : "bridge volume [m^3]", has_n ? N : V, state_.formation_gap,
               rupture_lian_ ? "Lian et al. 1993" : "toroidal", state_.range_factor,
               range_capped_ ? " (capped by unsatContactRangeFactor: larger bridges rupture at it)" : "");
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
  }

  void beginPass(SurfacesIntersectData &sidata, ForceData &, ForceData &) {
    if (is_wall_) return;
    computeflag_ = sidata.computeflag != 0;
    const int64_t step = update->ntimestep;
    const int nlocal = atom->nlocal;
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    wetting_ = state_.wet_request;
    if (wetting_) {
      wet_N_ = state_.wet_neck_ratio > 0.0 ? std::min(state_.wet_neck_ratio, state_.neck_ratio) : state_.neck_ratio;
      state_.last_wet_neck_ratio = wet_N_;
    }
    for (int i = 0; i < nlocal; ++i) {
      if (wetting_) {
        w[i] = 0.0;
        for (int k = 0; k < unsat::A_COUNT; ++k) aux[i][k] = 0.0;
        aux[i][unsat::A_CCUR_STEP] = aux[i][unsat::A_CPREV_STEP] = -1.0;
      }
      if (aux[i][unsat::A_CCUR_STEP] != static_cast<double>(step)) {
        aux[i][unsat::A_CPREV] = aux[i][unsat::A_CCUR];
        aux[i][unsat::A_CPREV_STEP] = aux[i][unsat::A_CCUR_STEP];
        aux[i][unsat::A_CCUR] = 0.0;
        aux[i][unsat::A_CCUR_STEP] = static_cast<double>(step);
      }
      aux[i][unsat::A_W0] = w[i];
    }
    fix_aux_->do_forward_comm();
    double **rows = fix_bonds_->array_atom;
    for (int i = 0; i < nlocal; ++i) rows[i][0] = 0.0;
    if (static_cast<int>(state_.bridge_share.size()) < atom->nmax) state_.bridge_share.resize(atom->nmax);
    std::fill(state_.bridge_share.begin(), state_.bridge_share.begin() + nlocal, 0.0);
    visited_.clear();
    state_.bond_hist.clear();
    state_.bond_key.clear();
    state_.triangles.clear();
    state_.pass.clear();
    range_limit_ = state_.range_factor - 1.0;
  }

  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {
    if (is_wall_) return;
    classify_and_apply();
    if (wetting_) {
      state_.wet_request = false;
      wetting_ = false;
    }
    state_.cum_ruptured += state_.pass.n_ruptured;
    state_.cum_formed += state_.pass.n_formed;
  }

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &, ForceData &) {
    if (is_wall_) return;
    bond(sidata, true);
  }

  void endSurfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}

  void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &) {
    if (is_wall_) return;
    // a wet non-touching bond reports a (zero) force update so that LIGGGHTS
    // lists it in compute pair/gran/local; its force is applied in endPass
    if (bond(scdata, false)) scdata.has_force_update = true;
  }

 private:
  /* One bond per call: update its water (wetting, neck solve, rupture,
   * formation) and record it for classification; the capillary force is
   * applied in endPass, once every bond's water is known.  Returns true if
   * the bond holds water.  Sphere "1" of the
   * kernel is the larger particle, ties broken by the smaller tag, so that
   * both ranks that see a cross-rank bond compute it identically. */
  bool bond(SurfacesCloseData &data, bool touching) {
    double *const hist = &data.contact_history[history_offset_];
    const int i = data.i, j = data.j;
    const int nlocal = atom->nlocal;
    const int *const tag = atom->tag;
    const double ri = data.radi, rj = data.radj;
    const bool i_is_1 = ri > rj || (ri == rj && tag[i] < tag[j]);
    const double R1 = i_is_1 ? ri : rj, R2 = i_is_1 ? rj : ri;
    const double r = std::sqrt(data.rsq);
    const double h = r - data.radsum;
    const int64_t step = update->ntimestep;
    const unsat::Liquid &L = state_.liquid;
    // a bond between a local and a ghost atom is seen by two ranks; it is
    // counted on one: the one owning the atom with the smaller tag.
    const double weight = (j < nlocal || tag[i] < tag[j]) ? 1.0 : 0.0;
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    int state = static_cast<int>(hist[unsat::H_STATE]);
    const int entry_state = state;
    unsat::Bridge br;    // the bridge's state this step, when it holds water
    bool fresh = false;  // br is an exact solve of this step (not the line)

    if (wetting_) {
      // [P] Sec. 2.2 step 1: water volume from the neck Y_b = N R2 at the
      // current gap (or a given volume), for every pair within the formation gap.
      clear(hist);
      state = unsat::BOND_NONE;
      if (h <= state_.formation_gap && wettable_[atom->type[i]] && wettable_[atom->type[j]]) {
        if (state_.neck_ratio > 0.0) {
          br = unsat::bridge_from_neck_ratio(R1, R2, h, wet_N_, L);
        } else {
          br = solve(R1, R2, h, state_.bridge_volume, 0.0, weight);
        }
        if (br.exists()) {
          hist[unsat::H_VOLUME] = br.volume;
          state = unsat::BOND_BRIDGE;
          fresh = true;
        }
      }
    } else if (state == unsat::BOND_BRIDGE || state == unsat::BOND_SATURATED) {
      // [P] Sec. 2.2 step 4 / Fig. 3: constant volume, neck re-solved by
      // secant; between solves, on the line through the last one while the
      // gap stays within resolve_gap * neck of it (unsat::BridgeLine)
      const double V = hist[unsat::H_VOLUME];
      // with rupture_lian the bridge breaks beyond Lian's gap, and every
      // bridge at the contact range's end (br stays "no bridge")
      if (!(rupture_lian_ && h > unsat::rupture_gap_lian(V, L)) && !(h > range_limit_ * (R1 + R2) / kRangeMargin)) {
        const double y0 = hist[unsat::H_NECK0], h0 = hist[unsat::H_H0];
        if (hist[unsat::H_LINE] > 0.0 && unsat::line_reaches(h, h0, resolve_gap_ * y0)) {
          br = unsat::bridge_on_line(load_line(hist, V, state), h);
          state_.pass.n_line += weight;
        } else {
          // warm start: the line's neck at h (the last two solves), else the last neck
          const double yl = y0 + (h - h0) * hist[unsat::H_DNECK];
          br = solve(R1, R2, h, V, y0 > 0.0 && yl > 0.0 ? yl : hist[unsat::H_NECK], weight);
          fresh = true;
        }
      }
      if (br.exists()) {
        state = unsat::BOND_BRIDGE;
      } else if (br.reason == unsat::NoBridge::VolumeTooLarge && br.neck > 0.0) {
        state = unsat::BOND_SATURATED;
      } else {
        // rupture: the water goes to the two particles' films (docs/model.md),
        // in proportion to their surface areas R^2.  Computed in tag order so
        // that both ranks that see this bond split it identically.
        const bool i_first = tag[i] < tag[j];
        const double ra = i_first ? ri : rj, rb = i_first ? rj : ri;
        const double share_a = V * (ra * ra) / (ra * ra + rb * rb);
        const double share_b = V - share_a;
        w[i] += i_first ? share_a : share_b;
        if (j < nlocal) w[j] += i_first ? share_b : share_a;
        state_.pass.n_ruptured += weight;
        clear(hist);
        state = unsat::BOND_NONE;
      }
    } else if (state == unsat::BOND_PENDING) {
      const double pstep = hist[unsat::H_PSTEP];
      if (pstep == static_cast<double>(step)) {
        // marked in this same step (a second pass at one step): keep waiting
      } else if (touching && aux[i][unsat::A_CPREV_STEP] == pstep && aux[j][unsat::A_CPREV_STEP] == pstep &&
                 aux[i][unsat::A_CPREV] >= 1.0 && aux[j][unsat::A_CPREV] >= 1.0) {
        state = form_from_films(hist, i, j, R1, R2, h, weight, nlocal, br);
        fresh = true;
      } else {
        clear(hist);
        state = unsat::BOND_NONE;
      }
    } else if (touching && (aux[i][unsat::A_W0] > 0.0 || aux[j][unsat::A_W0] > 0.0) && wettable_[atom->type[i]] &&
               wettable_[atom->type[j]]) {
      // new contact between particles that hold water: marked now, formed at
      // the next step from the films as they are then (docs/model.md).
      hist[unsat::H_STATE] = unsat::BOND_PENDING;
      hist[unsat::H_PSTEP] = static_cast<double>(step);
      state = unsat::BOND_PENDING;
      aux[i][unsat::A_CCUR] += 1.0;
      if (j < nlocal) aux[j][unsat::A_CCUR] += 1.0;
    }

    if (data.contact_flags) {
      if (state != unsat::BOND_NONE) *data.contact_flags |= CONTACT_COHESION_MODEL;
      else *data.contact_flags &= ~CONTACT_COHESION_MODEL;
    }
    if (state == unsat::BOND_PENDING) state_.pass.n_pending += weight;
    if (state != unsat::BOND_BRIDGE && state != unsat::BOND_SATURATED) return false;

    // store the bridge and enter it in both particles' rows of wet bonds
    const double alpha_i = i_is_1 ? br.alpha1 : br.alpha2;
    const double alpha_j = i_is_1 ? br.alpha2 : br.alpha1;
    const bool i_lo = tag[i] < tag[j];
    hist[unsat::H_NECK] = br.neck;
    hist[unsat::H_SUCTION] = br.suction;
    hist[unsat::H_STATE] = state;
    hist[unsat::H_PSTEP] = 0.0;
    hist[unsat::H_ALPHA_LO] = i_lo ? alpha_i : alpha_j;
    hist[unsat::H_ALPHA_HI] = i_lo ? alpha_j : alpha_i;
    hist[unsat::H_FGORGE] = br.force_gorge;
    // boundary method [H74]: the two contact lines give slightly different
    // forces under the toroidal approximation; the mean acts on both
    // particles, equal and opposite (docs/model.md, "Bulk water").
    hist[unsat::H_FBOUND] = 0.5 * (br.force_boundary1 + br.force_boundary2);
    if (fresh && resolve_gap_ > 0.0) {
      // the line through the previous solve (if the bridge kept its kind)
      // and this one; it may stand in for solves only if the two are close
      const double y0 = hist[unsat::H_NECK0], h0 = hist[unsat::H_H0];
      if (y0 > 0.0 && state == entry_state && h != h0) {
        const unsat::BridgeLine prev = load_line(hist, hist[unsat::H_VOLUME], state);
        store_line(hist, unsat::bridge_line(h0, prev.b0, h, br));
        hist[unsat::H_LINE] = unsat::line_reaches(h, h0, 4.0 * resolve_gap_ * y0) ? 1.0 : 0.0;
      } else {
        unsat::BridgeLine flat;  // first solve: no slope yet
        flat.h0 = h;
        flat.b0 = br;
        store_line(hist, flat);
        hist[unsat::H_LINE] = 0.0;
      }
    }
    double **rows = fix_bonds_->array_atom;
    add_to_row(rows[i], tag[j], alpha_i, br.neck, tag[i]);
    if (j < nlocal) add_to_row(rows[j], tag[i], alpha_j, br.neck, tag[j]);
    visited_.push_back(Visited{i, j, hist, weight});
    return true;
  }

  static void store_line(double *hist, const unsat::BridgeLine &ln) {
    hist[unsat::H_H0] = ln.h0;
    hist[unsat::H_NECK0] = ln.b0.neck;
    hist[unsat::H_DNECK] = ln.d_neck;
    hist[unsat::H_S0] = ln.b0.suction;
    hist[unsat::H_DS] = ln.d_suction;
    hist[unsat::H_A10] = ln.b0.alpha1;
    hist[unsat::H_DA1] = ln.d_alpha1;
    hist[unsat::H_A20] = ln.b0.alpha2;
    hist[unsat::H_DA2] = ln.d_alpha2;
    hist[unsat::H_FG0] = ln.b0.force_gorge;
    hist[unsat::H_DFG] = ln.d_force_gorge;
    hist[unsat::H_FB0] = 0.5 * (ln.b0.force_boundary1 + ln.b0.force_boundary2);
    hist[unsat::H_DFB] = ln.d_force_boundary;
  }

  static unsat::BridgeLine load_line(const double *hist, double V, int state) {
    unsat::BridgeLine ln;
    ln.h0 = hist[unsat::H_H0];
    ln.b0.reason = state == unsat::BOND_SATURATED ? unsat::NoBridge::VolumeTooLarge : unsat::NoBridge::None;
    ln.b0.volume = V;
    ln.b0.neck = hist[unsat::H_NECK0];
    ln.d_neck = hist[unsat::H_DNECK];
    ln.b0.suction = hist[unsat::H_S0];
    ln.d_suction = hist[unsat::H_DS];
    ln.b0.alpha1 = hist[unsat::H_A10];
    ln.d_alpha1 = hist[unsat::H_DA1];
    ln.b0.alpha2 = hist[unsat::H_A20];
    ln.d_alpha2 = hist[unsat::H_DA2];
    ln.b0.force_gorge = hist[unsat::H_FG0];
    ln.d_force_gorge = hist[unsat::H_DFG];
    ln.b0.force_boundary1 = ln.b0.force_boundary2 = hist[unsat::H_FB0];
    ln.d_force_boundary = hist[unsat::H_DFB];
    return ln;
  }

  void add_to_row(double *row, int partner, double alpha, double neck, int owner) {
    unsat::BondRow br{row};
    if (!br.add(static_cast<double>(partner), alpha, neck, state_.max_bonds)) {
      char msg[256];
      snprintf(msg, sizeof msg,
               "cohesion model capillary/unsat: particle %d has more than %d wet bonds; raise fix property/global "
               "unsatMaxBondsPerParticle", owner, state_.max_bonds);
      error->one(FLERR, msg);
    }
  }

  /* After all bonds of the pass: complete the rows of wet bonds on ghost
   * atoms, classify every wet bond as bulk or meniscus water ([P] Sec. 2.2
   * step 2), and apply its capillary force ([P] step 3): gorge force for
   * meniscus water, boundary method for bulk water. */
  void classify_and_apply() {
    const int nlocal = atom->nlocal;
    const int *const tag = atom->tag;
    double **x = atom->x;
    double **f = atom->f;
    double **rows = fix_bonds_->array_atom;
    for (int i = 0; i < nlocal; ++i) unsat::BondRow{rows[i]}.sort();
    fix_bonds_->do_forward_comm();

    PairGran *pg = dynamic_cast<PairGran *>(force->pair);
    const bool tally = pg && pg->evflag;
    const bool want_tri = state_.collect_triangles;
    for (size_t b = 0; b < visited_.size(); ++b) {
      const Visited &v = visited_[b];
      const int i = v.i, j = v.j;
      double *hist = v.hist;
      const unsat::BondRow row_i{rows[i]}, row_j{rows[j]};
      const int self_ij = row_i.find(tag[j]), self_ji = row_j.find(tag[i]);
      bool bulk = false;
      // common wet neighbours k of i and j: merge of the two sorted rows
      int p = 0, q = 0;
      const int ni = row_i.count(), nj = row_j.count();
      while (bulk_on_ && p < ni && q < nj && (!bulk || want_tri)) {
        const double ti = row_i.tag(p), tj = row_j.tag(q);
        if (ti < tj) { ++p; continue; }
        if (tj < ti) { ++q; continue; }
        const int tk = static_cast<int>(ti);
        const int kmap = atom->map(tk);
        if (kmap >= 0) {
          const int k = domain->closest_image(i, kmap);
          const unsat::BondRow row_k{rows[k]};
          const int ki = row_k.find(tag[i]), kj = row_k.find(tag[j]);
          if (ki >= 0 && kj >= 0 &&
              unsat::bulk_triangle(x[i], x[j], x[k], row_i.alpha(self_ij), row_i.alpha(p), row_j.alpha(self_ji),
                                   row_j.alpha(q), row_k.alpha(ki), row_k.alpha(kj))) {
            bulk = true;
            if (want_tri) record_triangle(tag[i], tag[j], tk, v.weight);
          }
        }
        ++p;
        ++q;
      }
      const double V = hist[unsat::H_VOLUME];
      // [P] Sec. 2.2 step 3: gorge force for meniscus water, boundary method
      // (floored at zero, unsat::bulk_water_force) for bulk water
      const double F = bulk ? unsat::bulk_water_force(hist[unsat::H_FBOUND]) : hist[unsat::H_FGORGE];
      state_.bridge_share[i] += 0.5 * V;
      if (j < nlocal) state_.bridge_share[j] += 0.5 * V;
      hist[unsat::H_TYPE] = bulk ? unsat::WATER_BULK : unsat::WATER_MENISCUS;
      hist[unsat::H_FORCE] = F;
      if (!bulk) hist[unsat::H_CLUSTER] = 0.0;
      if (v.weight > 0.0) {
        state_.pass.n_bridge += 1.0;
        if (hist[unsat::H_STATE] == unsat::BOND_SATURATED) state_.pass.n_saturated += 1.0;
        state_.pass.v_bridge.add(V);
        state_.pass.vs_bridge.add(V * hist[unsat::H_SUCTION]);
        if (bulk) { state_.pass.n_bulk += 1.0; state_.pass.v_bulk.add(V); }
        else { state_.pass.n_meniscus += 1.0; state_.pass.v_meniscus.add(V); }
      }
      if (want_tri) {  // every copy of the bond gets its cluster id
        state_.bond_hist.push_back(hist);
        state_.bond_key.push_back(unsat::bond_key(tag[i], tag[j]));
      }
      if (!computeflag_) continue;
      // attractive, along the line of centres
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double s = F / std::sqrt(dx * dx + dy * dy + dz * dz);
      const double fx = -s * dx, fy = -s * dy, fz = -s * dz;  // force on i
      f[i][0] += fx; f[i][1] += fy; f[i][2] += fz;
      if (j < nlocal) { f[j][0] -= fx; f[j][1] -= fy; f[j][2] -= fz; }
      if (tally) pg->ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fx, fy, fz, dx, dy, dz);
    }
  }

  /* Water counted once (unsat_water_union.h) for the bonds of the last
   * pass.  Each half of a bridge is estimated on the rank that owns its
   * particle, against the bridges and neighbours of that particle (which
   * that rank always has); no communication. */
  void compute_union(int samples) {
    const int nlocal = atom->nlocal;
    const int *const tag = atom->tag;
    double **x = atom->x;
    const double *rad = atom->radius;
    double **rows = fix_bonds_->array_atom;
    if (static_cast<int>(state_.union_share.size()) < atom->nmax) state_.union_share.resize(atom->nmax);
    std::fill(state_.union_share.begin(), state_.union_share.begin() + nlocal, 0.0);
    state_.union_bridge.clear();
    for (size_t b = 0; b < visited_.size(); ++b) {
      const Visited &v = visited_[b];
      const double V = v.hist[unsat::H_VOLUME];
      const unsat::BridgeShape self = shape(v.i, v.j, v.hist[unsat::H_NECK]);
      for (int side = 0; side < 2; ++side) {
        const int a = side == 0 ? v.i : v.j, other = side == 0 ? v.j : v.i;
        if (a >= nlocal) continue;  // the owner of a does this half
        shapes_.clear();
        balls_.clear();
        const unsat::BondRow row{rows[a]};
        for (int k = 0; k < row.count(); ++k) {
          const int tk = static_cast<int>(row.tag(k));
          if (tk == tag[other]) continue;
          const int km = atom->map(tk);
          if (km < 0) continue;
          const int kk = domain->closest_image(a, km);
          shapes_.push_back(shape(a, kk, row.neck(k)));
          unsat::Ball ball;
          for (int c = 0; c < 3; ++c) ball.x[c] = x[kk][c];
          ball.r = rad[kk];
          balls_.push_back(ball);
        }
        // is a the shape's sphere 1 (same rule as shape())?
        const bool a_is_1 = self.c1[0] == x[a][0] && self.c1[1] == x[a][1] && self.c1[2] == x[a][2];
        const double w = unsat::union_weight_half(self, a_is_1, shapes_.data(), static_cast<int>(shapes_.size()),
                                                  balls_.data(), static_cast<int>(balls_.size()), samples);
        state_.union_share[a] += V * w;
        state_.union_bridge.add(V * w);
      }
    }
  }

  /* Voxel count of the last pass in region reg (unsat_water_voxels.h):
   * this rank counts the voxels whose centres lie in its subdomain, against
   * every sphere and every bridge it has (local and ghost atoms; ghost rows
   * come with the forward communication of classify_and_apply).  A bridge
   * reaching into the subdomain has both particles within the ghost cutoff
   * (the contact range, >= one diameter), so it is here. */
  void compute_voxels(const unsat::SrRegion &reg, double hv, int64_t *counts) {
    double lo[3], hi[3];
    if (reg.kind == unsat::SrRegion::BLOCK) {
      for (int d = 0; d < 3; ++d) { lo[d] = reg.lo[d]; hi[d] = reg.hi[d]; }
    } else {
      lo[0] = reg.xc - reg.R; hi[0] = reg.xc + reg.R;
      lo[1] = reg.yc - reg.R; hi[1] = reg.yc + reg.R;
      lo[2] = reg.zlo; hi[2] = reg.zhi;
    }
    unsat::VoxelRange g;
    g.h = hv;
    for (int d = 0; d < 3; ++d) {
      g.lo[d] = lo[d];
      const int64_t n = static_cast<int64_t>(std::ceil((hi[d] - lo[d]) / hv));
      // the same expression on both sides of a subdomain boundary: every
      // voxel is owned once; the outermost ranks take what lies beyond the box
      const int64_t a = comm->myloc[d] == 0 ? 0 : unsat::voxel_index_from(domain->sublo[d], lo[d], hv);
      const int64_t b = comm->myloc[d] == comm->procgrid[d] - 1 ? n : unsat::voxel_index_from(domain->subhi[d], lo[d], hv);
      g.k0[d] = std::max<int64_t>(0, std::min(a, n));
      g.k1[d] = std::max(g.k0[d], std::min(b, n));
    }
    const int nall = atom->nlocal + atom->nghost;
    const int *const tag = atom->tag;
    double **x = atom->x;
    const double *rad = atom->radius;
    double **rows = fix_bonds_->array_atom;
    balls_.clear();
    shapes_.clear();
    for (int a = 0; a < nall; ++a) {
      unsat::Ball ball;
      for (int c = 0; c < 3; ++c) ball.x[c] = x[a][c];
      ball.r = rad[a];
      balls_.push_back(ball);
      const unsat::BondRow row{rows[a]};
      for (int k = 0; k < row.count(); ++k) {
        const int tk = static_cast<int>(row.tag(k));
        if (tk < tag[a]) continue;  // from the smaller tag (copies are harmless)
        const int km = atom->map(tk);
        if (km < 0) continue;
        shapes_.push_back(shape(a, domain->closest_image(a, km), row.neck(k)));
      }
    }
    const unsat::VoxelCount vc =
        unsat::count_voxels(g, [&reg](const double *p) { return reg.inside(p); }, balls_.data(),
                            static_cast<int>(balls_.size()), shapes_.data(), static_cast<int>(shapes_.size()), voxel_marks_);
    counts[0] = vc.region;
    counts[1] = vc.solid;
    counts[2] = vc.wet;
  }

  /* The liquid region of the bridge between atoms a and b, with the larger
   * sphere first; for equal spheres the one from which the other lies in the
   * direction with a positive first non-zero component.  (Geometry only, not
   * atom ids: the sample points must not depend on how atoms are numbered.) */
  unsat::BridgeShape shape(int a, int b, double neck) {
    const double ra = atom->radius[a], rb = atom->radius[b];
    bool a1 = ra > rb;
    if (ra == rb) {
      const double *xa = atom->x[a], *xb = atom->x[b];
      const double dx = xb[0] - xa[0], dy = xb[1] - xa[1], dz = xb[2] - xa[2];
      a1 = dx > 0.0 || (dx == 0.0 && (dy > 0.0 || (dy == 0.0 && dz > 0.0)));
    }
    return a1 ? unsat::bridge_shape(atom->x[a], ra, atom->x[b], rb, neck, state_.liquid)
              : unsat::bridge_shape(atom->x[b], rb, atom->x[a], ra, neck, state_.liquid);
  }

  /* A bulk triangle is recorded once: from the bond between its two
   * smallest tags, on the rank that counts that bond. */
  void record_triangle(int ti, int tj, int tk, double weight) {
    if (weight <= 0.0) return;
    const int a = std::min(ti, tj), b = std::max(ti, tj);
    if (!(b < tk)) return;
    state_.triangles.push_back(a);
    state_.triangles.push_back(b);
    state_.triangles.push_back(tk);
  }

  /* Pending bond formed from the particles' films: each particle gives an
   * equal share of its start-of-pass film to each bond marked on it in the
   * previous step, capped so that the bridge ruptures inside the contact
   * range.  Returns the new state; fills br. */
  int form_from_films(double *hist, int i, int j, double R1, double R2, double h, double weight, int nlocal,
                      unsat::Bridge &br) {
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    double take_i = aux[i][unsat::A_W0] / aux[i][unsat::A_CPREV];
    double take_j = aux[j][unsat::A_W0] / aux[j][unsat::A_CPREV];
    double V = take_i + take_j;
    const double hcap = range_limit_ * (R1 + R2) / kRangeMargin;  // rupture must come before this gap
    const double vcap = rupture_lian_ ? std::pow(hcap / (1.0 + 0.5 * state_.liquid.theta), 3)
                                      : unsat::min_volume_at_gap(R1, R2, hcap, state_.liquid);
    if (V > vcap) {
      const double f = vcap / V;
      take_i *= f;
      take_j *= f;
      V = take_i + take_j;
    }
    clear(hist);
    if (!(V > 0.0)) return unsat::BOND_NONE;
    const unsat::Bridge nb = solve(R1, R2, h, V, 0.0, weight);
    int st;
    if (nb.exists()) st = unsat::BOND_BRIDGE;
    else if (nb.reason == unsat::NoBridge::VolumeTooLarge && nb.neck > 0.0) st = unsat::BOND_SATURATED;
    else return unsat::BOND_NONE;  // no bridge possible here: the water stays on the particles
    w[i] -= take_i;
    if (j < nlocal) w[j] -= take_j;
    hist[unsat::H_VOLUME] = V;
    br = nb;
    state_.pass.n_formed += weight;
    return st;
  }

  /* Neck solve for volume V at gap h (warm start y_guess, 0: cold), counted
   * for the solver statistics on the rank that counts the bond. */
  unsat::Bridge solve(double R1, double R2, double h, double V, double y_guess, double weight) {
    const unsat::NeckSolve ns = unsat::neck_from_volume(R1, R2, h, V, state_.liquid, y_guess);
    state_.pass.n_solves += weight;
    state_.pass.n_iterations += weight * ns.iterations;
    return ns.bridge;
  }

  static void clear(double *hist) {
    for (int k = 0; k < unsat::H_COUNT; ++k) hist[k] = 0.0;
  }

  double scalar_property(const char *name, bool required, bool &found) {
    Fix *f = modify->find_fix_property(name, "property/global", "scalar", 0, 0, "cohesion model capillary/unsat", false);
    found = (f != NULL);
    if (!found) {
      if (required) {
        char msg[512];
        snprintf(msg, sizeof msg,
                 "cohesion model capillary/unsat needs 'fix ID all property/global %s scalar VALUE' (%s)", name,
                 std::strcmp(name, "unsatSurfaceTension") == 0 ? "N/m" : "degrees");
        error->all(FLERR, msg);
      }
      return 0.0;
    }
    return static_cast<FixPropertyGlobal *>(f)->compute_scalar();
  }

  void fail(const char *name, const char *expected, double got) {
    char msg[512];
    snprintf(msg, sizeof msg, "cohesion model capillary/unsat: property/global %s expects %s, got %g", name, expected, got);
    error->all(FLERR, msg);
  }

  FixPropertyAtom *ensure_property_atom(const char *name, int nvalues, bool restart) {
    const char *kind = nvalues == 1 ? "scalar" : "vector";
    Fix *f = modify->find_fix_property(name, "property/atom", kind, nvalues, 0, "cohesion model capillary/unsat", false);
    if (f) return static_cast<FixPropertyAtom *>(f);
    std::vector<std::string> args = {name, "all", "property/atom", name, kind, restart ? "yes" : "no", "yes", "no"};
    for (int k = 0; k < nvalues; ++k) args.push_back("0");
    std::vector<const char *> argv;
    for (size_t k = 0; k < args.size(); ++k) argv.push_back(args[k].c_str());
    modify->add_fix(static_cast<int>(argv.size()), const_cast<char **>(argv.data()));
    FixPropertyAtom *fp = static_cast<FixPropertyAtom *>(
        modify->find_fix_property(name, "property/atom", kind, nvalues, 0, "cohesion model capillary/unsat"));
    // The fix set every existing atom's values when it was created.  Without
    // this, Modify::setup would set them again after the first run's setup
    // force pass, wiping what that pass (the wetting) wrote.  New atoms still
    // get the defaults (create_attribute stays on).
    fp->just_created = 0;
    return fp;
  }

  /* The smallest and largest particle radius over all ranks [m] (one
   * allreduce); with no particles yet, equal spheres of unit size (with a
   * warning where the contact range depends on the sizes). */
  void radius_range(double &rmin, double &rmax) {
    rmin = 1e300;
    rmax = 0.0;
    for (int i = 0; i < atom->nlocal; ++i) {
      rmin = std::min(rmin, atom->radius[i]);
      rmax = std::max(rmax, atom->radius[i]);
    }
    double g[2] = {-rmin, rmax}, gg[2];
    MPI_Allreduce(g, gg, 2, MPI_DOUBLE, MPI_MAX, world);
    rmin = -gg[0];
    rmax = gg[1];
    if (!(rmax > 0.0)) {
      rmin = rmax = 1.0;
      if (state_.bridge_volume > 0.0 || state_.formation_gap > 0.0)
        error->warning(FLERR, "cohesion model capillary/unsat: no particles at init; contact range estimated for unit spheres");
    }
  }

  /* Contact distance factor: 1 + the largest rupture gap / (R1 + R2) over
   * the bridges that wetting can create in this packing (radii rmin..rmax
   * [m], radius_range), with a margin. */
  double required_range_factor(double rmin, double rmax) {
    double ratio = 0.0;
    const int nq = 6;
    for (int a = 0; a < nq; ++a) {
      for (int b = 0; b <= a; ++b) {
        // radii on a geometric grid between the smallest and the largest
        const double R1 = rmin * std::pow(rmax / rmin, double(a) / (nq - 1));
        const double R2 = rmin * std::pow(rmax / rmin, double(b) / (nq - 1));
        double V;
        if (state_.neck_ratio > 0.0) {
          unsat::Bridge br = unsat::bridge_from_neck_ratio(R1, R2, state_.formation_gap, state_.neck_ratio, state_.liquid);
          if (!br.exists()) br = unsat::bridge_from_neck_ratio(R1, R2, 0.0, state_.neck_ratio, state_.liquid);
          if (!br.exists()) continue;
          V = br.volume;
        } else {
          V = state_.bridge_volume;
        }
        const double hr = rupture_lian_ ? unsat::rupture_gap_lian(V, state_.liquid)
                                        : unsat::rupture_gap(R1, R2, V, state_.liquid, 1e-6);
        if (std::isfinite(hr)) ratio = std::max(ratio, hr / (R1 + R2));
        ratio = std::max(ratio, state_.formation_gap / (R1 + R2));
      }
    }
    return 1.0 + kRangeMargin * ratio + 1e-3;
  }

  static constexpr double kRangeMargin = 1.05;  // contact range / largest rupture gap [-]

  struct Visited {
    int i, j;        // atom indices as in the neighbour list (i local)
    double *hist;    // this model's contact history values
    double weight;   // 1 on the rank that counts the bond
  };

  unsat::WaterState state_;
  std::vector<Visited> visited_;  // wet bonds of this pass (capacity kept between passes)
  std::vector<unsat::BridgeShape> shapes_;  // scratch for compute_union
  std::vector<unsat::Ball> balls_;
  std::vector<unsigned char> voxel_marks_;  // scratch for compute_voxels
  bool is_wall_;
  bool computeflag_ = true;
  bool rupture_lian_ = false;
  double resolve_gap_ = 2e-5;  // line between solves while |h - h0| <= this * neck [-]
  bool bulk_on_ = true;        // classify bulk water (off: all meniscus)
  bool range_capped_ = false;  // unsatContactRangeFactor below the worst-case factor
  bool wetting_ = false;
  double wet_N_ = 0.0;  // neck ratio of the current wetting pass
  int history_offset_ = 0;
  double range_limit_ = 0.0;
  std::vector<char> wettable_;  // per atom type (1-based): may hold water
  FixPropertyAtom *fix_water_ = NULL;
  FixPropertyAtom *fix_aux_ = NULL;
  FixPropertyAtom *fix_bonds_ = NULL;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif  // COHESION_MODEL_CAPILLARY_UNSAT_H_
#endif  // COHESION_MODEL
