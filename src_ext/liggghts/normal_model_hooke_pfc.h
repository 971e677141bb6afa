/* LIGGGHTS-Unsat -- normal model hooke/pfc: the paper's contact law, PFC3D's
 * linear contact model with its stiffnesses from the deformability method
 * (the physics: src_ext/kernel/unsat_contact_linear.h; docs/contact_law.md).
 *
 *   pair_style gran model hooke/pfc tangential history [cohesion capillary/unsat ...]
 *     [limitForce on|off]          no attractive normal contact force (default off)
 *   fix ID all property/global effectiveModulus peratomtypepair n  E*_11 ... [Pa]
 *   fix ID all property/global stiffnessRatio   peratomtypepair n  kn/ks ... [-] (0: no shear stiffness)
 *   fix ID all property/global dampingRatio     peratomtypepair n  beta_n ... [-] (normal dashpot)
 *  [fix ID all property/global shearDampingRatio peratomtypepair n  beta_s ... [-] (shear dashpot; absent: 0)]
 *   fix ID all property/global coefficientFriction peratomtypepair n  mu ... (the tangential model's)
 *
 * Per contact: kn = E* pi min(R1,R2)^2 / (R1 + R2) (at a wall E* pi R1),
 * ks = kn / (kn/ks), dashpots 2 beta_n sqrt(m_c kn) on the normal and
 * 2 beta_s sqrt(m_c ks) on the shear relative velocity (PFC's dp_nratio,
 * dp_sratio).  The tangential model
 * (history: incremental shear spring, Coulomb limit) reads ks and c_s from
 * this model.  GPL-2.0-or-later, like LIGGGHTS.
 */
#ifdef NORMAL_MODEL
// id 21: unused by LIGGGHTS-PUBLIC 3.8 (it uses 0-4, 8-12)
NORMAL_MODEL(HOOKE_PFC,hooke/pfc,21)
#else

#ifndef NORMAL_MODEL_HOOKE_PFC_H_
#define NORMAL_MODEL_HOOKE_PFC_H_

#include <string>
#include <vector>

#include "atom.h"
#include "contact_models.h"
#include "error.h"
#include "fix_property_global.h"
#include "force.h"
#include "modify.h"
#include "normal_model_base.h"

#include "unsat_contact_linear.h"
#include "unsat_linear_tables.h"

namespace LIGGGHTS {
namespace ContactModels {

template <>
class NormalModel<HOOKE_PFC> : public NormalModelBase {
 public:
  NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
      : NormalModelBase(lmp, hsetup, c), ntypes_(0), limit_force_(false) {}

  void registerSettings(Settings &settings) { settings.registerOnOff("limitForce", limit_force_, false); }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  // the per-type-pair tables, each value checked (unsat_linear_tables.h)
  void connectToProperties(PropertyRegistry &) {
    ntypes_ = atom->ntypes;
    pairs_ = unsat::read_linear_tables(atom, modify, error, "model hooke/pfc");
  }

  inline double stressStrainExponent() { return 1.0; }

  inline void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
    const unsat::contact::LinearPair &p = pairs_[sidata.itype * (ntypes_ + 1) + sidata.jtype];
    const double kn = sidata.is_wall ? unsat::contact::normal_stiffness_wall(p.modulus, sidata.radi)
                                     : unsat::contact::normal_stiffness(p.modulus, sidata.radi, sidata.radj);
    const double kt = unsat::contact::shear_stiffness(kn, p.kratio);
    const double gamman = unsat::contact::dashpot(p.damping, sidata.meff, kn);
    // (no square root for the decks' shear dashpot of ratio 0)
    const double gammat = p.shear_damping > 0.0 ? unsat::contact::dashpot(p.shear_damping, sidata.meff, kt) : 0.0;

    // LIGGGHTS' sign convention: vn < 0 while the surfaces approach
    double Fn = unsat::contact::normal_force(kn, gamman, sidata.deltan, sidata.vn);
    if (limit_force_ && Fn < 0.0) Fn = 0.0;
    sidata.Fn = Fn;
    sidata.kn = kn;
    sidata.kt = kt;
    sidata.gamman = gamman;
    sidata.gammat = gammat;

    if (sidata.is_wall) {
      const double Fa = Fn * sidata.area_ratio;
      i_forces.delta_F[0] += Fa * sidata.en[0];
      i_forces.delta_F[1] += Fa * sidata.en[1];
      i_forces.delta_F[2] += Fa * sidata.en[2];
    } else {
      i_forces.delta_F[0] += Fn * sidata.en[0];
      i_forces.delta_F[1] += Fn * sidata.en[1];
      i_forces.delta_F[2] += Fn * sidata.en[2];
      j_forces.delta_F[0] -= Fn * sidata.en[0];
      j_forces.delta_F[1] -= Fn * sidata.en[1];
      j_forces.delta_F[2] -= Fn * sidata.en[2];
    }
  }

  void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &) {
    if (scdata.contact_flags) *scdata.contact_flags |= CONTACT_NORMAL_MODEL;
  }
  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

 private:
  int ntypes_;
  std::vector<unsat::contact::LinearPair> pairs_;  // [itype * (ntypes + 1) + jtype]
  bool limit_force_;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif  // NORMAL_MODEL_HOOKE_PFC_H_
#endif
