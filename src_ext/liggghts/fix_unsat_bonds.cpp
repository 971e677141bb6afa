/* LIGGGHTS-Unsat -- fix unsat/bonds (see fix_unsat_bonds.h) */
#include "fix_unsat_bonds.h"

#include <algorithm>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"

using namespace LAMMPS_NS;

namespace {
// a bond as doubles, for the exchange and restart buffers (its bytes)
inline void put_bond(const unsat::Bond &b, double *buf) { std::memcpy(buf, &b, sizeof(unsat::Bond)); }
inline void get_bond(unsat::Bond &b, const double *buf) { std::memcpy(static_cast<void *>(&b), buf, sizeof(unsat::Bond)); }
}  // namespace

FixUnsatBonds::FixUnsatBonds(LAMMPS *lmp, int narg, char **arg) : FixCountingReneighbors(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, "fix unsat/bonds takes no arguments (it is created by cohesion model capillary/unsat)");
  restart_peratom = 1;
  create_attribute = 1;
  comm_reverse = ACC_COUNT;
  comm_forward = 1 + ROW_COUNT * kRowChunk;
  grow_arrays(atom->nmax);
  atom->add_callback(0);  // grow, copy, exchange
  atom->add_callback(1);  // restart
}

FixUnsatBonds::~FixUnsatBonds() {
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
}

void FixUnsatBonds::set_max_bonds(int m) { max_bonds_ = m; }

void FixUnsatBonds::init() {
  // one atom's bonds must fit the exchange buffer's reserve
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, 1 + max_bonds_ * unsat::kBondDoubles);
}

double FixUnsatBonds::memory_usage() {
  double bytes = bonds_.capacity() * sizeof(std::vector<unsat::Bond>);
  for (size_t i = 0; i < bonds_.size(); ++i) bytes += bonds_[i].capacity() * sizeof(unsat::Bond);
  bytes += (row_off_.capacity() + row_n_.capacity()) * sizeof(int);
  bytes += (row_data_.capacity() + acc_.capacity()) * sizeof(double);
  return bytes;
}

void FixUnsatBonds::grow_arrays(int nmax) {
  if (static_cast<int>(bonds_.size()) < nmax) bonds_.resize(nmax);
}

void FixUnsatBonds::copy_arrays(int i, int j, int delflag) {
  if (delflag) bonds_[j].swap(bonds_[i]);  // i is discarded
  else bonds_[j] = bonds_[i];
}

void FixUnsatBonds::set_arrays(int i) { bonds_[i].clear(); }

int FixUnsatBonds::find(int i, int64_t t) const {
  const std::vector<unsat::Bond> &b = bonds_[i];
  for (size_t k = 0; k < b.size(); ++k)
    if (b[k].partner == t) return static_cast<int>(k);
  return -1;
}

int FixUnsatBonds::pack_exchange(int i, double *buf) {
  const std::vector<unsat::Bond> &b = bonds_[i];
  buf[0] = static_cast<double>(b.size());
  for (size_t k = 0; k < b.size(); ++k) put_bond(b[k], buf + 1 + k * unsat::kBondDoubles);
  return 1 + static_cast<int>(b.size()) * unsat::kBondDoubles;
}

int FixUnsatBonds::unpack_exchange(int nlocal, double *buf) {
  std::vector<unsat::Bond> &b = bonds_[nlocal];
  b.resize(static_cast<size_t>(buf[0]));
  for (size_t k = 0; k < b.size(); ++k) get_bond(b[k], buf + 1 + k * unsat::kBondDoubles);
  return 1 + static_cast<int>(b.size()) * unsat::kBondDoubles;
}

// restart: buf[0] is the number of values including itself (LIGGGHTS' rule)
int FixUnsatBonds::pack_restart(int i, double *buf) {
  const int n = pack_exchange(i, buf + 1);
  buf[0] = 1 + n;
  return 1 + n;
}

void FixUnsatBonds::unpack_restart(int nlocal, int nth) {
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  unpack_exchange(nlocal, &extra[nlocal][m + 1]);
}

int FixUnsatBonds::size_restart(int i) { return 2 + static_cast<int>(bonds_[i].size()) * unsat::kBondDoubles; }

