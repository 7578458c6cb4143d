/* ----------------------------------------------------------------------
   TLSPH plugin: the coefficients of the EOS models (tlsph_eos.h) and their checks.
------------------------------------------------------------------------- */

#include "tlsph_coeff.h"
#include "tlsph_eos.h"

namespace TLSPH {

// eos polynomial c0 c1 c2 c3: c1 is the bulk modulus at J = 1 (the wave speed's), so > 0
void EOSPolynomial::read(CoeffWords &w)
{
  c0 = w.number("eos polynomial c0");
  c1 = w.number("eos polynomial c1");
  c2 = w.number("eos polynomial c2");
  c3 = w.number("eos polynomial c3");
  w.require(c1 > 0.0, "eos polynomial c1 (the bulk modulus at J = 1) must be > 0", c1);
}

// eos shock c0 s Gamma: the Hugoniot's sound speed c0 > 0 (it sets the wave speed), slope
// s >= 0, Grueneisen parameter Gamma >= 0
void EOSShock::read(CoeffWords &w)
{
  c0 = w.number("eos shock c0");
  s = w.number("eos shock s");
  gamma = w.number("eos shock Gamma");
  w.require(c0 > 0.0, "eos shock c0 must be > 0", c0);
  w.require(s >= 0.0, "eos shock s must be >= 0", s);
  w.require(gamma >= 0.0, "eos shock Gamma must be >= 0", gamma);
}

}    // namespace TLSPH
