/* LIGGGHTS-Unsat -- fix membrane/flexible: a flexible membrane of balls that
 * holds a confining pressure on a cylindrical specimen (Li et al. 2017; the
 * paper's Sec. 3, Fig. 8).
 *
 *   fix ID group membrane/flexible cylinder xc yc R zlo zhi type T
 *        pressure P|v_name link_stiffness k
 *        [ball_diameter d] [specimen GROUP] [density rho] [damping alpha]
 *        [link_compression yes|no] [link_slack s] [link_stop r] [stop_stiffness k_stop]
 *        [envelope yes|no] [end_walls yes|no]
 *        [attach_bottom GROUP] [attach_top GROUP] [contacts pair|membrane]
 *
 * Creates (once; kept in restart files) nz rings of nt balls of type T and
 * diameter d [m] with centres on the cylinder of radius R + d/2 about
 * (xc, yc), rings from zlo to zhi [m], in a close-packed net, and adds them
 * to the fix group.  The fix integrates its balls itself (do not add them to
 * fix nve/sphere): velocity Verlet with local damping alpha (PFC-style,
 * default 0.7, the paper's Table 1), no rotation.  Per ball, every step:
 *   - confining pressure: f = -P c A_i, A_i = one third of the vector area of
 *     the six triangles around the ball (follows the bulging membrane), c =
 *     (Rbar - d/2) / Rbar the ratio of the specimen-side (inner envelope)
 *     area to the ball-centre area, Rbar the balls' mean radius (envelope
 *     no: c = 1, the plain Li et al. method);
 *   - in-plane elastic links to its six neighbours, stiffness k [N/m], rest
 *     length of the ideal net times (1 + link_slack) (default 0), slack in
 *     compression unless link_compression.
 * The end rings are clamped to the platens: they stay on the cylinder
 * R + d/2 and their z moves with the mean z of GROUP (attach_bottom /
 * attach_top; fixed if none).  End walls (end_walls yes, the default): the
 * free balls' centres stay at least d/2 inside the end rings' planes (the
 * platens' faces as frictionless rigid planes; docs/rig.md Sec. 3, end walls).
 * Contacts between the specimen group's grains and the balls (contacts):
 *   pair (default): the pair style computes them, like any other contact;
 *   membrane: this fix computes them, normal force only (the paper's Table 1
 *     gives the membrane-specimen contact no shear stiffness and no
 *     friction), with the pair style's own law (model hertz or hooke/pfc,
 *     the same tables; unsat_contact_hertz.h, unsat_contact_linear.h), from
 *     a list of its own remade at each reneighbouring: the pair style then
 *     carries neither their neighbour-list entries nor their tangential
 *     history.  The deck must exclude those pairs from the pair style
 *     (neigh_modify exclude type G T for each grain type G), and their
 *     friction (and with hooke/pfc their stiffness ratio) must be 0; both
 *     are checked at init.  As with newton off in the pair style, a pair is
 *     computed on each rank that owns one of its atoms.  The pair virial
 *     does not include these contacts.  docs/rig.md Sec. 3.
 * Defaults: d = smallest diameter in the specimen group; rho = 2690 kg/m^3.
 * Link stop: beyond link_stop (default 1.25) times its nominal length a
 * link adds a second spring stop_stiffness [N/m] (default: the stiffest the
 * explicit step allows, docs/rig.md Sec. 3).
 * Global vector f_ID[k] (thermo, fix ave/time), all from the current
 * positions: 9 values, listed once, with their names and units, in
 * FixMembraneFlexible::kOutputs (below; printed at init
 * and in docs/rig.md Sec. 3, which tests/test_outputs.py checks against it).
 * Documentation: docs/rig.md.  GPL-2.0-or-later.
 */
#ifdef FIX_CLASS
FixStyle(membrane/flexible,FixMembraneFlexible)
#else

#ifndef LMP_FIX_MEMBRANE_FLEXIBLE_H
#define LMP_FIX_MEMBRANE_FLEXIBLE_H

#include <string>
#include <vector>

#include "unsat_contact_linear.h"
#include "unsat_exact_sum.h"
#include "unsat_lmp_util.h"
#include "unsat_rig.h"

namespace LAMMPS_NS {

class FixMembraneFlexible : public unsat::FixCountingReneighbors {
 public:
  FixMembraneFlexible(class LAMMPS *, int, char **);
  int setmask();
  void post_create();
  void init();
  void setup(int);
  void initial_integrate(int);
  void post_integrate();
  void setup_pre_force(int);
  void pre_force(int);
  void post_force(int);
  void final_integrate();
  double compute_vector(int);
  void write_restart(FILE *);
  void restart(char *);

  // the global vector's entries, in order (f_ID[k] is entry k - 1)
  enum Out { PRESSURE, CARRIED, VOLUME, EPS_V, LATERAL_AREA, MEAN_RADIUS, BALLS, NET_FORCE, ON_WALL, NOUT };
  /* The global vector, listed once: name (the column name of the Mr deck's
   * history title and of the Python readers), unit, meaning (docs/rig.md
   * Sec. 3 has this table; tests/test_outputs.py checks it against the one
   * printed at init). */
  static constexpr unsat::Output kOutputs[] = {
      {"pressure_Pa", "Pa", "applied confining pressure P"},
      {"carried_confining_Pa", "Pa", "confining stress the specimen carries: sum of the free balls' radial contact force / sum of the radial part of c A_i"},
      {"volume_m3", "m^3", "volume enclosed by the ball-centre surface, end caps included"},
      {"eps_v", "-", "volumetric strain (V0 - V) / V0, V0 at the first run"},
      {"lateral_area_m2", "m^2", "lateral area of the ball-centre surface"},
      {"mean_radius_m", "m", "mean radius of the balls' centres"},
      {"balls", "-", "number of membrane balls"},
      {"net_force", "-", "|sum of the closed surface's vector areas| / lateral area: the net pressure force over P x area (0 up to round-off)"},
      {"balls_on_wall", "-", "free balls pressed on an end wall this step"},
  };  static_assert(sizeof kOutputs / sizeof kOutputs[0] == NOUT, "one kOutputs row per entry of enum Out");


