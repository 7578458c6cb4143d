/* ----------------------------------------------------------------------
   TLSPH plugin: the surface of a rigid die (see tlsph_die_surface.h)
------------------------------------------------------------------------- */

#include "tlsph_die_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace TLSPH {

static constexpr double COS_CREASE = 0.7071067811865476;    // cos 45 deg: an edge of the die
// find_contacts: two faces' pushes are one curved surface's fully within 20 degrees of
// each other and not at all beyond 40; a face lies behind another's contact plane fully
// at an elevation of 0 and not at all from half a degree up; duplicates share a contact
// in the ratio exp(-d / (TIE x R)) of their distances
static const double COS_SAME_FULL = std::cos(20.0 * M_PI / 180.0);
static const double COS_SAME_NONE = std::cos(40.0 * M_PI / 180.0);
static const double SIN_ELEVATION = std::sin(0.5 * M_PI / 180.0);
static constexpr double TIE = 0.05;
static constexpr int SWEEPS_MAX = 50;

void DieSurface::place(Mesh m, double scale, const Vec3 &axis, double angle, const Vec3 &shift)
{
  mesh_ = std::move(m);
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(angle * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  for (Vec3 &v : mesh_.vertices) v = rot * (scale * v) + shift;
  const int nf = mesh_.faces.size();
  area_.resize(nf);
  area_total_ = 0.0;
  for (int f = 0; f < nf; f++) {
    const auto &t = mesh_.faces[f];
    const Vec3 &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]], &c = mesh_.vertices[t[2]];
    area_[f] = 0.5 * (b - a).cross(c - a).norm();
    area_total_ += area_[f];
  }
  smooth_ = sides_ = false;
  index_ = TriangleIndex();
  index_lo_ = Vec3::Constant(1.0e300);
  index_hi_ = Vec3::Constant(-1.0e300);
}

Vec3 DieSurface::lower() const
{
  Vec3 lo = Vec3::Constant(1.0e300);
  for (const Vec3 &v : mesh_.vertices) lo = lo.cwiseMin(v);
  return lo;
}

Vec3 DieSurface::upper() const
{
  Vec3 hi = Vec3::Constant(-1.0e300);
  for (const Vec3 &v : mesh_.vertices) hi = hi.cwiseMax(v);
  return hi;
}

// the mesh's faces around each vertex and across each edge: the face normals
// (right-hand winding), and what the surface load and an oriented die need of them
int DieSurface::analyse(bool smooth, bool sides)
{
  smooth_ = smooth;
  sides_ = sides;
  const int nf = mesh_.faces.size();
  face_normal_.resize(nf);
  std::vector<std::vector<int>> at_vertex(mesh_.vertices.size());
  for (int f = 0; f < nf; f++) {
    const auto &t = mesh_.faces[f];
    face_normal_[f] = (mesh_.vertices[t[1]] - mesh_.vertices[t[0]])
                         .cross(mesh_.vertices[t[2]] - mesh_.vertices[t[0]])
                         .normalized();
    for (int k = 0; k < 3; k++) at_vertex[t[k]].push_back(f);
  }
  // across[f][k]: the face on the other side of the edge opposite corner k, -1 where the
  // edge has one face only or more than two (the mesh's boundary); flipped: faces that run
  // a shared edge the same way, i.e. are wound against each other
  std::vector<std::array<int, 3>> across(nf);
  int flipped = 0;
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      const int v1 = mesh_.faces[f][(k + 1) % 3], v2 = mesh_.faces[f][(k + 2) % 3];
      int other = -1, count = 0;
      for (int g : at_vertex[v1]) {
        if (g == f) continue;
        const auto &u = mesh_.faces[g];
        for (int m = 0; m < 3; m++)
          if (u[m] == v2) {
            other = g;
            count++;
            if (u[(m + 2) % 3] == v1) flipped++;    // g also runs v1 -> v2
          }
      }
      across[f][k] = count == 1 ? other : -1;
    }
  if (smooth_) smooth_normals(at_vertex, across);
  if (sides_) side_normals(at_vertex, across);
  return flipped / 2;    // each such edge was counted from both its faces
}

