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
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "atom.h"
#include "error.h"
#include "fix.h"
#include "group.h"
#include "input.h"
#include "variable.h"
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

/** A keyword's value given as a number or as v_name: an equal-style
 *  variable, evaluated each time the fix uses it (for example a pressure
 *  ramp).  bind() finds the variable at init (decks may define it after
 *  the fix); now() stops the run when the variable leaves [0, inf). */
struct NumberOrVariable {
  const char *style, *keyword;  // for the messages
  double number = 0.0;          // the value when no variable is given
  std::string var;              // the variable's name without "v_", or empty
  int index = -1;               // the variable's index after bind()

  NumberOrVariable(const char *style_, const char *keyword_) : style(style_), keyword(keyword_) {}
  bool is_variable() const { return !var.empty(); }
  void bind(LAMMPS_NS::Error *error, LAMMPS_NS::Variable *variables) {
    if (var.empty()) return;
    index = variables->find(const_cast<char *>(var.c_str()));
    if (index < 0 || !variables->equalstyle(index))
      error->all(FLERR, (std::string(style) + ": keyword '" + keyword + "': '" + var + "' is not an equal-style variable").c_str());
  }
  double now(LAMMPS_NS::Error *error, LAMMPS_NS::Variable *variables) const {
    if (index < 0) return number;
    const double v = variables->compute_equal(index);
    if (!(v >= 0.0) || !std::isfinite(v))
      error->all(FLERR, (std::string(style) + ": keyword '" + keyword + "': variable '" + var + "' must stay >= 0").c_str());
    return v;
  }
};

class Args;

/** One keyword of a fix's argument list: its name and how its values are
 *  read.  read(a, iarg) reads the words after arg[iarg] (the keyword) into
 *  their member and returns how many words it used, the keyword included.
 *  A fix lists its keywords once, in a table given to Args::parse, which
 *  also names them all when a keyword is unknown. */
struct Keyword {
  const char *name;
  std::function<int(const Args &, int)> read;
};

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

  int narg() const { return narg_; }
  /** Word number i of the argument list (NULL past its end). */
  const char *at(int i) const { return i < narg_ ? arg_[i] : NULL; }

  /** Value number k (0-based) after keyword at arg[iarg], as a finite double. */
  double real(int iarg, int k, const char *expected) const {
    const int ia = iarg + 1 + k;
    if (ia >= narg_) fail(std::string("keyword '") + arg_[iarg] + "' needs " + expected);
    char *end = NULL;
    const double v = std::strtod(arg_[ia], &end);
    if (end == arg_[ia] || *end != '\0' || !std::isfinite(v)) bad(iarg, k, expected);
    return v;
  }
  /** real() that must be > 0. */
  double positive(int iarg, int k, const char *expected) const {
    const double v = real(iarg, k, expected);
    if (!(v > 0.0)) bad(iarg, k, expected);
    return v;
  }
  /** real() that must be >= 0. */
  double nonnegative(int iarg, int k, const char *expected) const {
    const double v = real(iarg, k, expected);
    if (!(v >= 0.0)) bad(iarg, k, expected);
    return v;
  }
  /** A whole number in [lo, hi]. */
  int integer(int iarg, int k, int lo, int hi, const char *expected) const {
    const double v = real(iarg, k, expected);
    if (!(v >= lo && v <= hi && v == std::floor(v))) bad(iarg, k, expected);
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

  /** The keywords a parse() met, in the order given. */
  struct Given {
    std::vector<std::string> names;
    bool has(const char *name) const {
      for (const std::string &n : names)
        if (n == name) return true;
      return false;
    }
  };

  /** Read arg[first] .. arg[narg - 1] as keywords of the table.  An unknown
   *  keyword stops the run naming every keyword the table has. */
  Given parse(int first, const std::vector<Keyword> &table) const {
    Given given;
    for (int iarg = first; iarg < narg_;) {
      const Keyword *k = NULL;
      for (const Keyword &e : table)
        if (std::strcmp(e.name, arg_[iarg]) == 0) k = &e;
      if (!k) {
        std::string m = std::string("unknown keyword '") + arg_[iarg] + "' (expected ";
        for (size_t e = 0; e < table.size(); ++e)
          m += std::string(e == 0 ? "" : e + 1 == table.size() ? " or " : ", ") + table[e].name;
        fail(m + ")");
      }
      given.names.push_back(k->name);
      iarg += k->read(*this, iarg);
    }
    return given;
  }

 private:
  [[noreturn]] void bad(int iarg, int k, const char *expected) const {
    fail(std::string("keyword '") + arg_[iarg] + "' expects " + expected + ", got '" + arg_[iarg + 1 + k] + "'");
  }

  LAMMPS_NS::Error *error_;
  const char *style_;
  int narg_;
  char **arg_;
};

