/* ----------------------------------------------------------------------
   TLSPH plugin: the words of a pair_coeff tlsph line, read into a Material (see
   tlsph_coeff.h). A new sub-model is one reader below and one line in its table.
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
namespace {

// the words of one line, read from left to right
struct Words {
  LAMMPS *lmp;
  int narg;
  char **arg;
  int k;
  KeywordSet seen;               // keywords (and failure kinds) given so far
  std::string table_file;        // strength table's file, for the checks across sub-models

  Error *error() const { return lmp->error; }
  bool left(int n) const { return k + n <= narg; }
  // the next word as a number; what names it in the messages ("strength j2 H")
  const char *word(const char *what)
  {
    if (k >= narg) error()->all(FLERR, "Pair tlsph: missing value for {}", what);
    return arg[k++];
  }
  double number(const char *what) { return arg_number(lmp, "pair_coeff tlsph", what, word(what)); }
  // an optional flag word after a keyword's values
  bool flag(const char *name)
  {
    if (k >= narg || strcmp(arg[k], name) != 0) return false;
    k++;
    return true;
  }
};

struct Reader {
  const char *name;
  void (*read)(Words &, Material &);
};

template <size_t N> std::string names(const Reader (&table)[N])
{
  std::string s;
  for (size_t i = 0; i < N; i++) s += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  return s;
}

// the kind word of a keyword with several models (eos log|linear), then that model's reader
template <size_t N>
void choose(Words &w, Material &m, const char *what, const Reader (&table)[N], bool once_per_kind)
{
  const std::string kind = w.word(what);
  for (const Reader &r : table)
    if (kind == r.name) {
      if (once_per_kind) w.seen.once(std::string(what) + " " + kind);
      r.read(w, m);
      return;
    }
  w.error()->all(FLERR, "Pair tlsph {} '{}' unknown; expected {}", what, kind, names(table));
}

// ---- elastic constants (Table 1) and the kernel's support over the spacing

void read_rho0(Words &w, Material &m)
{
  m.rho0 = w.number("rho0");
  if (m.rho0 <= 0.0) w.error()->all(FLERR, "Pair tlsph rho0 must be > 0, got {}", m.rho0);
}

void read_E(Words &w, Material &m)
{
  m.E = w.number("E");
  if (m.E <= 0.0) w.error()->all(FLERR, "Pair tlsph E must be > 0, got {}", m.E);
}

void read_nu(Words &w, Material &m)
{
  m.nu = w.number("nu");
  if (m.nu <= -1.0 || m.nu >= 0.5)
    w.error()->all(FLERR, "Pair tlsph nu must be in (-1, 0.5), got {}", m.nu);
}

void read_skr(Words &w, Material &m)
{
  m.skr = w.number("skr");
  if (m.skr <= 1.0) w.error()->all(FLERR, "Pair tlsph skr must be > 1, got {}", m.skr);
}

// ---- EOS: pressure from the total volume ratio J

const Reader EOS_MODELS[] = {
    {"log", [](Words &, Material &m) { m.eos = EOSKind::LOG; }},
    {"linear", [](Words &, Material &m) { m.eos = EOSKind::LINEAR; }},
};

// ---- strength: the flow stress the radial return (Eq. 21-25) returns to

void read_j2(Words &w, Material &m)
{
  m.strength = StrengthKind::J2;
  m.sigma_y = w.number("strength j2 sigma_y");
  m.H = w.number("strength j2 H");
  if (m.sigma_y <= 0.0) w.error()->all(FLERR, "Pair tlsph strength j2 sigma_y must be > 0");
  if (m.H < 0.0) w.error()->all(FLERR, "Pair tlsph strength j2 H must be >= 0");
}

// (A + B eps^n)(1 + C ln(epsdot/epsdot0))(1 - T*^m): A > 0 and B >= 0 keep the flow stress
// positive and growing with strain, n > 0 and m > 0 keep it finite at eps = 0 and T = T0
void read_johnson_cook(Words &w, Material &m)
{
  m.strength = StrengthKind::JOHNSON_COOK;
  m.jc_A = w.number("johnson_cook A");
  m.jc_B = w.number("johnson_cook B");
  m.jc_n = w.number("johnson_cook n");
  m.jc_C = w.number("johnson_cook C");
  m.jc_epsdot0 = w.number("johnson_cook epsdot0");
  m.jc_T0 = w.number("johnson_cook T0");
  m.jc_Tmelt = w.number("johnson_cook Tmelt");
  m.jc_m = w.number("johnson_cook m");
  auto check = [&](bool ok, const char *what, double v) {
    if (!ok) w.error()->all(FLERR, "Pair tlsph johnson_cook {}, got {}", what, v);
  };
  check(m.jc_A > 0.0, "A must be > 0", m.jc_A);
  check(m.jc_B >= 0.0, "B must be >= 0", m.jc_B);
  check(m.jc_n > 0.0, "n must be > 0", m.jc_n);
  check(m.jc_C >= 0.0, "C must be >= 0", m.jc_C);
  check(m.jc_epsdot0 > 0.0, "epsdot0 must be > 0", m.jc_epsdot0);
  check(m.jc_Tmelt > m.jc_T0, "Tmelt must be > T0", m.jc_Tmelt);
  check(m.jc_m > 0.0, "m must be > 0", m.jc_m);
}

void read_table(Words &w, Material &m)
{
  if (!w.left(1)) w.error()->all(FLERR, "Pair tlsph: missing file name for strength table");
  m.strength = StrengthKind::TABLE;
  w.table_file = w.word("strength table");
  m.table = std::make_shared<const FlowTable>(read_flow_table(w.lmp, w.table_file));
}

const Reader STRENGTH_MODELS[] = {
    {"elastic", [](Words &, Material &m) { m.strength = StrengthKind::ELASTIC; }},
    {"j2", read_j2},
    {"johnson_cook", read_johnson_cook},
    {"table", read_table},
};

// ---- temperature and plastic heating

void read_temperature(Words &w, Material &m)
{
  m.T_init = w.number("temperature");
  m.T_given = true;
}

void read_heating(Words &w, Material &m)
{
  m.heat_beta = w.number("heating beta");
  m.heat_cp = w.number("heating cp");
  if (m.heat_beta < 0.0 || m.heat_beta > 1.0)
    w.error()->all(FLERR, "Pair tlsph heating beta must be in [0, 1], got {}", m.heat_beta);
  if (m.heat_cp <= 0.0) w.error()->all(FLERR, "Pair tlsph heating cp must be > 0, got {}", m.heat_cp);
}

// ---- failure: a bond breaks at a plastic strain or a stretch (each kind once)

double failure_value(Words &w, const char *what)
{
  const double v = w.number(what);
  if (v <= 0.0) w.error()->all(FLERR, "Pair tlsph {} must be > 0, got {}", what, v);
  return v;
}

const Reader FAILURE_MODELS[] = {
    {"plastic_strain",
     [](Words &w, Material &m) { m.fail_plastic = failure_value(w, "failure plastic_strain"); }},
    {"stretch", [](Words &w, Material &m) { m.fail_stretch = failure_value(w, "failure stretch"); }},
};

void read_failure(Words &w, Material &m)
{
  if (!w.left(2)) w.error()->all(FLERR, "Pair tlsph failure needs a kind and a value");
  choose(w, m, "failure", FAILURE_MODELS, true);
}

// ---- numerical effects: artificial viscosity (Eq. 13-14), hourglass control (Eq. 16-18),
// the volume-consistency penalty

void read_viscosity(Words &w, Material &m)
{
  m.q1 = w.number("viscosity q1");
  m.q2 = w.number("viscosity q2");
  if (m.q1 < 0.0 || m.q2 < 0.0) w.error()->all(FLERR, "Pair tlsph viscosity q1 and q2 must be >= 0");
  m.visc_switch = w.flag("switch");
}

void read_hourglass(Words &w, Material &m)
{
  m.Hg = w.number("hourglass Hg");
  if (m.Hg < 0.0) w.error()->all(FLERR, "Pair tlsph hourglass Hg must be >= 0, got {}", m.Hg);
  m.hg_elastic = w.flag("elastic");
}

void read_consistency(Words &w, Material &m)
{
  m.consistency = w.number("consistency kc");
  if (m.consistency < 0.0)
    w.error()->all(FLERR, "Pair tlsph consistency kc must be >= 0, got {}", m.consistency);
}

// the keywords of pair_coeff tlsph, in the order the doc page lists them
const Reader KEYWORDS[] = {
    {"rho0", read_rho0},
    {"E", read_E},
    {"nu", read_nu},
    {"skr", read_skr},
    {"eos", [](Words &w, Material &m) { choose(w, m, "eos", EOS_MODELS, false); }},
    {"strength", [](Words &w, Material &m) { choose(w, m, "strength", STRENGTH_MODELS, false); }},
    {"temperature", read_temperature},
    {"heating", read_heating},
    {"failure", read_failure},
    {"viscosity", read_viscosity},
    {"hourglass", read_hourglass},
    {"consistency", read_consistency},
};

// the defaults and checks that need more than one sub-model
void check_together(Words &w, Material &m)
{
  if (!w.seen.given("rho0") || !w.seen.given("E") || !w.seen.given("nu"))
    w.error()->all(FLERR, "Pair tlsph pair_coeff needs rho0, E and nu");
  if (!m.T_given) m.T_init = (m.strength == StrengthKind::JOHNSON_COOK) ? m.jc_T0 : 0.0;
  if (m.strength == StrengthKind::TABLE && !m.T_given && m.table->size(FlowTable::TEMPERATURE) > 1)
    w.error()->all(FLERR,
                   "Pair tlsph strength table '{}': the table's flow stress depends on "
                   "temperature ({:.6g} to {:.6g}); give the initial temperature with "
                   "temperature T",
                   w.table_file, m.table->lowest(FlowTable::TEMPERATURE),
                   m.table->highest(FlowTable::TEMPERATURE));
  if (m.heat_beta > 0.0 && m.strength == StrengthKind::ELASTIC)
    w.error()->all(FLERR, "Pair tlsph heating needs a plastic strength model (j2, johnson_cook "
                          "or table)");
}

}    // namespace

Material read_coeff(LAMMPS *lmp, int narg, char **arg, int first)
{
  Words w{lmp, narg, arg, first, KeywordSet(lmp, "Pair tlsph pair_coeff"), {}};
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