// corner normals of every face: at each vertex, the area-weighted mean of the normals of
// the faces there within CREASE of the face's own; and the creases: the edges whose faces
// are further apart (or that have one face only), and the corners on them (what surface
// yes interpolates, and where it takes the closest-point direction instead)
void DieSurface::smooth_normals(const std::vector<std::vector<int>> &at_vertex,
                                 const std::vector<std::array<int, 3>> &across)
{
  const int nf = mesh_.faces.size();
  corner_normal_.resize(nf);
  crease_.assign(nf, 0);
  std::vector<char> on_crease(mesh_.vertices.size(), 0);
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      Vec3 sum = Vec3::Zero();
      for (int g : at_vertex[mesh_.faces[f][k]])
        if (face_normal_[g].dot(face_normal_[f]) > COS_CREASE) sum += area_[g] * face_normal_[g];
      corner_normal_[f][k] = sum.normalized();
      const int g = across[f][k];
      if (g < 0 || face_normal_[g].dot(face_normal_[f]) <= COS_CREASE) {
        crease_[f] |= 1 << k;
        on_crease[mesh_.faces[f][(k + 1) % 3]] = on_crease[mesh_.faces[f][(k + 2) % 3]] = 1;
      }
    }
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++)
      if (on_crease[mesh_.faces[f][k]]) crease_[f] |= 8 << k;
}

// the normals that tell the die's outside from its inside at a closest point (Baerentzen
// and Aanaes, IEEE TVCG 11, 2005): the face's own in its interior, the mean of the two
// faces' on an edge, the faces' angle-weighted mean at a vertex. Zero on the mesh's
// boundary, where the die has no inside.
void DieSurface::side_normals(const std::vector<std::vector<int>> &at_vertex,
                               const std::vector<std::array<int, 3>> &across)
{
  const int nf = mesh_.faces.size(), nv = mesh_.vertices.size();
  edge_side_.resize(nf);
  vertex_side_.assign(nv, Vec3::Zero());
  std::vector<char> boundary(nv, 0);
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      const int g = across[f][k];
      edge_side_[f][k] = g < 0 ? Vec3::Zero() : Vec3(face_normal_[f] + face_normal_[g]);
      if (g < 0) boundary[mesh_.faces[f][(k + 1) % 3]] = boundary[mesh_.faces[f][(k + 2) % 3]] = 1;
    }
  for (int v = 0; v < nv; v++) {
    if (boundary[v]) continue;
    for (int f : at_vertex[v]) {
      const auto &t = mesh_.faces[f];
      const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      const Vec3 e1 = mesh_.vertices[t[(k + 1) % 3]] - mesh_.vertices[v];
      const Vec3 e2 = mesh_.vertices[t[(k + 2) % 3]] - mesh_.vertices[v];
      vertex_side_[v] += std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * face_normal_[f];
    }
  }
}

// where on its face a closest point with barycentric coordinates lam lies: returns the
// number of zero coordinates (0 inside the face, 1 on the edge opposite corner edge, 2 at
// corner corner)
static int feature(const double *lam, int &edge, int &corner)
{
  int nzero = 0;
  edge = corner = 0;
  for (int k = 0; k < 3; k++)
    if (lam[k] == 0.0) {
      nzero++;
      edge = k;
    } else
      corner = k;
  return nzero;
}

// whether the point p, whose closest point on face f has the barycentric coordinates lam,
// lies inside the die (oriented yes; never on the mesh's boundary)
bool DieSurface::inside(int f, const double *lam, const Vec3 &d) const
{
  int edge, corner;
  const int nzero = feature(lam, edge, corner);
  const Vec3 &side = nzero == 0 ? face_normal_[f]
      : nzero == 1              ? edge_side_[f][edge]
                                : vertex_side_[mesh_.faces[f][corner]];
  return side.dot(d) < 0.0;
}

