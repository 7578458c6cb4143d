/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/history
   The named quantities of fix tlsph/state, their columns in the order given: the names
   stay what they are when a sub-model appends a history of its own.
------------------------------------------------------------------------- */

#include "compute_tlsph_history.h"

#include "error.h"
#include "fix_tlsph_state.h"

#include <cstring>

using namespace LAMMPS_NS;

namespace {
using Named = FixTLSPHState::Named;

const Named *find_named(const char *word)
{
  for (const Named &n : FixTLSPHState::NAMED)
    if (strcmp(n.name, word) == 0) return &n;
  return nullptr;
}

// the number of output columns (unknown names count 0: the base class names them)
int width(int narg, char **arg)
{
  int w = 0;
  for (int iarg = 3; iarg < narg; iarg++)
    if (const Named *n = find_named(arg[iarg])) w += n->width;
  return w;
}

std::vector<const char *> names()
{
  std::vector<const char *> list;
  for (const Named &n : FixTLSPHState::NAMED) list.push_back(n.name);
  return list;
}
}    // namespace

ComputeTLSPHHistory::ComputeTLSPHHistory(LAMMPS *lmp, int narg, char **arg) :
    ComputeTLSPHAtom(lmp, narg, arg, width(narg, arg), names())
{
  if (narg < 4)
    error->all(FLERR, "Compute tlsph/history needs at least one name of a history quantity");
  for (int iarg = 3; iarg < narg; iarg++) {
    const Named *n = find_named(arg[iarg]);
    for (int k = 0; k < n->width; k++) cols.push_back(n->first + k);
  }
}

void ComputeTLSPHHistory::fill(int i, double *row)
{
  const double *h = state->state[i];
  for (size_t k = 0; k < cols.size(); k++) row[k] = h[cols[k]];
}
