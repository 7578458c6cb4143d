// Standalone driver for fuzz_stl.cpp when libFuzzer is not available (g++): feeds the
// target a bounded, reproducible stream of inputs mutated from valid ASCII and binary
// STL seeds. Usage: tlsph_fuzz_stl [executions [seed]]; files given after them are run
// as they are (to replay a libFuzzer crash input).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

using Bytes = std::string;

Bytes ascii_seed(int nfacets)
{
  Bytes s = "solid seed\n";
  for (int f = 0; f < nfacets; f++) {
    s += " facet normal 0 0 1\n  outer loop\n";
    s += "   vertex " + std::to_string(f) + " 0 0\n";
    s += "   vertex " + std::to_string(f + 1) + " 0 0.5\n";
    s += "   vertex " + std::to_string(f) + " 1 -1e-3\n";
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid seed\n";
}

Bytes binary_seed(int nfacets, const char *head)
{
  Bytes s(80, ' ');
  memcpy(&s[0], head, strlen(head));
  const uint32_t n = nfacets;
  s.append(reinterpret_cast<const char *>(&n), 4);
  for (int f = 0; f < nfacets; f++) {
    const float rec[12] = {0, 0, 1, (float) f, 0, 0, (float) f + 1, 0, 0.5f, (float) f, 1, 0};
    s.append(reinterpret_cast<const char *>(rec), sizeof(rec));
    s.append(2, '\0');
  }
  return s;
}

const char *const WORDS[] = {"solid", "facet", "normal", "outer", "loop", "vertex", "endloop",
                             "endfacet", "endsolid", "nan", "inf", "-0", "1e309", "\n", " ",
                             "0x1p3", "1e-320", "\t", "\r\n"};

// one random edit: flip, insert, erase, truncate, duplicate, a keyword, a facet count
void mutate(Bytes &s, std::mt19937 &rng)
{
  auto pick = [&](size_t n) { return n ? (size_t) (rng() % n) : 0; };
  switch (rng() % 7) {
    case 0: if (!s.empty()) s[pick(s.size())] ^= (char) (1 << (rng() % 8)); break;
    case 1: s.insert(pick(s.size() + 1), 1 + rng() % 4, (char) rng()); break;
    case 2: if (!s.empty()) { size_t a = pick(s.size()); s.erase(a, 1 + rng() % 16); } break;
    case 3: s.resize(pick(s.size() + 1)); break;
    case 4: if (!s.empty()) { size_t a = pick(s.size()); s.insert(pick(s.size()), s.substr(a, 1 + rng() % 64)); } break;
    case 5: s.insert(pick(s.size() + 1), WORDS[rng() % (sizeof(WORDS) / sizeof(WORDS[0]))]); break;
    default:
      if (s.size() >= 84) {
        const uint32_t n = rng() % 3 ? rng() % 8 : rng();
        memcpy(&s[80], &n, 4);
      }
  }
}

}    // namespace

int main(int argc, char **argv)
{
  const long runs = argc > 1 ? atol(argv[1]) : 20000;
  const unsigned seed = argc > 2 ? (unsigned) atol(argv[2]) : 12345u;
  for (int k = 3; k < argc; k++) {
    std::ifstream in(argv[k], std::ios::binary);
    const Bytes s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t *>(s.data()), s.size());
  }
  const std::vector<Bytes> seeds = {ascii_seed(1), ascii_seed(3), binary_seed(2, "bin"),
                                    binary_seed(3, "solid looks like ascii"), Bytes()};
  std::mt19937 rng(seed);
  for (long r = 0; r < runs; r++) {
    Bytes s = seeds[r % seeds.size()];
    const int edits = 1 + rng() % 8;
    for (int e = 0; e < edits; e++) mutate(s, rng);
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t *>(s.data()), s.size());
  }
  printf("fuzz_stl: %ld executions (seed %u) without a crash\n", runs, seed);
  return 0;
}