/** Table entries for the common kinds of keyword: one value, read into v
 *  (each stops the run naming the keyword and `expected` when the value
 *  is missing or out of its range). */
namespace kw {
inline Keyword real(const char *name, double &v, const char *expected) {
  return {name, [&v, expected](const Args &a, int i) { v = a.real(i, 0, expected); return 2; }};
}
inline Keyword positive(const char *name, double &v, const char *expected) {
  return {name, [&v, expected](const Args &a, int i) { v = a.positive(i, 0, expected); return 2; }};
}
inline Keyword nonnegative(const char *name, double &v, const char *expected) {
  return {name, [&v, expected](const Args &a, int i) { v = a.nonnegative(i, 0, expected); return 2; }};
}
/** A value in [lo, hi) (hi excluded, for example a damping coefficient below 1). */
inline Keyword below(const char *name, double &v, double lo, double hi, const char *expected) {
  return {name, [&v, lo, hi, expected](const Args &a, int i) {
            v = a.real(i, 0, expected);
            if (!(v >= lo && v < hi)) a.fail(std::string("keyword '") + a.at(i) + "' expects " + expected + ", got '" + a.at(i + 1) + "'");
            return 2;
          }};
}
inline Keyword integer(const char *name, int &v, int lo, int hi, const char *expected) {
  return {name, [&v, lo, hi, expected](const Args &a, int i) { v = a.integer(i, 0, lo, hi, expected); return 2; }};
}
inline Keyword yesno(const char *name, bool &v) {
  return {name, [&v](const Args &a, int i) { v = a.yesno(i); return 2; }};
}
inline Keyword word(const char *name, std::string &v, const char *expected) {
  return {name, [&v, expected](const Args &a, int i) { v = a.word(i, 0, expected); return 2; }};
}
/** The ID of a group that exists. */
inline Keyword group(const char *name, std::string &v, LAMMPS_NS::Group *groups) {
  return {name, [&v, groups](const Args &a, int i) {
            v = a.word(i, 0, "a group ID");
            if (groups->find(v.c_str()) < 0) a.fail(std::string("keyword '") + a.at(i) + "': group '" + v + "' does not exist");
            return 2;
          }};
}
/** A number (> 0 when positive, else >= 0) or v_name, into v. */
inline Keyword number_or_variable(NumberOrVariable &v, bool positive, const char *expected) {
  return {v.keyword, [&v, positive, expected](const Args &a, int i) {
            const char *w = a.word(i, 0, expected);
            if (std::strncmp(w, "v_", 2) == 0) v.var = w + 2;
            else v.number = positive ? a.positive(i, 0, expected) : a.nonnegative(i, 0, expected);
            return 2;
          }};
}
}  // namespace kw

/** Declare a fix's global vector: n intensive entries, current at every
 *  step, the fix's state kept in restart files; `integrates` when the fix
 *  moves atoms (LIGGGHTS then checks it against the other integrators). */
inline void declare_global_vector(LAMMPS_NS::Fix *fix, int n, bool integrates) {
  fix->vector_flag = 1;
  fix->size_vector = n;
  fix->global_freq = 1;
  fix->extvector = 0;
  fix->restart_global = 1;
  fix->time_integrate = integrates ? 1 : 0;
}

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
  void setup_pre_neighbor() override { count(); }
  void pre_neighbor() override { count(); }
  void min_setup_pre_neighbor() override { count(); }
  void min_pre_neighbor() override { count(); }
  LAMMPS_NS::bigint reneighbors() const { return reneighbors_; }

  /** When a cache of local indices was made: the reneighbouring and the
   *  atom counts (a fix that adds atoms, as fix membrane/flexible does,
   *  changes them without a reneighbouring).  A default stamp is stale. */
  struct IndexStamp {
    LAMMPS_NS::bigint reneighbors = -1;
    int nlocal = -1, nall = -1;
  };
  /** Is the cache stamped s stale?  If so, s takes the present stamp (the
   *  caller remakes the cache). */
  bool restamp(IndexStamp &s) const {
    const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
    if (s.reneighbors == reneighbors_ && s.nlocal == nlocal && s.nall == nall) return false;
    s.reneighbors = reneighbors_;
    s.nlocal = nlocal;
    s.nall = nall;
    return true;
  }

 protected:
  /** Called at each reneighbouring, after it is counted. */
  virtual void reneighbored() {}

 private:
  void count() {
    ++reneighbors_;
    reneighbored();
  }
  LAMMPS_NS::bigint reneighbors_ = 0;
};

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_LMP_UTIL_H
