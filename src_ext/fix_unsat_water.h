/* LIGGGHTS-Unsat -- fix unsat/water
 *
 *   fix ID group unsat/water [wet yes|no] [void_volume V] [drift_warning TOL]
 *
 * Wets the packing (once, at the start of the next run) with the water
 * parameters of cohesion model capillary/unsat, and reports the water
 * budget as a global vector for thermo_style, fix print and fix ave/time:
 *   f_ID[1]  bridges [-]                    f_ID[7]  (W - W0)/W0, water drift [-]
 *   f_ID[2]  bridge water [m^3]             f_ID[8]  ruptures since wetting [-]
 *   f_ID[3]  particle-held water [m^3]      f_ID[9]  bridges formed from films [-]
 *   f_ID[4]  total water W [m^3]            f_ID[10] saturated bridges [-]
 *   f_ID[5]  volume-weighted suction [Pa]   f_ID[11] pending new contacts [-]
 *   f_ID[6]  Sr = W / void_volume [-]       f_ID[12] mean secant iterations [-]
 * Totals are exact sums (unsat_exact_sum.h): the same on any number of ranks.
 * Documentation: docs/fix_unsat_water.md.  GPL-2.0-or-later.
 */
#ifdef FIX_CLASS
FixStyle(unsat/water,FixUnsatWater)
#else

#ifndef LMP_FIX_UNSAT_WATER_H
#define LMP_FIX_UNSAT_WATER_H

#include "fix.h"
#include "unsat_exact_sum.h"
#include "unsat_water_state.h"

namespace LAMMPS_NS {

class FixUnsatWater : public Fix {
 public:
  FixUnsatWater(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  double compute_vector(int);
  void write_restart(FILE *);
  void restart(char *);

  enum { NOUT = 12 };

 private:
  unsat::WaterState *state();
  void gather();

  bool wet_;           // wetting requested by the user
  bool wet_posted_;    // request handed to the model
  double void_volume_; // m^3, 0 = unknown
  double drift_tol_;   // relative drift that triggers a warning
  bool drift_warned_;
  double w0_;          // total water at wetting (or first setup) [m^3]
  bool have_w0_;
  bigint cached_step_;
  double out_[NOUT];
};

}  // namespace LAMMPS_NS

#endif
#endif
