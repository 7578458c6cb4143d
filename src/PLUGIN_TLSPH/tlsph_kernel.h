/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: SPH smoothing kernels (header-only, no LAMMPS dependency).

   h is the SUPPORT radius: W(r) = 0 for r >= h.  q = r/h in [0,1), dim = 2 or 3.
   Every kernel is normalised so that its integral over R^dim is 1.

   wendland  (Wendland C2)
     3D: W = 21/(2 pi h^3) (1-q)^4 (1+4q)      2D: W = 7/(pi h^2) (1-q)^4 (1+4q)
     dW/dr = C/h^(dim+1) * (-20 q (1-q)^3)
   cubic     (M4 cubic spline; the classic smoothing length is h/2), s = 2q
     W = sigma/(h/2)^dim f(s),  sigma = 1/pi (3D), 10/(7 pi) (2D)
     f(s) = 1 - 1.5 s^2 + 0.75 s^3  (s < 1),   0.25 (2-s)^3  (1 <= s < 2)
     dW/dr = sigma/(h/2)^dim * (2/h) f'(s),  f'(s) = -3 s + 2.25 s^2  or  -0.75 (2-s)^2
   spiky     (Desbrun & Gascuel / Mueller et al.)
     3D: W = 15/(pi h^6) (h-r)^3,  dW/dr = -45/(pi h^6) (h-r)^2
     2D: W = 10/(pi h^5) (h-r)^3,  dW/dr = -30/(pi h^5) (h-r)^2
------------------------------------------------------------------------- */
#ifndef TLSPH_KERNEL_H
#define TLSPH_KERNEL_H

#include <cmath>
#include <cstring>
#include <initializer_list>

namespace TLSPH {

enum class KernelKind { WENDLAND_C2, CUBIC_SPLINE, SPIKY };

namespace kernel_detail {
constexpr double PI = 3.14159265358979323846;
// normalisation C of W = C/h^dim g(q) for each kind, indexed [kind][dim==3]
constexpr double NORM[3][2] = {
    {7.0 / PI, 21.0 / (2.0 * PI)},               // wendland: g = (1-q)^4 (1+4q)
    {40.0 / (7.0 * PI), 8.0 / PI},               // cubic: sigma 2^dim, g = f(2q)
    {10.0 / PI, 15.0 / PI}};                     // spiky: g = (1-q)^3
}    // namespace kernel_detail

// particle spacing l0 = V^(1/dim) of a particle of volume V (an area in 2d)
inline double spacing(double vol, int dim)
{
  return dim == 3 ? std::cbrt(vol) : std::sqrt(vol);
}

// one partner's vector of the shape matrix (Eq. 7), V_j W'(|X_ij|) / |X_ij| X_ij = V_j grad W:
// M = sum_j s_j (x) X_ij and the corrected gradient g_ij = M^-T s_j (Eq. 8)
template <class V> inline V shape_vector(double vj, double dw, const V &dX, double r)
{
  return (vj * dw / r) * dX;
}

// the kernel at one support radius h: W, dW/dr and dW/dr / r with no division per call
// (1/h and the normalisation taken once), for the loops over many pairs at one support
struct KernelAt {
  KernelKind kind;
  double ih, cw, cdw;    // 1/h, C/h^dim, C/h^(dim+1)

  // kernel value, normalised so that its integral over R^dim is 1
  double w(double r) const
  {
    const double q = r * ih;
    if (!(q < 1.0)) return 0.0;
    const double t = 1.0 - q;
    switch (kind) {
      case KernelKind::WENDLAND_C2:
        return cw * (t * t) * (t * t) * (1.0 + 4.0 * q);
      case KernelKind::CUBIC_SPLINE: {
        const double s = 2.0 * q;
        if (s < 1.0) return cw * (1.0 - s * s * (1.5 - 0.75 * s));
        const double u = 2.0 - s;
        return cw * 0.25 * u * u * u;
      }
      case KernelKind::SPIKY:
        return cw * t * t * t;
    }
    return 0.0;
  }

  // dW/dr (<= 0 inside the support)
  double dw(double r) const
  {
    const double q = r * ih;
    if (!(q < 1.0)) return 0.0;
    const double t = 1.0 - q;
    switch (kind) {
      case KernelKind::WENDLAND_C2:
        return -20.0 * cdw * q * t * t * t;
      case KernelKind::CUBIC_SPLINE: {
        const double s = 2.0 * q;
        if (s < 1.0) return 2.0 * cdw * s * (2.25 * s - 3.0);
        const double u = 2.0 - s;
        return -1.5 * cdw * u * u;
      }
      case KernelKind::SPIKY:
        return -3.0 * cdw * t * t;
    }
    return 0.0;
  }

  // dW/dr / r for r > 0, the factor of a kernel gradient along the separation; for the
  // Wendland kernel and the cubic spline's inner part without a division (q / r = 1/h)
  double dw_over_r(double r) const
  {
    const double q = r * ih;
    if (!(q < 1.0)) return 0.0;
    const double t = 1.0 - q;
    switch (kind) {
      case KernelKind::WENDLAND_C2:
        return -20.0 * cdw * ih * t * t * t;
      case KernelKind::CUBIC_SPLINE: {
        const double s = 2.0 * q;
        if (s < 1.0) return 4.0 * cdw * ih * (2.25 * s - 3.0);
        const double u = 2.0 - s;
        return -1.5 * cdw * u * u / r;
      }
      case KernelKind::SPIKY:
        return -3.0 * cdw * t * t / r;
    }
    return 0.0;
  }
};

// h is the SUPPORT radius: W(r) = 0 for r >= h.  dim is 2 or 3.
struct Kernel {
  KernelKind kind = KernelKind::WENDLAND_C2;
  int dim = 3;

  KernelAt at(double h) const
  {
    const double ih = 1.0 / h;
    const double cw = kernel_detail::NORM[static_cast<int>(kind)][dim == 3] * (dim == 3 ? ih * ih * ih : ih * ih);
    return {kind, ih, cw, cw * ih};
  }
  // kernel value, normalised so that its integral over R^dim is 1
  double w(double r, double h) const { return at(h).w(r); }
  // dW/dr (<= 0 inside the support)
  double dw(double r, double h) const { return at(h).dw(r); }
};

// "wendland", "cubic", "spiky"
inline const char *kernel_name(KernelKind k)
{
  switch (k) {
    case KernelKind::WENDLAND_C2: return "wendland";
    case KernelKind::CUBIC_SPLINE: return "cubic";
    case KernelKind::SPIKY: return "spiky";
  }
  return "unknown";
}

// inverse of kernel_name, false (out untouched) if unknown
inline bool parse_kernel(const char *name, KernelKind &out)
{
  if (!name) return false;
  for (KernelKind k : {KernelKind::WENDLAND_C2, KernelKind::CUBIC_SPLINE, KernelKind::SPIKY})
    if (std::strcmp(name, kernel_name(k)) == 0) {
      out = k;
      return true;
    }
  return false;
}

}    // namespace TLSPH
#endif
