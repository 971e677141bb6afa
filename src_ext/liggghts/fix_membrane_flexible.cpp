/* LIGGGHTS-Unsat -- fix membrane/flexible (see fix_membrane_flexible.h, docs/rig.md) */
#include "fix_membrane_flexible.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "force.h"
#include "global_properties.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "property_registry.h"
#include "update.h"
#include "variable.h"

#include "unsat_contact_hertz.h"
#include "unsat_linear_tables.h"
#include "unsat_lmp_util.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using unsat::rig::Vec3;

namespace {
const char *kStyle = "fix membrane/flexible";

// Neighbor keeps its type exclusions protected: a pointer to member formed
// in a derived class's scope reads them from any Neighbor (no object of the
// derived type is ever made).
struct NeighborExclusions : Neighbor {
  static bool excluded(const Neighbor *n, int t1, int t2) {
    const int count = n->*(&NeighborExclusions::nex_type);
    const int *e1 = n->*(&NeighborExclusions::ex1_type), *e2 = n->*(&NeighborExclusions::ex2_type);
    for (int k = 0; k < count; ++k)
      if ((e1[k] == t1 && e2[k] == t2) || (e1[k] == t2 && e2[k] == t1)) return true;
    return false;
  }
};
}

FixMembraneFlexible::FixMembraneFlexible(LAMMPS *lmp, int narg, char **arg)
    : FixCountingReneighbors(lmp, narg, arg), xc_(0), yc_(0), R_(0), zlo_(0), zhi_(0), d_(0), rho_(2690.0), type_(0), pressure_(kStyle, "pressure"),
      k_link_(0), compression_(false), damping_(0.7), ig_bot_(-1), ig_top_(-1), built_(false),
      tag0_(0), L_ring_(0), L_diag_(0), zref_bot_(0), zref_top_(0), have_ref_(false), v_ref_(0), dtv_(0), dtf_(0),
      p_now_(0), slack_(0.0), stop_ratio_(1.25), k_stop_(0.0), k_stop_set_(false), envelope_(true), envelope_factor_(1.0), end_walls_(true), wall_lo_(0), wall_hi_(0), on_wall_(0), own_contacts_(false), hertz_(false), yeff_(NULL), betaeff_(NULL),
      cached_step_(-1), outputs_told_(false) {
  for (int k = 0; k < NOUT; ++k) out_[k] = 0.0;
  const unsat::Args a(error, kStyle, narg, arg);
  using namespace unsat::kw;
  const unsat::Args::Given given = a.parse(3, {
      {"cylinder",
       [this](const unsat::Args &a, int i) {
         const char *e = "xc yc R zlo zhi in m (R > 0, zlo < zhi)";
         xc_ = a.real(i, 0, e);
         yc_ = a.real(i, 1, e);
         R_ = a.positive(i, 2, e);
         zlo_ = a.real(i, 3, e);
         zhi_ = a.real(i, 4, e);
         if (!(zhi_ > zlo_)) a.fail(std::string("keyword 'cylinder' expects ") + e);
         return 6;
       }},
      integer("type", type_, 1, atom->ntypes, "an atom type 1..ntypes for the membrane balls"),
      number_or_variable(pressure_, true, "a confining pressure > 0 in Pa or v_name"),
      positive("link_stiffness", k_link_, "a link stiffness > 0 in N/m"),
      positive("ball_diameter", d_, "a ball diameter > 0 in m"),
      unsat::kw::group("specimen", specimen_, group),
      positive("density", rho_, "a ball density > 0 in kg/m^3"),
      below("damping", damping_, 0.0, 1.0, "a local damping coefficient 0 <= alpha < 1"),
      yesno("link_compression", compression_),
      nonnegative("link_slack", slack_, "a slack strain >= 0 before the links pull"),
      real("link_stop", stop_ratio_, "a stop stretch ratio > 1 (L_stop / nominal link length)"),
      nonnegative("stop_stiffness", k_stop_, "a stop stiffness >= 0 in N/m (0: no stop)"),
      yesno("envelope", envelope_),
      yesno("end_walls", end_walls_),
      unsat::kw::group("attach_bottom", attach_bot_, group),
      unsat::kw::group("attach_top", attach_top_, group),
      {"contacts",
       [this](const unsat::Args &a, int i) {
         const char *e = "pair (the pair style computes the grain-membrane contacts) or membrane (this fix does)";
         const std::string w = a.word(i, 0, e);
         if (w != "pair" && w != "membrane") a.fail(std::string("keyword 'contacts' expects ") + e + ", got '" + w + "'");
         own_contacts_ = w == "membrane";
         return 2;
       }},
  });
  k_stop_set_ = given.has("stop_stiffness");
  if (!given.has("cylinder")) a.fail("keyword 'cylinder xc yc R zlo zhi' is required");
  if (!given.has("type")) a.fail("keyword 'type' (atom type of the membrane balls) is required");
  if (!given.has("pressure")) a.fail("keyword 'pressure' (confining pressure in Pa) is required");
  if (!given.has("link_stiffness")) a.fail("keyword 'link_stiffness' (N/m) is required");
  if (!(d_ > 0.0) && specimen_.empty())
    a.fail("give 'ball_diameter' or 'specimen GROUP' (the default diameter is the specimen's smallest)");
  if (!atom->radius_flag || !atom->rmass_flag) a.fail("needs atom_style granular (radius and mass per atom)");
  if (own_contacts_ && specimen_.empty())
    a.fail("keyword 'contacts membrane' needs 'specimen GROUP' (the grains the balls touch)");
  if (!(stop_ratio_ > 1.0 + slack_)) a.fail("keyword 'link_stop' expects a stop ratio above 1 + link_slack");

  unsat::declare_global_vector(this, NOUT, true);
}

