/* LIGGGHTS-Unsat -- fix unsat/water (see fix_unsat_water.h, docs/fix_unsat_water.md) */
#include "fix_unsat_water.h"

#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <algorithm>
#include <initializer_list>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_unsat_bonds.h"
#include "memory.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "unsat_lmp_util.h"
#include "unsat_water_network.h"

using namespace LAMMPS_NS;
using namespace FixConst;


FixUnsatWater::FixUnsatWater(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), wet_(false), wet_posted_(false), target_sr_(0.0), target_iterations_(0),
      overlap_samples_(64), voxel_h_(0.0),
      void_volume_(0.0), void_auto_(false),
      cluster_every_(0), collecting_(false), n_clusters_(0), largest_cluster_(0), n_triangles_(0), drift_tol_(1e-10),
      drift_warned_(false), w0_(0.0), have_w0_(false), cached_step_(-1) {
  for (int k = 0; k < NOUT; ++k) out_[k] = 0.0;
  const unsat::Args a(error, "fix unsat/water", narg, arg);
  using namespace unsat::kw;
  a.parse(3, {
      yesno("wet", wet_),
      {"void_volume",
       [this](const unsat::Args &a, int i) {  // a volume or 'auto'
         void_auto_ = a.at(i + 1) && strcmp(a.at(i + 1), "auto") == 0;
         if (!void_auto_) void_volume_ = a.positive(i, 0, "a void volume > 0 in m^3 or 'auto'");
         return 2;
       }},
      {"sr_region",
       [this](const unsat::Args &a, int i) {  // block xlo xhi ylo yhi zlo zhi | zcylinder xc yc R zlo zhi
         const char *kind = a.at(i + 1);
         const bool block = kind && strcmp(kind, "block") == 0;
         if (!block && !(kind && strcmp(kind, "zcylinder") == 0)) a.fail("keyword 'sr_region' expects 'block' or 'zcylinder'");
         const int n = block ? 6 : 5;
         double v[6];
         for (int k = 0; k < n; ++k) v[k] = a.real(i, 1 + k, block ? "xlo xhi ylo yhi zlo zhi in m" : "xc yc R zlo zhi in m");
         if (block) {
           region_.kind = unsat::SrRegion::BLOCK;
           for (int d = 0; d < 3; ++d) {
             region_.lo[d] = v[2 * d];
             region_.hi[d] = v[2 * d + 1];
             if (!(region_.hi[d] > region_.lo[d])) a.fail("keyword 'sr_region block' expects xlo < xhi, ylo < yhi, zlo < zhi");
           }
         } else {
           region_.kind = unsat::SrRegion::ZCYLINDER;
           region_.xc = v[0]; region_.yc = v[1]; region_.R = v[2]; region_.zlo = v[3]; region_.zhi = v[4];
           if (!(region_.R > 0.0) || !(region_.zhi > region_.zlo)) a.fail("keyword 'sr_region zcylinder' expects R > 0 and zlo < zhi");
         }
         return 2 + n;
       }},
      {"target_sr",
       [this](const unsat::Args &a, int i) {
         target_sr_ = a.real(i, 0, "a degree of saturation 0 < Sr < 1");
         if (!(target_sr_ > 0.0 && target_sr_ < 1.0)) a.fail("keyword 'target_sr' expects a degree of saturation 0 < Sr < 1");
         return 2;
       }},
      integer("overlap_samples", overlap_samples_, 0, 1000000, "a whole number of points per bond >= 0"),
      positive("sr_voxel", voxel_h_, "a voxel edge > 0 in m (a small fraction of the smallest grain)"),
      integer("clusters", cluster_every_, 0, INT_MAX, "a whole number of steps >= 0"),
      positive("drift_warning", drift_tol_, "a relative tolerance > 0"),
      integer("bonds", bonds_every_, 1, INT_MAX, "a whole number of steps >= 1 (per-bond output every N steps)"),
  });
  if (target_sr_ > 0.0 && !wet_) a.fail("keyword 'target_sr' needs 'wet yes'");
  if (target_sr_ > 0.0 && region_.kind == unsat::SrRegion::NONE && !void_auto_ && !(void_volume_ > 0.0))
    a.fail("keyword 'target_sr' needs 'void_volume' or 'sr_region' to define Sr");
  if (voxel_h_ > 0.0 && region_.kind == unsat::SrRegion::NONE)
    a.fail("keyword 'sr_voxel' needs 'sr_region' (the voxels fill that region)");
  if (region_.kind != unsat::SrRegion::NONE && (void_auto_ || void_volume_ > 0.0))
    a.fail("give either 'void_volume' or 'sr_region', not both");
  unsat::declare_global_vector(this, NOUT, false);
  if (bonds_every_ > 0) {  // per-bond local array for dump local (f_ID[1] .. f_ID[NBOND])
    local_flag = 1;
    size_local_cols = NBOND;
    size_local_rows = 0;
    local_freq = bonds_every_;
  }
}

