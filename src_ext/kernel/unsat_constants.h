/* LIGGGHTS-Unsat -- the project's mathematical constants (one copy each). */
#ifndef LIGGGHTS_UNSAT_CONSTANTS_H
#define LIGGGHTS_UNSAT_CONSTANTS_H

namespace unsat {

constexpr double kPi = 3.14159265358979323846;

}  // namespace unsat

#endif