int FixMembraneFlexible::setmask() {
  return INITIAL_INTEGRATE | POST_INTEGRATE | kReneighborMask | (own_contacts_ ? PRE_FORCE : 0) | POST_FORCE |
         FINAL_INTEGRATE;
}

/* After a restart the balls exist (restart() has run): build only once. */
void FixMembraneFlexible::post_create() {
  if (!built_) build();
}

void FixMembraneFlexible::build() {
  const unsat::Args a(error, kStyle, 0, NULL);
  if (!(d_ > 0.0)) {  // smallest diameter in the specimen group
    const int ig = group->find(specimen_.c_str());
    const int bit = group->bitmask[ig];
    double dmin = 1e300;
    for (int i = 0; i < atom->nlocal; ++i)
      if (atom->mask[i] & bit) dmin = std::min(dmin, 2.0 * atom->radius[i]);
    MPI_Allreduce(MPI_IN_PLACE, &dmin, 1, MPI_DOUBLE, MPI_MIN, world);
    if (!(dmin < 1e300)) a.fail("group '" + specimen_ + "' (keyword 'specimen') has no particles to size the balls by");
    d_ = dmin;
  }
  const double rm = R_ + 0.5 * d_;
  grid_ = unsat::rig::MembraneGrid::for_cylinder(rm, zlo_, zhi_, d_);
  if (grid_.nz < 3) a.fail("membrane not closed: the cylinder is shorter than two ball rows (zhi - zlo < d)");
  if (comm->me == 0 && 2.0 * R_ / d_ < 35.0) {
    char m[256];
    snprintf(m, sizeof m,
             "%s: specimen diameter / ball diameter = %.1f < 35: the confining pressure and the volume are less accurate "
             "(Qu et al. 2019; the paper used 33)",
             kStyle, 2.0 * R_ / d_);
    error->warning(FLERR, m);
  }
  const std::vector<Vec3> ideal = grid_.positions(xc_, yc_, rm, zlo_, zhi_);
  const std::array<int, 6> nb = grid_.neighbours(0, 1);
  L_ring_ = std::sqrt(std::pow(ideal[nb[0]][0] - ideal[grid_.index(0, 1)][0], 2) +
                      std::pow(ideal[nb[0]][1] - ideal[grid_.index(0, 1)][1], 2));
  {
    const Vec3 &p = ideal[grid_.index(0, 1)], &q = ideal[nb[1]];
    L_diag_ = std::sqrt(std::pow(q[0] - p[0], 2) + std::pow(q[1] - p[1], 2) + std::pow(q[2] - p[2], 2));
  }

  int maxtag = 0;
  for (int i = 0; i < atom->nlocal; ++i) maxtag = std::max(maxtag, atom->tag[i]);
  MPI_Allreduce(MPI_IN_PLACE, &maxtag, 1, MPI_INT, MPI_MAX, world);
  tag0_ = maxtag;

  const double *lo = domain->sublo, *hi = domain->subhi;
  const double r = 0.5 * d_, mass = rho_ * 4.0 / 3.0 * unsat::kPi * r * r * r;
  const int n = grid_.nt * grid_.nz;
  int mine = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 &p = ideal[k];
    bool in = true;
    for (int c = 0; c < 3; ++c) {
      const bool top = hi[c] >= domain->boxhi[c];
      in = in && p[c] >= lo[c] && (p[c] < hi[c] || (top && p[c] <= hi[c]));
    }
    if (!in) continue;
    double xyz[3] = {p[0], p[1], p[2]};
    atom->avec->create_atom(type_, xyz);
    const int m = atom->nlocal - 1;
    atom->tag[m] = tag0_ + 1 + k;
    atom->mask[m] |= groupbit;
    atom->radius[m] = r;
    atom->rmass[m] = mass;
    if (atom->density_flag) atom->density[m] = rho_;
    for (int f = 0; f < modify->nfix; ++f)
      if (modify->fix[f]->create_attribute) {
        modify->fix[f]->pre_set_arrays();
        modify->fix[f]->set_arrays(m);
      }
    ++mine;
  }
  int total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT, MPI_SUM, world);
  if (total != n) a.fail("membrane not closed: " + std::to_string(n - total) + " of " + std::to_string(n) +
                         " balls fall outside the simulation box (enlarge it by at least the ball diameter)");
  atom->natoms += n;
  if (atom->map_style) {
    atom->nghost = 0;
    atom->map_init();
    atom->map_set();
  }
  built_ = true;
  if (comm->me == 0) {
    char m[256];
    snprintf(m, sizeof m, "%s: %d balls (%d rings x %d) of diameter %g m, tags %d..%d\n", kStyle, n, grid_.nz,
             grid_.nt, d_, tag0_ + 1, tag0_ + n);
    unsat::tell(screen, logfile, m);
  }
}

