/* LIGGGHTS-Unsat -- fix unsat/bonds: the wet bonds, stored with their atoms
 *
 * Internal fix, created by cohesion model capillary/unsat (ID unsat_bonds);
 * a deck never names it.  Each wet bond (unsat::Bond: partner tag plus a
 * typed unsat::BondHistory, unsat_bond.h) lives with its owner, the atom of
 * the smaller tag, and moves with it: exchange between ranks, sorting,
 * restart files (grow_arrays / copy_arrays / pack_exchange /
 * unpack_exchange / pack_restart / unpack_restart, as LIGGGHTS' own
 * per-atom fixes do).
 *
 * Storage: one flat store of bonds, each local atom's bonds one block of it
 * (offset, count, capacity per atom), remade in local order at every
 * reneighbouring (pre_neighbor, after exchange and sorting, as LAMMPS remakes
 * its bond lists then), so that a pass reads the bonds as one stream.  An
 * atom moved in memory (copy_arrays) takes its block's offset with it; a bond
 * added to a full block moves the block to the end of the store; the holes
 * this leaves are dropped at the next remake, or earlier when the room
 * allotted at a remake is used up (the store never grows by reallocation).
 * Adding a bond may remake the store: pointers into it and Spans hold until
 * the next insert().
 *
 * Bonds therefore outlive the neighbour lists: the
 * granular pair style keeps its ordinary range, and a stretched bridge is
 * followed through its partner's ghost copy (the ghost cutoff reaches the
 * bond range; cohesion model capillary/unsat sets comm's cutghostuser).
 *
 * Two communications per pass, both driven by the cohesion model:
 *  - forward, variable size: each atom's row of owned wet bonds (partner,
 *    half-filling angles) to its ghost copies, for the bulk/meniscus
 *    classification, in chunks of kRowChunk entries per atom (as many
 *    forward communications as the longest row needs: LIGGGHTS sizes its
 *    buffers by the largest message per atom times the atoms sent, which
 *    unsatMaxBondsPerParticle entries would make tens of MB per rank);
 *    what only the outputs read of each entry (neck, volume: the water
 *    sums, the water counted once) goes the same way when an output asks
 *    for it (forward_values), not every pass;
 *  - reverse, fixed size: what the owner's bonds did to a ghost partner
 *    (capillary force, water to or from its film, pending marks) back to
 *    the partner's owner.
 * GPL-2.0-or-later, like LIGGGHTS.
 */
#ifdef FIX_CLASS
FixStyle(unsat/bonds,FixUnsatBonds)
#else

#ifndef LMP_FIX_UNSAT_BONDS_H
#define LMP_FIX_UNSAT_BONDS_H

#include <functional>
#include <vector>

#include "unsat_bond.h"
#include "unsat_lmp_util.h"

namespace LAMMPS_NS {

class FixUnsatBonds : public unsat::FixCountingReneighbors {
 public:
  /** The ID cohesion model capillary/unsat gives this fix (restart files
   *  match per-atom data by it). */
  static constexpr const char *kId = "unsat_bonds";
  /** Columns of the reverse communication (per atom). */
  enum Acc { ACC_FX = 0, ACC_FY, ACC_FZ, ACC_WATER, ACC_MARKS, ACC_COUNT };
  /** One entry of a row: an owned wet bond, as its ghost copies see it. */
  enum Row { ROW_PARTNER = 0, ROW_ALPHA_A, ROW_ALPHA_B, ROW_COUNT };
  /** What the outputs read of an entry besides (forward_values). */
  enum Value { VALUE_NECK = 0, VALUE_VOLUME, VALUE_COUNT };

  FixUnsatBonds(class LAMMPS *, int, char **);
  ~FixUnsatBonds();
  // reneighbors(): the bond graph's cache of local indices keys on it;
  // the store is remade in local order there (reneighbored)
  int setmask() { return kReneighborMask; }
  void init();
  /** Bytes of the store, the rows and the accumulators, and of what the
   *  pair style keeps per bond and per atom besides (the bond graph, the
   *  drift references, the last pass's wet bonds: set_model_memory), so
   *  that LIGGGHTS' "Memory usage per processor" counts all of the water
   *  model's memory. */
  double memory_usage();
  /** The pair style's own bytes (cohesion model capillary/unsat sets it at
   *  init and clears it when it is deleted). */
  void set_model_memory(std::function<double()> f) { model_memory_ = std::move(f); }

  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);
  int pack_restart(int, double *);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();

  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  int pack_reverse_comm(int, int, double *);
  void unpack_reverse_comm(int, int *, double *);

