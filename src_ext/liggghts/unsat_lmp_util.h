/* LIGGGHTS-Unsat -- small LIGGGHTS-side helpers shared by the project's fixes:
 * messages for the screen and the log, a fix's list of its outputs (one
 * table per fix: name, unit, meaning), keyword parsing that stops with
 * error->all naming the keyword and what was expected, exact
 * (rank-independent) sums over MPI ranks, and a fix base that counts
 * reneighbourings (for caches of local indices).
 * GPL-2.0-or-later.
 */
#ifndef LIGGGHTS_UNSAT_LMP_UTIL_H
#define LIGGGHTS_UNSAT_LMP_UTIL_H

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "error.h"
#include "fix.h"
#include "unsat_exact_sum.h"

namespace unsat {

/** A message for the screen and the log file (rank 0 calls it; either may be NULL). */
inline void tell(FILE *screen, FILE *logfile, const char *msg) {
  if (screen) fputs(msg, screen);
  if (logfile) fputs(msg, logfile);
}

/** One entry of a fix's global vector: its name (the column name the
 * Python readers and the decks' file titles use), unit ("-" when
 * dimensionless) and meaning.  Each fix lists its entries once, in a table
 * kOutputs that fills its vector through an enum of the same order; the
 * doc page's table is checked against the printed list (tests/test_outputs.py). */
struct Output {
  const char *name, *unit, *what;
};

/** The line a fix prints at init: "fix STYLE: outputs f_ID[k], k = 1:name[unit] ...". */
inline std::string outputs_line(const char *style, const char *id, const Output *out, int n) {
  std::string m = std::string("fix ") + style + ": outputs f_" + id + "[k], k =";
  for (int c = 0; c < n; ++c) m += " " + std::to_string(c + 1) + ":" + out[c].name + "[" + out[c].unit + "]";
  return m + "\n";
}

/** Keyword reader for "fix ID group STYLE key value ..." argument lists. */
class Args {
 public:
  Args(LAMMPS_NS::Error *error, const char *style, int narg, char **arg)
      : error_(error), style_(style), narg_(narg), arg_(arg) {}

  [[noreturn]] void fail(const std::string &what) const {
    const std::string m = std::string(style_) + ": " + what;
    error_->all(FLERR, m.c_str());
    std::abort();  // not reached: error->all does not return
  }

  /** Value number k (0-based) after keyword at arg[iarg], as a finite double. */
  double real(int iarg, int k, const char *expected) const {
    const int ia = iarg + 1 + k;
    if (ia >= narg_) fail(std::string("keyword '") + arg_[iarg] + "' needs " + expected);
    char *end = NULL;
    const double v = std::strtod(arg_[ia], &end);
    if (end == arg_[ia] || *end != '\0' || !std::isfinite(v))
      fail(std::string("keyword '") + arg_[iarg] + "' expects " + expected + ", got '" + arg_[ia] + "'");
    return v;
  }
  /** real() that must be > 0. */
  double positive(int iarg, int k, const char *expected) const {
    const double v = real(iarg, k, expected);
    if (!(v > 0.0)) fail(std::string("keyword '") + arg_[iarg] + "' expects " + expected + ", got '" + arg_[iarg + 1 + k] + "'");
    return v;
  }
  /** real() that must be >= 0. */
  double nonnegative(int iarg, int k, const char *expected) const {
    const double v = real(iarg, k, expected);
    if (!(v >= 0.0)) fail(std::string("keyword '") + arg_[iarg] + "' expects " + expected + ", got '" + arg_[iarg + 1 + k] + "'");
    return v;
  }
  /** A whole number in [lo, hi]. */
  int integer(int iarg, int k, int lo, int hi, const char *expected) const {
    const double v = real(iarg, k, expected);
    if (!(v >= lo && v <= hi && v == std::floor(v)))
      fail(std::string("keyword '") + arg_[iarg] + "' expects " + expected + ", got '" + arg_[iarg + 1 + k] + "'");
    return static_cast<int>(v);
  }
  /** yes|no. */
  bool yesno(int iarg) const {
    if (iarg + 1 >= narg_ || (std::strcmp(arg_[iarg + 1], "yes") && std::strcmp(arg_[iarg + 1], "no")))
      fail(std::string("keyword '") + arg_[iarg] + "' expects 'yes' or 'no'");
    return std::strcmp(arg_[iarg + 1], "yes") == 0;
  }
  /** A word after the keyword (for example a group or file name). */
  const char *word(int iarg, int k, const char *expected) const {
    const int ia = iarg + 1 + k;
    if (ia >= narg_) fail(std::string("keyword '") + arg_[iarg] + "' needs " + expected);
    return arg_[ia];
  }

