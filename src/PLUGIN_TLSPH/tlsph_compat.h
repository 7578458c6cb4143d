/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: what the plugin was built against, checked against the host at load time
   (tlsph_plugin.cpp): the MPI library here, the host version TLSPH_HOST_VERSION_INT from
   cmake/TLSPHHost.cmake.
------------------------------------------------------------------------- */
#ifndef TLSPH_COMPAT_H
#define TLSPH_COMPAT_H

#include <mpi.h>    // defines OPEN_MPI or MPICH_VERSION

namespace TLSPH {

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