FixUnsatWater::~FixUnsatWater() { memory->destroy(bond_array_); }

/* The columns of the per-bond output, in order (docs/fix_unsat_water.md):
 * each wet or pending bond once, on the rank of its owner (the smaller tag). */
const char *const FixUnsatWater::kBondColumns[NBOND] = {
    "id1",        "id2",  "x1",    "y1",      "z1",    "x2",    "y2",      "z2",     "gap",    "volume",
    "neck",       "suction", "force", "state", "type", "cluster", "alpha1", "alpha2", "f_gorge", "f_boundary"};

/* Fill the per-bond local array from the bonds of the last pass. */
void FixUnsatWater::fill_bonds() {
  const int k = modify->find_fix(FixUnsatBonds::kId);
  FixUnsatBonds *fb = k >= 0 ? dynamic_cast<FixUnsatBonds *>(modify->fix[k]) : NULL;
  int n = 0;
  if (fb)
    for (int i = 0; i < atom->nlocal; ++i) n += static_cast<int>(fb->bonds(i).size());
  if (n > bond_rows_max_) {
    bond_rows_max_ = n;
    memory->destroy(bond_array_);
    memory->create(bond_array_, bond_rows_max_, NBOND, "unsat/water:bonds");
  }
  size_local_rows = n;
  array_local = bond_array_;
  if (!fb) return;
  const unsat::WaterState *s = state();
  double **x = atom->x;
  const double *rad = atom->radius;
  int row = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    for (const unsat::Bond &b : fb->bonds(i)) {
      double *r = bond_array_[row++];
      const int m = atom->map(static_cast<int>(b.partner));
      const int j = m >= 0 ? domain->closest_image(i, m) : i;
      const unsat::BondHistory &h = b.h;
      const bool wet = h.wet(), bulk = wet && h.type == unsat::WATER_BULK;
      const unsat::Bridge n = h.now();
      const double v[NBOND] = {static_cast<double>(atom->tag[i]), static_cast<double>(b.partner),
                               x[i][0], x[i][1], x[i][2], x[j][0], x[j][1], x[j][2],
                               std::sqrt((x[i][0] - x[j][0]) * (x[i][0] - x[j][0]) + (x[i][1] - x[j][1]) * (x[i][1] - x[j][1]) +
                                         (x[i][2] - x[j][2]) * (x[i][2] - x[j][2])) - rad[i] - rad[j],
                               h.volume, wet ? n.neck : 0.0, wet ? n.suction : 0.0,
                               wet ? unsat::bond_force(h, bulk) : 0.0, static_cast<double>(h.state),
                               wet ? static_cast<double>(h.type) : 0.0,
                               bulk ? static_cast<double>(s ? s->cluster_of(unsat::bond_key(atom->tag[i], b.partner)) : 0) : 0.0,
                               wet ? h.alpha_a(n) : 0.0, wet ? h.alpha_b(n) : 0.0, wet ? n.force_gorge : 0.0,
                               wet ? unsat::BondHistory::f_boundary(n) : 0.0};
      for (int c = 0; c < NBOND; ++c) r[c] = v[c];
    }
}

int FixUnsatWater::setmask() { return PRE_FORCE | END_OF_STEP; }

unsat::WaterState *FixUnsatWater::state() {
  std::map<const void *, unsat::WaterState *> &reg = unsat::water_state_registry();
  std::map<const void *, unsat::WaterState *>::iterator it = reg.find(lmp);
  return it == reg.end() ? NULL : it->second;
}

