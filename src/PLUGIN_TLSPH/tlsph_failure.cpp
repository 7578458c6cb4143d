/* ----------------------------------------------------------------------
   TLSPH plugin: the coefficients of the failure kinds (tlsph_failure.h) and their checks.
------------------------------------------------------------------------- */

#include "tlsph_coeff.h"
#include "tlsph_failure.h"

namespace TLSPH {

static double positive(CoeffWords &w, const char *what)
{
  const double v = w.number(what);
  w.require(v > 0.0, std::string(what) + " must be > 0", v);
  return v;
}

void FailurePlasticStrain::read(CoeffWords &w) { e = positive(w, "failure plastic_strain"); }

void FailurePrincipalStress::read(CoeffWords &w) { s = positive(w, "failure principal_stress"); }

void FailurePrincipalStrain::read(CoeffWords &w) { e = positive(w, "failure principal_strain"); }

void FailureStretch::read(CoeffWords &w) { s = positive(w, "failure stretch"); }

// D1 + D2 is the failure strain at zero triaxiality (before the rate factor)
void FailureJohnsonCook::read(CoeffWords &w)
{
  D1 = w.number("failure johnson_cook D1");
  D2 = w.number("failure johnson_cook D2");
  D3 = w.number("failure johnson_cook D3");
  D4 = w.number("failure johnson_cook D4");
  epsdot0 = w.number("failure johnson_cook epsdot0");
  w.require(D1 + D2 > 0.0, "failure johnson_cook D1 + D2 (the failure strain at zero triaxiality) must be > 0", D1 + D2);
  w.require(D4 >= 0.0, "failure johnson_cook D4 must be >= 0", D4);
  w.require(epsdot0 > 0.0, "failure johnson_cook epsdot0 must be > 0", epsdot0);
}

}    // namespace TLSPH
