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

#include "atom.h"
#include "cohesion_model_base.h"
#include "comm.h"
#include "contact_models.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include "unsat_bridge.h"
#include "unsat_water_state.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class CohesionModel<COHESION_CAPILLARY_UNSAT> : public CohesionModelBase {
 public:
  CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb)
      : CohesionModelBase(lmp, hsetup, cmb), is_wall_(cmb->is_wall()) {
    static const char *names[unsat::H_COUNT] = {"unsatVolume", "unsatNeck",  "unsatSuction",
                                                "unsatForce",  "unsatState", "unsatPendingStep"};
    history_offset_ = hsetup->add_history_value(names[0], "0");
    for (int k = 1; k < unsat::H_COUNT; ++k) {
      const int off = hsetup->add_history_value(names[k], "0");
      if (off != history_offset_ + k) error->all(FLERR, "cohesion model capillary/unsat: history values not contiguous");
    }
    if (!is_wall_) unsat::water_state_registry()[lmp] = &state_;
  }

  ~CohesionModel() {
    std::map<const void *, unsat::WaterState *> &reg = unsat::water_state_registry();
    std::map<const void *, unsat::WaterState *>::iterator it = reg.find(lmp);
    if (it != reg.end() && it->second == &state_) reg.erase(it);
  }

  void registerSettings(Settings &) {}
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &) {
    if (is_wall_) return;
    static const char *who = "cohesion model capillary/unsat";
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

    // per-atom water and bookkeeping (restart and ghost communication on)
    fix_water_ = ensure_property_atom("unsatWater", 1);
    fix_aux_ = ensure_property_atom("unsatAtomAux", unsat::A_COUNT);

    // contact range: every bridge must rupture inside the neighbor range,
    // or its water would be dropped with the contact history.
    state_.range_factor = required_range_factor();
    neighbor->register_contact_dist_factor(state_.range_factor);
    if (comm->me == 0) {
      char msg[256];
      snprintf(msg, sizeof msg,
               "%s: gamma %g N/m, theta %g deg, %s %g, formation gap %g m; contact distance factor %.4f\n", who,
               gamma, theta_deg, has_n ? "neck ratio" : "bridge volume [m^3]", has_n ? N : V, state_.formation_gap,
               state_.range_factor);
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
  }

  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {
    if (is_wall_) return;
    const int64_t step = update->ntimestep;
    const int nlocal = atom->nlocal;
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    wetting_ = state_.wet_request;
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
    state_.pass.clear();
    state_.pass_step = step;
    range_limit_ = state_.range_factor - 1.0;
  }

  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {
    if (is_wall_) return;
    if (wetting_) {
      state_.wet_request = false;
      state_.wetted_step = update->ntimestep;
      wetting_ = false;
    }
    state_.cum_ruptured += state_.pass.n_ruptured;
    state_.cum_formed += state_.pass.n_formed;
  }

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    if (is_wall_) return;
    bond(sidata, true, i_forces, j_forces);
  }

  void endSurfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}

  void surfacesClose(SurfacesCloseData &scdata, ForceData &i_forces, ForceData &j_forces) {
    if (is_wall_) return;
    if (bond(scdata, false, i_forces, j_forces)) scdata.has_force_update = true;
  }

 private:
  /* One bond per call; returns true if a capillary force was applied. */
  bool bond(SurfacesCloseData &data, bool touching, ForceData &i_forces, ForceData &j_forces) {
    double *const hist = &data.contact_history[history_offset_];
    const int i = data.i, j = data.j;
    const int nlocal = atom->nlocal;
    const int *const tag = atom->tag;
    const double ri = data.radi, rj = data.radj;
    const double R1 = std::max(ri, rj), R2 = std::min(ri, rj);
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

    if (wetting_) {
      // [P] Sec. 2.2 step 1: water volume from the neck Y_b = N R2 at the
      // current gap (or a given volume), for every pair within the formation gap.
      for (int k = 0; k < unsat::H_COUNT; ++k) hist[k] = 0.0;
      state = unsat::BOND_NONE;
      if (h <= state_.formation_gap) {
        unsat::Bridge br;
        if (state_.neck_ratio > 0.0) {
          br = unsat::bridge_from_neck_ratio(R1, R2, h, state_.neck_ratio, L);
        } else {
          const unsat::NeckSolve ns = unsat::neck_from_volume(R1, R2, h, state_.bridge_volume, L);
          br = ns.bridge;
          state_.pass.n_solves += weight;
          state_.pass.n_iterations += weight * ns.iterations;
        }
        if (br.exists()) {
          store(hist, br, br.volume, unsat::BOND_BRIDGE);
          state = unsat::BOND_BRIDGE;
        }
      }
    } else if (state == unsat::BOND_BRIDGE || state == unsat::BOND_SATURATED) {
      // [P] Sec. 2.2 step 4 / Fig. 3: constant volume, neck re-solved by secant
      const double V = hist[unsat::H_VOLUME];
      const unsat::NeckSolve ns = unsat::neck_from_volume(R1, R2, h, V, L, hist[unsat::H_NECK]);
      state_.pass.n_solves += weight;
      state_.pass.n_iterations += weight * ns.iterations;
      if (ns.bridge.exists()) {
        store(hist, ns.bridge, V, unsat::BOND_BRIDGE);
      } else if (ns.bridge.reason == unsat::NoBridge::VolumeTooLarge && ns.bridge.neck > 0.0) {
        store(hist, ns.bridge, V, unsat::BOND_SATURATED);
      } else {
        // rupture: the water goes to the two particles' films (docs/model.md),
        // in proportion to their surface areas R^2.  Computed in tag order so
        // that both ranks that see this bond split it identically.
        const bool i_first = tag[i] < tag[j];
        const double ra = i_first ? ri : rj, rb = i_first ? rj : ri;
        const double share_a = V * (ra * ra) / (ra * ra + rb * rb);
        const double share_b = V - share_a;
        const double share_i = i_first ? share_a : share_b;
        const double share_j = i_first ? share_b : share_a;
        w[i] += share_i;
        if (j < nlocal) w[j] += share_j;
        state_.pass.n_ruptured += weight;
        state_.pass.v_moved.add(weight * V);
        for (int k = 0; k < unsat::H_COUNT; ++k) hist[k] = 0.0;
        state = unsat::BOND_NONE;
      }
    } else if (state == unsat::BOND_PENDING) {
      const double pstep = hist[unsat::H_PSTEP];
      if (pstep == static_cast<double>(step)) {
        // marked in this same step (a second pass at one step): keep waiting
      } else if (touching && aux[i][unsat::A_CPREV_STEP] == pstep && aux[j][unsat::A_CPREV_STEP] == pstep &&
                 aux[i][unsat::A_CPREV] >= 1.0 && aux[j][unsat::A_CPREV] >= 1.0) {
        form_from_films(hist, i, j, R1, R2, h, weight, nlocal);
        state = static_cast<int>(hist[unsat::H_STATE]);
      } else {
        for (int k = 0; k < unsat::H_COUNT; ++k) hist[k] = 0.0;
        state = unsat::BOND_NONE;
      }
    } else if (touching && (aux[i][unsat::A_W0] > 0.0 || aux[j][unsat::A_W0] > 0.0)) {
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

    const double V = hist[unsat::H_VOLUME];
    state_.pass.n_bridge += weight;
    if (state == unsat::BOND_SATURATED) state_.pass.n_saturated += weight;
    if (weight > 0.0) {
      state_.pass.v_bridge.add(V);
      state_.pass.vs_bridge.add(V * hist[unsat::H_SUCTION]);
    }
    // gorge force, attractive, along the line of centres ([P] Fig. 2)
    const double F = hist[unsat::H_FORCE];
    const double rinv = 1.0 / r;
    for (int k = 0; k < 3; ++k) {
      const double fk = F * data.delta[k] * rinv;  // delta = x_i - x_j
      i_forces.delta_F[k] -= fk;
      j_forces.delta_F[k] += fk;
    }
    return true;
  }

  /* Pending bond formed from the particles' films: each particle gives an
   * equal share of its start-of-pass film to each bond marked on it in the
   * previous step, capped so that the bridge ruptures inside the contact range. */
  void form_from_films(double *hist, int i, int j, double R1, double R2, double h, double weight, int nlocal) {
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    double take_i = aux[i][unsat::A_W0] / aux[i][unsat::A_CPREV];
    double take_j = aux[j][unsat::A_W0] / aux[j][unsat::A_CPREV];
    double V = take_i + take_j;
    const double vcap = unsat::min_volume_at_gap(R1, R2, range_limit_ * (R1 + R2) / kRangeMargin, state_.liquid);
    if (V > vcap) {
      const double f = vcap / V;
      take_i *= f;
      take_j *= f;
      V = take_i + take_j;
    }
    for (int k = 0; k < unsat::H_COUNT; ++k) hist[k] = 0.0;
    if (!(V > 0.0)) return;
    const unsat::NeckSolve ns = unsat::neck_from_volume(R1, R2, h, V, state_.liquid);
    state_.pass.n_solves += weight;
    state_.pass.n_iterations += weight * ns.iterations;
    int st;
    if (ns.bridge.exists()) st = unsat::BOND_BRIDGE;
    else if (ns.bridge.reason == unsat::NoBridge::VolumeTooLarge && ns.bridge.neck > 0.0) st = unsat::BOND_SATURATED;
    else return;  // no bridge possible here: the water stays on the particles
    w[i] -= take_i;
    if (j < nlocal) w[j] -= take_j;
    store(hist, ns.bridge, V, st);
    state_.pass.n_formed += weight;
    state_.pass.v_moved.add(weight * V);
  }

  static void store(double *hist, const unsat::Bridge &br, double V, int st) {
    hist[unsat::H_VOLUME] = V;
    hist[unsat::H_NECK] = br.neck;
    hist[unsat::H_SUCTION] = br.suction;
    hist[unsat::H_FORCE] = br.force_gorge;
    hist[unsat::H_STATE] = st;
    hist[unsat::H_PSTEP] = 0.0;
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

  FixPropertyAtom *ensure_property_atom(const char *name, int nvalues) {
    Fix *f = modify->find_fix_property(name, "property/atom", nvalues == 1 ? "scalar" : "vector", nvalues, 0,
                                       "cohesion model capillary/unsat", false);
    if (f) return static_cast<FixPropertyAtom *>(f);
    std::string args[8 + unsat::A_COUNT];
    args[0] = name;
    args[1] = "all";
    args[2] = "property/atom";
    args[3] = name;
    args[4] = nvalues == 1 ? "scalar" : "vector";
    args[5] = "yes";  // restart
    args[6] = "yes";  // communicate ghost
    args[7] = "no";   // reverse communication
    for (int k = 0; k < nvalues; ++k) args[8 + k] = "0";
    const char *argv[8 + unsat::A_COUNT];
    for (int k = 0; k < 8 + nvalues; ++k) argv[k] = args[k].c_str();
    modify->add_fix(8 + nvalues, const_cast<char **>(argv));
    return static_cast<FixPropertyAtom *>(modify->find_fix_property(name, "property/atom",
                                                                    nvalues == 1 ? "scalar" : "vector", nvalues, 0,
                                                                    "cohesion model capillary/unsat"));
  }

  /* Contact distance factor: 1 + the largest rupture gap / (R1 + R2) over
   * the bridges that wetting can create in this packing, with a margin. */
  double required_range_factor() {
    double rmin = 1e300, rmax = 0.0;
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; ++i) {
      rmin = std::min(rmin, atom->radius[i]);
      rmax = std::max(rmax, atom->radius[i]);
    }
    double g[2] = {-rmin, rmax}, gg[2];
    MPI_Allreduce(g, gg, 2, MPI_DOUBLE, MPI_MAX, world);
    rmin = -gg[0];
    rmax = gg[1];
    if (!(rmax > 0.0)) {
      // no particles yet: assume equal spheres of unit size for the ratio
      rmin = rmax = 1.0;
      if (state_.bridge_volume > 0.0 || state_.formation_gap > 0.0)
        error->warning(FLERR, "cohesion model capillary/unsat: no particles at init; contact range estimated for unit spheres");
    }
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
        const double hr = unsat::rupture_gap(R1, R2, V, state_.liquid, 1e-6);
        if (std::isfinite(hr)) ratio = std::max(ratio, hr / (R1 + R2));
        ratio = std::max(ratio, state_.formation_gap / (R1 + R2));
      }
    }
    return 1.0 + kRangeMargin * ratio + 1e-3;
  }

  static constexpr double kRangeMargin = 1.05;  // contact range / largest rupture gap [-]

  unsat::WaterState state_;
  bool is_wall_;
  bool wetting_ = false;
  int history_offset_ = 0;
  double range_limit_ = 0.0;
  FixPropertyAtom *fix_water_ = NULL;
  FixPropertyAtom *fix_aux_ = NULL;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif  // COHESION_MODEL_CAPILLARY_UNSAT_H_
#endif  // COHESION_MODEL