void FixUnsatWater::init() {
  unsat::WaterState *s = state();
  if (!s)
    error->all(FLERR, "fix unsat/water requires 'pair_style gran ... cohesion capillary/unsat' to be defined");
  if (comm->me == 0 && !columns_told_) {  // the global vector's entries and the local array's columns, once
    const std::string f = "fix unsat/water: ";
    std::string m = unsat::outputs_line("unsat/water", id, kOutputs, NOUT);
    if (bonds_every_ > 0) {
      m += f + "per-bond output f_" + id + "[k], k =";
      for (int c = 0; c < NBOND; ++c) m += " " + std::to_string(c + 1) + ":" + kBondColumns[c];
      m += "\n";
    }
    unsat::tell(screen, logfile, m.c_str());
  }
  columns_told_ = true;
  if (wet_ && !wet_posted_) {
    s->wet_request = true;
    wet_posted_ = true;
    have_w0_ = false;
  }
}

void FixUnsatWater::setup_pre_force(int) {
  unsat::WaterState *s = state();
  if (s && s->wet_request && target_sr_ > 0.0) wet_to_target();
  // bulk clusters are always computed for the setup pass (so 'run 0' has them)
  if (s) s->collect_triangles = collecting_ = true;
}

/* Wet at neck ratio N with a full pair pass and return the Sr it gives. */
double FixUnsatWater::wet_at(double N) {
  unsat::WaterState *s = state();
  s->wet_neck_ratio = N;
  s->wet_request = true;
  force->pair->compute(0, 0);
  ++target_iterations_;
  cached_step_ = -1;
  gather();
  return out_[SR];
}

/* Target-Sr wetting: Sr(N) increases with N; find N in (0, N_max] (N_max =
   unsatNeckRatio, for which the contact range was sized) with Sr within
   1e-4 of the target by bracketed Illinois regula falsi on full wetting
   passes, during setup and before the setup force computation; the forces
   of the trial passes are then cleared. */
void FixUnsatWater::wet_to_target() {
  unsat::WaterState *s = state();
  if (!(s->params.neck_ratio > 0.0))
    error->all(FLERR, "fix unsat/water: keyword 'target_sr' needs fix property/global unsatNeckRatio (the largest N)");
  const double nmax = s->params.neck_ratio, tol = 1e-4;
  double lo = 0.0, flo = -target_sr_;  // Sr -> 0 as N -> 0
  double hi = nmax, fhi = wet_at(hi) - target_sr_;
  if (fhi < 0.0) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "fix unsat/water: target_sr %g is above the Sr %g reached at the largest neck ratio unsatNeckRatio = %g",
             target_sr_, fhi + target_sr_, nmax);
    error->all(FLERR, msg);
  }
  double N = hi, fN = fhi;
  int side = 0;
  for (int k = 0; k < 60 && std::fabs(fN) > tol; ++k) {
    N = hi - fhi * (hi - lo) / (fhi - flo);
    if (!(N > lo && N < hi)) N = 0.5 * (lo + hi);
    fN = wet_at(N) - target_sr_;
    if (fN < 0.0) { lo = N; flo = fN; if (side == -1) fhi *= 0.5; side = -1; }
    else { hi = N; fhi = fN; if (side == 1) flo *= 0.5; side = 1; }
  }
  if (std::fabs(fN) > tol) error->all(FLERR, "fix unsat/water: target_sr wetting did not converge");
  // the last trial pass did the wetting; clear the forces it added
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; ++i)
    for (int k = 0; k < 3; ++k) {
      atom->f[i][k] = 0.0;
      if (atom->torque) atom->torque[i][k] = 0.0;
    }
  s->wet_neck_ratio = 0.0;
  wetted_sr_ = fN + target_sr_;
  wetted_n_ = N;
  tell_wetting_ = true;  // told in setup(), with Sr_once of the setup pass
}

void FixUnsatWater::pre_force(int) {
  if (cluster_every_ > 0 && update->ntimestep % cluster_every_ == 0) {
    unsat::WaterState *s = state();
    if (s) s->collect_triangles = collecting_ = true;
  }
}