int FixMembraneFlexible::ball_index(int i) const {
  if (!(atom->mask[i] & groupbit)) return -1;
  const int k = atom->tag[i] - tag0_ - 1;
  return (k >= 0 && k < grid_.nt * grid_.nz) ? k : -1;
}

void FixMembraneFlexible::refresh_balls() {
  if (!restamp(balls_stamp_)) return;
  balls_.clear();
  for (int i = 0; i < atom->nlocal; ++i) {
    const int k = ball_index(i);
    if (k < 0) continue;
    Ball b;
    b.i = i;
    b.k = k;
    b.ring = k / grid_.nt;
    b.clamped = b.ring == 0 || b.ring == grid_.nz - 1;
    const std::array<int, 6> nb = grid_.neighbours(k % grid_.nt, b.ring);
    for (int q = 0; q < 6; ++q) {
      b.nb[q] = -1;
      if (nb[q] < 0 || b.clamped) continue;  // end rings take no forces of their own
      const int loc = atom->map(tag0_ + 1 + nb[q]);
      if (loc < 0) {
        char m[256];
        snprintf(m, sizeof m,
                 "%s: membrane ball %d's neighbour %d is on no rank nearby (membrane torn, or the ghost cut-off "
                 "(neighbor skin) is below the ball spacing)",
                 kStyle, tag0_ + 1 + k, tag0_ + 1 + nb[q]);
        fprintf(stderr, "ERROR on proc %d: %s\n", comm->me, m);  // error->one's screen text can be lost in MPI_Abort
        fflush(stderr);
        error->one(FLERR, m);
      }
      b.nb[q] = loc;
    }
    balls_.push_back(b);
  }
  // the links: one entry per link between two local free balls (made by the
  // end of lower ball index), one per local end otherwise
  std::vector<int> entry_of(atom->nlocal, -1);
  for (size_t e = 0; e < balls_.size(); ++e) entry_of[balls_[e].i] = static_cast<int>(e);
  links_.clear();
  for (size_t e = 0; e < balls_.size(); ++e) {
    Ball &b = balls_[e];
    if (b.clamped) continue;
    for (int q = 0; q < 6; ++q) {
      const int j = b.nb[q], f = j < atom->nlocal ? entry_of[j] : -1;
      if (f >= 0 && f < static_cast<int>(e) && !balls_[f].clamped) {  // the other end came first: its entry
        const Ball &o = balls_[f];
        int qo = -1;
        for (int p = 0; p < 6; ++p)
          if (o.nb[p] == b.i) qo = p;
        if (qo >= 0 && along_ring(qo) == along_ring(q)) {
          b.link[q] = o.link[qo];
          b.neg[q] = true;
          continue;
        }
      }
      b.link[q] = static_cast<int>(links_.size());
      b.neg[q] = false;
      links_.push_back(Link{b.i, j, along_ring(q) ? L_ring_ : L_diag_});
    }
  }
  link_f_.resize(links_.size());
  carried_fn_.assign(balls_.size(), 0.0);
  carried_area_.assign(balls_.size(), 0.0);
  carried_r2_.assign(balls_.size(), 0.0);
}

/* contacts membrane: the pair style's law, read from the same tables, and
 * what the deck must hold for this fix to be the only one computing the
 * grain-ball contacts, each checked: the pairs excluded from the pair
 * style's lists, no shear force (friction 0; with hooke/pfc no shear
 * stiffness), no cohesion or rolling model the fix would leave out. */
