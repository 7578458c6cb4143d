/* ----------------------------------------------------------------------
   TLSPH plugin: common base of the per-atom TLSPH computes
------------------------------------------------------------------------- */

#include "compute_tlsph_atom.h"

#include "atom.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "force.h"
#include "memory.h"
#include "pair_tlsph.h"
#include "update.h"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;

ComputeTLSPHAtom::ComputeTLSPHAtom(LAMMPS *lmp, int narg, char **arg, int ncols,
                                   const std::vector<const char *> &keywords) :
    Compute(lmp, narg, arg), pair(nullptr), state(nullptr), nmax(0), out(nullptr),
    outvec(nullptr)
{
  for (int iarg = 3; iarg < narg; iarg++) {
    bool ok = false;
    std::string list;
    for (const char *k : keywords) {
      ok = ok || strcmp(arg[iarg], k) == 0;
      list += std::string(list.empty() ? "" : ", ") + k;
    }
    if (!ok)
      error->all(FLERR, "Compute {} keyword '{}' unknown; expected {}", style, arg[iarg],
                 list.empty() ? "no keywords" : list);
    if (has(arg[iarg])) error->all(FLERR, "Compute {}: '{}' is given twice", style, arg[iarg]);
    given.emplace_back(arg[iarg]);
  }
  peratom_flag = 1;
  size_peratom_cols = ncols == 1 ? 0 : ncols;
}

ComputeTLSPHAtom::~ComputeTLSPHAtom()
{
  memory->destroy(out);
  memory->destroy(outvec);
}

void ComputeTLSPHAtom::init()
{
  pair = PairTLSPH::find(lmp, fmt::format("Compute {}", style).c_str());
}

void ComputeTLSPHAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  state = pair->state;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    if (size_peratom_cols) {
      memory->destroy(out);
      memory->create(out, nmax, size_peratom_cols, "tlsph/atom:out");
      array_atom = out;
    } else {
      memory->destroy(outvec);
      memory->create(outvec, nmax, "tlsph/atom:out");
      vector_atom = outvec;
    }
  }
  const int ncols = size_peratom_cols ? size_peratom_cols : 1;
  // from the positions and history now (the end of the step, after any reset); a particle
  // without active partners (every bond broken) has no F: zeros, unless the compute says
  // it reads no field
  const bool have = state && state->built;
  for (int i = 0; i < atom->nlocal; i++) {
    double *row = size_peratom_cols ? out[i] : &outvec[i];
    for (int k = 0; k < ncols; k++) row[k] = 0.0;
    if (have && (atom->mask[i] & groupbit) && state->ntags(i) > 0 &&
        (state->npartner[i] > 0 || !reads_fields()))
      fill(i, row);
  }
}

bool ComputeTLSPHAtom::has(const char *keyword) const
{
  return std::find(given.begin(), given.end(), keyword) != given.end();
}

TLSPH::Mat3 ComputeTLSPHAtom::defgrad(int i) const
{
  TLSPH::Mat3 F;
  pair->deformation(i, F);
  if (!has("total")) return F;
  return F * TLSPH::mat_from9(&state->state[i][FixTLSPHState::FTOT]);
}

double ComputeTLSPHAtom::memory_usage()
{
  return (double) nmax * (size_peratom_cols ? size_peratom_cols : 1) * sizeof(double);
}
