/* LIGGGHTS-Unsat -- run-time registration of the project's styles with
 * Debian's prebuilt libliggghts.so (see unsat_register.cpp). */
#ifndef LIGGGHTS_UNSAT_REGISTER_H
#define LIGGGHTS_UNSAT_REGISTER_H

#include <cstdio>

namespace LAMMPS_NS { class LAMMPS; }

namespace unsat {
/** Adds cohesion model capillary/unsat and its granular pair/wall variants
 *  to the process-wide factories.  Call once, before creating LAMMPS. */
void register_granular_styles();
/** Adds the project's fix styles to one LAMMPS instance's style map. */
void register_fix_styles(LAMMPS_NS::LAMMPS *lmp);
/** Prints the project's styles (for -h). */
void print_styles(FILE *out);
}  // namespace unsat

#endif
