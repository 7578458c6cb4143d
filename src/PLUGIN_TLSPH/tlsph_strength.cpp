/* ----------------------------------------------------------------------
   TLSPH plugin: the coefficients of the strength models (tlsph_strength.h) and their
   checks.
------------------------------------------------------------------------- */

#include "tlsph_coeff.h"
#include "tlsph_strength.h"

namespace TLSPH {

void StrengthJ2::read(CoeffWords &w)
{
  sigma_y = w.number("strength j2 sigma_y");
  H = w.number("strength j2 H");
  w.require(sigma_y > 0.0, "strength j2 sigma_y must be > 0", sigma_y);
  w.require(H >= 0.0, "strength j2 H must be >= 0", H);
}

// A > 0 and B >= 0 keep the flow stress positive and growing with strain, n > 0 and m > 0
// keep it finite at eps = 0 and T = T0
void StrengthJohnsonCook::read(CoeffWords &w)
{
  A = w.number("johnson_cook A");
  B = w.number("johnson_cook B");
  n = w.number("johnson_cook n");
  C = w.number("johnson_cook C");
  epsdot0 = w.number("johnson_cook epsdot0");
  T0 = w.number("johnson_cook T0");
  Tmelt = w.number("johnson_cook Tmelt");
  m = w.number("johnson_cook m");
  w.require(A > 0.0, "johnson_cook A must be > 0", A);
  w.require(B >= 0.0, "johnson_cook B must be >= 0", B);
  w.require(n > 0.0, "johnson_cook n must be > 0", n);
  w.require(C >= 0.0, "johnson_cook C must be >= 0", C);
  w.require(epsdot0 > 0.0, "johnson_cook epsdot0 must be > 0", epsdot0);
  w.require(Tmelt > T0, "johnson_cook Tmelt must be > T0", Tmelt);
  w.require(m > 0.0, "johnson_cook m must be > 0", m);
}

void StrengthTable::read(CoeffWords &w)
{
  if (!w.left(1)) w.fail("strength table: missing file name");
  file = w.word("strength table");
  table = std::make_shared<const FlowTable>(read_flow_table(w.lmp, file));
}

}    // namespace TLSPH
