/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the few API differences between supported LAMMPS hosts.
   TLSPH_HOST_VERSION_INT is set by cmake/TLSPHHost.cmake from the host's headers.
------------------------------------------------------------------------- */
#ifndef TLSPH_COMPAT_H
#define TLSPH_COMPAT_H

#include "domain.h"

namespace TLSPH {

// Domain::minimum_image() takes the caller's file and line first since 22 Jul 2025
inline void minimum_image(LAMMPS_NS::Domain *domain, double *delta)
{
#if TLSPH_HOST_VERSION_INT >= 20250722
  domain->minimum_image(__FILE__, __LINE__, delta);
#else
  domain->minimum_image(delta);
#endif
}

// the MPI library the plugin was compiled for; compared with the host's at load time
#if defined(OPEN_MPI)
constexpr const char *BUILD_MPI = "Open MPI";
#elif defined(MPICH_VERSION)
constexpr const char *BUILD_MPI = "MPICH";
#else
constexpr const char *BUILD_MPI = "unknown MPI";
#endif

}    // namespace TLSPH
#endif
