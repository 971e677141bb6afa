/* LIGGGHTS-Unsat -- fix unsat/bridge_table (see fix_unsat_bridge_table.h). */
#include "fix_unsat_bridge_table.h"

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "comm.h"
#include "error.h"
#include "unsat_lmp_util.h"

using namespace LAMMPS_NS;

FixUnsatBridgeTable::FixUnsatBridgeTable(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  const unsat::Args a(error, "fix unsat/bridge_table", narg, arg);
  if (narg != 4) a.fail("expected 'fix ID all unsat/bridge_table FILE' (a table of unsatpost bridge-table)");
  // rank 0 reads first, so that a bad file gives one message; the others read once it is known good
  std::string problem;
  if (comm->me == 0) {
    try {
      table_ = unsat::BridgeTable::read(arg[3]);
    } catch (const std::runtime_error &e) {
      problem = e.what();
    }
  }
  int n = static_cast<int>(problem.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  problem.resize(n);
  MPI_Bcast(&problem[0], n, MPI_CHAR, 0, world);
  if (n > 0) a.fail(problem);
  if (comm->me != 0) table_ = unsat::BridgeTable::read(arg[3]);
  if (comm->me == 0) {
    char m[512];
    snprintf(m, sizeof m, "fix unsat/bridge_table: %s: theta %g..%g deg, R2/R1 %g..%g, V/R2^3 %g..%g\n", arg[3],
             unsat::rad2deg(table_.theta_axis().lo), unsat::rad2deg(table_.theta_axis().hi),
             table_.q_lo(), table_.q_hi(), std::exp(table_.lnv_axis().lo), std::exp(table_.lnv_axis().hi));
    unsat::tell(screen, logfile, m);
  }
}
