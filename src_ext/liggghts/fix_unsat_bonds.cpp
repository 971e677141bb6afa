/* LIGGGHTS-Unsat -- fix unsat/bonds (see fix_unsat_bonds.h) */
#include "fix_unsat_bonds.h"

#include <algorithm>
#include <cstring>
#include <limits>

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
  int bad = 0;
  MPI_Allreduce(&bad_restart_record_, &bad, 1, MPI_INT, MPI_MAX, world);
  if (bad) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "fix unsat/bonds: the wet bonds read_restart gave are not records of %d values (written by another "
             "version of LIGGGHTS-Unsat?): continue with that version's lmp_unsat, or read_data and wet again",
             unsat::kBondDoubles);
    error->all(FLERR, msg);
  }
  // one atom's bonds must fit the exchange buffer's reserve
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, 1 + max_bonds_ * unsat::kBondDoubles);
}

double FixUnsatBonds::memory_usage() {
  double bytes = store_.capacity() * sizeof(unsat::Bond);
  bytes += (off_.capacity() + n_.capacity() + cap_.capacity() + row_off_.capacity() + row_n_.capacity()) * sizeof(int);
  bytes += (row_data_.capacity() + values_.capacity() + acc_.capacity()) * sizeof(double);
  if (model_memory_) bytes += model_memory_();
  return bytes;
}

/* ---- the store ------------------------------------------------------------ */

// a new slot has no bonds and no block of its own
void FixUnsatBonds::grow_arrays(int nmax) {
  if (static_cast<int>(off_.size()) < nmax) {
    off_.resize(nmax, 0);
    n_.resize(nmax, 0);
    cap_.resize(nmax, 0);
  }
}

// j takes i's block (LIGGGHTS copies an atom into the slot of one that left,
// and permutes atoms when it sorts them); j's old block becomes a hole.  Two
// slots may share a block until the remake at the next reneighbouring, which
// follows exchange and sorting before any bond is written (Verlet::run), and
// copies each local atom's block on its own.
void FixUnsatBonds::copy_arrays(int i, int j, int) {
  off_[j] = off_[i];
  n_[j] = n_[i];
  cap_[j] = cap_[i];
}

void FixUnsatBonds::set_arrays(int i) { n_[i] = cap_[i] = 0; }

// a block of cap bonds at the end of the store; when the store's room is
// used up it is remade first (dropping its holes, with room again), so that
// it never grows by reallocation: at most its bonds, the holes and the room
int FixUnsatBonds::append_block(int cap) {
  if (store_.size() + cap > store_.capacity()) remake(cap);
  const size_t off = store_.size();
  store_.resize(off + cap);
  return static_cast<int>(off);
}

void FixUnsatBonds::insert(int i, int k, const unsat::Bond &b) {
  if (n_[i] == cap_[i]) {  // full: the block moves to the end, twice as large
    const int cap = std::max(4, 2 * n_[i]);
    const int off = append_block(cap);  // may move the store: offsets, not pointers
    std::copy(store_.begin() + off_[i], store_.begin() + off_[i] + n_[i], store_.begin() + off);
    off_[i] = off;
    cap_[i] = cap;
  }
  unsat::Bond *v = &store_[off_[i]];
  std::copy_backward(v + k, v + n_[i], v + n_[i] + 1);
  v[k] = b;
  ++n_[i];
}

void FixUnsatBonds::erase(int i, int k) {
  unsat::Bond *v = &store_[off_[i]];
  std::copy(v + k + 1, v + n_[i], v + k);
  --n_[i];
}

// each local atom's bonds copied into a new store in local order, each
// block exactly its bonds, with room for an eighth more (blocks that grow,
// atoms that arrive) besides `extra`.  No spare capacity per block: with
// about 2.5 bonds per atom one spare bond each was more than a quarter of the store
// (docs/performance.md, "Memory"); a bond added to a full block moves it
// to the end of the store at twice its size, and the few atoms that gain a
// bond between two reneighbourings pay that once.
void FixUnsatBonds::remake(int extra) {
  const int nlocal = atom->nlocal;
  size_t total = 0;
  for (int i = 0; i < nlocal; ++i) total += n_[i];
  const size_t room = total + total / 8 + 256 + extra;
  if (room > static_cast<size_t>(std::numeric_limits<int>::max()))
    error->one(FLERR, "fix unsat/bonds: more than 2^31 wet bonds on one rank");
  std::vector<unsat::Bond> fresh;
  fresh.reserve(room);
  fresh.resize(total);
  int off = 0;
  for (int i = 0; i < nlocal; ++i) {
    if (!n_[i]) {
      off_[i] = cap_[i] = 0;
      continue;
    }
    std::copy(store_.begin() + off_[i], store_.begin() + off_[i] + n_[i], fresh.begin() + off);
    off_[i] = off;
    cap_[i] = n_[i];
    off += cap_[i];
  }
  store_.swap(fresh);
  // the slots above nlocal hold no block now
  for (size_t i = nlocal; i < off_.size(); ++i) n_[i] = cap_[i] = 0;
}

int FixUnsatBonds::find(int i, int64_t t) const {
  const unsat::Bond *v = store_.data() + off_[i];
  for (int k = 0; k < n_[i]; ++k)
    if (v[k].partner == t) return k;
  return -1;
}

int FixUnsatBonds::pack_exchange(int i, double *buf) {
  const unsat::Bond *v = store_.data() + off_[i];
  buf[0] = static_cast<double>(n_[i]);
  for (int k = 0; k < n_[i]; ++k) put_bond(v[k], buf + 1 + k * unsat::kBondDoubles);
  return 1 + n_[i] * unsat::kBondDoubles;
}

