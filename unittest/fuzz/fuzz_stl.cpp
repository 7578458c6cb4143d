// libFuzzer target for the STL reader of fix tlsph/die (src/PLUGIN_TLSPH/tlsph_stl.cpp).
// Any input must either parse into a consistent mesh or throw std::runtime_error; a crash,
// a sanitizer report or another exception is a failure. Build for libFuzzer with clang:
//   clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -Isrc/PLUGIN_TLSPH
//     -I/usr/include/eigen3 unittest/fuzz/fuzz_stl.cpp src/PLUGIN_TLSPH/tlsph_stl.cpp
// (clang: apt-get install clang); without clang, fuzz_driver.cpp runs it under g++.
#include "tlsph_stl.h"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  TLSPH::Mesh mesh;
  try {
    mesh = TLSPH::parse_stl(reinterpret_cast<const char *>(data), size, "fuzz.stl");
  } catch (const std::runtime_error &) {
    return 0;
  }
  if (mesh.faces.empty()) abort();
  const int nv = mesh.vertices.size();
  for (const auto &f : mesh.faces)
    for (int k = 0; k < 3; k++)
      if (f[k] < 0 || f[k] >= nv) abort();
  for (const auto &v : mesh.vertices)
    if (!v.allFinite()) abort();
  return 0;
}