void FixMembraneFlexible::init_contacts() {
  PairGran *pg = dynamic_cast<PairGran *>(force->pair);
  if (!pg) error->all(FLERR, (std::string(kStyle) + ": keyword 'contacts membrane' needs pair_style gran").c_str());
  hertz_ = pg->contact_match("normal", "hertz");
  if (!hertz_ && !pg->contact_match("normal", "hooke/pfc"))
    error->all(FLERR, (std::string(kStyle) + ": keyword 'contacts membrane' supports the pair style's model hertz or "
                       "hooke/pfc (else use contacts pair)").c_str());
  if (!pg->contact_match("surface", "default") || !pg->contact_match("rolling_friction", "off") ||
      !(pg->contact_match("cohesion", "off") || pg->contact_match("cohesion", "capillary/unsat")))
    error->all(FLERR, (std::string(kStyle) + ": keyword 'contacts membrane' computes normal contacts only: it needs "
                       "the pair style's surface default, rolling_friction off and cohesion off or capillary/unsat "
                       "(else use contacts pair)").c_str());
  const int ig = group->find(specimen_.c_str());
  if (ig < 0) error->all(FLERR, (std::string(kStyle) + ": the specimen group no longer exists").c_str());
  const int bit = group->bitmask[ig];
  const int n = atom->ntypes;
  std::vector<int> present(n + 1, 0);
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & bit) present[atom->type[i]] = 1;
  MPI_Allreduce(MPI_IN_PLACE, present.data(), n + 1, MPI_INT, MPI_MAX, world);
  FixPropertyGlobal *mu = static_cast<FixPropertyGlobal *>(
      modify->find_fix_property("coefficientFriction", "property/global", "peratomtypepair", n, n, kStyle, false));
  FixPropertyGlobal *wet = static_cast<FixPropertyGlobal *>(
      modify->find_fix_property("unsatWettable", "property/global", "peratomtype", n, 0, kStyle, false));
  if (!hertz_) linear_ = unsat::read_linear_tables(atom, modify, error, kStyle);
  char m[400];
  for (int t = 1; t <= n; ++t) {
    if (!present[t]) continue;
    if (t == type_)
      error->all(FLERR, (std::string(kStyle) + ": keyword 'contacts membrane': the specimen group holds atoms of the "
                         "membrane's type").c_str());
    if (!NeighborExclusions::excluded(neighbor, t, type_)) {
      snprintf(m, sizeof m, "%s: keyword 'contacts membrane' needs 'neigh_modify exclude type %d %d' (the fix computes "
               "those contacts; the pair style would count them twice)", kStyle, t, type_);
      error->all(FLERR, m);
    }
    if (mu && mu->compute_array(t - 1, type_ - 1) != 0.0) {
      snprintf(m, sizeof m, "%s: keyword 'contacts membrane' computes normal forces only: coefficientFriction of types "
               "%d %d expects 0 (the paper's Table 1), got %g", kStyle, t, type_, mu->compute_array(t - 1, type_ - 1));
      error->all(FLERR, m);
    }
    if (!hertz_ && linear_[t * (n + 1) + type_].kratio != 0.0) {
      snprintf(m, sizeof m, "%s: keyword 'contacts membrane' computes normal forces only: stiffnessRatio of types %d %d "
               "expects 0 (no shear stiffness, the paper's Table 1), got %g", kStyle, t, type_,
               linear_[t * (n + 1) + type_].kratio);
      error->all(FLERR, m);
    }
  }
  if (pg->contact_match("cohesion", "capillary/unsat") && wet && wet->compute_vector(type_ - 1) != 0.0) {
    snprintf(m, sizeof m, "%s: keyword 'contacts membrane' carries no water: unsatWettable of the membrane's type %d "
             "expects 0", kStyle, type_);
    error->all(FLERR, m);
  }
  if (hertz_) {  // LIGGGHTS' own mixing of youngsModulus, poissonsRatio, coefficientRestitution (model hertz's)
    force->registry.registerProperty("Yeff", &MODEL_PARAMS::createYeff);
    force->registry.registerProperty("betaeff", &MODEL_PARAMS::createBetaEff);
    force->registry.connect("Yeff", yeff_, kStyle);
    force->registry.connect("betaeff", betaeff_, kStyle);
  }
  cand_stamp_ = IndexStamp();  // the list is remade at the next step
}

/* contacts membrane: every grain-ball pair this rank computes -- grain or
 * ball local, the other local or a ghost -- within the pair style's own
 * criterion, centre distance below the radii's sum plus the skin, from the
 * positions at the reneighbouring (the lists LIGGGHTS builds then hold
 * every pair that can touch before the next one).  The balls are binned by
 * position in cells no smaller than the largest reach, and each grain
 * looks at the 27 cells around it, in local order: a grain's contacts
 * are summed in the same order on any number of ranks where its
 * neighbourhood is the same. */
void FixMembraneFlexible::refresh_contacts() {
  if (!restamp(cand_stamp_)) return;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  cand_.clear();
  double **x = atom->x;
  const double *rad = atom->radius;
  const int *mask = atom->mask;
  const int sbit = group->bitmask[group->find(specimen_.c_str())];
  const double skin = neighbor->skin;
  // the balls (local and ghost): their box, and the largest grain near them
  std::vector<int> balls;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, rb = 0.0, rg = 0.0;
  for (int i = 0; i < nall; ++i) {
    if (ball_index(i) >= 0) {
      balls.push_back(i);
      rb = std::max(rb, rad[i]);
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[i][c]);
        hi[c] = std::max(hi[c], x[i][c]);
      }
    } else if (mask[i] & sbit) {
      rg = std::max(rg, rad[i]);
    }
  }
  if (balls.empty()) return;
  const double reach = rb + rg + skin;  // no pair farther apart than this can touch before the next list
  int nb[3];
  for (int c = 0; c < 3; ++c) nb[c] = std::max(1, std::min(1000, static_cast<int>((hi[c] - lo[c]) / reach) + 1));
  auto bin_of = [&](const double *p, int c) { return static_cast<int>(std::floor((p[c] - lo[c]) / reach)); };
  bin_head_.assign(static_cast<size_t>(nb[0]) * nb[1] * nb[2], -1);
  bin_next_.assign(nall, -1);
  for (int k = static_cast<int>(balls.size()) - 1; k >= 0; --k) {  // each cell's balls in local order
    const int i = balls[k];
    int ic[3];
    for (int c = 0; c < 3; ++c) ic[c] = std::min(nb[c] - 1, std::max(0, bin_of(x[i], c)));
    const size_t cb = (static_cast<size_t>(ic[2]) * nb[1] + ic[1]) * nb[0] + ic[0];
    bin_next_[i] = bin_head_[cb];
    bin_head_[cb] = i;
  }
  for (int g = 0; g < nall; ++g) {
    if (!(mask[g] & sbit) || ball_index(g) >= 0) continue;
    int ic[3];
    bool outside = false;
    for (int c = 0; c < 3; ++c) {
      ic[c] = bin_of(x[g], c);
      if (ic[c] < -1 || ic[c] > nb[c]) outside = true;  // no ball's cell is next to it
    }
    if (outside) continue;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int cx = ic[0] + dx, cy = ic[1] + dy, cz = ic[2] + dz;
          if (cx < 0 || cy < 0 || cz < 0 || cx >= nb[0] || cy >= nb[1] || cz >= nb[2]) continue;
          for (int b = bin_head_[(static_cast<size_t>(cz) * nb[1] + cy) * nb[0] + cx]; b >= 0; b = bin_next_[b]) {
            if (g >= nlocal && b >= nlocal) continue;  // both ghosts: their owners compute it
            const double ddx = x[g][0] - x[b][0], ddy = x[g][1] - x[b][1], ddz = x[g][2] - x[b][2];
            const double cut = rad[g] + rad[b] + skin;
            if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) cand_.push_back(candidate(g, b));
          }
        }
  }
}

