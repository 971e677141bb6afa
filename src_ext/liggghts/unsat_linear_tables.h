/* LIGGGHTS-Unsat -- the per-type-pair tables of the paper's linear contact
 * law (src_ext/kernel/unsat_contact_linear.h), read once for every reader:
 * model hooke/pfc (normal_model_hooke_pfc.h) and fix membrane/flexible's
 * own grain-membrane contacts (contacts membrane).
 *
 *   fix ID all property/global effectiveModulus peratomtypepair n  E*_11 ... [Pa]
 *   fix ID all property/global stiffnessRatio   peratomtypepair n  kn/ks ... [-] (0: no shear stiffness)
 *   fix ID all property/global dampingRatio     peratomtypepair n  beta_n ... [-]
 *  [fix ID all property/global shearDampingRatio peratomtypepair n  beta_s ... [-] (absent: 0)]
 *
 * Each value is checked (unsat::contact::validate_pair) and the tables must
 * be symmetric; a missing table or a bad value stops the run with
 * error->all naming the property.  GPL-2.0-or-later.
 */
#ifndef LIGGGHTS_UNSAT_LINEAR_TABLES_H
#define LIGGGHTS_UNSAT_LINEAR_TABLES_H

#include <cstdio>
#include <string>
#include <vector>

#include "atom.h"
#include "error.h"
#include "fix_property_global.h"
#include "modify.h"

#include "unsat_contact_linear.h"

namespace unsat {

/** The linear law of every type pair, [i * (ntypes + 1) + j] for types
 *  i, j in 1..ntypes; who names the reader in the messages. */
inline std::vector<contact::LinearPair> read_linear_tables(LAMMPS_NS::Atom *atom, LAMMPS_NS::Modify *modify,
                                                           LAMMPS_NS::Error *error, const char *who) {
  using LAMMPS_NS::FixPropertyGlobal;
  const int n = atom->ntypes;
  auto table = [&](const char *name, const char *what, bool required) {
    LAMMPS_NS::Fix *f = modify->find_fix_property(name, "property/global", "peratomtypepair", n, n, who, false);
    if (!f && required) {
      char msg[320];
      snprintf(msg, sizeof msg, "%s needs 'fix ID all property/global %s peratomtypepair %d ...' (%s)", who, name, n,
               what);
      error->all(FLERR, msg);
    }
    return static_cast<FixPropertyGlobal *>(f);
  };
  FixPropertyGlobal *fe = table("effectiveModulus", "E* in Pa per type pair", true);
  FixPropertyGlobal *fk = table("stiffnessRatio", "kn/ks per type pair, 0: no shear stiffness", true);
  FixPropertyGlobal *fd = table("dampingRatio", "critical damping ratio per type pair", true);
  FixPropertyGlobal *fs = table("shearDampingRatio", "", false);
  std::vector<contact::LinearPair> pairs((n + 1) * (n + 1), contact::LinearPair());
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) {
      contact::LinearPair &p = pairs[i * (n + 1) + j];
      p.modulus = fe->compute_array(i - 1, j - 1);
      p.kratio = fk->compute_array(i - 1, j - 1);
      p.damping = fd->compute_array(i - 1, j - 1);
      p.shear_damping = fs ? fs->compute_array(i - 1, j - 1) : 0.0;
      const std::string bad = contact::validate_pair(p, i, j);
      if (!bad.empty()) error->all(FLERR, (std::string(who) + ": " + bad).c_str());
    }
  for (int i = 1; i <= n; ++i)
    for (int j = i + 1; j <= n; ++j) {
      const contact::LinearPair &a = pairs[i * (n + 1) + j], &b = pairs[j * (n + 1) + i];
      if (a.modulus != b.modulus || a.kratio != b.kratio || a.damping != b.damping ||
          a.shear_damping != b.shear_damping) {
        char msg[256];
        snprintf(msg, sizeof msg,
                 "%s: effectiveModulus, stiffnessRatio, dampingRatio and shearDampingRatio must be symmetric "
                 "tables (types %d %d differ from %d %d)",
                 who, i, j, j, i);
        error->all(FLERR, msg);
      }
    }
  return pairs;
}

}  // namespace unsat

#endif