void FixUnsatWater::end_of_step() {
  if (collecting_) {
    compute_clusters();
    cached_step_ = -1;
  }
  if (bonds_every_ > 0 && update->ntimestep % bonds_every_ == 0) fill_bonds();
}

/* Bulk clusters from the triangles of the last pass: gathered on rank 0,
   joined there (unsat::bulk_clusters), and the cluster ids broadcast back;
   each rank keeps those of the bonds it owns, by key (WaterState::
   bond_cluster: the per-bond output looks them up).  Cost: one gather of
   the triangles. */
void FixUnsatWater::compute_clusters() {
  unsat::WaterState *s = state();
  collecting_ = false;
  if (!s) return;
  s->collect_triangles = false;
  int n = static_cast<int>(s->triangles.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<int64_t> all;
  if (comm->me == 0) {
    for (int p = 1; p < comm->nprocs; ++p) displs[p] = displs[p - 1] + counts[p - 1];
    all.resize(displs[comm->nprocs - 1] + counts[comm->nprocs - 1]);
  }
  MPI_Gatherv(s->triangles.data(), n, MPI_INT64_T, all.data(), counts.data(), displs.data(), MPI_INT64_T, 0, world);
  unsat::Clusters cl;
  if (comm->me == 0) cl = unsat::bulk_clusters(all);
  int meta[4] = {static_cast<int>(cl.keys.size()), cl.count, cl.largest, static_cast<int>(all.size() / 3)};
  MPI_Bcast(meta, 4, MPI_INT, 0, world);
  cl.keys.resize(meta[0]);
  cl.id.resize(meta[0]);
  MPI_Bcast(cl.keys.data(), meta[0], MPI_INT64_T, 0, world);
  MPI_Bcast(cl.id.data(), meta[0], MPI_INT, 0, world);
  n_clusters_ = meta[1];
  largest_cluster_ = meta[2];
  n_triangles_ = meta[3];
  // this rank's bonds in a cluster, by key (the bonds' outputs look their ids up: cluster_of)
  s->bond_cluster.clear();
  for (size_t b = 0; b < s->bond_key.size(); ++b) {
    const std::vector<int64_t>::const_iterator it = std::lower_bound(cl.keys.begin(), cl.keys.end(), s->bond_key[b]);
    if (it != cl.keys.end() && *it == s->bond_key[b]) s->bond_cluster.emplace_back(s->bond_key[b], cl.id[it - cl.keys.begin()]);
  }
  std::sort(s->bond_cluster.begin(), s->bond_cluster.end());
  std::vector<std::pair<int64_t, int>>(s->bond_cluster).swap(s->bond_cluster);  // no capacity beyond them
}

/* Void volume [m^3]: the given one; (auto) the box volume minus the exact
   volume of the group's spheres; or (sr_region) the region's volume less
   the exact volume of the group's spheres inside it (cut spheres by their
   share, unsat_region_volume.h). */
double FixUnsatWater::void_volume() {
  const bool region = region_.kind != unsat::SrRegion::NONE;
  if (!region && !void_auto_) return void_volume_;
  unsat::ExactSum solids;
  double **x = atom->x;
  const double *r = atom->radius;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit)
      solids.add(region ? region_.solid(x[i], r[i]) : 4.0 / 3.0 * unsat::kPi * r[i] * r[i] * r[i]);
  unsat::sum_exact({&solids}, world);
  return (region ? region_.volume() : domain->xprd * domain->yprd * domain->zprd) - solids.value();
}

/* Water of the specimen region [m^3]: of the group's particles whose
   centres are in it, their films and their shares of their bridges
   (`share`: half of each bridge, summed -- WaterState::bridge_share -- or
   counted once -- WaterState::union_share). */
double FixUnsatWater::region_water(const std::vector<double> &share) {
  unsat::ExactSum water;
  double **x = atom->x;
  FixPropertyAtom *fw = static_cast<FixPropertyAtom *>(
      modify->find_fix_property("unsatWater", "property/atom", "scalar", 0, 0, "fix unsat/water", false));
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit) || !region_.inside(x[i])) continue;
    if (fw) water.add(fw->vector_atom[i]);
    if (i < static_cast<int>(share.size())) water.add(share[i]);
  }
  unsat::sum_exact({&water}, world);
  return water.value();
}

