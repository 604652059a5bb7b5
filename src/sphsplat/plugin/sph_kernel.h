/* -*- c++ -*- ----------------------------------------------------------
   sphsplat: the SPH kernels, defined once.

   Every style and fix of the plugin that evaluates a kernel takes it from here.  Each kernel
   has compact support 2h; `dim` is 2 or 3.  Normalisations (integral of W over the plane or
   space = 1):
     cubic    (Monaghan & Lattanzio 1985 B-spline, the paper's eq. 10), q = r/h:
              W = a (2/3 - q^2 + q^3/2) for q < 1, a (2 - q)^3 / 6 for 1 <= q < 2,
              a = 15/(7 pi h^2) in 2D, 3/(2 pi h^3) in 3D
     lucy     (Lucy 1977), q = r/(2h):  W = b (1 + 3q)(1 - q)^3,
              b = 5/(pi (2h)^2) in 2D, 105/(16 pi (2h)^3) in 3D
     wendland (Wendland C2), q = r/(2h):  W = A (1 - q)^4 (1 + 4q),
              A = 7/(pi (2h)^2) in 2D, 21/(2 pi (2h)^3) in 3D

   Three layers, each written once per kernel:
     Pair       the constants of one type pair (h, dim folded in): q = r qinv, the dW/dr
                prefactor dn, W's prefactor wn; cached by the pair style per type pair.
     w, F, wF   W(r), the pair factor F = (dW/dr)/r (grad_i W_ij = F x_ij) and both at once,
                with branches on the kernel's shells: the reference loops.
     Fused      the same kernels branch-free ((x)_+ = max(x, 0), so every kernel is 0 beyond
                its support) with the constants a SIMD loop hoists: grad_num<KIND>(q) is the
                numerator of F, F = grad_num / r for the kernels whose F keeps a 1/r
                (grad_over_r<KIND>) and F = grad_num otherwise; fused_w<KIND>(q) is W.
   To add a kernel: a Kind, its name in kind_from_name() (and in config.KERNELS), its
   normalisation in norm(), its constants in pair_consts(), and its shells in Pair::w,
   Pair::F, grad_num and fused_w below.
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

/* one type pair's kernel: q = r qinv (qinv = 1/h for the cubic spline, 1/(2h) otherwise),
     cubic:    dW/dr = dn (-2 q + 1.5 q^2) or -dn (2 - q)^2 / 2,  dn = a / h
     lucy:     dW/dr = -dn q (1 - q)^2,                         dn = 12 b / (2h)
     wendland: dW/dr = -dn q (1 - q)^3,                         dn = 20 A / (2h)
   and wn, W's prefactor a, b or A (as dn / (qinv c), c = 1, 12, 20) */

struct Pair {
  int kind;
  double qinv, dn, wn;

  // W(r)
  double w(double r) const
  {
    const double q = r * qinv;
    if (kind == CUBIC) {
      if (q < 1.0) return wn * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
      if (q < 2.0) {
        const double t = 2.0 - q;
        return wn * t * t * t * (1.0 / 6.0);
      }
      return 0.0;
    }
    if (q >= 1.0) return 0.0;
    const double t = 1.0 - q;
    if (kind == WENDLAND) return wn * t * t * t * t * (1.0 + 4.0 * q);
    return wn * (1.0 + 3.0 * q) * t * t * t;
  }

  // F = (dW/dr) / r: grad_i W_ij = F x_ij, F <= 0
  double F(double r) const
  {
    const double q = r * qinv;
    if (kind == CUBIC) {
      if (q < 1.0) return dn * qinv * (-2.0 + 1.5 * q);
      if (q < 2.0) return -dn * 0.5 * (2.0 - q) * (2.0 - q) / r;
      return 0.0;
    }
    if (q >= 1.0) return 0.0;
    if (kind == WENDLAND) return -dn * qinv * (1.0 - q) * (1.0 - q) * (1.0 - q);
    return -dn * qinv * (1.0 - q) * (1.0 - q);
  }

  // both
  void wF(double r, double &wr, double &Fr) const
  {
    wr = w(r);
    Fr = F(r);
  }
};

inline Pair pair_consts(int kind, double h, int dim)
{
  Pair p;
  p.kind = kind;
  const double a = norm(kind, h, dim);
  if (kind == CUBIC) {
    p.qinv = 1.0 / h;
    p.dn = a / h;
  } else {
    const double sup = 2.0 * h;
    p.qinv = 1.0 / sup;
    p.dn = ((kind == WENDLAND) ? 20.0 : 12.0) * a / sup;
  }
  p.wn = p.dn / p.qinv / (kind == CUBIC ? 1.0 : (kind == WENDLAND ? 20.0 : 12.0));
  return p;
}

// W(r, h) and dW/dr (r, h), for a single evaluation (the pair styles cache Pair per type pair)
inline double w(int kind, double r, double h, int dim)
{
  return pair_consts(kind, h, dim).w(r);
}

inline double dwdr(int kind, double r, double h, int dim)
{
  return r > 0.0 ? pair_consts(kind, h, dim).F(r) * r : 0.0;
}

/* the branch-free forms for SIMD loops (no branch on q; every kernel is 0 beyond its
   support, so a loop may run over pairs a little beyond it), with the constants hoisted */

struct Fused {
  double qinv, g1, g2, wn;
  explicit Fused(const Pair &p) :
      qinv(p.qinv), g1(p.kind == CUBIC ? 2.0 * p.dn : -p.dn * p.qinv), g2(0.5 * p.dn), wn(p.wn)
  {
  }
};

// (x)_+ for a double or a compiler vector of doubles (in a vectorised loop of doubles, the form
// that compiles to one max)
template <class T> inline T pos(T x)
{
  return x < T{} ? T{} : x;
}

// F = grad_num / r where grad_over_r, F = grad_num elsewhere; T: double or a vector of doubles
template <int KIND> constexpr bool grad_over_r = (KIND == CUBIC);

template <int KIND, class T> inline T grad_num(T q, const Fused &c)
{
  if (KIND == CUBIC) {
    // W = a [(2 - q)_+^3 - 4 (1 - q)_+^3] / 6, so dW/dr = (a/h) [2 (1 - q)_+^2 - (2 - q)_+^2 / 2]
    const T t = pos<T>(2.0 - q), u = pos<T>(1.0 - q);
    return c.g1 * u * u - c.g2 * t * t;
  }
  const T t = pos<T>(1.0 - q);
  if (KIND == WENDLAND) return c.g1 * t * t * t;
  return c.g1 * t * t;
}

template <int KIND, class T> inline T fused_w(T q, const Fused &c)
{
  if (KIND == CUBIC) {
    const T t = pos<T>(2.0 - q), u = pos<T>(1.0 - q);
    return c.wn * (t * t * t - 4.0 * u * u * u) * (1.0 / 6.0);
  }
  const T t = pos<T>(1.0 - q);
  if (KIND == WENDLAND) return c.wn * t * t * t * t * (1.0 + 4.0 * q);
  return c.wn * (1.0 + 3.0 * q) * t * t * t;
}

// F at r (q = r qinv) from grad_num
template <int KIND, class T> inline T fused_F(T q, T r, const Fused &c)
{
  if (grad_over_r<KIND>) return grad_num<KIND, T>(q, c) / r;
  return grad_num<KIND, T>(q, c);
}

}    // namespace Kernel
}    // namespace SPHSPLAT

#endif
