/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the numeric arguments of the plugin's commands.
   Every number a style reads from its command line goes through these, so that a
   malformed one stops with "<style> <keyword>: expected a number, got 'abc'" (the
   style and keyword named), not with LAMMPS's generic parser message.
------------------------------------------------------------------------- */
#ifndef TLSPH_ARGS_H
#define TLSPH_ARGS_H

#include "lmptype.h"

#include <string>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace TLSPH {

// a floating-point argument: style e.g. "fix tlsph/die", key e.g. "stiffness"
double arg_number(LAMMPS_NS::LAMMPS *lmp, const std::string &style, const std::string &key,
                  const char *word);
// an integer argument
LAMMPS_NS::bigint arg_integer(LAMMPS_NS::LAMMPS *lmp, const std::string &style,
                              const std::string &key, const char *word);

}    // namespace TLSPH
#endif
