/* LIGGGHTS-Unsat -- lmp_unsat: the stock LIGGGHTS 3.8 driver (src/main.cpp
 * of LIGGGHTS-PUBLIC) plus the run-time registration of the project's styles. */
#include <mpi.h>
#include <signal.h>
#include <string.h>

#include "input.h"
#include "lammps.h"
#include "signal_handling.h"

#include "unsat_register.h"

using namespace LAMMPS_NS;

int main(int argc, char **argv) {
  struct sigaction int_action, usr1_action;
  memset(&int_action, 0, sizeof(struct sigaction));
  memset(&usr1_action, 0, sizeof(struct sigaction));
  int_action.sa_handler = SignalHandler::int_handler;
  sigaction(SIGINT, &int_action, NULL);
  sigaction(SIGTERM, &int_action, NULL);
  usr1_action.sa_handler = SignalHandler::usr1_handler;
  sigaction(SIGUSR1, &usr1_action, NULL);

  MPI_Init(&argc, &argv);
  unsat::register_granular_styles();

  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  for (int k = 1; k < argc; ++k)
    if (me == 0 && (strcmp(argv[k], "-h") == 0 || strcmp(argv[k], "-help") == 0)) unsat::print_styles(stdout);

  // (the project's fix styles are added by LAMMPS::post_create, at the end
  // of this constructor and after every 'clear': src_ext/liggghts/unsat_register.cpp)
  LAMMPS *lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  lammps->input->file();
  delete lammps;

  MPI_Finalize();
  return 0;
}