/* A candidate pair and the parts of its law that its radii, masses and
 * types fix (computed as the pair style computes them per step). */
FixMembraneFlexible::Candidate FixMembraneFlexible::candidate(int g, int b) const {
  const double *rad = atom->radius, *rmass = atom->rmass;
  const int tg = atom->type[g], tb = atom->type[b];
  Candidate c{g, b, rad[g] + rad[b], {0.0, 0.0, 0.0, 0.0}};
  const double meff = rmass[g] * rmass[b] / (rmass[g] + rmass[b]);
  if (hertz_) {
    c.law[0] = yeff_[tg][tb];
    c.law[1] = betaeff_[tg][tb];
    c.law[2] = rad[g] * rad[b] / c.radsum;
    c.law[3] = meff;
  } else {
    const unsat::contact::LinearPair &p = linear_[tg * (atom->ntypes + 1) + tb];
    c.law[0] = unsat::contact::normal_stiffness(p.modulus, rad[g], rad[b]);
    c.law[1] = unsat::contact::dashpot(p.damping, meff, c.law[0]);
  }
  return c;
}

void FixMembraneFlexible::setup_pre_force(int vflag) { pre_force(vflag); }

/* contacts membrane: the normal force of each grain-ball contact, with the
 * pair style's law (model hertz: unsat_contact_hertz.h, LIGGGHTS' Y* and
 * beta; model hooke/pfc: unsat_contact_linear.h, the same tables), added
 * to the local atoms of the pair before the pair style adds its own (the
 * membrane's post_force then reads the balls' contact forces). */
