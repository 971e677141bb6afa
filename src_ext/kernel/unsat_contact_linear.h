/* LIGGGHTS-Unsat -- the paper's contact law: PFC3D's linear contact model
 * with its stiffnesses from the deformability method (pure functions, no
 * LIGGGHTS; the adapter is normal_model_hooke_pfc.h).
 *
 * Per contact of two balls of radii R1, R2 (or a ball R1 and a wall):
 *   kn = E* A / L,  A = pi r^2,  r = min(R1, R2) (r = R1 at a wall),
 *        L = R1 + R2 (L = R1 at a wall)                           [PFC-D]
 *   ks = kn / kappa,  kappa = kn/ks, the "normal to shear stiffness
 *        ratio"; kappa = 0 means no shear stiffness, as the paper's
 *        Table 1 writes it for the membrane and platen contacts  [PFC-D][P]
 *   Fn = kn overlap + c_n v_n,   c_n = 2 beta_n sqrt(m_c kn)      [PFC-L]
 *   Fs: incremental, ks, Coulomb limit mu |Fn|; c_s = 2 beta_s sqrt(m_c ks)
 *       (LIGGGHTS' tangential history model)                      [PFC-L]
 *   beta_n, beta_s: the normal and shear critical damping ratios
 *       (PFC's dp_nratio, dp_sratio; dp_sratio 0 by default)      [PFC-L]
 *   m_c = m1 m2 / (m1 + m2) (m1 at a wall).
 * The stiffness is fixed per contact: unlike Hertz it does not grow with the
 * overlap, so an assembly softens relative to Hertz as the stress rises.
 *
 * Explicit time step: the central-difference (velocity Verlet) scheme for
 * a damped linear oscillator is stable for
 *   dt < (2 / omega) (sqrt(1 + beta^2) - beta),  omega = sqrt(kn / m_c)  [BLM]
 * (at beta = 0.7: dt < 1.04 / omega, half of the undamped 2 / omega).
 * A shear dashpot also damps the balls' rotation, through the lever arm R
 * on a moment of inertia 0.4 m R^2: its damping rate per contact is 2.5
 * c_s / m, which with several contacts limits dt below the normal modes'
 * step (docs/contact_law.md, "Time step").
 * The stiffest, lightest contact is that of two of the smallest balls:
 * kn / m_c = 3 E* / (4 r^2 rho) (for a pair of radii r <= R, kn / m_c falls
 * as R grows).
 *
 * Units: moduli and stresses in Pa, lengths in m, masses in kg, stiffnesses
 * in N/m, damping coefficients in N s/m, times in s.
 * Sources:
 *   [PFC-D] Itasca (2014), PFC 5.0 documentation, "Deformability method"
 *           (emod, kratio) and "Linear Model" (kn, ks, kratio);
 *   [PFC-L] Itasca (2014), PFC 5.0, "Linear Model": dashpot
 *           c = 2 beta sqrt(m_c k), beta the critical damping ratio;
 *   [P]     the seed paper, Table 1 (E* 6000 specimen and membrane/platen-
 *           specimen, 600 membrane-membrane; kn/ks 1.2 specimen, 0 else;
 *           friction 0.5 specimen, 0 else; damping ratio 0.7 throughout);
 *           its units as printed are kN/m, read as E* in kPa
 *           (shared/reference/physics.md, "Contact properties");
 *   [BLM]   Belytschko, Liu & Moran (2000), Nonlinear Finite Elements for
 *           Continua and Structures, Wiley, Sec. 6.2.4, eq. (6.2.15).
 */
#ifndef LIGGGHTS_UNSAT_CONTACT_LINEAR_H
#define LIGGGHTS_UNSAT_CONTACT_LINEAR_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "unsat_constants.h"

namespace unsat {
namespace contact {

/** The linear law of one pair of atom types. */
struct LinearPair {
  double modulus = 0.0;  // effective modulus E* [Pa] (> 0)
  double kratio = 0.0;   // kn / ks [-] (>= 0; 0: no shear stiffness)
  double damping = 0.0;  // critical damping ratio beta_n of the normal dashpot [-] (>= 0)
  double shear_damping = 0.0;  // critical damping ratio beta_s of the shear dashpot [-] (>= 0)
};

/** kn of two balls [PFC-D]: E* pi min(R1,R2)^2 / (R1 + R2) [N/m]. */
inline double normal_stiffness(double modulus, double r1, double r2) {
  const double r = std::min(r1, r2);
  return modulus * kPi * r * r / (r1 + r2);
}

/** kn of a ball and a wall [PFC-D]: E* pi R^2 / R = E* pi R [N/m]. */
inline double normal_stiffness_wall(double modulus, double r) { return modulus * kPi * r; }

/** ks = kn / kappa [PFC-D]; kappa = 0: no shear stiffness ([P] Table 1) [N/m]. */
inline double shear_stiffness(double kn, double kratio) { return kratio > 0.0 ? kn / kratio : 0.0; }

/** Dashpot coefficient c = 2 beta sqrt(m_c k) [PFC-L] [N s/m]. */
inline double dashpot(double beta, double m_c, double k) { return 2.0 * beta * std::sqrt(m_c * k); }

/** The normal contact force [PFC-L] [N], LIGGGHTS' sign convention (vn < 0
 *  while the surfaces approach): Fn = kn overlap - c_n vn; kn [N/m], c_n
 *  [N s/m], overlap [m], vn [m/s].  No limit: attractive while the surfaces
 *  separate fast (model hooke/pfc's limitForce off, its default). */
inline double normal_force(double kn, double gamman, double deltan, double vn) { return kn * deltan - gamman * vn; }

/** Largest contact frequency sqrt(kn / m_c) [1/s] among balls of radius
 *  >= r_min and density rho: two balls of radius r_min (header). */
inline double max_frequency(double modulus, double r_min, double rho) {
  return std::sqrt(3.0 * modulus / (4.0 * r_min * r_min * rho));
}

/** Critical time step of the damped oscillator [BLM] eq. (6.2.15) [s]. */
inline double critical_time_step(double omega, double beta) {
  return 2.0 / omega * (std::sqrt(1.0 + beta * beta) - beta);
}

/** Checks one type pair's values; empty when valid, else a message naming
 *  the fix property/global that holds the bad value. */
inline std::string validate_pair(const LinearPair &p, int itype, int jtype) {
  char msg[320];
  auto bad = [&](const char *key, const char *expected, double got) {
    std::snprintf(msg, sizeof msg, "%s (types %d %d) expects %s, got %g", key, itype, jtype, expected, got);
    return std::string(msg);
  };
  if (!(p.modulus > 0.0 && std::isfinite(p.modulus)))
    return bad("effectiveModulus", "an effective modulus E* > 0 in Pa (the paper's specimen: 6e6)", p.modulus);
  if (!(p.kratio >= 0.0 && std::isfinite(p.kratio)))
    return bad("stiffnessRatio", "a normal to shear stiffness ratio kn/ks >= 0 (0: no shear stiffness)", p.kratio);
  if (!(p.damping >= 0.0 && std::isfinite(p.damping)))
    return bad("dampingRatio", "a critical damping ratio >= 0 (the paper's: 0.7)", p.damping);
  if (!(p.shear_damping >= 0.0 && std::isfinite(p.shear_damping)))
    return bad("shearDampingRatio", "a critical damping ratio of the shear dashpot >= 0", p.shear_damping);
  return std::string();
}

}  // namespace contact
}  // namespace unsat

#endif