// whether the closest point, on feature (nzero, edge, corner) of face f, lies on a crease
bool DieSurface::on_crease(int f, int nzero, int edge, int corner) const
{
  return (nzero == 1 && (crease_[f] & (1 << edge))) || (nzero >= 2 && (crease_[f] & (8 << corner)));
}

// the die's normal at the closest point (barycentric coordinates lam) of face f, on the
// side the contact pushes to (n): on a crease (the point on a crease edge, or at a corner
// on one) n itself, which turns continuously around a convex edge and is the same from
// the faces on either side; else the corner normals interpolated with lam (continuous
// across the edges of a smooth surface), on the particle's side of the face
Vec3 DieSurface::surface_normal(int f, const double *lam, const Vec3 &n) const
{
  int edge, corner;
  const int nzero = feature(lam, edge, corner);
  if (on_crease(f, nzero, edge, corner)) return n;
  const auto &cn = corner_normal_[f];
  const Vec3 m = (lam[0] * cn[0] + lam[1] * cn[1] + lam[2] * cn[2]).normalized();
  return face_normal_[f].dot(n) < 0.0 ? Vec3(-m) : m;
}

/* ----------------------------------------------------------------------
   d nf / d p. The closest point q moves with p by T = dq/dp: the projection onto the
   face's plane (q inside the face) or onto its edge (q on an edge); at a corner q stays.
   nf = +-M/|M|, M = sum_k lam_k c_k (c_k the corner normals, lam_k(q) linear with the
   in-plane gradient N x (v_k+2 - v_k+1) / |N|^2, N = (v1 - v0) x (v2 - v0)), so that
   d nf / dp = +-(I - nf nf^T) sum_k c_k (T grad lam_k)^T / |M|.
   On a crease nf is the closest-point direction, which turns at the rate 1/dist about
   the edge: zero is returned there (see fix tlsph/die).
------------------------------------------------------------------------- */

Mat3 DieSurface::normal_gradient(const Contact &c) const
{
  int edge, corner;
  const int nzero = feature(c.lam, edge, corner);
  // at a corner nf is its corner normal (or, on a crease, the closest-point direction)
  if (nzero >= 2 || on_crease(c.face, nzero, edge, corner)) return Mat3::Zero();
  const auto &t = mesh_.faces[c.face];
  const Vec3 v[3] = {mesh_.vertices[t[0]], mesh_.vertices[t[1]], mesh_.vertices[t[2]]};
  const Mat3 I = Mat3::Identity();
  Mat3 T;
  if (nzero == 0) {
    T = I - face_normal_[c.face] * face_normal_[c.face].transpose();
  } else {
    const Vec3 e = (v[(edge + 2) % 3] - v[(edge + 1) % 3]).normalized();
    T = e * e.transpose();
  }
  const Vec3 N = (v[1] - v[0]).cross(v[2] - v[0]);
  const auto &cn = corner_normal_[c.face];
  Mat3 dM = Mat3::Zero();
  Vec3 M = Vec3::Zero();
  for (int k = 0; k < 3; k++) {
    const Vec3 grad = N.cross(v[(k + 2) % 3] - v[(k + 1) % 3]) / N.squaredNorm();
    dM += cn[k] * (T * grad).transpose();
    M += c.lam[k] * cn[k];
  }
  const double sign = face_normal_[c.face].dot(c.n) < 0.0 ? -1.0 : 1.0;
  return (sign / M.norm()) * (I - c.nf * c.nf.transpose()) * dM;
}

