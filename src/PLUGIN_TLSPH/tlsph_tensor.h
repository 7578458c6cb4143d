/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: small fixed-size 3x3 tensor helpers (header-only, Eigen only).
   Everything works on Eigen fixed-size types: no heap allocation.
------------------------------------------------------------------------- */
#ifndef TLSPH_TENSOR_H
#define TLSPH_TENSOR_H

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace TLSPH {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// symmetric 3x3 from a 6-vector in the order xx yy zz xy xz yz
inline Mat3 sym_from6(const double *v)
{
  Mat3 m;
  m << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  return m;
}

// symmetric 3x3 (upper triangle is read) to a 6-vector in the order xx yy zz xy xz yz
inline void sym_to6(const Mat3 &m, double *v)
{
  v[0] = m(0, 0); v[1] = m(1, 1); v[2] = m(2, 2);
  v[3] = m(0, 1); v[4] = m(0, 2); v[5] = m(1, 2);
}

// a full 3x3 tensor <-> 9 doubles, row-major (xx xy xz yx yy yz zx zy zz)
inline Mat3 mat_from9(const double *v)
{
  Mat3 m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}
inline void mat_to9(const Mat3 &m, double *v)
{
  for (int a = 0; a < 3; a++)
    for (int c = 0; c < 3; c++) v[3 * a + c] = m(a, c);
}

// F = R U by Higham's scaled Newton iteration; false (R = I, U = F) if det F <= 0 or F not finite
inline bool polar_decomposition(const Mat3 &F, Mat3 &R, Mat3 &U)
{
  R.setIdentity();
  U = F;
  Mat3 X = F, cof;
  bool scale = true;
  for (int it = 0; it < 30; ++it) {
    // X^-T = cof(X)/det X, the cofactor columns being cross products of X's columns
    cof.col(0) = X.col(1).cross(X.col(2));
    cof.col(1) = X.col(2).cross(X.col(0));
    cof.col(2) = X.col(0).cross(X.col(1));
    const double det = X.col(0).dot(cof.col(0));
    // the first pass sees det F (NaN/inf if F is not finite); later ones stay > 0 barring overflow
    if (!(det > 0.0) || !std::isfinite(det)) return false;
    // g = det^(-1/3) takes out a volume change; skipped below 5 % (within 1.7 % of 1: no
    // fewer iterations, and nearly incompressible metal stays there)
    const double g = (scale && std::fabs(det - 1.0) > 0.05) ? 1.0 / std::cbrt(det) : 1.0;
    const Mat3 Xn = (0.5 * g) * X + (0.5 / (g * det)) * cof;
    const double diff2 = (Xn - X).squaredNorm();
    X = Xn;
    // the iteration is quadratic near the end: the error after a step of size d is about
    // d^2/2, so a step below 1e-7 leaves X within about 5e-15 of R
    if (diff2 < 1e-14) break;
    if (diff2 < 1e-4) scale = false;     // converging (< 1e-2): plain Newton is quadratic from here
  }
  R = X;
  const Mat3 S = R.transpose() * F;
  U = 0.5 * (S + S.transpose());
  return true;
}

namespace tensor_detail {
// A = V diag(l) V^T, l ascending, by Eigen's closed form; a nearly repeated pair (where the closed form loses
// about half its digits, e.g. uniaxial strain) is redone by one exact Jacobi rotation in the plane orthogonal
// to the third eigenvector (accurate, like its eigenvalue, as it is well separated)
inline void sym_eigen(const Mat3 &A, Vec3 &l, Mat3 &V)
{
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(A);
  l = es.eigenvalues();
  V = es.eigenvectors();
  const double lo = l(1) - l(0), hi = l(2) - l(1);
  if (!(std::min(lo, hi) < 1e-2 * (lo + hi))) return;    // well separated (or all equal): accurate as is
  const int k = lo < hi ? 2 : 0, i = lo < hi ? 0 : 1;    // k: the distinct one, (i, i+1): the pair
  const Vec3 vk = V.col(k);
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = (V.col(i) - vk.dot(V.col(i)) * vk).normalized();
  B.col(1) = vk.cross(B.col(0));
  Eigen::Matrix2d M = B.transpose() * A * B;
  Eigen::JacobiRotation<double> J;
  if (J.makeJacobi(M, 0, 1)) {
    M.applyOnTheLeft(0, 1, J.adjoint());
    M.applyOnTheRight(0, 1, J);
    B.applyOnTheRight(0, 1, J);
  }
  const int s = M(0, 0) <= M(1, 1) ? 0 : 1;
  l(i) = M(s, s);
  l(i + 1) = M(1 - s, 1 - s);
  V.col(i) = B.col(s);
  V.col(i + 1) = B.col(1 - s);
}
}    // namespace tensor_detail

// Green-Lagrange strain E = (F^T F - I)/2
inline Mat3 green_lagrange(const Mat3 &F)
{
  return 0.5 * (F.transpose() * F - Mat3::Identity());
}

// Hencky (Lagrangian) strain 1/2 ln(F^T F) from the closed-form symmetric eigensolver
inline Mat3 log_strain(const Mat3 &F)
{
  Vec3 l;
  Mat3 V;
  tensor_detail::sym_eigen(F.transpose() * F, l, V);
  return V * Vec3(0.5 * l.array().log()).asDiagonal() * V.transpose();
}

// deviatoric part m - tr(m)/3 I
inline Mat3 deviator(const Mat3 &m)
{
  return m - (m.trace() / 3.0) * Mat3::Identity();
}

// von Mises equivalent stress sqrt(3/2 s:s), s = deviator of sigma
inline double von_mises(const Mat3 &sigma)
{
  return std::sqrt(1.5 * deviator(sigma).squaredNorm());
}

// principal stretches (ascending) of V = F R^T and the quaternion (w >= 0) of its right-handed eigenbasis
inline bool stretch_ellipsoid(const Mat3 &F, Vec3 &stretches, Eigen::Quaterniond &q)
{
  Mat3 R, U;
  if (!polar_decomposition(F, R, U)) return false;
  const Mat3 S = F * R.transpose();
  Mat3 E;
  tensor_detail::sym_eigen(0.5 * (S + S.transpose()), stretches, E);
  if (E.determinant() < 0.0) E.col(2) = -E.col(2);
  q = Eigen::Quaterniond(E);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return true;
}

// the ellipsoid S (symmetric positive definite: squared half-axes along its eigenvectors)
// with the ratio of its largest to its smallest half-axis limited to aspect (>= 1): the
// logarithms of the half-axes about their mean are scaled down, the axes kept, and the
// whole scaled so that its thickness across the unit vector n, sqrt(n . S n), stays.
// S itself where the ratio is within the limit.
inline Mat3 limit_aspect(const Mat3 &S, double aspect, const Vec3 &n)
{
  Vec3 l;
  Mat3 V;
  tensor_detail::sym_eigen(S, l, V);
  const Vec3 ln = l.array().log();
  const double spread = 0.5 * (ln(2) - ln(0)), limit = std::log(aspect);
  if (!(spread > limit)) return S;
  const double mean = ln.sum() / 3.0, t = limit / spread;
  const Mat3 out = V * Vec3((mean + t * (ln.array() - mean)).exp()).asDiagonal() * V.transpose();
  return (n.dot(S * n) / n.dot(out * n)) * out;
}

}    // namespace TLSPH
#endif
