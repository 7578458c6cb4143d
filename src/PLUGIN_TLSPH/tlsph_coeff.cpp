/* ----------------------------------------------------------------------
   TLSPH plugin: the words of a pair_coeff tlsph line, read into a Material (see
   tlsph_coeff.h). A keyword is one reader below and one line in its table; the EOS and
   strength keywords choose a model of their family (tlsph_submodel.h), which reads its
   own coefficients (tlsph_eos.cpp, tlsph_strength.cpp).
------------------------------------------------------------------------- */

#include "tlsph_coeff.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include "tlsph_args.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

namespace TLSPH {

CoeffWords::CoeffWords(LAMMPS *lmp, int narg, char **arg, int first) :
    lmp(lmp), narg(narg), arg(arg), k(first), seen(lmp, "Pair tlsph pair_coeff")
{
}

const char *CoeffWords::word(const char *what)
{
  if (k >= narg) fail(fmt::format("pair_coeff: missing value for {}", what));
  return arg[k++];
}

double CoeffWords::number(const char *what)
{
  return arg_number(lmp, "pair_coeff tlsph", what, word(what));
}

bool CoeffWords::flag(const char *name)
{
  if (k >= narg || strcmp(arg[k], name) != 0) return false;
  k++;
  return true;
}

void CoeffWords::require(bool ok, const std::string &what, double value)
{
  if (!ok) fail(fmt::format("{}, got {}", what, value));
}

void CoeffWords::fail(const std::string &message)
{
  lmp->error->all(FLERR, "Pair tlsph {}", message);
}

namespace {

using Words = CoeffWords;

struct Reader {
  const char *name;
  void (*read)(Words &, Material &);
};

template <size_t N> std::string names(const Reader (&table)[N])
{
  std::vector<std::string> v;
  for (const Reader &r : table) v.emplace_back(r.name);
  return or_list(v);
}

// the model word of a sub-model family (eos log|linear|polynomial), then its read()
template <class Family> void choose_model(Words &w, Family &family, const char *what)
{
  const std::string kind = w.word(what);
  if (!family.choose(kind, [&](auto &model) { model.read(w); }))
    w.fail(fmt::format("{} '{}' unknown; expected {}", what, kind, Family::names()));
}

// ---- elastic constants (Table 1) and the kernel's support over the spacing

void read_rho0(Words &w, Material &m)
{
  m.rho0 = w.number("rho0");
  w.require(m.rho0 > 0.0, "rho0 must be > 0", m.rho0);
}

void read_E(Words &w, Material &m)
{
  m.E = w.number("E");
  w.require(m.E > 0.0, "E must be > 0", m.E);
}

void read_nu(Words &w, Material &m)
{
  m.nu = w.number("nu");
  w.require(m.nu > -1.0 && m.nu < 0.5, "nu must be in (-1, 0.5)", m.nu);
}

void read_skr(Words &w, Material &m)
{
  m.skr = w.number("skr");
  w.require(m.skr > 1.0, "skr must be > 1", m.skr);
}

// ---- temperature and plastic heating

void read_temperature(Words &w, Material &m)
{
  m.T_init = w.number("temperature");
  m.T_given = true;
}

// ---- failure: the kinds of tlsph_failure.h, each kind once, several together

void read_failure(Words &w, Material &m)
{
  if (!w.left(2)) w.fail("failure needs a kind and a value");
  const std::string kind = w.word("failure");
  w.seen.once("failure " + kind);
  if (!m.failure.choose(kind, [&](auto &model) { model.read(w); }))
    w.fail(fmt::format("failure '{}' unknown; expected {}", kind, Failure::names()));
}

// ---- numerical effects: artificial viscosity (Eq. 13-14), hourglass control (Eq. 16-18),
// the volume-consistency penalty

void read_viscosity(Words &w, Material &m)
{
  m.q1 = w.number("viscosity q1");
  m.q2 = w.number("viscosity q2");
  if (m.q1 < 0.0 || m.q2 < 0.0) w.fail("viscosity q1 and q2 must be >= 0");
  m.visc_switch = w.flag("switch");
}

void read_hourglass(Words &w, Material &m)
{
  m.Hg = w.number("hourglass Hg");
  w.require(m.Hg >= 0.0, "hourglass Hg must be >= 0", m.Hg);
  m.hg_elastic = w.flag("elastic");
}

void read_consistency(Words &w, Material &m)
{
  m.consistency = w.number("consistency kc");
  w.require(m.consistency >= 0.0, "consistency kc must be >= 0", m.consistency);
}

// the keywords of pair_coeff tlsph, in the order the doc page lists them
const Reader KEYWORDS[] = {
    {"rho0", read_rho0},
    {"E", read_E},
    {"nu", read_nu},
    {"skr", read_skr},
    {"eos", [](Words &w, Material &m) { choose_model(w, m.eos, "eos"); }},
    {"strength", [](Words &w, Material &m) { choose_model(w, m.strength, "strength"); }},
    {"temperature", read_temperature},
    {"heating", [](Words &w, Material &m) { m.heating.read(w); }},
    {"failure", read_failure},
    {"viscosity", read_viscosity},
    {"hourglass", read_hourglass},
    {"consistency", read_consistency},
};

// the defaults and checks that need more than one sub-model
void check_together(Words &w, Material &m)
{
  if (!w.seen.given("rho0") || !w.seen.given("E") || !w.seen.given("nu"))
    w.fail("pair_coeff needs rho0, E and nu");
  if (!m.T_given) m.T_init = m.strength.visit([](const auto &s) { return s.initial_temperature(); });
  if (m.strength.is<StrengthTable>()) {
    const StrengthTable &t = m.strength.get<StrengthTable>();
    if (!m.T_given && t.table->size(FlowTable::TEMPERATURE) > 1)
      w.fail(fmt::format("strength table '{}': the table's flow stress depends on temperature "
                         "({:.6g} to {:.6g}); give the initial temperature with temperature T",
                         t.file, t.table->lowest(FlowTable::TEMPERATURE),
                         t.table->highest(FlowTable::TEMPERATURE)));
  }
  if (m.heating.on() && m.strength.is<StrengthElastic>())
    w.fail("heating needs a plastic strength model (j2, johnson_cook or table)");
}

}    // namespace

void Heating::read(CoeffWords &w)
{
  beta = w.number("heating beta");
  cp = w.number("heating cp");
  w.require(beta >= 0.0 && beta <= 1.0, "heating beta must be in [0, 1]", beta);
  w.require(cp > 0.0, "heating cp must be > 0", cp);
}

Material read_coeff(LAMMPS *lmp, int narg, char **arg, int first)
{
  Words w(lmp, narg, arg, first);
  Material m;
  while (w.k < narg) {
    const std::string key = arg[w.k++];
    const Reader *r = nullptr;
    for (const Reader &c : KEYWORDS)
      if (key == c.name) r = &c;
    if (!r)
      lmp->error->all(FLERR, "Unknown pair_coeff tlsph keyword '{}'; expected {}", key,
                      names(KEYWORDS));
    if (key != "failure") w.seen.once(key);    // failure: once per kind
    r->read(w, m);
  }
  check_together(w, m);
  m.derive();
  m.set = true;
  return m;
}

FlowTable read_flow_table(LAMMPS *lmp, const std::string &path)
{
  std::string msg;
  std::vector<double> flat;
  if (lmp->comm->me == 0) {
    try {
      flat = FlowTable::read_csv(path).pack();
    } catch (std::exception &e) {
      msg = e.what();
    }
  }
  int len[2] = {(int) msg.size(), (int) flat.size()};
  MPI_Bcast(len, 2, MPI_INT, 0, lmp->world);
  if (len[0] > 0) {
    msg.resize(len[0]);
    MPI_Bcast(&msg[0], len[0], MPI_CHAR, 0, lmp->world);
    lmp->error->all(FLERR, "Pair tlsph strength table: {}", msg);
  }
  flat.resize(len[1]);
  MPI_Bcast(flat.data(), len[1], MPI_DOUBLE, 0, lmp->world);
  FlowTable t = FlowTable::unpack(flat.data(), flat.size());
  if (lmp->comm->me == 0)
    utils::logmesg(lmp,
                   "pair tlsph: flow stress table '{}': {} strains ({:.6g} to {:.6g}), {} "
                   "strain rates ({:.6g} to {:.6g}), {} temperatures ({:.6g} to {:.6g})\n",
                   path, t.size(FlowTable::STRAIN), t.lowest(FlowTable::STRAIN),
                   t.highest(FlowTable::STRAIN), t.size(FlowTable::RATE),
                   std::exp(t.lowest(FlowTable::RATE)), std::exp(t.highest(FlowTable::RATE)),
                   t.size(FlowTable::TEMPERATURE), t.lowest(FlowTable::TEMPERATURE),
                   t.highest(FlowTable::TEMPERATURE));
  return t;
}

}    // namespace TLSPH
