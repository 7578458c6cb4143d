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

}    // namespace TLSPH
