/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the words of a pair_coeff tlsph line, read into a Material.
   Each keyword is one sub-model (elastic constants, EOS, strength, temperature, heating,
   failure, viscosity, hourglass, volume consistency) with its own reader and checks,
   registered by name in one table (tlsph_coeff.cpp); a keyword given twice in a line is
   refused, so no value is overwritten silently.
------------------------------------------------------------------------- */
#ifndef TLSPH_COEFF_H
#define TLSPH_COEFF_H

#include "tlsph_args.h"
#include "tlsph_material.h"

#include <string>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace TLSPH {

// the words of one pair_coeff line, read from left to right by the keywords' readers and
// the sub-models' read() (tlsph_eos.cpp, tlsph_strength.cpp)
class CoeffWords {
 public:
  CoeffWords(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg, int first);
  LAMMPS_NS::LAMMPS *lmp;
  int narg;
  char **arg;
  int k;           // the next word
  KeywordSet seen;    // keywords (and failure kinds) given so far

  bool left(int n) const { return k + n <= narg; }
  // the next word; what names it in the messages ("strength j2 H")
  const char *word(const char *what);
  // the next word as a number
  double number(const char *what);
  // an optional flag word after a keyword's values
  bool flag(const char *name);
  // stop with "Pair tlsph <what>, got <value>" unless ok ("johnson_cook n must be > 0")
  void require(bool ok, const std::string &what, double value);
  [[noreturn]] void fail(const std::string &message);
};

// arg[first..narg) of a pair_coeff tlsph line into a checked material with its derived
// constants (Material::derive) and set = true
Material read_coeff(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg, int first);

// a flow stress table: rank 0 reads and checks the CSV file, every rank gets the table
FlowTable read_flow_table(LAMMPS_NS::LAMMPS *lmp, const std::string &path);

}    // namespace TLSPH
#endif
