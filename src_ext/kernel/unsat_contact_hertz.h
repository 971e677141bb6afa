/* LIGGGHTS-Unsat -- the normal force of LIGGGHTS' Hertz contact law (model
 * hertz), for contacts that a fix computes itself (fix membrane/flexible's
 * grain-membrane contacts, contacts membrane) with the same law as the pair
 * style.  Pure function, no LIGGGHTS; the effective properties Y* and beta
 * are LIGGGHTS' own per-type-pair tables (its PropertyRegistry's "Yeff" and
 * "betaeff"), not recomputed here.
 *
 * For a contact of overlap delta [m] between balls of effective radius
 * R* = R1 R2 / (R1 + R2) (R1 at a wall) and effective mass m* = m1 m2 /
 * (m1 + m2) [kg]:
 *   kn = 4/3 Y* sqrt(R* delta)                               [H][DM] eq. (2)
 *   Sn = 2 Y* sqrt(R* delta)        (the normal contact stiffness dFn/ddelta)
 *   gamma_n = -2 sqrt(5/6) beta sqrt(Sn m*),
 *   beta = ln e / sqrt(ln^2 e + pi^2), e the restitution coefficient  [T][L]
 *   Fn = -gamma_n vn + kn delta  (vn < 0 while the surfaces approach) [L]
 * so that the elastic part is Hertz's 4/3 Y* sqrt(R*) delta^(3/2).
 * The order of the operations is LIGGGHTS', so that a fix's force equals the
 * pair style's to the last bit where the inputs are the same.
 *
 * Units: Y* in Pa, lengths in m, masses in kg, velocities in m/s, forces in N.
 * Sources:
 *   [H]  Hertz (1882), J. reine angew. Math. 92, 156-171;
 *   [DM] Di Renzo & Di Maio (2004), Chem. Eng. Sci. 59, 525-541, eq. (2);
 *   [T]  Tsuji, Tanaka & Ishida (1992), Powder Technol. 71, 239-250;
 *   [L]  LIGGGHTS-PUBLIC 3.8, src/normal_model_hertz.h (the pair style's
 *        model this function mirrors) and global_properties.cpp (createBetaEff).
 */
#ifndef LIGGGHTS_UNSAT_CONTACT_HERTZ_H
#define LIGGGHTS_UNSAT_CONTACT_HERTZ_H

#include <cmath>

namespace unsat {
namespace contact {

/** The normal force of model hertz [L] [N], positive repulsive.
 *  yeff: Y* [Pa]; betaeff: beta [-] (<= 0, LIGGGHTS' sign); reff: R* [m];
 *  meff: m* [kg]; deltan: overlap [m] (>= 0); vn: normal relative velocity
 *  [m/s], < 0 approaching.  limitForce off (LIGGGHTS' default): the force
 *  may be attractive while the surfaces separate fast. */
inline double hertz_normal_force(double yeff, double betaeff, double reff, double meff, double deltan, double vn) {
  const double sqrtval = std::sqrt(reff * deltan);
  const double Sn = 2. * yeff * sqrtval;
  const double kn = 4. / 3. * yeff * sqrtval;  // [DM] eq. (2)
  const double sqrtFiveOverSix = 0.91287092917527685576161630466800355658790782499663875;
  const double gamman = -2. * sqrtFiveOverSix * betaeff * std::sqrt(Sn * meff);  // [T][L]
  const double Fn_damping = -gamman * vn;
  const double Fn_contact = kn * deltan;
  return Fn_damping + Fn_contact;
}

}  // namespace contact
}  // namespace unsat

#endif
