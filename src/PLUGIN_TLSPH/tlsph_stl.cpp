/* ----------------------------------------------------------------------
   TLSPH plugin: STL reader, closest point on a triangle, triangle BVH.
   Binary STL: 80-byte header, uint32 facet count n, n x (normal, 3 vertices as 12
   little-endian float32, uint16 attribute) = 84 + 50 n bytes. ASCII STL:
   solid NAME / facet normal nx ny nz / outer loop / vertex x y z (x3) / endloop /
   endfacet ... endsolid NAME (several solids allowed). Facet normals are ignored: the
   contact normal comes from the geometry.
------------------------------------------------------------------------- */

#include "tlsph_stl.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sys/stat.h>
#include <stdexcept>
#include <unordered_map>

namespace TLSPH {

namespace {

[[noreturn]] void fail(const std::string &name, const std::string &where, const std::string &what)
{
  throw std::runtime_error("STL file '" + name + "' " + where + ": " + what);
}

// builds the indexed mesh, merging bitwise equal vertices and skipping degenerate facets
class MeshBuilder {
 public:
  void add(const Vec3 &a, const Vec3 &b, const Vec3 &c)
  {
    // degenerate: area below 1e-12 of the longest edge squared (needle, sliver or point)
    const double e2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!((b - a).cross(c - a).norm() > 1.0e-12 * e2)) {
      mesh.ndegenerate++;
      return;
    }
    mesh.faces.push_back({vertex(a), vertex(b), vertex(c)});
  }
  Mesh mesh;

 private:
  struct Key {
    std::uint64_t bits[3];
    bool operator==(const Key &o) const { return !std::memcmp(bits, o.bits, sizeof(bits)); }
  };
  struct Hash {
    std::size_t operator()(const Key &k) const
    {
      return std::hash<std::uint64_t>()(k.bits[0] ^ (k.bits[1] * 0x9e3779b97f4a7c15ULL) ^
                                        (k.bits[2] * 0xc2b2ae3d27d4eb4fULL));
    }
  };
  std::unordered_map<Key, int, Hash> index;

  int vertex(const Vec3 &p)
  {
    Key k;
    for (int d = 0; d < 3; d++) {
      const double x = p[d] == 0.0 ? 0.0 : p[d];    // -0 and +0 are one vertex
      std::memcpy(&k.bits[d], &x, sizeof(double));
    }
    auto it = index.emplace(k, (int) mesh.vertices.size());
    if (it.second) mesh.vertices.push_back(p);
    return it.first->second;
  }
};

float read_float_le(const unsigned char *p)
{
  const std::uint32_t u = (std::uint32_t) p[0] | ((std::uint32_t) p[1] << 8) |
      ((std::uint32_t) p[2] << 16) | ((std::uint32_t) p[3] << 24);
  float f;
  std::memcpy(&f, &u, sizeof(f));
  return f;
}

Mesh parse_binary(const unsigned char *data, std::size_t size, const std::string &name)
{
  if (size < 84)
    fail(name, "(binary)", "truncated: " + std::to_string(size) +
             " bytes, a binary STL has at least an 84-byte header");
  const std::uint64_t n = (std::uint64_t) data[80] | ((std::uint64_t) data[81] << 8) |
      ((std::uint64_t) data[82] << 16) | ((std::uint64_t) data[83] << 24);
  const std::uint64_t need = 84 + 50 * n;
  if (size < need) {
    const std::uint64_t complete = (size - 84) / 50;
    fail(name, "(binary) at byte " + std::to_string(84 + 50 * complete),
         "truncated: the header announces " + std::to_string(n) + " facets (" +
             std::to_string(need) + " bytes) but the file has " + std::to_string(size) +
             " bytes; facet " + std::to_string(complete + 1) + " is incomplete");
  }
  MeshBuilder mb;
  for (std::uint64_t f = 0; f < n; f++) {
    const unsigned char *rec = data + 84 + 50 * f;
    Vec3 v[3];
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++) {
        v[k][d] = read_float_le(rec + 12 + 12 * k + 4 * d);
        if (!std::isfinite(v[k][d]))
          fail(name, "(binary) facet " + std::to_string(f + 1) + " at byte " +
                   std::to_string(84 + 50 * f + 12 + 12 * k + 4 * d),
               "vertex " + std::to_string(k + 1) + " has a non-finite coordinate");
      }
    mb.add(v[0], v[1], v[2]);
  }
  mb.mesh.binary = true;
  return std::move(mb.mesh);
}

