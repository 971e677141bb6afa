/* LIGGGHTS-Unsat -- cohesion model capillary/unsat
 *
 * Pendular liquid bridges with a water volume per bond, kept constant as
 * the grains move by re-solving the neck (secant method), bulk/meniscus
 * classification and the matching capillary force ([P] Sec. 2.2;
 * docs/model.md).  The physics is in unsat_bridge.h (one bridge) and
 * unsat_bond.h (one bond's life); this class is the LIGGGHTS plumbing.
 *
 *   pair_style gran model hertz tangential history cohesion capillary/unsat
 *   fix ... property/global unsatSurfaceTension scalar 0.0728   # N/m
 *   fix ... property/global unsatContactAngle   scalar 0        # degrees
 *   fix ... property/global unsatNeckRatio      scalar 0.3      # N = Y_b/R2, or:
 *   fix ... property/global unsatBridgeVolume   scalar 1e-12    # m^3 per bridge
 *   fix ... property/global unsatFormationGap   scalar 0        # m (optional)
 *   fix water all unsat/water wet yes                           # wets, reports
 *
 * Design (docs/performance.md): the bonds are not in the pair style's
 * contact history.  They live with their owner atom (the smaller tag) in
 * fix unsat/bonds, so the neighbour lists keep the range of the dry contacts
 * plus the formation gap, and each bond is computed once, by its owner's
 * rank.  A pass of the pair style:
 *   beginPass   films of the pass to the ghosts (wetting: clear every bond)
 *   pair loop   new bonds: wetting (gap <= formation gap) and pending
 *               bonds at new contacts between particles that hold water
 *   endPass     1. every owned bond follows its gap (unsat::follow_bond,
 *                  form_from_films) and applies its force for the water
 *                  type of its last classification; 2. rows of wet bonds
 *                  to the ghosts, and the bond graph (wet ends, candidate
 *                  triangles) rebuilt if a wet bond formed or ruptured
 *                  anywhere or the atoms were reneighboured; 3. bulk/
 *                  meniscus classification (a candidate re-tested only
 *                  when the drift since its last test could change it),
 *                  and the force's difference where the type changed;
 *               4. what reached ghost partners back to their owners.
 * Walls are dry: the model does nothing for particle-wall contacts.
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
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "atom.h"
#include "cohesion_model_base.h"
#include "comm.h"
#include "contact_models.h"
#include "domain.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "fix_unsat_bonds.h"
#include "fix_unsat_bridge_table.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"

#include "unsat_bond.h"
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
    if (!is_wall_) {
      unsat::water_state_registry()[lmp] = &state_;
      state_.compute_union = [this](int samples) { compute_union(samples); };
      state_.compute_voxels = [this](const unsat::SrRegion &reg, double hv, int64_t *c) { compute_voxels(reg, hv, c); };
      state_.compute_tallies = [this]() { compute_tallies(); };
    }
  }

  ~CohesionModel() {
    // the fix outlives a pair style that is redefined (and LIGGGHTS deletes
    // the pair styles before the fixes)
    if (fix_bonds_ && modify->find_fix(FixUnsatBonds::kId) >= 0) fix_bonds_->set_model_memory(nullptr);
    std::map<const void *, unsat::WaterState *> &reg = unsat::water_state_registry();
    std::map<const void *, unsat::WaterState *>::iterator it = reg.find(lmp);
    if (it != reg.end() && it->second == &state_) reg.erase(it);
  }

  // pair_style ... cohesion capillary/unsat
  //   [rupture_lian on|off]: rupture at Lian et al.'s (1993) gap
  //     (1 + theta/2) V^(1/3) (default on) or at the toroidal existence
  //     limit (off); docs/model.md, "Rupture"
  //   [resolve_tol t]: between exact neck solves a bridge follows the line
  //     through its last two solves within a window that adapts so that the
  //     line's error stays below t (default unsat::kDefaultResolveTol =
  //     1e-5; 0: the fixed window resolve_gap), docs/performance.md
  //   [resolve_gap g]: the window a new bridge starts with, g * neck (the
  //     fixed window with resolve_tol 0; default unsat::kDefaultResolveGap =
  //     5e-5, chosen by accuracy; 0: solve every step)
  //   [bulk on|off]: off: every wet bond is meniscus water (no triangle
  //     search; for comparisons and benchmarks), default on
  //   [young_laplace on|off]: on: each bridge is the exact (Young-Laplace)
  //     one of its volume, read from the table of fix unsat/bridge_table
  //     (rupture at the table's rupture gap, so rupture_lian does not
  //     apply; between table reads the line of resolve_gap / resolve_tol);
  //     off (default): the paper's toroidal bridge.  docs/model.md Sec. 9
  void registerSettings(Settings &settings) {
    settings.registerOnOff("young_laplace", young_laplace_, false);
    settings.registerOnOff("rupture_lian", rupture_lian_, true);
    settings.registerDoubleSetting("resolve_gap", resolve_gap_, unsat::kDefaultResolveGap);
    settings.registerDoubleSetting("resolve_tol", resolve_tol_, unsat::kDefaultResolveTol);
    settings.registerOnOff("bulk", bulk_on_, true);
  }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &) {
    if (is_wall_) return;
    static const char *who = "cohesion model capillary/unsat";
    // a bond's partner is found by its tag
    if (atom->map_style == 0)
      error->all(FLERR, "cohesion model capillary/unsat requires 'atom_modify map array' (or 'map hash') before the "
                        "box is created (or before read_restart)");
    if (force->newton_pair)
      error->all(FLERR, "cohesion model capillary/unsat requires 'newton off' (LIGGGHTS' granular pair styles)");
    bool found = false;
    unsat::BondParams p;
    const double gamma = scalar_property("unsatSurfaceTension", true, found);
    const double theta_deg = scalar_property("unsatContactAngle", true, found);
    p.liquid.gamma = gamma;  // checked below (validate_params), then made a Liquid
    bool has_n = false, has_v = false, has_gap = false, has_mb = false;
    p.neck_ratio = scalar_property("unsatNeckRatio", false, has_n);
    p.bridge_volume = scalar_property("unsatBridgeVolume", false, has_v);
    if (has_n == has_v)
      error->all(FLERR, "cohesion model capillary/unsat: define exactly one of fix property/global "
                        "unsatNeckRatio (neck radius / smaller radius, 0 < N < 1) or unsatBridgeVolume "
                        "(water volume per bridge, m^3)");
    p.formation_gap = scalar_property("unsatFormationGap", false, has_gap);
    const double mb = scalar_property("unsatMaxBondsPerParticle", false, has_mb);
    if (has_mb && mb != std::floor(mb)) fail("unsatMaxBondsPerParticle", "a whole number of wet bonds per particle from 4 to 1000", mb);
    p.max_bonds = has_mb ? static_cast<int>(std::min(mb, 1e6)) : 32;
    p.rupture_lian = rupture_lian_;
    p.resolve_gap = resolve_gap_;
    p.resolve_tol = resolve_tol_;
    p.bulk = bulk_on_;
    // every value checked in one place (unsat::validate_params)
    const std::string bad = unsat::validate_params(p, theta_deg);
    if (!bad.empty()) error->all(FLERR, (std::string(who) + ": " + bad).c_str());
    p.liquid = unsat::make_liquid(gamma, unsat::deg2rad(theta_deg));
    if (young_laplace_) {  // the exact bridges: the table at this contact angle
      FixUnsatBridgeTable *ft = NULL;
      for (int k = 0; k < modify->nfix && !ft; ++k) ft = dynamic_cast<FixUnsatBridgeTable *>(modify->fix[k]);
      if (!ft)
        error->all(FLERR, "cohesion model capillary/unsat: young_laplace on needs 'fix ID all unsat/bridge_table FILE' "
                          "(a table of unsatpost bridge-table) defined before the run");
      try {
        exact_table_ = ft->table().at_theta(p.liquid.theta);
      } catch (const std::runtime_error &e) {
        error->all(FLERR, (std::string(who) + ": " + e.what()).c_str());
      }
      p.exact = &exact_table_;
    }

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

    // per-atom water and bookkeeping (restart and ghost communication on),
    // and the bonds themselves (fix unsat/bonds: exchange and restart)
    fix_water_ = ensure_property_atom("unsatWater", 1, true);
    fix_aux_ = ensure_property_atom("unsatAtomAux", unsat::A_COUNT, true);
    fix_bonds_ = ensure_bond_fix();
    fix_bonds_->set_max_bonds(p.max_bonds);
    fix_bonds_->set_model_memory([this] { return memory_bytes(); });

    // bond range: every bridge ruptures inside it (its rupture gap from the
    // largest bridges wetting can make in this packing, with a margin)
    double rmin, rmax;
    radius_range(p, rmin, rmax);
    p.range_factor = required_range_factor(p, rmin, rmax);
    // optional cap (unsatContactRangeFactor): bridges rupture at the cap if
    // their own rupture gap lies beyond it (docs/capillary_unsat.md)
    bool has_rf = false;
    const double rf = scalar_property("unsatContactRangeFactor", false, has_rf);
    range_capped_ = false;
    const double formation_factor = 1.0 + unsat::kRangeMargin * p.formation_gap / (2.0 * rmin) + 1e-3;
    if (has_rf) {
      if (!(rf >= formation_factor)) {
        char msg[256];
        snprintf(msg, sizeof msg, "a contact distance factor >= %.6g (1 + the formation gap over the smallest "
                 "diameter, with a margin)", formation_factor);
        fail("unsatContactRangeFactor", msg, rf);
      }
      range_capped_ = rf < p.range_factor;
      p.range_factor = std::min(rf, p.range_factor);
    }
    state_.params = p;
    // the pair loop needs only the pairs within the formation gap; the
    // partners of stretched bonds are ghosts as far as the bond range reaches
    neighbor->register_contact_dist_factor(formation_factor);
    comm->cutghostuser = std::max(comm->cutghostuser, p.range_factor * 2.0 * rmax + neighbor->skin);
    if (comm->me == 0) {
      char msg[320];
      snprintf(msg, sizeof msg,
               "%s: gamma %g N/m, theta %g deg, %s %g, formation gap %g m, rupture %s; bond range factor %.4f%s\n",
               who, gamma, theta_deg, has_n ? "neck ratio" : "bridge volume [m^3]", has_n ? p.neck_ratio : p.bridge_volume,
               p.formation_gap, p.exact ? "exact (Young-Laplace table)" : p.rupture_lian ? "Lian et al. 1993" : "toroidal",
               p.range_factor,
               range_capped_ ? " (capped by unsatContactRangeFactor: larger bridges rupture at it)" : "");
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
  }

  void beginPass(SurfacesIntersectData &sidata, ForceData &, ForceData &) {
    if (is_wall_) return;
    active_ = sidata.computeflag != 0;  // a pass that only reads (compute pair/gran/local) leaves the water alone
    if (!active_) return;
    const int64_t step = update->ntimestep;
    const int nlocal = atom->nlocal;
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    wetting_ = state_.wet_request;
    if (wetting_) {
      const double N = state_.params.neck_ratio;
      wet_N_ = state_.wet_neck_ratio > 0.0 ? std::min(state_.wet_neck_ratio, N) : N;
      state_.last_wet_neck_ratio = wet_N_;
    }
    bool films = false;  // does any atom here (local or ghost) hold film water?
    for (int i = 0; i < nlocal; ++i) {
      if (wetting_) {
        w[i] = 0.0;
        for (int k = 0; k < unsat::A_COUNT; ++k) aux[i][k] = 0.0;
        aux[i][unsat::A_CCUR_STEP] = aux[i][unsat::A_CPREV_STEP] = -1.0;
        fix_bonds_->clear(i);
        graph_changed_ = true;
      }
      if (aux[i][unsat::A_CCUR_STEP] != static_cast<double>(step)) {
        aux[i][unsat::A_CPREV] = aux[i][unsat::A_CCUR];
        aux[i][unsat::A_CPREV_STEP] = aux[i][unsat::A_CCUR_STEP];
        aux[i][unsat::A_CCUR] = 0.0;
        aux[i][unsat::A_CCUR_STEP] = static_cast<double>(step);
      }
      aux[i][unsat::A_W0] = w[i];
      films = films || w[i] > 0.0;
    }
    fix_aux_->do_forward_comm();
    for (int k = nlocal; k < nlocal + atom->nghost && !films; ++k) films = aux[k][unsat::A_W0] > 0.0;
    films_here_ = films;
    fix_bonds_->clear_acc();
    state_.bond_key.clear();
    state_.triangles.clear();
    state_.pass.clear_events();
  }

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &, ForceData &) {
    if (!is_wall_ && active_) candidate(sidata, true);
  }

  void endSurfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}

  void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &) {
    if (!is_wall_ && active_) candidate(scdata, false);
  }

  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {
    if (is_wall_ || !active_) return;
    advance_bonds();
    refresh_graph(fix_bonds_->forward_rows(graph_stale() ? 1 : 0));
    classify_and_apply();
    finish_pass();
    if (wetting_) {
      state_.wet_request = false;
      wetting_ = false;
    }
    state_.cum_ruptured += state_.pass.n_ruptured;
    state_.cum_formed += state_.pass.n_formed;
  }

 private:
  /* A pair of the pair loop: a new bond if there is none yet -- at wetting
   * a bridge within the formation gap ([P] Sec. 2.2 step 1), otherwise a
   * pending bond at a new contact between particles that hold water (it
   * forms from their films at the next step, docs/model.md).  Done by the
   * rank that owns the atom with the smaller tag (the bond's owner). */
  void candidate(SurfacesCloseData &data, bool touching) {
    // outside wetting only touching particles that hold film water make new
    // bonds: with no film on this rank (most passes of a settled packing)
    // no pair needs a look
    if (!wetting_ && (!touching || !films_here_)) return;
    const int i = data.i, j = data.j;
    double **aux = fix_aux_->array_atom;
    if (!wetting_ && !(aux[i][unsat::A_W0] > 0.0 || aux[j][unsat::A_W0] > 0.0)) return;
    const int *const tag = atom->tag;
    const int a = tag[i] < tag[j] ? i : j, b = a == i ? j : i;
    if (a >= atom->nlocal) return;  // the owner is a ghost here: its own rank does this
    if (!wettable_[atom->type[i]] || !wettable_[atom->type[j]]) return;
    if (wetting_) {
      const double h = std::sqrt(data.rsq) - data.radsum;
      if (!(h <= state_.params.formation_gap) || fix_bonds_->find(a, tag[b]) >= 0) return;
      unsat::Bond nb;
      nb.partner = tag[b];
      unsat::BondStep st;
      const unsat::BondGeometry g{atom->radius[a], atom->radius[b], h};
      bool wet = false;
      table_guard([&] { wet = unsat::wet_bond(nb.h, g, wet_N_, state_.params, st); });
      tally_solves(st);
      if (wet) insert_bond(a, nb);
      return;
    }
    if (fix_bonds_->find(a, tag[b]) >= 0) return;
    unsat::Bond nb;
    nb.partner = tag[b];
    nb.h.state = unsat::BOND_PENDING;
    nb.h.pstep = update->ntimestep;
    nb.h.fresh = 1;
    insert_bond(a, nb);
    aux[a][unsat::A_CCUR] += 1.0;
    if (b < atom->nlocal) aux[b][unsat::A_CCUR] += 1.0;
    else fix_bonds_->acc(b)[FixUnsatBonds::ACC_MARKS] += 1.0;
  }

  /* A bond into its owner's list, kept sorted by partner tag (so that the
   * order of the force sums does not depend on the neighbour lists). */
  void insert_bond(int a, const unsat::Bond &nb) {
    const FixUnsatBonds::Span v = fix_bonds_->bonds(a);
    if (v.size() >= state_.params.max_bonds) {
      char msg[256];
      snprintf(msg, sizeof msg,
               "cohesion model capillary/unsat: particle %d has more than %d wet bonds; raise fix property/global "
               "unsatMaxBondsPerParticle", atom->tag[a], state_.params.max_bonds);
      error->one(FLERR, msg);
    }
    int k = 0;
    while (k < v.size() && v[k].partner < nb.partner) ++k;
    fix_bonds_->insert(a, k, nb);
    // a pending bond has no row and no triangle: the bond graph stands
    if (nb.h.wet()) graph_changed_ = true;
  }

  /* The partner of a bond of local atom i: its image closest to i. */
  int partner_index(int i, int64_t t) {
    const int m = atom->map(static_cast<int>(t));
    if (m < 0) {
      char msg[256];
      snprintf(msg, sizeof msg,
               "cohesion model capillary/unsat: the partner %ld of a wet bond of particle %d is not on this rank "
               "(ghost cutoff below the bond range; comm_modify cutoff overridden?)", static_cast<long>(t), atom->tag[i]);
      error->one(FLERR, msg);
    }
    return domain->closest_image(i, m);
  }

  /* 1. Every bond owned here follows its gap: [P] Sec. 2.2 step 4 for the
   * wet ones, formation from the films for the pending ones marked at the
   * previous step (unsat_bond.h).  Water to and from the films goes to the
   * local atoms now and to ghost partners through the accumulators. */
  void advance_bonds() {
    const int nlocal = atom->nlocal;
    const int64_t step = update->ntimestep;
    double **x = atom->x;
    const double *rad = atom->radius;
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    // the wet bonds' partner images of the last pass hold while no atom
    // moved between ranks or in memory (no reneighbouring since the last
    // graph refresh) and no wet bond was added or removed here since; the
    // few pending bonds look theirs up
    const bool reuse = !graph_stale();
    pg_ = dynamic_cast<PairGran *>(force->pair);
    tally_ = pg_ && pg_->evflag;
    img_prev_.resize(wet_.size());  // the last pass's partner images, before its list is remade
    for (size_t k = 0; k < wet_.size(); ++k) img_prev_[k] = wet_[k].j;
    wet_.clear();
    fix_bonds_->begin_rows();
    values_ready_ = false;
    size_t old = 0;
    for (int i = 0; i < nlocal; ++i) {
      FixUnsatBonds::Span v = fix_bonds_->bonds(i);
      fix_bonds_->start_row(i);
      for (int k = 0; k < v.size();) {
        unsat::BondHistory &b = v[k].h;
        const bool was_wet = b.wet() && !b.fresh;
        int j;
        if (reuse && was_wet) {
          if (old >= img_prev_.size())
            error->one(FLERR, "cohesion model capillary/unsat: internal error, wet bonds out of step with the last pass");
          j = img_prev_[old++];
        } else {
          j = partner_index(i, v[k].partner);
        }
        const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (b.fresh) {  // made in this pass: not advanced again
          b.fresh = 0;
          if (b.wet()) add_wet(i, j, v[k], dx, dy, dz, r);
          ++k;
          count_pending(b);
          continue;
        }
        const unsat::BondGeometry g{rad[i], rad[j], r - rad[i] - rad[j]};
        unsat::BondStep st;
        if (b.wet()) {
          table_guard([&] { unsat::follow_bond(b, g, state_.params, st); });
        } else if (b.state == unsat::BOND_PENDING && b.pstep != step) {
          const double ps = static_cast<double>(b.pstep);
          if (g.h < 0.0 && aux[i][unsat::A_CPREV_STEP] == ps && aux[j][unsat::A_CPREV_STEP] == ps &&
              aux[i][unsat::A_CPREV] >= 1.0 && aux[j][unsat::A_CPREV] >= 1.0) {
            const unsat::Films f{aux[i][unsat::A_W0], aux[j][unsat::A_W0], aux[i][unsat::A_CPREV], aux[j][unsat::A_CPREV]};
            table_guard([&] { unsat::form_from_films(b, g, f, state_.params, st); });
          } else {
            b = unsat::BondHistory();  // contact lost, or its films counted another way: no bridge
          }
        }
        tally_solves(st);
        if (st.ruptured) state_.pass.n_ruptured += 1.0;
        if (st.formed) state_.pass.n_formed += 1.0;
        if (st.formed) graph_changed_ = true;  // a pending bond became wet: a new row (a rupture is erased below)
        w[i] += st.water_a;
        if (j < nlocal) w[j] += st.water_b;
        else fix_bonds_->acc(j)[FixUnsatBonds::ACC_WATER] += st.water_b;
        if (b.state == unsat::BOND_NONE) {
          fix_bonds_->erase(i, k);
          v = fix_bonds_->bonds(i);  // one bond fewer
          if (was_wet) graph_changed_ = true;  // a pending bond that lapsed had no row
          continue;
        }
        if (b.wet()) add_wet(i, j, v[k], dx, dy, dz, r);
        count_pending(b);
        ++k;
      }
    }
    // each wet bond of the last pass came by once (a bond is fresh only in
    // the pass that made it: a mark that outlived it would shift every later
    // bond's partner image)
    if (reuse && old != img_prev_.size())
      error->one(FLERR, "cohesion model capillary/unsat: internal error, wet bonds out of step with the last pass");
  }

  /* An owned wet bond after its step: its row entry, its place in the
   * order of the bonds for the classification (the bond itself stays where
   * it is: a later bond of the same atom may be erased, which moves only
   * the bonds after it), and its capillary force for the water type of its
   * last classification ([P] Sec. 2.2 step 3; classify_and_apply corrects
   * the few bonds whose type changes).  dx, dy, dz: x_i - x_j, r its
   * length [m]. */
  void add_wet(int i, int j, unsat::Bond &bd, double dx, double dy, double dz, double r) {
    const unsat::BondHistory &b = bd.h;
    const unsat::Bridge n = b.now();
    wet_.push_back(WetBond{&bd, i, j});
    fix_bonds_->add_row(i, static_cast<double>(bd.partner), b.alpha_a(n), b.alpha_b(n));
    apply_force(i, j, unsat::bond_force(n.force_gorge, unsat::BondHistory::f_boundary(n), b.type == unsat::WATER_BULK),
                dx, dy, dz, r);
  }

  /* Force F [N] (attractive positive) of the bond (i, j) along the line of
   * centres (dx, dy, dz: x_i - x_j, r its length [m]): on i, and on j or
   * its accumulator (a ghost partner's goes to its owner, finish_pass); the
   * whole pair's virial here (the bond is computed once). */
  void apply_force(int i, int j, double F, double dx, double dy, double dz, double r) {
    double **f = atom->f;
    const int nlocal = atom->nlocal;
    const double s = F / r;
    const double fx = -s * dx, fy = -s * dy, fz = -s * dz;  // force on i
    f[i][0] += fx; f[i][1] += fy; f[i][2] += fz;
    if (j < nlocal) { f[j][0] -= fx; f[j][1] -= fy; f[j][2] -= fz; }
    else {
      double *aj = fix_bonds_->acc(j);
      aj[FixUnsatBonds::ACC_FX] -= fx; aj[FixUnsatBonds::ACC_FY] -= fy; aj[FixUnsatBonds::ACC_FZ] -= fz;
    }
    if (tally_) pg_->ev_tally_xyz(i, j, nlocal, 1, 0.0, 0.0, fx, fy, fz, dx, dy, dz);
  }

  void count_pending(const unsat::BondHistory &b) {
    if (b.state == unsat::BOND_PENDING) state_.pass.n_pending += 1.0;
  }

  // a step of the bond kernel; young_laplace on: a bridge the table does not
  // hold (unsat::exact_rupture_gap, naming the table and the value) stops the run
  template <class Step>
  void table_guard(Step step) {
    try {
      step();
    } catch (const std::runtime_error &e) {
      error->one(FLERR, (std::string("cohesion model capillary/unsat: ") + e.what()).c_str());
    }
  }

  void tally_solves(const unsat::BondStep &st) {
    state_.pass.n_solves += st.solves;
    state_.pass.n_iterations += st.iterations;
    if (st.on_line) state_.pass.n_line += 1.0;
  }

  /* 2b. Each particle's wet bond ends (its own bonds and those owned by its
   * partners), from the rows of every atom this rank has (local and ghost;
   * each tag once: its map() index), sorted by partner tag.  A bond of two
   * particles this rank sees is always here: its owner is one of them. */
  void build_ends() {
    const int nall = atom->nlocal + atom->nghost;
    const int *const tag = atom->tag;
    if (static_cast<int>(end_off_.size()) < atom->nmax + 1) end_off_.resize(atom->nmax + 1);
    std::fill(end_off_.begin(), end_off_.begin() + nall + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) {
        for (int x = 0; x < nall; ++x) end_off_[x + 1] += end_off_[x];
        fit(ends_, end_off_[nall]);
        end_fill_.assign(end_off_.begin(), end_off_.begin() + nall);
      }
      for (int x = 0; x < nall; ++x) {
        if (atom->map(tag[x]) != x) continue;  // an image: its tag's own index does it
        const double *r = fix_bonds_->row(x);
        for (int e = 0; e < fix_bonds_->row_size(x); ++e, r += FixUnsatBonds::ROW_COUNT) {
          const int y = atom->map(static_cast<int>(r[FixUnsatBonds::ROW_PARTNER]));
          if (y < 0) continue;  // beyond this rank's ghosts: no bond of ours touches it
          if (pass == 0) {
            ++end_off_[x + 1];
            ++end_off_[y + 1];
          } else {
            const uint32_t entry = static_cast<uint32_t>(fix_bonds_->first_entry(x) + e);
            ends_[end_fill_[x]++] = unsat::WetEnd{static_cast<int32_t>(r[FixUnsatBonds::ROW_PARTNER]), entry, 0};
            ends_[end_fill_[y]++] = unsat::WetEnd{tag[x], entry, 1};
          }
        }
      }
    }
    for (int x = 0; x < nall; ++x)
      std::sort(ends_.begin() + end_off_[x], ends_.begin() + end_off_[x + 1],
                [](const unsat::WetEnd &p, const unsat::WetEnd &q) { return p.tag < q.tag; });
  }
  const unsat::WetEnd *ends(int x) const { return ends_.data() + end_off_[x]; }
  int n_ends(int x) const { return end_off_[x + 1] - end_off_[x]; }
  // where an entry's half-filling angle on the owner (on_b 0) or the partner is in the rows
  static int alpha_index(uint32_t entry, bool on_b) {
    return static_cast<int>(entry) * FixUnsatBonds::ROW_COUNT + (on_b ? FixUnsatBonds::ROW_ALPHA_B : FixUnsatBonds::ROW_ALPHA_A);
  }
  // what the outputs read of an end's bond (FixUnsatBonds::Value), after ensure_values
  double end_value(const unsat::WetEnd &e, int col) const { return fix_bonds_->value(e.entry)[col]; }

  /* The necks and volumes of every row entry of the last pass, local and
   * ghost (the water sums and the water counted once read them): the owned
   * wet bonds' (the local entries: the wet bonds in store order, as
   * advance_bonds added them) sent to the ghosts' entries, once per pass,
   * when an output first asks.  Collective: fix unsat/water's gathers call
   * it on every rank. */
  void ensure_values() {
    if (values_ready_) return;
    values_ready_ = true;
    std::vector<double> &v = fix_bonds_->values();
    v.clear();
    for (int i = 0; i < atom->nlocal; ++i)
      for (const unsat::Bond &bd : fix_bonds_->bonds(i))
        if (bd.h.wet()) {
          static_assert(FixUnsatBonds::VALUE_NECK == 0 && FixUnsatBonds::VALUE_VOLUME == 1, "values: neck, volume");
          v.push_back(bd.h.now().neck);
          v.push_back(bd.h.volume);
        }
    fix_bonds_->forward_values();
  }

  /* 2c. The bond graph (which pairs hold wet bonds, and where their rows
   * and atoms are) changes only when a wet bond forms or ruptures somewhere
   * or the atoms are reneighboured (exchanged, sorted, ghosts rebuilt).
   * Then, on every rank, the wet ends are gathered again and the candidate
   * triangles of every owned wet bond listed
   * (build_triangles); otherwise both stand, and the ends' values are read
   * from the new rows.  changed: whether that happened on any rank (the
   * rows' allreduce carries it): a bond formed on one rank moves the rows
   * its ghosts have on the others. */
  /* Has this rank's part of the bond graph changed since its last refresh? */
  bool graph_stale() const { return graph_changed_ || fix_bonds_->reneighbors() != graph_reneighbors_; }

  void refresh_graph(int changed) {
    graph_changed_ = false;
    if (!changed) return;
    graph_reneighbors_ = fix_bonds_->reneighbors();
    build_ends();
    build_triangles();
    take_drift_reference();
    state_.graph_builds += 1.0;
  }

  /* The reference of the drift bounds: positions and row angles now, as
   * floats (half the memory; drift_bounds adds their rounding to the
   * drifts, so that the bounds stay bounds). */
  void take_drift_reference() {
    const int nall = atom->nlocal + atom->nghost;
    double **x = atom->x;
    fit(x_ref_, 3 * static_cast<size_t>(nall));
    for (int k = 0; k < nall; ++k)
      for (int c = 0; c < 3; ++c) x_ref_[3 * k + c] = static_cast<float>(x[k][c]);
    const double *R = fix_bonds_->rows();
    const size_t n = fix_bonds_->entries();
    fit(alpha_ref_, 2 * n);
    for (size_t m = 0; m < n; ++m, R += FixUnsatBonds::ROW_COUNT) {
      alpha_ref_[2 * m] = static_cast<float>(R[FixUnsatBonds::ROW_ALPHA_A]);
      alpha_ref_[2 * m + 1] = static_cast<float>(R[FixUnsatBonds::ROW_ALPHA_B]);
    }
  }

  // A float >= d >= 0 (a bound stored as a float stays a bound): rounding
  // to nearest loses at most 2^-24 of the value, the factor adds 2^-22,
  // and the tiny term covers the floats' subnormal range.  (std::nextafter,
  // a library call per atom and entry, made drift_bounds 5 times slower.)
  static float float_up(double d) { return static_cast<float>(d * (1.0 + 0x1p-22) + 1e-37); }
  // A float reference r stands for the double it was made from within
  // |r| kFloatRef (round to nearest: 2^-24 |r| and the difference between
  // |r| and the double's magnitude, 2^-23 covers both).
  static constexpr double kFloatRef = 1.0 / 8388608.0;  // 2^-23

  /* Since the graph's refresh, per atom this rank holds (local or ghost:
   * every corner of its candidates) its displacement [m] (disp_), and per
   * row entry the larger change of its two half-filling angles [rad]
   * (angle_drift_; the owned bonds' own angles are the local entries, in
   * the order of the wet bonds).  Indices of atoms and rows are those of
   * the refresh until the next one. */
  void drift_bounds() {
    const int nall = atom->nlocal + atom->nghost;
    double **x = atom->x;
    fit(disp_, nall);
    for (int k = 0; k < nall; ++k) {
      const float *r = &x_ref_[3 * k];
      const double dx = x[k][0] - r[0], dy = x[k][1] - r[1], dz = x[k][2] - r[2];
      // from the float reference, plus its distance from the true one (at
      // most the sum of its components' roundings)
      const double e = kFloatRef * (std::fabs(r[0]) + std::fabs(r[1]) + std::fabs(r[2]));
      disp_[k] = float_up(std::sqrt(dx * dx + dy * dy + dz * dz) + e);
    }
    const double *R = fix_bonds_->rows();
    const size_t n = fix_bonds_->entries();
    if (2 * n != alpha_ref_.size())
      error->one(FLERR, "cohesion model capillary/unsat: internal error, bond rows out of step with the graph");
    fit(angle_drift_, n);
    for (size_t m = 0; m < n; ++m, R += FixUnsatBonds::ROW_COUNT) {
      const float ra = alpha_ref_[2 * m], rb = alpha_ref_[2 * m + 1];
      angle_drift_[m] = float_up(std::max(std::fabs(R[FixUnsatBonds::ROW_ALPHA_A] - ra) + kFloatRef * std::fabs(ra),
                                          std::fabs(R[FixUnsatBonds::ROW_ALPHA_B] - rb) + kFloatRef * std::fabs(rb)));
    }
  }

  /* The candidate triangles of every owned wet bond (i, j): the particles c
   * with wet bonds to both i and j (merge of the sorted ends of i and j),
   * in the order of c's tag, with the image of c closest to i and where the
   * four half-filling angles at the corners other than this bond's are in
   * the rows.  Whether a candidate is bulk water depends on the angles and
   * positions of the pass and is decided every pass (classify_and_apply). */
  void build_triangles() {
    tri_off_.assign(1, 0);
    tris_.clear();
    if (!state_.params.bulk) return;
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; ++i) {
      const FixUnsatBonds::Span v = fix_bonds_->bonds(i);
      for (int k = 0; k < v.size(); ++k) {
        if (v[k].h.wet()) {
          const int jm = atom->map(static_cast<int>(v[k].partner));
          const unsat::WetEnd *ei = ends(i), *ej = ends(jm);
          const int ni = n_ends(i), nj = n_ends(jm);
          int p = 0, q = 0;
          while (p < ni && q < nj) {
            if (ei[p].tag < ej[q].tag) { ++p; continue; }
            if (ej[q].tag < ei[p].tag) { ++q; continue; }
            // bonds (i, c) and (j, c) are one row entry each: c's angles are
            // the other column of the entries i's and j's ends point at
            const int cm = atom->map(ei[p].tag);
            tris_.push_back(Triangle{domain->closest_image(i, cm), ei[p].entry, ei[p].on_b, ej[q].entry, ej[q].on_b,
                                     unsat::kUntested, 0.0, 0.0});
            ++p;
            ++q;
          }
          tri_off_.push_back(static_cast<int>(tris_.size()));
        }
      }
    }
  }

  /* 3. Every wet bond owned here: bulk or meniscus water ([P] Sec. 2.2
   * step 2: a triangle of wet bonds whose water overlaps at each corner),
   * and, where that changed its water type, its capillary force corrected
   * ([P] step 3: gorge force for meniscus water, boundary method for bulk
   * water, along the line of centres; add_wet applied the old type's). */
  void classify_and_apply() {
    const int *const tag = atom->tag;
    double **x = atom->x;
    const bool want_tri = state_.collect_triangles;
    const bool classify = state_.params.bulk;
    if (classify && tri_off_.size() != wet_.size() + 1)
      error->one(FLERR, "cohesion model capillary/unsat: internal error, triangle list out of step with the bonds");
    const double *R = fix_bonds_->rows();
    if (classify) drift_bounds();
    const int rc = FixUnsatBonds::ROW_COUNT;
    for (size_t wb = 0; wb < wet_.size(); ++wb) {  // the wet bonds in advance_bonds' order
      const WetBond &W = wet_[wb];
      const int i = W.i, j = W.j;
      bool bulk = false;
      if (classify) {
        // candidates c in tag order: bulk if the water overlaps at all three
        // corners.  A candidate keeps its last result while the drift of
        // its corners since that test cannot have crossed its margin
        // (unsat::triangle_holds): the same result as a test, without the
        // trigonometry.  Since the test a corner moved by at most its
        // displacement since the refresh now plus that at the test, an
        // angle likewise; the bound takes the largest over the three
        // corners and over the three bonds' angles.
        const double dd_ij = std::max(disp_[i], disp_[j]), da_ij = angle_drift_[wb];  // float bounds, exact as doubles
        const double *own = R + wb * rc;  // the bond's own row entry (the local entries are the wet bonds in order)
        for (int t = tri_off_[wb]; t < tri_off_[wb + 1] && (!bulk || want_tri); ++t) {
          Triangle &T = tris_[t];
          const double dd = std::max(dd_ij, static_cast<double>(disp_[T.c]));
          const double da = std::max({da_ij, static_cast<double>(angle_drift_[T.entry_ic]),
                                      static_cast<double>(angle_drift_[T.entry_jc])});
          if (!unsat::triangle_holds(T.last, dd + T.dd0, da + T.da0)) {
            // the angles at i and c of bond (i, c), at j and c of bond (j, c)
            T.last = unsat::triangle_test(x[i], x[j], x[T.c], own[FixUnsatBonds::ROW_ALPHA_A],
                                          R[alpha_index(T.entry_ic, T.i_on_b)], own[FixUnsatBonds::ROW_ALPHA_B],
                                          R[alpha_index(T.entry_jc, T.j_on_b)], R[alpha_index(T.entry_ic, !T.i_on_b)],
                                          R[alpha_index(T.entry_jc, !T.j_on_b)]);
            T.dd0 = dd;
            T.da0 = da;
          }
          if (T.last.bulk) {
            bulk = true;
            // each triangle once: from the bond of its two smallest tags
            if (want_tri && W.bond->partner < tag[T.c]) {
              state_.triangles.push_back(tag[i]);
              state_.triangles.push_back(W.bond->partner);
              state_.triangles.push_back(tag[T.c]);
            }
          }
        }
      }
      unsat::BondHistory &b = W.bond->h;
      const uint8_t type = bulk ? unsat::WATER_BULK : unsat::WATER_MENISCUS;
      if (b.type != type) {
        // add_wet applied the force of the old type ([P] step 3: gorge
        // force for meniscus water, boundary method for bulk water): the
        // difference, along the same line of centres
        const unsat::Bridge n = b.now();
        const double fg = n.force_gorge, fb = unsat::BondHistory::f_boundary(n);
        const double dF = unsat::bond_force(fg, fb, bulk) - unsat::bond_force(fg, fb, !bulk);
        b.type = type;  // written only when it changes: most passes leave the record as it is
        if (dF != 0.0) {
          const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
          apply_force(i, j, dF, dx, dy, dz, std::sqrt(dx * dx + dy * dy + dz * dz));
        }
      }
      if (want_tri) state_.bond_key.push_back(unsat::bond_key(tag[i], W.bond->partner));
    }
  }

  /* 4. What the bonds did to ghost partners, to their owners. */
  void finish_pass() {
    fix_bonds_->reverse_acc();
    double **f = atom->f;
    double *w = fix_water_->vector_atom;
    double **aux = fix_aux_->array_atom;
    for (int i = 0; i < atom->nlocal; ++i) {
      const double *a = fix_bonds_->acc(i);
      f[i][0] += a[FixUnsatBonds::ACC_FX];
      f[i][1] += a[FixUnsatBonds::ACC_FY];
      f[i][2] += a[FixUnsatBonds::ACC_FZ];
      w[i] += a[FixUnsatBonds::ACC_WATER];
      aux[i][unsat::A_CCUR] += a[FixUnsatBonds::ACC_MARKS];
    }
  }

  /* The water sums of the last pass (fix unsat/water reads them): over the
   * bonds owned here, and per local atom half of each of its bridges (its
   * ends, owned here or by a ghost partner). */
  void compute_tallies() {
    ensure_values();
    unsat::PassTally &t = state_.pass;
    t.clear_water();
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; ++i)
      for (const unsat::Bond &bd : fix_bonds_->bonds(i)) {
        const unsat::BondHistory &b = bd.h;
        if (!b.wet()) continue;
        t.n_bridge += 1.0;
        if (b.state == unsat::BOND_SATURATED) t.n_saturated += 1.0;
        t.v_bridge.add(b.volume);
        t.vs_bridge.add(b.volume * b.now().suction);
        if (b.type == unsat::WATER_BULK) { t.n_bulk += 1.0; t.v_bulk.add(b.volume); }
        else { t.n_meniscus += 1.0; t.v_meniscus.add(b.volume); }
      }
    if (static_cast<int>(state_.bridge_share.size()) < atom->nmax) state_.bridge_share.resize(atom->nmax);
    for (int i = 0; i < nlocal; ++i) {
      double s = 0.0;
      for (int e = 0; e < n_ends(i); ++e) s += end_value(ends(i)[e], FixUnsatBonds::VALUE_VOLUME);
      state_.bridge_share[i] = 0.5 * s;
    }
  }

  /* Water counted once (unsat_water_union.h) for the bonds of the last
   * pass.  Each half of a bridge is estimated on the rank that owns its
   * particle, against the other bridges and the neighbours of that
   * particle (its ends, which this rank always has); no communication. */
  void compute_union(int samples) {
    ensure_values();
    const int nlocal = atom->nlocal;
    double **x = atom->x;
    const double *rad = atom->radius;
    if (static_cast<int>(state_.union_share.size()) < atom->nmax) state_.union_share.resize(atom->nmax);
    std::fill(state_.union_share.begin(), state_.union_share.begin() + nlocal, 0.0);
    state_.union_bridge.clear();
    for (int a = 0; a < nlocal; ++a) {
      const unsat::WetEnd *e = ends(a);
      const int n = n_ends(a);
      // a's bridges and wet neighbours, each shaped once; each bridge in
      // turn is moved to the end and tested against the n - 1 before it
      // (union_weight_half only counts and tests them: their order does not matter)
      shapes_.clear();
      balls_.clear();
      for (int k = 0; k < n; ++k) {
        const int kk = domain->closest_image(a, atom->map(e[k].tag));
        shapes_.push_back(shape(a, kk, end_value(e[k], FixUnsatBonds::VALUE_NECK)));
        unsat::Ball ball;
        for (int c = 0; c < 3; ++c) ball.x[c] = x[kk][c];
        ball.r = rad[kk];
        balls_.push_back(ball);
      }
      for (int s = 0; s < n; ++s) {
        std::swap(shapes_[s], shapes_[n - 1]);
        std::swap(balls_[s], balls_[n - 1]);
        const unsat::BridgeShape &self = shapes_[n - 1];
        // is a the shape's sphere 1 (same rule as shape())?
        const bool a_is_1 = self.c1[0] == x[a][0] && self.c1[1] == x[a][1] && self.c1[2] == x[a][2];
        const double wgt = unsat::union_weight_half(self, a_is_1, shapes_.data(), n - 1, balls_.data(), n - 1, samples);
        std::swap(shapes_[s], shapes_[n - 1]);
        std::swap(balls_[s], balls_[n - 1]);
        const double vol = end_value(e[s], FixUnsatBonds::VALUE_VOLUME);
        state_.union_share[a] += vol * wgt;
        state_.union_bridge.add(vol * wgt);
      }
    }
  }

  /* Voxel count of the last pass in region reg (unsat_water_voxels.h):
   * this rank counts the voxels whose centres lie in its subdomain, against
   * every sphere and every bridge it has (local and ghost atoms, their rows
   * of owned bonds).  A bridge reaching into the subdomain has both
   * particles within the ghost cutoff (the bond range), so it is here. */
  void compute_voxels(const unsat::SrRegion &reg, double hv, int64_t *counts) {
    ensure_values();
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
    double **x = atom->x;
    const double *rad = atom->radius;
    balls_.clear();
    shapes_.clear();
    for (int a = 0; a < nall; ++a) {
      unsat::Ball ball;
      for (int c = 0; c < 3; ++c) ball.x[c] = x[a][c];
      ball.r = rad[a];
      balls_.push_back(ball);
      const double *r = fix_bonds_->row(a);
      for (int e = 0; e < fix_bonds_->row_size(a); ++e, r += FixUnsatBonds::ROW_COUNT) {
        const int km = atom->map(static_cast<int>(r[FixUnsatBonds::ROW_PARTNER]));
        if (km < 0) continue;
        const double neck = fix_bonds_->value(fix_bonds_->first_entry(a) + e)[FixUnsatBonds::VALUE_NECK];
        shapes_.push_back(shape(a, domain->closest_image(a, km), neck));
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
    const unsat::Liquid &L = state_.params.liquid;
    return a1 ? unsat::bridge_shape(atom->x[a], ra, atom->x[b], rb, neck, L)
              : unsat::bridge_shape(atom->x[b], rb, atom->x[a], ra, neck, L);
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
    add_fix(args);
    FixPropertyAtom *fp = static_cast<FixPropertyAtom *>(
        modify->find_fix_property(name, "property/atom", kind, nvalues, 0, "cohesion model capillary/unsat"));
    // The fix set every existing atom's values when it was created.  Without
    // this, Modify::setup would set them again after the first run's setup
    // force pass, wiping what that pass (the wetting) wrote.  New atoms still
    // get the defaults (create_attribute stays on).
    fp->just_created = 0;
    return fp;
  }

  // v.resize(n), growing to an eighth more than n when it must grow, not
  // to twice its old size (std::vector's rule, which left the per-atom and
  // per-entry arrays up to twice what they hold when the ghosts grew by a few)
  template <class V>
  static void fit(V &v, size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 8);
    v.resize(n);
  }

  // bytes held per bond and per atom besides fix unsat/bonds' store
  // (FixUnsatBonds::memory_usage reports them with its own)
  double memory_bytes() const {
    auto v = [](const auto &c) { return static_cast<double>(c.capacity() * sizeof(c[0])); };
    return v(end_off_) + v(end_fill_) + v(ends_) + v(wet_) + v(img_prev_) + v(disp_) + v(angle_drift_) +
           v(tri_off_) + v(tris_) + v(x_ref_) + v(alpha_ref_) + v(shapes_) + v(balls_) + v(voxel_marks_) +
           v(state_.triangles) + v(state_.bond_key) + v(state_.bond_cluster) + v(state_.bridge_share) +
           v(state_.union_share);
  }

  /* fix unsat/bonds, ID unsat_bonds: found (a later run, or re-created
   * after read_restart, when LIGGGHTS hands it the bonds of the file). */
  FixUnsatBonds *ensure_bond_fix() {
    const char *id = FixUnsatBonds::kId;
    int k = modify->find_fix(id);
    if (k < 0) {
      add_fix({id, "all", "unsat/bonds"});
      k = modify->find_fix(id);
    }
    FixUnsatBonds *fb = k >= 0 ? dynamic_cast<FixUnsatBonds *>(modify->fix[k]) : NULL;
    if (!fb) error->all(FLERR, "cohesion model capillary/unsat: fix ID unsat_bonds is taken by another fix style");
    fb->just_created = 0;  // as for the property/atom fixes: Modify::setup would clear the wetting's bonds
    return fb;
  }

  void add_fix(const std::vector<std::string> &args) {
    std::vector<const char *> argv;
    for (size_t k = 0; k < args.size(); ++k) argv.push_back(args[k].c_str());
    modify->add_fix(static_cast<int>(argv.size()), const_cast<char **>(argv.data()));
  }

  /* The smallest and largest particle radius over all ranks [m] (one
   * allreduce); with no particles yet, equal spheres of unit size (with a
   * warning where the bond range depends on the sizes). */
  void radius_range(const unsat::BondParams &p, double &rmin, double &rmax) {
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
      if (p.bridge_volume > 0.0 || p.formation_gap > 0.0)
        error->warning(FLERR, "cohesion model capillary/unsat: no particles at init; bond range estimated for unit spheres");
    }
  }

  /* Bond range factor: 1 + the largest rupture gap / (R1 + R2) over the
   * bridges that wetting can create in this packing (radii rmin..rmax [m],
   * radius_range), with a margin. */
  double required_range_factor(const unsat::BondParams &p, double rmin, double rmax) {
    double ratio = 0.0;
    const int nq = 6;
    for (int a = 0; a < nq; ++a) {
      for (int b = 0; b <= a; ++b) {
        // radii on a geometric grid between the smallest and the largest
        const double R1 = rmin * std::pow(rmax / rmin, double(a) / (nq - 1));
        const double R2 = rmin * std::pow(rmax / rmin, double(b) / (nq - 1));
        double V;
        if (p.neck_ratio > 0.0) {
          unsat::Bridge br = unsat::bridge_from_neck_ratio(R1, R2, p.formation_gap, p.neck_ratio, p.liquid);
          if (!br.exists()) br = unsat::bridge_from_neck_ratio(R1, R2, 0.0, p.neck_ratio, p.liquid);
          if (!br.exists()) continue;
          V = br.volume;
        } else {
          V = p.bridge_volume;
        }
        double hr;
        if (p.exact) {  // the table's rupture gap, if it holds the bridge (else wetting stops with an error)
          try {
            hr = unsat::exact_rupture_gap(p, R1, R2, V);
          } catch (const std::runtime_error &) {
            continue;
          }
        } else {
          hr = p.rupture_lian ? unsat::rupture_gap_lian(V, p.liquid) : unsat::rupture_gap(R1, R2, V, p.liquid, 1e-6);
        }
        if (std::isfinite(hr)) ratio = std::max(ratio, hr / (R1 + R2));
        ratio = std::max(ratio, p.formation_gap / (R1 + R2));
      }
    }
    return 1.0 + unsat::kRangeMargin * ratio + 1e-3;
  }

  unsat::WaterState state_;
  std::vector<int> end_off_, end_fill_;     // per atom: its wet bond ends in ends_
  std::vector<unsat::WetEnd> ends_;
  // A candidate bulk triangle of an owned wet bond (i, j): the third
  // particle c (its image closest to i), the row entries of bonds (i, c)
  // and (j, c) (angle_drift_'s indices) and whether i, j are their partners
  // b (which of each entry's two angles is theirs, alpha_index; the other
  // is c's).  56 bytes.
  struct Triangle {
    int c;
    uint32_t entry_ic : 31, i_on_b : 1;
    uint32_t entry_jc : 31, j_on_b : 1;
    unsat::TriangleTest last; // its last exact test (unsat::kUntested after the graph's refresh)
    double dd0, da0;          // its drift bounds (since the refresh) at that test [m], [rad]
  };
  // An owned wet bond of this pass, in order (advance_bonds): the bond, its
  // atom and its partner's closest image (its half-filling angles are its
  // row entry, the wet bond's index among the local entries)
  struct WetBond {
    unsat::Bond *bond;
    int i, j;
  };
  std::vector<WetBond> wet_;
  std::vector<int> img_prev_;        // the last pass's wet bonds' partner images (its wet_[k].j; advance_bonds)
  std::vector<float> disp_;          // per atom: displacement since the graph's refresh, a bound [m] (drift_bounds)
  std::vector<float> angle_drift_;   // per row entry: its angles' change since the refresh, a bound [rad]
  std::vector<int> tri_off_;     // per owned wet bond (in order): its candidates in tris_
  std::vector<Triangle> tris_;
  std::vector<float> x_ref_;      // positions of the atoms (local and ghost) at the graph's refresh, rounded [m]
  std::vector<float> alpha_ref_;  // per row entry: its two half-filling angles at the graph's refresh, rounded [rad]
  bool graph_changed_ = true;    // a wet bond was added or removed here since the last graph refresh
  bigint graph_reneighbors_ = -1;  // reneighbouring of the ends, triangles and partner images (FixUnsatBonds::reneighbors)
  std::vector<unsat::BridgeShape> shapes_;  // scratch for compute_union, compute_voxels
  std::vector<unsat::Ball> balls_;
  std::vector<unsigned char> voxel_marks_;  // scratch for compute_voxels
  bool is_wall_;
  bool active_ = false;        // this pass computes (not a read-only pass)
  bool rupture_lian_ = true;
  double resolve_gap_ = unsat::kDefaultResolveGap;  // starting (or fixed) window of the line, x neck [-]
  double resolve_tol_ = unsat::kDefaultResolveTol;  // accuracy the adaptive window keeps [-] (0: fixed)
  bool bulk_on_ = true;        // classify bulk water (off: all meniscus)
  bool young_laplace_ = false; // exact bridges from fix unsat/bridge_table's table (off: toroidal)
  unsat::BridgeTable exact_table_;  // that table at this run's contact angle
  bool range_capped_ = false;  // unsatContactRangeFactor below the worst-case factor
  bool wetting_ = false;
  double wet_N_ = 0.0;  // neck ratio of the current wetting pass
  bool films_here_ = true;  // this pass: some local or ghost atom holds film water (beginPass)
  bool values_ready_ = false;  // the rows' values of this pass were sent (ensure_values)
  PairGran *pg_ = NULL;        // this pass: the pair style (its virial tally) ...
  bool tally_ = false;         // ... and whether it tallies this step
  std::vector<char> wettable_;  // per atom type (1-based): may hold water
  FixPropertyAtom *fix_water_ = NULL;
  FixPropertyAtom *fix_aux_ = NULL;
  FixUnsatBonds *fix_bonds_ = NULL;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif  // COHESION_MODEL_CAPILLARY_UNSAT_H_
#endif  // COHESION_MODEL
