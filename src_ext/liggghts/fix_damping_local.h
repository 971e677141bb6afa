/* LIGGGHTS-Unsat -- fix damping/local: PFC's local (non-viscous) damping of
 * the grains (Cundall 1987; Itasca PFC 5.0, "Local damping").
 *
 *   fix ID group damping/local alpha [torque yes|no]
 *
 * Every step, after the forces (define it after every fix that adds forces
 * to the group, e.g. fix gravity): each component of a particle's force
 * becomes F - alpha |F| sign(v) and, with torque yes (the default), each
 * component of its torque T - alpha |T| sign(omega) (unsat::rig::
 * local_damping).  0 <= alpha < 1; PFC3D 4's default is 0.7.  The paper's
 * "damping ratio 0.7" is read as the contact dashpots' (docs/contact_law.md);
 * this fix is the other reading, to measure its effect.
 * GPL-2.0-or-later.
 */
#ifdef FIX_CLASS
FixStyle(damping/local,FixDampingLocal)
#else

#ifndef LMP_FIX_DAMPING_LOCAL_H
#define LMP_FIX_DAMPING_LOCAL_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDampingLocal : public Fix {
 public:
  FixDampingLocal(class LAMMPS *lmp, int narg, char **arg);
  int setmask() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;

 private:
  double alpha_;  // local damping coefficient [-]
  bool torque_;   // damp the torques too
};

}  // namespace LAMMPS_NS

#endif
#endif