// whitespace-separated words with their line numbers
class Tokens {
 public:
  Tokens(const char *d, std::size_t n, const std::string &name) : p(d), end(d + n), file(name) {}
  bool next(std::string &word)
  {
    while (p < end && std::isspace((unsigned char) *p)) {
      if (*p == '\n') line++;
      p++;
    }
    if (p == end) return false;
    const char *s = p;
    while (p < end && !std::isspace((unsigned char) *p)) p++;
    word.assign(s, p);
    return true;
  }
  void skip_line()
  {
    while (p < end && *p != '\n') p++;
  }
  std::string where() const { return "line " + std::to_string(line); }
  std::string expect_word(const char *what)
  {
    std::string w;
    if (!next(w)) fail(file, where(), std::string("unexpected end of file, expected ") + what);
    return w;
  }
  void expect(const char *keyword)
  {
    const std::string w = expect_word(keyword);
    if (w != keyword) fail(file, where(), "expected '" + std::string(keyword) + "', got '" + w + "'");
  }
  double number(const char *what)
  {
    const std::string w = expect_word(what);
    char *stop = nullptr;
    const double x = std::strtod(w.c_str(), &stop);
    if (stop == w.c_str() || *stop != '\0')
      fail(file, where(), std::string("expected a number for ") + what + ", got '" + w + "'");
    return x;
  }

 private:
  const char *p, *end;
  std::string file;
  long line = 1;
};

// one facet after 'facet': normal (ignored), a loop of exactly three vertices
void parse_facet(Tokens &t, MeshBuilder &mb, long facet, const std::string &name)
{
  t.expect("normal");
  for (int d = 0; d < 3; d++) t.number("the facet normal");
  t.expect("outer");
  t.expect("loop");
  Vec3 v[3];
  int nv = 0;
  std::string w;
  const std::string facet_txt = "facet " + std::to_string(facet);
  while ((w = t.expect_word("'vertex' or 'endloop'")) == "vertex") {
    Vec3 p;
    for (int d = 0; d < 3; d++) p[d] = t.number("a vertex coordinate");
    if (!p.allFinite())
      fail(name, t.where(), facet_txt + " vertex " + std::to_string(nv + 1) +
               " has a non-finite coordinate");
    if (nv < 3) v[nv] = p;
    nv++;
  }
  if (w != "endloop") fail(name, t.where(), "expected 'vertex' or 'endloop', got '" + w + "'");
  if (nv != 3)
    fail(name, t.where(), facet_txt + " has " + std::to_string(nv) + " vertices, expected 3");
  t.expect("endfacet");
  mb.add(v[0], v[1], v[2]);
}

Mesh parse_ascii(const char *data, std::size_t size, const std::string &name)
{
  Tokens t(data, size, name);
  MeshBuilder mb;
  long facet = 0;
  std::string w;
  while (t.next(w)) {
    if (w != "solid") fail(name, t.where(), "expected 'solid', got '" + w + "'");
    t.skip_line();    // the solid's name
    while ((w = t.expect_word("'facet' or 'endsolid'")) == "facet") parse_facet(t, mb, ++facet, name);
    if (w != "endsolid") fail(name, t.where(), "expected 'facet' or 'endsolid', got '" + w + "'");
    t.skip_line();
  }
  return std::move(mb.mesh);
}

// ASCII if it starts with "solid", is not exactly the size its binary header announces,
// and its first kilobyte is text
bool looks_ascii(const unsigned char *data, std::size_t size)
{
  if (size >= 84) {
    const std::uint64_t n = (std::uint64_t) data[80] | ((std::uint64_t) data[81] << 8) |
        ((std::uint64_t) data[82] << 16) | ((std::uint64_t) data[83] << 24);
    if (84 + 50 * n == size) return false;
  }
  std::size_t k = 0;
  while (k < size && std::isspace(data[k])) k++;
  if (size - k < 5 || std::memcmp(data + k, "solid", 5) != 0) return false;
  for (std::size_t i = 0; i < std::min<std::size_t>(size, 1024); i++)
    if (data[i] == 0 || (data[i] < 32 && !std::isspace(data[i]))) return false;
  return true;
}

}    // namespace