void FixMembraneFlexible::pre_force(int) {
  if (!own_contacts_) return;
  refresh_contacts();
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const int nlocal = atom->nlocal;
  for (const Candidate &c : cand_) {
    const int g = c.g, b = c.b;
    const double dx = x[g][0] - x[b][0], dy = x[g][1] - x[b][1], dz = x[g][2] - x[b][2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    if (rsq >= c.radsum * c.radsum) continue;
    // the pair style's contact geometry (en from the ball to the grain)
    const double r = std::sqrt(rsq), rinv = 1.0 / r;
    const double enx = dx * rinv, eny = dy * rinv, enz = dz * rinv;
    const double deltan = c.radsum - r;
    const double vn = (v[g][0] - v[b][0]) * enx + (v[g][1] - v[b][1]) * eny + (v[g][2] - v[b][2]) * enz;
    const double Fn = hertz_ ? unsat::contact::hertz_normal_force(c.law[0], c.law[1], c.law[2], c.law[3], deltan, vn)
                             : unsat::contact::normal_force(c.law[0], c.law[1], deltan, vn);
    const double fx = Fn * enx, fy = Fn * eny, fz = Fn * enz;  // on the grain
    if (g < nlocal) { f[g][0] += fx; f[g][1] += fy; f[g][2] += fz; }
    if (b < nlocal) { f[b][0] -= fx; f[b][1] -= fy; f[b][2] -= fz; }
  }
}

void FixMembraneFlexible::init() {
  if (comm->me == 0 && !outputs_told_) unsat::tell(screen, logfile, unsat::outputs_line("membrane/flexible", id, kOutputs, NOUT).c_str());
  outputs_told_ = true;
  dtv_ = update->dt;
  dtf_ = 0.5 * update->dt;
  pressure_.bind(error, input->variable);
  if (own_contacts_) init_contacts();
  ig_bot_ = attach_bot_.empty() ? -1 : group->find(attach_bot_.c_str());
  ig_top_ = attach_top_.empty() ? -1 : group->find(attach_top_.c_str());
  if ((!attach_bot_.empty() && ig_bot_ < 0) || (!attach_top_.empty() && ig_top_ < 0))
    error->all(FLERR, (std::string(kStyle) + ": an attach group no longer exists").c_str());
  // explicit integration of the links: dt well below the period of one ball on its links
  // (a ball on six links k has the period 2 pi sqrt(m / 6k); tcrit = 2 sqrt(m / 6k))
  const double m = rho_ * 4.0 / 3.0 * unsat::kPi * std::pow(0.5 * d_, 3);
  const double dt = update->dt;
  const double tcrit = 2.0 * std::sqrt(m / (6.0 * k_link_));
  if (comm->me == 0 && dt > 0.2 * tcrit) {
    char w[256];
    snprintf(w, sizeof w, "%s: time step %g s is more than 0.2 x the link stability limit %g s", kStyle, dt, tcrit);
    error->warning(FLERR, w);
  }
  // the link stop: by default the stiffest stop that stays well inside the
  // explicit stability limit, dt = 0.1 x 2 sqrt(m / 6 (k + k_stop))
  const double k_total_max = 0.04 * m / (6.0 * dt * dt);
  if (!k_stop_set_) k_stop_ = std::max(0.0, k_total_max - k_link_);
  else if (k_stop_ + k_link_ > 6.25 * k_total_max) {  // dt > 0.25 x tcrit of the stopped links
    char w[320];
    snprintf(w, sizeof w, "%s: keyword 'stop_stiffness' expects a stiffness below %g N/m for this time step "
             "(dt <= 0.25 x 2 sqrt(m / 6 (k + k_stop))), got %g", kStyle, 6.25 * k_total_max - k_link_, k_stop_);
    error->all(FLERR, w);
  }
}

/* The per-step collective, once per step in post_integrate (positions do
 * not change again before post_force): the attach groups' mean z now,
 * minus at the first run (the end rings' shift), and the balls' mean radius
 * for the inner-envelope factor.  Exact sums: the same on any number of
 * ranks. */
void FixMembraneFlexible::step_collective(double &dz_bottom, double &dz_top) {
  unsat::ExactSum s[6];
  const int bb = ig_bot_ >= 0 ? group->bitmask[ig_bot_] : 0, bt = ig_top_ >= 0 ? group->bitmask[ig_top_] : 0;
  double **x = atom->x;
  const int *mask = atom->mask;
  if (bb || bt)
    for (int i = 0; i < atom->nlocal; ++i) {
      if (mask[i] & bb) { s[0].add(x[i][2]); s[1].add(1.0); }
      if (mask[i] & bt) { s[2].add(x[i][2]); s[3].add(1.0); }
    }
  if (envelope_) {
    refresh_balls();
    for (const Ball &b : balls_) {
      const int i = b.i;
      s[4].add(std::sqrt((x[i][0] - xc_) * (x[i][0] - xc_) + (x[i][1] - yc_) * (x[i][1] - yc_)));
    }
    s[5].add(static_cast<double>(balls_.size()));
  }
  if (bb || bt || envelope_) unsat::sum_exact({&s[0], &s[1], &s[2], &s[3], &s[4], &s[5]}, world);
  const double zb = s[1].value() > 0 ? s[0].value() / s[1].value() : 0.0;
  const double zt = s[3].value() > 0 ? s[2].value() / s[3].value() : 0.0;
  if ((bb && !(s[1].value() > 0)) || (bt && !(s[3].value() > 0)))
    error->all(FLERR, (std::string(kStyle) + ": an attach group (attach_bottom/attach_top) is empty").c_str());
  if (!have_ref_) {
    zref_bot_ = zb;
    zref_top_ = zt;
  }
  dz_bottom = bb ? zb - zref_bot_ : 0.0;
  dz_top = bt ? zt - zref_top_ : 0.0;
  envelope_factor_ = envelope_ ? unsat::rig::inner_envelope_factor(s[4].value() / s[5].value(), d_) : 1.0;
}

void FixMembraneFlexible::setup(int vflag) {
  // every ball must be present (lost balls open the membrane)
  int mine = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (ball_index(i) >= 0) ++mine;
  int total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT, MPI_SUM, world);
  const int n = grid_.nt * grid_.nz;
  if (total != n)
    error->all(FLERR, (std::string(kStyle) + ": membrane not closed: " + std::to_string(total) + " of " +
                       std::to_string(n) + " balls present (lost from the box, or the group was changed)").c_str());
  post_integrate();  // records the attach groups' reference on the first run
  post_force(vflag);
  if (!have_ref_) {
    cached_step_ = -1;
    v_ref_ = compute_vector(VOLUME);
    have_ref_ = true;
    cached_step_ = -1;
  }
}

void FixMembraneFlexible::initial_integrate(int) {
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *m = atom->rmass;
  refresh_balls();
  for (const Ball &b : balls_) {
    const int i = b.i;
    if (b.clamped) continue;  // end rings: post_integrate
    for (int c = 0; c < 3; ++c) {
      v[i][c] += dtf_ * f[i][c] / m[i];
      x[i][c] += dtv_ * v[i][c];
    }
  }
}

/* End rings are clamped to the platens (as a membrane is to the platens'
 * sides): x, y stay on the cylinder R + d/2, z moves with the platen.
 * End walls: the platens' faces (the end rings' planes) are frictionless
 * rigid planes for the free balls, whose centres stay at least d/2 inside
 * them (docs/rig.md Sec. 3, end walls): without them a free ball, which does not
 * touch the platen balls (membrane-platen pairs are excluded so that the
 * clamped rings do not fight the platens), can pass over a platen and fold
 * the membrane over it. */
