/* -*- c++ -*- ----------------------------------------------------------
   sphsplat: the SPH kernels, defined once.

   Every style and fix of the plugin that evaluates a kernel takes it from here.  Each kernel
   has compact support 2h; `dim` is 2 or 3.  Normalisations (integral of W over the plane or
   space = 1):
     cubic    (Monaghan & Lattanzio 1985 B-spline, the paper's eq. 10), s = r/h:
              W = a (2/3 - s^2 + s^3/2) for s < 1, a (2 - s)^3 / 6 for 1 <= s < 2,
              a = 15/(7 pi h^2) in 2D, 3/(2 pi h^3) in 3D
     lucy     (Lucy 1977), u = r/(2h):  W = b (1 + 3u)(1 - u)^3,
              b = 5/(pi (2h)^2) in 2D, 105/(16 pi (2h)^3) in 3D
     wendland (Wendland C2), u = r/(2h):  W = A (1 - u)^4 (1 + 4u),
              A = 7/(pi (2h)^2) in 2D, 21/(2 pi (2h)^3) in 3D
   To add a kernel: a Kind, its W and dW/dr here, its name in kind_from_name().
------------------------------------------------------------------------- */

#ifndef SPHSPLAT_SPH_KERNEL_H
#define SPHSPLAT_SPH_KERNEL_H

#include <cstring>

namespace SPHSPLAT {
namespace Kernel {

enum Kind { CUBIC = 0, LUCY = 1, WENDLAND = 2 };

static constexpr double PI = 3.14159265358979323846;

// the name a deck gives (pair_style sph/wcsph <kernel> ...); -1 if unknown
inline int kind_from_name(const char *name)
{
  if (strcmp(name, "cubic") == 0) return CUBIC;
  if (strcmp(name, "lucy") == 0) return LUCY;
  if (strcmp(name, "wendland") == 0) return WENDLAND;
  return -1;
}

// the normalisation factor a (cubic, per h^dim) or b, A (Lucy, Wendland, per (2h)^dim)
inline double norm(int kind, double h, int dim)
{
  if (kind == CUBIC) return (dim == 2) ? 15.0 / (7.0 * PI * h * h) : 3.0 / (2.0 * PI * h * h * h);
  const double s = 2.0 * h;
  if (kind == WENDLAND) return (dim == 2) ? 7.0 / (PI * s * s) : 21.0 / (2.0 * PI * s * s * s);
  return (dim == 2) ? 5.0 / (PI * s * s) : 105.0 / (16.0 * PI * s * s * s);
}

// W(r, h)
inline double w(int kind, double r, double h, int dim)
{
  const double a = norm(kind, h, dim);
  if (kind == CUBIC) {
    const double s = r / h;
    if (s < 1.0) return a * (2.0 / 3.0 - s * s + 0.5 * s * s * s);
    if (s < 2.0) return a * (2.0 - s) * (2.0 - s) * (2.0 - s) / 6.0;
    return 0.0;
  }
  const double u = r / (2.0 * h);
  if (u >= 1.0) return 0.0;
  const double t = 1.0 - u;
  if (kind == WENDLAND) return a * t * t * t * t * (1.0 + 4.0 * u);
  return a * (1.0 + 3.0 * u) * t * t * t;
}

// dW/dr (r, h)
inline double dwdr(int kind, double r, double h, int dim)
{
  const double a = norm(kind, h, dim);
  if (kind == CUBIC) {
    const double s = r / h;
    if (s < 1.0) return a * (-2.0 * s + 1.5 * s * s) / h;
    if (s < 2.0) return -a * 0.5 * (2.0 - s) * (2.0 - s) / h;
    return 0.0;
  }
  const double sup = 2.0 * h;
  const double u = r / sup;
  if (u >= 1.0) return 0.0;
  const double t = 1.0 - u;
  if (kind == WENDLAND) return -20.0 * a * u * t * t * t / sup;
  return -12.0 * a * u * t * t / sup;
}

}    // namespace Kernel
}    // namespace SPHSPLAT

#endif
