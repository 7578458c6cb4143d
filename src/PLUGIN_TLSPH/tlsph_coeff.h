/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the words of a pair_coeff tlsph line, read into a Material.
   Each keyword is one sub-model (elastic constants, EOS, strength, temperature, heating,
   failure, viscosity, hourglass, volume consistency) with its own reader and checks,
   registered by name in one table (tlsph_coeff.cpp); a keyword given twice in a line is
   refused, so no value is overwritten silently.
------------------------------------------------------------------------- */
#ifndef TLSPH_COEFF_H
#define TLSPH_COEFF_H

#include "tlsph_material.h"

#include <string>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace TLSPH {

// arg[first..narg) of a pair_coeff tlsph line into a checked material with its derived
// constants (Material::derive) and set = true
Material read_coeff(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg, int first);

// a flow stress table: rank 0 reads and checks the CSV file, every rank gets the table
FlowTable read_flow_table(LAMMPS_NS::LAMMPS *lmp, const std::string &path);

}    // namespace TLSPH
#endif