 private:
  LAMMPS_NS::Error *error_;
  const char *style_;
  int narg_;
  char **arg_;
};

/** A fix's global restart record: the byte count, then n doubles, written
 *  by rank 0 (LIGGGHTS' Fix::write_restart layout). */
inline void write_restart_doubles(FILE *fp, int me, const double *list, int n) {
  if (me != 0) return;
  const int size = n * static_cast<int>(sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), n, fp);
}

/** Sum exact accumulators over all ranks, in one collective: the result
 *  is the same on any decomposition when every term was added to an
 *  accumulator on its own (never a rank-local floating-point partial sum). */
inline void sum_exact(ExactSum *const *sums, size_t n, MPI_Comm world) {
  const int per = ExactSum::NLIMB + 1;
  std::vector<int64_t> buf(per * n), out(buf.size());
  for (size_t k = 0; k < n; ++k) {
    std::memcpy(&buf[per * k], sums[k]->limb, sizeof sums[k]->limb);
    buf[per * k + per - 1] = sums[k]->lost;
  }
  MPI_Allreduce(buf.data(), out.data(), static_cast<int>(buf.size()), MPI_INT64_T, MPI_SUM, world);
  for (size_t k = 0; k < n; ++k) {
    std::memcpy(sums[k]->limb, &out[per * k], sizeof sums[k]->limb);
    sums[k]->lost = out[per * k + per - 1];
  }
}

inline void sum_exact(std::initializer_list<ExactSum *> sums, MPI_Comm world) {
  sum_exact(sums.begin(), sums.size(), world);
}

inline void sum_exact(std::vector<ExactSum> &sums, MPI_Comm world) {
  std::vector<ExactSum *> p(sums.size());
  for (size_t k = 0; k < sums.size(); ++k) p[k] = &sums[k];
  sum_exact(p.data(), p.size(), world);
}

/** A fix that counts reneighbourings.  Local and ghost indices change only
 *  when LIGGGHTS exchanges, sorts and re-images the atoms and rebuilds
 *  their ghosts, which it does right before each neighbour build: at every
 *  run's setup and when the lists are rebuilt during a run (dynamics and
 *  minimisation).  Neighbor::ncalls does not count them: the setup resets
 *  it to 0.  A cache of local indices made at reneighbors() == n is valid
 *  while the count is n.  A derived fix ORs kReneighborMask into setmask(). */
class FixCountingReneighbors : public LAMMPS_NS::Fix {
 public:
  FixCountingReneighbors(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) : LAMMPS_NS::Fix(lmp, narg, arg) {}
  static constexpr int kReneighborMask = LAMMPS_NS::FixConst::PRE_NEIGHBOR | LAMMPS_NS::FixConst::MIN_PRE_NEIGHBOR;
  void setup_pre_neighbor() override { ++reneighbors_; }
  void pre_neighbor() override { ++reneighbors_; }
  void min_setup_pre_neighbor() override { ++reneighbors_; }
  void min_pre_neighbor() override { ++reneighbors_; }
  LAMMPS_NS::bigint reneighbors() const { return reneighbors_; }

 private:
  LAMMPS_NS::bigint reneighbors_ = 0;
};

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_LMP_UTIL_H
