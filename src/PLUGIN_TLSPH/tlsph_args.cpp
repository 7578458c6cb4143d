/* ----------------------------------------------------------------------
   TLSPH plugin: the numeric arguments of the plugin's commands (see tlsph_args.h)
------------------------------------------------------------------------- */

#include "tlsph_args.h"

#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cmath>
#include <cstdlib>

using namespace LAMMPS_NS;

double TLSPH::arg_number(LAMMPS *lmp, const std::string &style, const std::string &key,
                         const char *word)
{
  if (!word || !utils::is_double(word))
    lmp->error->all(FLERR, "{} {}: expected a number, got '{}'", style, key, word ? word : "");
  const double v = std::strtod(word, nullptr);
  if (!std::isfinite(v))
    lmp->error->all(FLERR, "{} {}: expected a finite number, got '{}'", style, key, word);
  return v;
}

bigint TLSPH::arg_integer(LAMMPS *lmp, const std::string &style, const std::string &key,
                          const char *word)
{
  if (!word || !utils::is_integer(word))
    lmp->error->all(FLERR, "{} {}: expected an integer, got '{}'", style, key, word ? word : "");
  return utils::bnumeric(FLERR, word, false, lmp);
}

void TLSPH::KeywordSet::once(const std::string &key)
{
  if (!seen.insert(key).second)
    lmp->error->all(FLERR, "{}: '{}' is given twice; give it once", style, key);
}