void FixUnsatWater::setup(int) {
  if (collecting_) compute_clusters();
  if (bonds_every_ > 0) fill_bonds();
  cached_step_ = -1;
  gather();
  if (tell_wetting_) {
    tell_wetting_ = false;
    gather_once();  // collective: every rank
    if (comm->me == 0) {
      char msg[320];
      snprintf(msg, sizeof msg,
               "fix unsat/water: wetted to Sr %.6f (target %.6f) at neck ratio N = %.8f, %d passes; "
               "water counted once: Sr_once %.6f\n",
               wetted_sr_, target_sr_, wetted_n_, target_iterations_, out_[SR_ONCE]);
      unsat::tell(screen, logfile, msg);
    }
  }
  if (!have_w0_) {  // the wetting reference: the drift is zero now
    w0_ = out_[TOTAL_WATER];
    have_w0_ = true;
    out_[DRIFT] = 0.0;
  } else if (std::fabs(out_[DRIFT]) > drift_tol_) {
    // water is never lost: between two runs nothing may change it
    char msg[640];
    snprintf(msg, sizeof msg,
             "fix unsat/water: the total water changed by %.3e (relative; %.6e -> %.6e m^3, %g bridges now) before "
             "this run: atoms were deleted (then define a new fix unsat/water) or the wet bonds were lost "
             "(fix unsat_bonds deleted, or a restart file written without them)",
             out_[DRIFT], w0_, out_[TOTAL_WATER], out_[BRIDGES]);
    error->all(FLERR, msg);
  }
}

void FixUnsatWater::gather() {
  if (cached_step_ == update->ntimestep) return;
  once_step_ = -1;
  unsat::WaterState *s = state();
  if (!s) error->all(FLERR, "fix unsat/water: the capillary/unsat pair style was removed");
  if (s->compute_tallies) s->compute_tallies();
  unsat::ExactSum vb = s->pass.v_bridge, vs = s->pass.vs_bridge, vm = s->pass.v_meniscus, vk = s->pass.v_bulk, vp;
  FixPropertyAtom *fw = static_cast<FixPropertyAtom *>(
      modify->find_fix_property("unsatWater", "property/atom", "scalar", 0, 0, "fix unsat/water", false));
  if (fw) {
    const double *w = fw->vector_atom;
    for (int i = 0; i < atom->nlocal; ++i) vp.add(w[i]);
  }
  unsat::sum_exact({&vb, &vs, &vp, &vm, &vk}, world);
  unsat::ExactSum tot = vb;
  tot.add(vp);
  double loc[10] = {s->pass.n_bridge,  s->cum_ruptured,       s->cum_formed,        s->pass.n_saturated, s->pass.n_pending,
                    s->pass.n_solves,  s->pass.n_iterations, s->pass.n_meniscus, s->pass.n_bulk,      s->pass.n_line};
  double glob[10];
  MPI_Allreduce(loc, glob, 10, MPI_DOUBLE, MPI_SUM, world);
  const bool region = region_.kind != unsat::SrRegion::NONE;
  const double vvoid = void_volume(), Vb = vb.value(), W = tot.value();
  out_[BRIDGES] = glob[0];
  out_[BRIDGE_WATER] = Vb;
  out_[PARTICLE_WATER] = vp.value();
  out_[TOTAL_WATER] = W;
  out_[SUCTION] = Vb > 0.0 ? vs.value() / Vb : 0.0;
  // Sr, the paper's (Sec. 2.2, Eq. 2): the summed water of the bridges and films over the void volume
  const double w_sr = region ? region_water(s->bridge_share) : W;
  out_[SR] = vvoid > 0.0 ? w_sr / vvoid : 0.0;
  out_[DRIFT] = (have_w0_ && w0_ > 0.0) ? (W - w0_) / w0_ : 0.0;
  out_[RUPTURES] = glob[1];
  out_[FORMED] = glob[2];
  out_[SATURATED] = glob[3];
  out_[PENDING] = glob[4];
  out_[EVALUATIONS] = glob[5] > 0.0 ? glob[6] / glob[5] : 0.0;
  out_[MENISCUS_BONDS] = glob[7];
  out_[BULK_BONDS] = glob[8];
  out_[MENISCUS_WATER] = vm.value();
  out_[BULK_WATER] = vk.value();
  out_[TRIANGLES] = n_triangles_;
  out_[CLUSTERS] = n_clusters_;
  out_[LARGEST_CLUSTER] = largest_cluster_;
  out_[VOID_VOLUME] = vvoid;
  out_[WET_N] = s->last_wet_neck_ratio;
  out_[LINE_SHARE] = glob[0] > 0.0 ? glob[9] / glob[0] : 0.0;
  out_[GRAPH_BUILDS] = s->graph_builds;
  if (vb.lost || vp.lost) error->warning(FLERR, "fix unsat/water: water volumes outside the exact-sum range");
  if (have_w0_ && std::fabs(out_[DRIFT]) > drift_tol_ && !drift_warned_) {
    char msg[256];
    snprintf(msg, sizeof msg, "fix unsat/water: total water drifted by %.3e (relative) since wetting", out_[DRIFT]);
    error->warning(FLERR, msg);
    drift_warned_ = true;
  }
  cached_step_ = update->ntimestep;
}