// the largest record over all ranks: LIGGGHTS writes rank 0's value into the
// file header, and the reader sizes every atom's slot by it
// (Modify::write_restart calls this on every rank)
int FixUnsatBonds::maxsize_restart() {
  int n = 0, nall = 0;
  for (int i = 0; i < atom->nlocal; ++i) n = std::max(n, static_cast<int>(bonds_[i].size()));
  MPI_Allreduce(&n, &nall, 1, MPI_INT, MPI_MAX, world);
  return 2 + nall * unsat::kBondDoubles;
}

/* ---- rows --------------------------------------------------------------- */

void FixUnsatBonds::begin_rows() {
  if (row_off_.size() < static_cast<size_t>(atom->nmax)) {
    row_off_.resize(atom->nmax);
    row_n_.resize(atom->nmax);
  }
  row_data_.clear();  // the ghosts' rows are appended by unpack_comm
}

int FixUnsatBonds::forward_rows(int flag) {
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  int longest[2] = {flag, 0};  // the caller's flag and the longest row, over all ranks
  for (int i = 0; i < nlocal; ++i) longest[1] = std::max(longest[1], row_n_[i]);
  for (int i = nlocal; i < nall; ++i) row_n_[i] = 0;
  MPI_Allreduce(MPI_IN_PLACE, longest, 2, MPI_INT, MPI_MAX, world);
  // in chunks of kRowChunk entries per atom: the communication buffers are
  // sized by the largest message per atom, not by unsatMaxBondsPerParticle
  const int passes = std::max(1, (longest[1] + kRowChunk - 1) / kRowChunk);
  for (pass_ = 0; pass_ < passes; ++pass_) comm->forward_comm_variable_fix(this);
  return longest[0];
}

/* Pass p sends entries [p K, (p + 1) K) of each row (K = kRowChunk), the
 * first pass also the row's length; a ghost's row is reserved whole when
 * its length arrives, so a ghost sent on in a later swap of the same pass
 * has that pass's entries already. */
int FixUnsatBonds::pack_comm(int n, int *list, double *buf, int, int *) {
  int m = 0;
  const int e0 = pass_ * kRowChunk;
  for (int k = 0; k < n; ++k) {
    const int i = list[k];
    if (pass_ == 0) buf[m++] = row_n_[i];
    const int e1 = std::min(row_n_[i], e0 + kRowChunk);
    const double *r = row(i);
    for (int e = e0 * ROW_COUNT; e < e1 * ROW_COUNT; ++e) buf[m++] = r[e];
  }
  return m;
}

void FixUnsatBonds::unpack_comm(int n, int first, double *buf) {
  int m = 0;
  const int e0 = pass_ * kRowChunk;
  for (int k = 0; k < n; ++k) {
    const int i = first + k;
    if (pass_ == 0) {
      row_n_[i] = static_cast<int>(buf[m++]);
      row_off_[i] = static_cast<int>(row_data_.size());
      row_data_.resize(row_data_.size() + static_cast<size_t>(row_n_[i]) * ROW_COUNT);
    }
    const int e1 = std::min(row_n_[i], e0 + kRowChunk);
    if (e1 <= e0) continue;
    std::memcpy(&row_data_[row_off_[i] + e0 * ROW_COUNT], buf + m, sizeof(double) * (e1 - e0) * ROW_COUNT);
    m += (e1 - e0) * ROW_COUNT;
  }
}

/* ---- accumulators -------------------------------------------------------- */

void FixUnsatBonds::clear_acc() {
  const size_t n = static_cast<size_t>(atom->nlocal + atom->nghost) * ACC_COUNT;
  if (acc_.size() < static_cast<size_t>(atom->nmax) * ACC_COUNT) acc_.resize(static_cast<size_t>(atom->nmax) * ACC_COUNT);
  std::fill(acc_.begin(), acc_.begin() + n, 0.0);
}

void FixUnsatBonds::reverse_acc() { comm->reverse_comm_fix(this); }

int FixUnsatBonds::pack_reverse_comm(int n, int first, double *buf) {
  std::memcpy(buf, acc(first), sizeof(double) * n * ACC_COUNT);
  return ACC_COUNT;
}

void FixUnsatBonds::unpack_reverse_comm(int n, int *list, double *buf) {
  for (int k = 0; k < n; ++k) {
    double *a = acc(list[k]);
    for (int c = 0; c < ACC_COUNT; ++c) a[c] += buf[k * ACC_COUNT + c];
  }
}