// the arriving atom gets a block of its own at the end of the store
int FixUnsatBonds::unpack_exchange(int nlocal, double *buf) {
  const int n = static_cast<int>(buf[0]);
  n_[nlocal] = cap_[nlocal] = 0;
  if (n > 0) {
    off_[nlocal] = append_block(n);
    n_[nlocal] = cap_[nlocal] = n;
    unsat::Bond *v = &store_[off_[nlocal]];
    for (int k = 0; k < n; ++k) get_bond(v[k], buf + 1 + k * unsat::kBondDoubles);
  }
  return 1 + n * unsat::kBondDoubles;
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
  // a file written with another bond record (another version of this
  // code) would be read as garbage: its size per bond gives it away.  The
  // atom then gets no bonds, and init() stops the run on every rank
  // (error->all: one rank's error->one would abort before its message is
  // flushed)
  const double *r = &extra[nlocal][m];
  const int n = static_cast<int>(r[1]);
  if (n < 0 || static_cast<int>(r[0]) != 2 + n * unsat::kBondDoubles) {
    bad_restart_record_ = 1;
    n_[nlocal] = cap_[nlocal] = 0;
    return;
  }
  unpack_exchange(nlocal, &extra[nlocal][m + 1]);
}

int FixUnsatBonds::size_restart(int i) { return 2 + n_[i] * unsat::kBondDoubles; }

// the largest record over all ranks: LIGGGHTS writes rank 0's value into the
// file header, and the reader sizes every atom's slot by it
// (Modify::write_restart calls this on every rank)
int FixUnsatBonds::maxsize_restart() {
  int n = 0, nall = 0;
  for (int i = 0; i < atom->nlocal; ++i) n = std::max(n, n_[i]);
  MPI_Allreduce(&n, &nall, 1, MPI_INT, MPI_MAX, world);
  return 2 + nall * unsat::kBondDoubles;
}

/* ---- rows --------------------------------------------------------------- */

void FixUnsatBonds::begin_rows() {
  if (row_off_.size() < static_cast<size_t>(atom->nmax)) {
    row_off_.resize(atom->nmax);
    row_n_.resize(atom->nmax);
  }
  // the ghosts' rows are appended by unpack_comm.  A capacity well beyond
  // the last pass's rows (left by a wetting, or by a pass with more bonds)
  // is given back, keeping an eighth more than they took
  const size_t last = row_data_.size();
  if (row_data_.capacity() > last + last / 4 + 4096) {
    std::vector<double> fresh;
    fresh.reserve(last + last / 8 + 1024);
    row_data_.swap(fresh);
  } else {
    row_data_.clear();
  }
  std::vector<double>().swap(values_);  // an output's, of the last pass
}

int FixUnsatBonds::forward_rows(int flag) {
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  int longest[2] = {flag, 0};  // the caller's flag and the longest row, over all ranks
  for (int i = 0; i < nlocal; ++i) longest[1] = std::max(longest[1], row_n_[i]);
  for (int i = nlocal; i < nall; ++i) row_n_[i] = 0;
  MPI_Allreduce(MPI_IN_PLACE, longest, 2, MPI_INT, MPI_MAX, world);
  longest_ = longest[1];
  local_entries_ = entries();
  rows_reneighbors_ = reneighbors();
  // in chunks of kRowChunk entries per atom: the communication buffers are
  // sized by the largest message per atom, not by unsatMaxBondsPerParticle
  const int passes = std::max(1, (longest[1] + kRowChunk - 1) / kRowChunk);
  sending_values_ = false;
  for (pass_ = 0; pass_ < passes; ++pass_) comm->forward_comm_variable_fix(this);
  return longest[0];
}

// the ghosts' entries are where the last forward_rows put them (row_off_),
// which holds until the atoms are reneighboured (every rank at once)
void FixUnsatBonds::forward_values() {
  if (reneighbors() != rows_reneighbors_)
    error->all(FLERR, "fix unsat/bonds: the bonds' necks and volumes were asked for after the atoms were "
                      "reneighboured and before the next force computation (read fix unsat/water's sums at the end "
                      "of a step: thermo, fix print, or between runs)");
  if (values_.size() != local_entries_ * VALUE_COUNT)
    error->one(FLERR, "fix unsat/bonds: internal error, the local values out of step with the rows");
  values_.resize(entries() * VALUE_COUNT);
  const int passes = std::max(1, (longest_ + kRowChunk - 1) / kRowChunk);
  sending_values_ = true;
  for (pass_ = 0; pass_ < passes; ++pass_) comm->forward_comm_variable_fix(this);
  sending_values_ = false;
}

/* Pass p sends entries [p K, (p + 1) K) of each row (K = kRowChunk), the
 * first pass also the row's length; a ghost's row is reserved whole when
 * its length arrives, so a ghost sent on in a later swap of the same pass
 * has that pass's entries already. */
int FixUnsatBonds::pack_comm(int n, int *list, double *buf, int, int *) {
  int m = 0;
  const int e0 = pass_ * kRowChunk;
  if (sending_values_) {
    for (int k = 0; k < n; ++k) {
      const int i = list[k];
      const int e1 = std::min(row_n_[i], e0 + kRowChunk);
      const double *v = value(first_entry(i));
      for (int e = e0 * VALUE_COUNT; e < e1 * VALUE_COUNT; ++e) buf[m++] = v[e];
    }
    return m;
  }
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
  if (sending_values_) {
    for (int k = 0; k < n; ++k) {
      const int i = first + k;
      const int e1 = std::min(row_n_[i], e0 + kRowChunk);
      if (e1 <= e0) continue;
      std::memcpy(&values_[(first_entry(i) + e0) * VALUE_COUNT], buf + m, sizeof(double) * (e1 - e0) * VALUE_COUNT);
      m += (e1 - e0) * VALUE_COUNT;
    }
    return;
  }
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