/* The water counted once, computed only when an output asks for it (its
   cost is the union sampling or the voxel count): f_ID[22]-[25] and Sr_once,
   f_ID[28] -- the union of the liquid regions (overlap_samples), or the
   voxels (sr_voxel), over the same void volume as Sr. */
void FixUnsatWater::gather_once() {
  gather();
  if (once_step_ == update->ntimestep) return;
  unsat::WaterState *s = state();
  unsat::ExactSum once;  // films + bridges counted once
  once.add(out_[PARTICLE_WATER]);  // films (the rounded exact sum: the same on any number of ranks)
  if (overlap_samples_ > 0 && s->compute_union) {
    s->compute_union(overlap_samples_);
    unsat::ExactSum ub = s->union_bridge;
    unsat::sum_exact({&ub}, world);
    once.add(ub);
  } else {
    once.add(out_[BRIDGE_WATER]);
  }
  const double Wonce = once.value(), vvoid = out_[VOID_VOLUME];
  double sr_once = vvoid > 0.0 ? Wonce / vvoid : 0.0, vox_water = 0.0, vox_void = 0.0;
  if (region_.kind != unsat::SrRegion::NONE)  // the region's own water, counted once (union count) or summed
    sr_once = overlap_samples_ > 0 ? (vvoid > 0.0 ? region_water(s->union_share) / vvoid : 0.0) : out_[SR];
  if (voxel_h_ > 0.0) {  // Sr on voxels (never above 1): wet / void voxel counts, exact integer sums
    int64_t c[3] = {0, 0, 0}, cg[3];
    if (s->compute_voxels) s->compute_voxels(region_, voxel_h_, c);
    MPI_Allreduce(c, cg, 3, MPI_INT64_T, MPI_SUM, world);
    const double h3 = voxel_h_ * voxel_h_ * voxel_h_;
    vox_void = static_cast<double>(cg[0] - cg[1]) * h3;
    vox_water = static_cast<double>(cg[2]) * h3;
    sr_once = cg[0] > cg[1] ? static_cast<double>(cg[2]) / static_cast<double>(cg[0] - cg[1]) : 0.0;
  }
  out_[WATER_ONCE] = Wonce;
  out_[OVERLAP] = out_[TOTAL_WATER] - Wonce;
  out_[VOXEL_WATER] = vox_water;
  out_[VOXEL_VOID] = vox_void;
  out_[SR_ONCE] = sr_once;
  once_step_ = update->ntimestep;
}

double FixUnsatWater::compute_vector(int n) {
  if ((n >= WATER_ONCE && n <= VOXEL_VOID) || n == SR_ONCE) gather_once();
  else gather();
  return out_[n];
}

void FixUnsatWater::write_restart(FILE *fp) {
  const double list[2] = {have_w0_ ? 1.0 : 0.0, w0_};
  unsat::write_restart_doubles(fp, comm->me, list, 2);
}

void FixUnsatWater::restart(char *buf) {
  double *list = reinterpret_cast<double *>(buf);
  have_w0_ = list[0] > 0.5;
  w0_ = list[1];
}