void DieSurface::cover(const Vec3 &lo, const Vec3 &hi, const Vec3 &margin)
{
  if ((lo.array() >= index_lo_.array()).all() && (hi.array() <= index_hi_.array()).all()) return;
  index_lo_ = lo - margin;
  index_hi_ = hi + margin;
  std::vector<TriangleIndex::Triangle> mine;
  for (int f = 0; f < (int) mesh_.faces.size(); f++) {
    const auto &t = mesh_.faces[f];
    const Vec3 &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]], &c = mesh_.vertices[t[2]];
    const Vec3 tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
    if ((thi.array() >= index_lo_.array()).all() && (tlo.array() <= index_hi_.array()).all())
      mine.push_back({a, b, c, f});
  }
  index_.build(std::move(mine));
}

/* ----------------------------------------------------------------------
   contacts of a particle at p (die frame) with search distance R: every face closer
   than R, nearest first, each with the share of its force that it does not duplicate.
   Two tests tell a duplicate, each a degree between 0 and 1 that changes smoothly with
   the position, so that a face's force fades in and out instead of being switched on
   already overlapping:
   - behind, P(b, c): c's closest point lies on or behind the contact plane of b (the
     shared edge of a flat or convex pair of faces), told by its elevation seen from b's
     closest point (at the bisector of a concave pair half the facet angle, however
     close the particle is). A point on or behind that plane is no nearer than b's, so
     the test orders the faces itself; where each is behind the other (the same closest
     point) neither shadows the other, S(b, c) = P(b, c) (1 - P(c, b)), and a face in
     the shadow of another casts none: v_c = prod_{b != c} (1 - v_b S(b, c)), solved by
     sweeping to its fixed point (exact after as many sweeps as shadows chain).
   - cone, K(b, c): the push directions are close (facets of one curved surface).
   Faces that duplicate each other share one contact, in the ratio of their visibility
   and of e_c = exp(-d_c / (TIE R)) (faded to 0 over the last TIE R of the search
   distance):
     weight_c = v_c e_c / (v_c e_c + sum_{b != c} max(K(b, c), S(b, c)) v_b e_b),
   so that two or more facets that tie in distance (at the bisector of a concave pair, at
   a vertex of a concave bowl, over the shared edge of a flat pair) carry one contact
   between them, exchanged smoothly as the particle passes; a face further by a few TIE R
   carries next to nothing, a face with no duplicate keeps v_c.
------------------------------------------------------------------------- */