void FixMembraneFlexible::post_integrate() {
  double dzb = 0.0, dzt = 0.0;
  step_collective(dzb, dzt);
  const double rm = R_ + 0.5 * d_;
  const double step = 2.0 * unsat::kPi / grid_.nt;
  wall_lo_ = zlo_ + dzb + 0.5 * d_;
  wall_hi_ = zhi_ + dzt - 0.5 * d_;
  refresh_balls();
  for (const Ball &b : balls_) {
    const int i = b.i, j = b.ring, ii = b.k % grid_.nt;
    if (!b.clamped) {
      if (!end_walls_) continue;
      double &z = atom->x[i][2], &vz = atom->v[i][2];
      if (z > wall_hi_) {
        z = wall_hi_;
        if (vz > 0.0) vz = 0.0;
      } else if (z < wall_lo_) {
        z = wall_lo_;
        if (vz < 0.0) vz = 0.0;
      }
      continue;
    }
    const double ang = grid_.phase(ii, j) * step;
    const double znew = (j == 0 ? zlo_ + dzb : zhi_ + dzt);
    atom->v[i][0] = atom->v[i][1] = 0.0;
    atom->v[i][2] = dtv_ > 0.0 ? (znew - atom->x[i][2]) / dtv_ : 0.0;
    atom->x[i][0] = xc_ + rm * std::cos(ang);
    atom->x[i][1] = yc_ + rm * std::sin(ang);
    atom->x[i][2] = znew;
  }
}

void FixMembraneFlexible::post_force(int) {
  p_now_ = pressure_.now(error, input->variable);
  double **x = atom->x, **v = atom->v, **f = atom->f, **torque = atom->torque;
  refresh_balls();
  on_wall_ = 0;
  const double c = envelope_factor_;  // from this step's post_integrate (or setup)
  for (size_t l = 0; l < links_.size(); ++l) {
    const Link &k = links_[l];
    const Vec3 xa{x[k.a][0], x[k.a][1], x[k.a][2]}, xb{x[k.b][0], x[k.b][1], x[k.b][2]};
    link_f_[l] = unsat::rig::link_force(xa, xb, k.Lnom * (1.0 + slack_), k_link_, compression_, k.Lnom * stop_ratio_,
                                        k_stop_);
  }
  for (size_t e = 0; e < balls_.size(); ++e) {
    const Ball &b = balls_[e];
    const int i = b.i;
    carried_fn_[e] = carried_area_[e] = carried_r2_[e] = 0.0;
    if (b.clamped) {  // clamped to a platen: no forces of its own
      f[i][0] = f[i][1] = f[i][2] = 0.0;
      continue;
    }
    Vec3 ring[6];
    for (int q = 0; q < 6; ++q) ring[q] = Vec3{x[b.nb[q]][0], x[b.nb[q]][1], x[b.nb[q]][2]};
    const Vec3 xi{x[i][0], x[i][1], x[i][2]};
    // [L17]: vector area of the ball's share of the surface (all six neighbours present off the end rings)
    const Vec3 A = unsat::rig::vertex_area_from_ring(xi, ring);
    // carried confining stress: radial contact force over the radial part of
    // the specimen-side (inner envelope) area
    // (kept unnormalised: the division by |r| happens only when the output asks)
    const double rx = xi[0] - xc_, ry = xi[1] - yc_;
    carried_fn_[e] = f[i][0] * rx + f[i][1] * ry;
    carried_area_[e] = c * (A[0] * rx + A[1] * ry);
    carried_r2_[e] = rx * rx + ry * ry;
    const double pc = p_now_ * c;
    double F[3] = {-pc * A[0], -pc * A[1], -pc * A[2]};  // pressure pushes inwards
    for (int q = 0; q < 6; ++q) {  // in q order on every rank: the same sum however the links are shared
      const Vec3 &fl = link_f_[b.link[q]];
      if (b.neg[q])
        for (int d = 0; d < 3; ++d) F[d] -= fl[d];
      else
        for (int d = 0; d < 3; ++d) F[d] += fl[d];
    }
    if (end_walls_) {  // an end wall takes the force into it (frictionless: the normal part only)
      const double ftot = f[i][2] + F[2];
      if ((x[i][2] >= wall_hi_ && ftot > 0.0) || (x[i][2] <= wall_lo_ && ftot < 0.0)) {
        F[2] = -f[i][2];
        ++on_wall_;
      }
    }
    for (int d = 0; d < 3; ++d) {
      // local (non-viscous) damping, PFC style: -alpha |F| sign(v)
      f[i][d] = unsat::rig::local_damping(f[i][d] + F[d], v[i][d], damping_);
    }
    torque[i][0] = torque[i][1] = torque[i][2] = 0.0;
  }
}

void FixMembraneFlexible::final_integrate() {
  double **v = atom->v, **f = atom->f;
  const double *m = atom->rmass;
  refresh_balls();
  for (const Ball &b : balls_) {
    const int i = b.i;
    if (b.clamped) continue;
    for (int c = 0; c < 3; ++c) v[i][c] += dtf_ * f[i][c] / m[i];
  }
}

/* All balls' positions on every rank, by grid index, then the two cap
 * centres on the axis at the end rings' mean height. */
