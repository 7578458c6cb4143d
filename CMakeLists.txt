# TLSPH plugin for stock LAMMPS: Total-Lagrangian SPH solid mechanics for metal forging.
cmake_minimum_required(VERSION 3.16)
project(tlsphplugin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Host LAMMPS: one of
#   -DLAMMPS_SOURCE_DIR=<lammps>      a LAMMPS source tree (its src/ has the headers and version.h)
#   -DLAMMPS_WHEEL_DIR=<site-packages/lammps> plus -DLAMMPS_PLUGIN_HEADER_DIR=<dir with lammpsplugin.h>
include(TLSPHHost)

option(TLSPH_ENABLE_TESTING "build the GoogleTest unit tests and register the pytest suite" ON)
option(TLSPH_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TLSPH_NATIVE "compile for this machine's CPU (-march=native: its vector units and FMA; \
the plugin then runs only on CPUs with the same instruction sets, and its round-off depends on \
where the data lie in memory)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(GLOB TLSPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/PLUGIN_TLSPH/*.cpp)
add_library(tlsphplugin MODULE ${TLSPH_SOURCES})
set_target_properties(tlsphplugin PROPERTIES PREFIX "" SUFFIX ".so"
  BUILD_RPATH "${TLSPH_MPI_RPATH}" INSTALL_RPATH "${TLSPH_MPI_RPATH}")
target_include_directories(tlsphplugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/PLUGIN_TLSPH
  ${LAMMPS_HEADER_DIRS})
target_compile_definitions(tlsphplugin PRIVATE LAMMPS_SMALLBIG OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX
  TLSPH_HOST_VERSION_INT=${LAMMPS_VERSION_INT}
  TLSPH_HOST_VERSION_STRING="${LAMMPS_VERSION_STRING}"
  TLSPH_HOST_NAME="${TLSPH_HOST}"
  TLSPH_PLUGIN_VERSION="${PROJECT_VERSION}")
# the plugin takes LAMMPS symbols from the host; it links the MPI it was compiled for so that a
# mismatched host gets to the version guard in tlsph_plugin.cpp instead of failing in dlopen
target_link_libraries(tlsphplugin PRIVATE MPI::MPI_CXX Eigen3::Eigen)
target_compile_options(tlsphplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)
# the plugin never reads errno: without it a square root is one instruction, and the loops
# over a particle's bonds that take roots vectorise
target_compile_options(tlsphplugin PRIVATE -fno-math-errno)
if(TLSPH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native TLSPH_HAS_MARCH_NATIVE)
  if(TLSPH_HAS_MARCH_NATIVE)
    # -Wmaybe-uninitialized: false positives inside GCC's AVX-512 intrinsics headers
    target_compile_options(tlsphplugin PRIVATE -march=native -Wno-maybe-uninitialized)
  endif()
endif()
if(TLSPH_SANITIZE)
  target_compile_options(tlsphplugin PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(tlsphplugin PRIVATE -fsanitize=address,undefined)
endif()

if(TLSPH_ENABLE_TESTING)
  enable_testing()
  add_subdirectory(unittest)
endif()