// 0 at t <= 0, 1 at t >= 1, C1 in between
static double smooth_step(double t)
{
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// P(b, c) and P(c, b) from one separation d = c.cp - b.cp (the other way it is -d, of the
// same length)
static void behind_both(const DieSurface::Contact &b, const DieSurface::Contact &c, double R,
                        double &pbc, double &pcb)
{
  const Vec3 d = c.cp - b.cp;
  const double len = d.norm();
  if (!(len > 1.0e-12 * R)) {
    pbc = pcb = 1.0;
    return;
  }
  pbc = 1.0 - smooth_step(b.n.dot(d) / (len * SIN_ELEVATION));
  pcb = 1.0 - smooth_step(-c.n.dot(d) / (len * SIN_ELEVATION));
}

static double cone(const DieSurface::Contact &b, const DieSurface::Contact &c)
{
  return smooth_step((b.n.dot(c.n) - COS_SAME_NONE) / (COS_SAME_FULL - COS_SAME_NONE));
}

void DieSurface::find_contacts(const Vec3 &p, double R, std::vector<Contact> &cand,
                               std::vector<Contact> &accepted) const
{
  cand.clear();
  accepted.clear();
  index_.query(p, R, [&](const TriangleIndex::Triangle &t) {
    Contact c;
    c.cp = closest_point_on_triangle(p, t.a, t.b, t.c, c.lam);
    const Vec3 d = p - c.cp;
    c.dist = c.gap = d.norm();
    if (!(c.dist < R)) return;
    c.n = c.dist > 1.0e-12 * R ? Vec3(d / c.dist) : (t.b - t.a).cross(t.c - t.a).normalized();
    c.face = t.id;
    c.weight = 1.0;
    cand.push_back(c);
  });
  std::sort(cand.begin(), cand.end(), [](const Contact &u, const Contact &v) {
    return u.dist < v.dist || (u.dist == v.dist && u.face < v.face);
  });
  // the die's side is a property of the point, told at its closest point on the whole
  // mesh (a further face's closest point on an edge can lie behind that edge from a point
  // outside the die); a centre inside is pushed out the way it came in
  // (there, as the centre crosses the surface, every other face's share has gone to 0
  // or is the same closest point)
  if (sides_ && !cand.empty() && inside(cand[0].face, cand[0].lam, p - cand[0].cp)) {
    Contact &c = accepted.emplace_back(cand[0]);
    c.n = -c.n;
    c.gap = -c.dist;
    c.nf = smooth_ ? surface_normal(c.face, c.lam, c.n) : c.n;
    return;
  }
  for (Contact &c : cand) c.nf = smooth_ ? surface_normal(c.face, c.lam, c.n) : c.n;
  const int n = cand.size();
  std::vector<double> &e = share_, &S = shadow_;
  e.resize(n);
  for (int k = 0; k < n; k++)    // a face entering the search range at R enters with share 0
    e[k] = std::exp((cand[0].dist - cand[k].dist) / (TIE * R)) *
        smooth_step((R - cand[k].dist) / (TIE * R));
  S.assign(n * n, 0.0);
  for (int j = 0; j < n; j++)
    for (int k = j + 1; k < n; k++) {
      if (e[j] == 0.0 && e[k] == 0.0) continue;
      double pjk, pkj;
      behind_both(cand[j], cand[k], R, pjk, pkj);
      if (e[j] != 0.0 && pjk > 0.0) S[j * n + k] = pjk * (1.0 - pkj);
      if (e[k] != 0.0 && pkj > 0.0) S[k * n + j] = pkj * (1.0 - pjk);
    }
  // the shadows on each face, (b, S(b, c)) by face c, b in order (the sweeps visit only these)
  std::vector<int> &first = shadow_first_;
  std::vector<std::pair<int, double>> &on = shadow_on_;
  first.assign(n + 1, 0);
  on.clear();
  for (int k = 0; k < n; k++) {
    for (int j = 0; j < n; j++)
      if (S[j * n + k] > 0.0) on.emplace_back(j, S[j * n + k]);
    first[k + 1] = on.size();
  }
  for (int sweep = 0; sweep < SWEEPS_MAX && !on.empty(); sweep++) {    // v, kept in weight
    double change = 0.0;
    for (int k = 0; k < n; k++) {
      double v = 1.0;
      for (int q = first[k]; q < first[k + 1]; q++) v *= 1.0 - cand[on[q].first].weight * on[q].second;
      change = std::max(change, std::abs(v - cand[k].weight));
      cand[k].weight = v;
    }
    if (change <= 1.0e-14) break;
  }
  for (int k = 0; k < n; k++) {
    const double own = cand[k].weight * e[k];
    if (own == 0.0) continue;
    double sum = own;
    for (int j = 0; j < n; j++)
      if (j != k && cand[j].weight > 0.0)
        sum += std::max(cone(cand[j], cand[k]), S[j * n + k]) * cand[j].weight * e[j];
    accepted.push_back(cand[k]);
    accepted.back().weight = own / sum;
  }
}

double DieSurface::memory_usage() const
{
  double bytes = (double) mesh_.faces.size() * (sizeof(mesh_.faces[0]) + sizeof(double));
  bytes += (double) (mesh_.vertices.size() + face_normal_.size() + vertex_side_.size()) * sizeof(Vec3);
  bytes += (double) index_.triangles().size() * sizeof(TriangleIndex::Triangle) * 2;
  bytes += (double) (corner_normal_.size() + edge_side_.size()) * sizeof(corner_normal_[0]);
  bytes += (double) crease_.size();
  return bytes;
}

}    // namespace TLSPH