  /** The bonds owned by local atom i: a view of its block of the store. */
  struct Span {
    unsat::Bond *first;
    int n;
    unsat::Bond *begin() const { return first; }
    unsat::Bond *end() const { return first + n; }
    int size() const { return n; }
    unsat::Bond &operator[](int k) const { return first[k]; }
  };
  Span bonds(int i) { return Span{store_.data() + off_[i], n_[i]}; }
  /** Bond b into atom i's block at position k (0 <= k <= bonds(i).size()). */
  void insert(int i, int k, const unsat::Bond &b);
  /** Atom i's bond k out of its block (the later ones move up one). */
  void erase(int i, int k);
  /** All of atom i's bonds out. */
  void clear(int i) { n_[i] = 0; }
  /** Index of the bond of atom i with partner tag t, or -1. */
  int find(int i, int64_t t) const;
  void set_max_bonds(int m);
  int max_bonds() const { return max_bonds_; }

  /** Rows: filled for the local atoms, in order of local index, by the
   *  caller while it advances their bonds (begin_rows, then for each local
   *  atom start_row and one add_row per owned wet bond), then sent to the
   *  ghosts (forward_rows), kRowChunk entries per atom per forward
   *  communication.  row(i) points at row_size(i) entries of ROW_COUNT
   *  doubles; the local rows are entries 0, 1, ... in the order they were
   *  added.  flag: the caller's flag, returned as its maximum over all
   *  ranks (the rows' allreduce carries it). */
  void begin_rows();
  void start_row(int i) {
    row_off_[i] = static_cast<int>(row_data_.size());
    row_n_[i] = 0;
  }
  void add_row(int i, double partner, double alpha_a, double alpha_b) {
    static_assert(ROW_COUNT == 3, "add_row writes the three columns of Row");
    // push_backs, inlined (a range insert was a call to memmove per bond:
    // 4 % of a pass, measured with perf)
    row_data_.push_back(partner);
    row_data_.push_back(alpha_a);
    row_data_.push_back(alpha_b);
    ++row_n_[i];
  }
  int forward_rows(int flag);
  /** The entries' values (VALUE_COUNT each, entry by entry as in rows()):
   *  the caller fills those of the local entries (values(), resized to
   *  VALUE_COUNT per local entry, in their order), then forward_values()
   *  sends them to the ghosts' entries; collective, valid until the next
   *  begin_rows(), which gives their memory back. */
  std::vector<double> &values() { return values_; }
  void forward_values();
  const double *value(size_t entry) const { return &values_[entry * VALUE_COUNT]; }
  static constexpr int kRowChunk = 16;  // row entries per atom per forward communication
  const double *row(int i) const { return &row_data_[row_off_[i]]; }
  int row_size(int i) const { return row_n_[i]; }
  /** All rows, and where atom i's row starts in them: the layout is the
   *  same from pass to pass while no wet bond forms or ruptures anywhere
   *  and the ghosts are not rebuilt (offsets stay valid, values are new). */
  const double *rows() const { return row_data_.data(); }
  size_t entries() const { return row_data_.size() / ROW_COUNT; }  // entries in rows()
  int first_entry(int i) const { return row_off_[i] / ROW_COUNT; }  // the number of atom i's first entry

  /** Per-atom accumulators for local and ghost atoms, zeroed by clear_acc;
   *  reverse_acc() adds the ghosts' values to their owners. */
  void clear_acc();
  double *acc(int i) { return &acc_[static_cast<size_t>(i) * ACC_COUNT]; }
  void reverse_acc();

 private:
  void reneighbored() override { remake(); }
  void remake(int extra = 0);         // the store in local order, with room for extra bonds more
  int append_block(int cap);            // a new block of cap bonds at the end of the store: its offset
  std::vector<unsat::Bond> store_;      // every local atom's block, in local order after remake()
  std::vector<int> off_, n_, cap_;      // per atom slot (nmax): block offset, bonds, capacity
  int max_bonds_ = 32;
  std::vector<int> row_off_, row_n_;  // per atom (local and ghost): where its row is
  int pass_ = 0;                      // chunk of the rows the forward communication carries
  int longest_ = 0;                   // the longest row of the last forward_rows, over all ranks
  size_t local_entries_ = 0;          // entries of the local rows at the last forward_rows
  LAMMPS_NS::bigint rows_reneighbors_ = -1;  // reneighbors() at the last forward_rows
  bool sending_values_ = false;       // the forward communication carries values_, not the rows
  std::vector<double> row_data_;
  std::vector<double> values_;
  std::function<double()> model_memory_;
  std::vector<double> acc_;           // nmax x ACC_COUNT
  int bad_restart_record_ = 0;        // a restart file's bonds of another record size (init() stops the run)
};

}  // namespace LAMMPS_NS

#endif
#endif
