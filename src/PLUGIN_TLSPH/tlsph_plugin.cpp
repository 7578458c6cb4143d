/* ----------------------------------------------------------------------
   TLSPH plugin: registers every style of the plugin, after checking that the
   host LAMMPS is the one the plugin was compiled for (version and MPI library).
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "library.h"
#include "tlsph_compat.h"

#include "compute_tlsph_damage.h"
#include "compute_tlsph_history.h"
#include "compute_tlsph_defgrad.h"
#include "compute_tlsph_density.h"
#include "compute_tlsph_ellipsoid.h"
#include "compute_tlsph_energy.h"
#include "compute_tlsph_hgerror.h"
#include "compute_tlsph_strain.h"
#include "compute_tlsph_stress.h"
#include "fix_tlsph_die.h"
#include "fix_tlsph_integrate.h"
#include "fix_tlsph_reset.h"
#include "fix_tlsph_symmetry.h"
#include "fix_tlsph_selfcontact.h"
#include "fix_tlsph_state.h"
#include "pair_tlsph.h"

#include <mpi.h>
#include <string>

using namespace LAMMPS_NS;

namespace {

template <class T> void *create_pair(void *lmp)
{
  return new T((LAMMPS *) lmp);
}

template <class T> void *create_compute(void *lmp, int argc, char **argv)
{
  return new T((LAMMPS *) lmp, argc, argv);
}

template <class T> void *create_fix(void *lmp, int argc, char **argv)
{
  return new T((LAMMPS *) lmp, argc, argv);
}

// the MPI library of the running process; a plugin linked to another MPI still resolves
// MPI symbols to the host's first, since the host loaded its MPI before the plugin
std::string host_mpi()
{
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(text, &len);
  std::string s(text, len);
  if (s.find("Open MPI") != std::string::npos) return "Open MPI";
  if (s.find("MPICH") != std::string::npos) return "MPICH";
  return "unknown MPI";
}

void add(lammpsplugin_regfunc reg, void *lmp, void *handle, const char *style, const char *name,
         const char *info, lammpsplugin_factory2 *creator)
{
  lammpsplugin_t plugin;
  plugin.version = TLSPH_HOST_VERSION_STRING;
  plugin.style = style;
  plugin.name = name;
  plugin.info = info;
  plugin.author = "TLSPH plugin developers";
  plugin.creator.v2 = creator;
  plugin.handle = handle;
  (*reg)(&plugin, lmp);
}

void add_pair(lammpsplugin_regfunc reg, void *lmp, void *handle, const char *name,
              const char *info, lammpsplugin_factory1 *creator)
{
  lammpsplugin_t plugin;
  plugin.version = TLSPH_HOST_VERSION_STRING;
  plugin.style = "pair";
  plugin.name = name;
  plugin.info = info;
  plugin.author = "TLSPH plugin developers";
  plugin.creator.v1 = creator;
  plugin.handle = handle;
  (*reg)(&plugin, lmp);
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  const int host_version = lammps_version(lmp);
  const std::string mpi = host_mpi();
  if (host_version != TLSPH_HOST_VERSION_INT || mpi != TLSPH::BUILD_MPI) {
    std::string msg = "tlsphplugin " TLSPH_PLUGIN_VERSION " was built for LAMMPS " +
        std::to_string(TLSPH_HOST_VERSION_INT) + " (" TLSPH_HOST_VERSION_STRING ") with " +
        TLSPH::BUILD_MPI + " (host '" TLSPH_HOST_NAME "') but was loaded into LAMMPS " +
        std::to_string(host_version) + " with " + mpi +
        "; rebuild the plugin against this LAMMPS (see README, -DLAMMPS_SOURCE_DIR)";
    lammps_error(lmp, LMP_ERROR_ALL, msg.c_str());
    return;
  }

  auto reg = (lammpsplugin_regfunc) regfunc;
  add(reg, lmp, handle, "fix", "tlsph/state",
      "TLSPH per-atom state: reference configuration, history, partners",
      &create_fix<FixTLSPHState>);
  add(reg, lmp, handle, "fix", "tlsph/reset",
      "TLSPH reference-configuration resets with cumulative deformation",
      &create_fix<FixTLSPHReset>);
  add(reg, lmp, handle, "fix", "tlsph/integrate",
      "TLSPH velocity Verlet with CFL-adaptive time step", &create_fix<FixTLSPHIntegrate>);
  add(reg, lmp, handle, "fix", "tlsph/die",
      "TLSPH rigid STL die: motion, contact with friction, reaction, die-fill map",
      &create_fix<FixTLSPHDie>);
  add(reg, lmp, handle, "fix", "tlsph/selfcontact",
      "TLSPH contact between non-partner particles (folds, separate bodies)",
      &create_fix<FixTLSPHSelfContact>);
  add(reg, lmp, handle, "fix", "tlsph/symmetry",
      "TLSPH symmetry planes: mirror-image ghost particles, a complete kernel at the plane",
      &create_fix<FixTLSPHSymmetry>);
  add(reg, lmp, handle, "compute", "tlsph/stress", "TLSPH Cauchy stress, von Mises, pressure",
      &create_compute<ComputeTLSPHStress>);
  add(reg, lmp, handle, "compute", "tlsph/strain", "TLSPH Green-Lagrange or Hencky strain",
      &create_compute<ComputeTLSPHStrain>);
  add(reg, lmp, handle, "compute", "tlsph/defgrad", "TLSPH deformation gradient and det F",
      &create_compute<ComputeTLSPHDefgrad>);
  add(reg, lmp, handle, "compute", "tlsph/density", "TLSPH volume fraction over its initial value",
      &create_compute<ComputeTLSPHDensity>);
  add(reg, lmp, handle, "compute", "tlsph/ellipsoid", "TLSPH grain ellipsoid for OVITO",
      &create_compute<ComputeTLSPHEllipsoid>);
  add(reg, lmp, handle, "compute", "tlsph/hgerror", "TLSPH hourglass error",
      &create_compute<ComputeTLSPHHgerror>);
  add(reg, lmp, handle, "compute", "tlsph/damage", "TLSPH fraction of broken bonds",
      &create_compute<ComputeTLSPHDamage>);
  add(reg, lmp, handle, "compute", "tlsph/history", "TLSPH per-particle history by name",
      &create_compute<ComputeTLSPHHistory>);
  add(reg, lmp, handle, "compute", "tlsph/energy", "TLSPH energy balance terms",
      &create_compute<ComputeTLSPHEnergy>);
  add_pair(reg, lmp, handle, "tlsph", "Total-Lagrangian SPH solid (Manson 2019)",
           &create_pair<PairTLSPH>);
}