Mesh parse_stl(const char *data, std::size_t size, const std::string &name)
{
  const auto *u = reinterpret_cast<const unsigned char *>(data);
  Mesh mesh = looks_ascii(u, size) ? parse_ascii(data, size, name) : parse_binary(u, size, name);
  if (mesh.faces.empty())
    fail(name, mesh.binary ? "(binary)" : "(ASCII)",
         mesh.ndegenerate ? "empty mesh: all " + std::to_string(mesh.ndegenerate) +
                 " facets are degenerate"
                          : std::string("empty mesh: no facets"));
  return mesh;
}

Mesh read_stl(const std::string &path)
{
  // a FIFO would block and a device (/dev/zero) never end: only regular files are read
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
    throw std::runtime_error("cannot open STL file '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error("STL file '" + path + "' is not a regular file");
  FILE *fp = fopen(path.c_str(), "rb");
  if (!fp) throw std::runtime_error("cannot open STL file '" + path + "': " + std::strerror(errno));
  std::string content;
  char buf[65536];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof(buf), fp)) > 0) content.append(buf, n);
  const int err = ferror(fp) ? errno : 0;
  fclose(fp);
  if (err) throw std::runtime_error("cannot read STL file '" + path + "': " + std::strerror(err));
  return parse_stl(content.data(), content.size(), path);
}

/* ---------------------------------------------------------------------- */

Vec3 closest_point_on_triangle(const Vec3 &p, const Vec3 &a, const Vec3 &b, const Vec3 &c,
                               double *lam)
{
  double dummy[3];
  double *l = lam ? lam : dummy;
  auto at = [l](double la, double lb, double lc) {
    l[0] = la;
    l[1] = lb;
    l[2] = lc;
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {    // vertex region a
    at(1.0, 0.0, 0.0);
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {    // vertex region b
    at(0.0, 1.0, 0.0);
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {    // edge ab
    const double v = d1 / (d1 - d3);
    at(1.0 - v, v, 0.0);
    return a + v * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {    // vertex region c
    at(0.0, 0.0, 1.0);
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {    // edge ac
    const double w = d2 / (d2 - d6);
    at(1.0 - w, 0.0, w);
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {    // edge bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    at(0.0, 1.0 - w, w);
    return b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);    // face interior
  const double v = vb * denom, w = vc * denom;
  at(1.0 - v - w, v, w);
  return a + v * ab + w * ac;
}

/* ---------------------------------------------------------------------- */

void TriangleIndex::build(std::vector<Triangle> tris)
{
  tri = std::move(tris);
  node.clear();
  if (tri.empty()) return;
  node.reserve(2 * tri.size() / LEAF + 2);
  node.push_back(Node());
  split(0, 0, (int) tri.size(), 0);
}

// node inode covers triangles [begin, end): a leaf, or two children split at the median
// centroid along the longest axis of the centroids' box (depth stays ~log2(n / LEAF))
void TriangleIndex::split(int inode, int begin, int end, int depth)
{
  Vec3 lo = tri[begin].a, hi = lo;
  Vec3 clo = Vec3::Constant(1e300), chi = Vec3::Constant(-1e300);
  for (int k = begin; k < end; k++) {
    const Triangle &t = tri[k];
    lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
    hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
    const Vec3 cen = (t.a + t.b + t.c) / 3.0;
    clo = clo.cwiseMin(cen);
    chi = chi.cwiseMax(cen);
  }
  node[inode].lo = lo;
  node[inode].hi = hi;
  if (end - begin <= LEAF || depth >= 60) {
    node[inode].first = begin;
    node[inode].count = end - begin;
    return;
  }
  int axis;
  (chi - clo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(tri.begin() + begin, tri.begin() + mid, tri.begin() + end,
                   [axis](const Triangle &u, const Triangle &v) {
                     return u.a[axis] + u.b[axis] + u.c[axis] < v.a[axis] + v.b[axis] + v.c[axis];
                   });
  const int left = (int) node.size();
  node.push_back(Node());
  node.push_back(Node());
  node[inode].first = left;
  node[inode].count = 0;
  split(left, begin, mid, depth + 1);
  split(left + 1, mid, end, depth + 1);
}

}    // namespace TLSPH
