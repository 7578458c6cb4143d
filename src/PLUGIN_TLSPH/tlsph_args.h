/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the numeric arguments of the plugin's commands.
   Every number a style reads from its command line goes through these, so that a
   malformed one stops with "<style> <keyword>: expected a number, got 'abc'" (the
   style and keyword named), not with LAMMPS's generic parser message.
------------------------------------------------------------------------- */
#ifndef TLSPH_ARGS_H
#define TLSPH_ARGS_H

#include "lmptype.h"

#include <set>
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

// the keywords of one command seen so far: one given twice, whose second value would
// silently replace the first, is an error naming the style ("fix tlsph/die: 'stiffness'
// is given twice; give it once")
class KeywordSet {
 public:
  KeywordSet(LAMMPS_NS::LAMMPS *lmp, std::string style) : lmp(lmp), style(std::move(style)) {}
  void once(const std::string &key);
  bool given(const std::string &key) const { return seen.count(key) > 0; }

 private:
  LAMMPS_NS::LAMMPS *lmp;
  std::string style;
  std::set<std::string> seen;
};

}    // namespace TLSPH
#endif