void FixMembraneFlexible::gather_positions(std::vector<Vec3> &xs) {
  const int n = grid_.nt * grid_.nz;
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; ++i) {
    const int k = ball_index(i);
    if (k < 0) continue;
    mine.push_back(k);
    for (int c = 0; c < 3; ++c) mine.push_back(atom->x[i][c]);
  }
  int cnt = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs);
  MPI_Allgather(&cnt, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int tot = 0;
  for (int p = 0; p < comm->nprocs; ++p) {
    displs[p] = tot;
    tot += counts[p];
  }
  std::vector<double> all(tot);
  MPI_Allgatherv(mine.data(), cnt, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);
  xs.assign(n + 2, Vec3{0.0, 0.0, 0.0});
  for (int q = 0; q + 4 <= tot; q += 4) xs[static_cast<int>(all[q])] = Vec3{all[q + 1], all[q + 2], all[q + 3]};
  double z0 = 0.0, z1 = 0.0;
  for (int i = 0; i < grid_.nt; ++i) {
    z0 += xs[grid_.index(i, 0)][2];
    z1 += xs[grid_.index(i, grid_.nz - 1)][2];
  }
  xs[n] = Vec3{xc_, yc_, z0 / grid_.nt};
  xs[n + 1] = Vec3{xc_, yc_, z1 / grid_.nt};
}

double FixMembraneFlexible::compute_vector(int index) {
  if (cached_step_ != update->ntimestep) {
    cached_step_ = update->ntimestep;
    std::vector<Vec3> xs;
    gather_positions(xs);
    const std::vector<std::array<int, 3>> closed = grid_.closed();
    const double V = unsat::rig::enclosed_volume(xs, closed);
    const std::vector<Vec3> At = unsat::rig::vertex_vector_areas(xs, grid_.tube());
    const int n = grid_.nt * grid_.nz;
    const double lateral = unsat::rig::vector_area_magnitude_sum(At, n);
    const std::vector<Vec3> Ac = unsat::rig::vertex_vector_areas(xs, closed);
    double net[3] = {0, 0, 0};
    for (const Vec3 &a : Ac)
      for (int c = 0; c < 3; ++c) net[c] += a[c];
    double rsum = 0.0;
    int nfree = 0;
    for (int j = 0; j < grid_.nz; ++j)
      for (int i = 0; i < grid_.nt; ++i) {
        const Vec3 &p = xs[grid_.index(i, j)];
        rsum += std::sqrt((p[0] - xc_) * (p[0] - xc_) + (p[1] - yc_) * (p[1] - yc_));
        ++nfree;
      }
    unsat::ExactSum fn, ar;  // exact sums: the same on any number of ranks
    for (size_t e = 0; e < carried_fn_.size(); ++e) {
      const double rr = std::sqrt(carried_r2_[e]);
      if (!(rr > 0.0)) continue;  // clamped, or on the axis
      fn.add(carried_fn_[e] / rr);
      ar.add(carried_area_[e] / rr);
    }
    unsat::sum_exact({&fn, &ar}, world);
    int walls = on_wall_;
    MPI_Allreduce(MPI_IN_PLACE, &walls, 1, MPI_INT, MPI_SUM, world);
    out_[PRESSURE] = p_now_;
    out_[CARRIED] = ar.value() > 0.0 ? fn.value() / ar.value() : 0.0;
    out_[VOLUME] = V;
    out_[EPS_V] = have_ref_ && v_ref_ > 0.0 ? (v_ref_ - V) / v_ref_ : 0.0;
    out_[LATERAL_AREA] = lateral;
    out_[MEAN_RADIUS] = nfree ? rsum / nfree : 0.0;
    out_[BALLS] = n;
    out_[NET_FORCE] = lateral > 0.0 ? std::sqrt(net[0] * net[0] + net[1] * net[1] + net[2] * net[2]) / lateral : 0.0;
    out_[ON_WALL] = walls;
  }
  return (index >= 0 && index < NOUT) ? out_[index] : 0.0;
}

void FixMembraneFlexible::write_restart(FILE *fp) {
  double list[16] = {1.0, static_cast<double>(tag0_), static_cast<double>(grid_.nt), static_cast<double>(grid_.nz),
                     d_, L_ring_, L_diag_, zref_bot_, zref_top_, have_ref_ ? 1.0 : 0.0, v_ref_, xc_, yc_, R_, zlo_, zhi_};
  unsat::write_restart_doubles(fp, comm->me, list, 16);
}

void FixMembraneFlexible::restart(char *buf) {
  const double *list = reinterpret_cast<double *>(buf);
  if (list[0] != 1.0) error->all(FLERR, (std::string(kStyle) + ": restart data of an unknown version").c_str());
  tag0_ = static_cast<int>(list[1]);
  grid_.nt = static_cast<int>(list[2]);
  grid_.nz = static_cast<int>(list[3]);
  d_ = list[4];
  L_ring_ = list[5];
  L_diag_ = list[6];
  zref_bot_ = list[7];
  zref_top_ = list[8];
  have_ref_ = list[9] != 0.0;
  v_ref_ = list[10];
  xc_ = list[11]; yc_ = list[12]; R_ = list[13]; zlo_ = list[14]; zhi_ = list[15];
  built_ = true;
}