 private:
  void build();
  int ball_index(int i) const;  // grid index of local atom i, -1 if not one of the fix's balls
  void step_collective(double &dz_bottom, double &dz_top);
  void gather_positions(std::vector<unsat::rig::Vec3> &x);
  void refresh_balls();  // the local balls and their neighbours' local indices, after a reneighbouring
  void init_contacts();  // contacts membrane: the pair style's law and the deck's exclusions, checked
  void refresh_contacts();  // contacts membrane: the grain-ball pairs within the skin, after a reneighbouring
  struct Candidate;
  Candidate candidate(int g, int b) const;

  /** A local ball of this rank: its local index, grid index and ring,
   *  whether it is on an end ring (clamped to a platen), and the local
   *  indices of its six neighbours (all -1 on an end ring, which takes no
   *  forces of its own).
   *  Local indices change only when LIGGGHTS rebuilds its neighbour lists
   *  (exchange, sort, borders), so the list is rebuilt then and read by
   *  every pass in between. */
  struct Ball {
    int i, k, ring;
    bool clamped;
    int nb[6];
    int link[6];  // free balls: the entry of links_ holding the force of link q on this ball (its negative
    bool neg[6];  //   when neg[q]: the link's other end owns it)
  };
  // One elastic link, computed once a step: the force on ball a from ball b
  // (nominal length Lnom).  A link between two local free balls is one
  // entry for both ends (the other end takes its exact negative: the link
  // force is antisymmetric to the last bit), so each such link costs one
  // square root instead of two; links to ghost or clamped balls are one
  // entry per local end.
  struct Link {
    int a, b;
    double Lnom;
  };
  // link q of a ball runs along its ring (E, W) or diagonally to the next one
  static bool along_ring(int q) { return q == 0 || q == 3; }

  unsat::rig::MembraneGrid grid_;
  double xc_, yc_, R_, zlo_, zhi_;  // specimen surface and ends [m]
  double d_;                       // ball diameter [m]
  double rho_;                     // ball density [kg/m^3]
  int type_;
  unsat::NumberOrVariable pressure_;  // confining pressure P, Pa
  double k_link_;                  // N/m
  bool compression_;
  double damping_;
  std::string specimen_, attach_bot_, attach_top_;
  int ig_bot_, ig_top_;
  bool built_;
  int tag0_;                       // ball k has tag tag0_ + 1 + k
  double L_ring_, L_diag_;         // rest lengths [m]
  double zref_bot_, zref_top_;     // attach groups' mean z at the first run
  bool have_ref_;
  double v_ref_;                   // enclosed volume at the first run
  double dtv_, dtf_;
  double p_now_;
  double slack_;                   // links pull beyond L0 (1 + slack)
  double stop_ratio_;              // link stop at this x the nominal length [-]
  double k_stop_;                  // stop stiffness [N/m] (0 until init: default)
  bool k_stop_set_;
  bool envelope_;                  // pressure on the inner envelope (default) or the centre surface
  double envelope_factor_;        // c of this step (step_collective)
  bool end_walls_;                 // platen faces are walls for the free balls
  double wall_lo_, wall_hi_;       // this step's limits of the free balls' centres [m]
  int on_wall_;                    // free balls pressed on an end wall this step (rank-local)
  // contacts membrane: the grain-ball contacts of this fix
  bool own_contacts_;              // contacts membrane (else the pair style computes them)
  bool hertz_;                     // the pair style's normal model: hertz (else hooke/pfc)
  double **yeff_, **betaeff_;      // model hertz: LIGGGHTS' effective modulus [Pa] and damping [-] per type pair
  std::vector<unsat::contact::LinearPair> linear_;  // model hooke/pfc: [itype * (ntypes + 1) + jtype]
  struct Candidate {               // a grain and a ball (local or ghost, not both ghosts) within the skin,
    int g, b;                      //   and what of their contact stays until the next list:
    double radsum;                 //   the radii's sum [m];
    double law[4];                 //   hertz: Y* [Pa], beta [-], R* [m], m* [kg]; hooke/pfc: kn [N/m], c_n [N s/m]
  };
  std::vector<Candidate> cand_;
  IndexStamp cand_stamp_;          // when the list was made
  std::vector<int> bin_head_, bin_next_;  // the balls binned by position (refresh_contacts)
  std::vector<Ball> balls_;        // this rank's balls, by local index
  std::vector<Link> links_;        // the links of balls_ (Ball::link)
  std::vector<unsat::rig::Vec3> link_f_;  // per entry of links_: this step's force on its end a [N]
  IndexStamp balls_stamp_;         // when the list was made
  std::vector<double> carried_fn_, carried_area_, carried_r2_;  // per entry of balls_, this step's: contact
      // force [N] and inner-envelope area [m^2] dotted with the ball's radial offset r [m], and |r|^2 [m^2];
      // divided by |r| and summed at output
  bigint cached_step_;
  bool outputs_told_;              // the output list was printed
  double out_[NOUT];
};

}  // namespace LAMMPS_NS

#endif
#endif
