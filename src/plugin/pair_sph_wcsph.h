/* -*- c++ -*- ----------------------------------------------------------
   sphsplat plugin: pair style sph/wcsph
   Weakly compressible SPH for free-surface liquids (Zhang, Zhang & Zheng's
   formulation with the stabilisation options a droplet impact needs).
   See docs/styles/pair_sph_wcsph.md.
------------------------------------------------------------------------- */

#ifndef SPHSPLAT_PAIR_SPH_WCSPH_H
#define SPHSPLAT_PAIR_SPH_WCSPH_H

#include "pair.h"

namespace LAMMPS_NS {

class PairSPHWCSPH : public Pair {
 public:
  PairSPHWCSPH(class LAMMPS *);
  ~PairSPHWCSPH() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void *extract(const char *, int &) override;

  // kernel value and radial derivative dW/dr at distance r for smoothing length h
  // (public so a unit test can call them through the library interface)
  double kernel_w(double r, double h) const;
  double kernel_dwdr(double r, double h) const;

 protected:
  enum { CUBIC = 0, LUCY = 1 };
  enum { EOS_LINEAR = 0, EOS_TAIT = 1 };
  int kernel;             // CUBIC or LUCY
  int eos;                // EOS_LINEAR or EOS_TAIT
  double delta;           // delta-SPH density diffusion coefficient (0: off)
  double alpha;           // Monaghan artificial viscosity coefficient (0: off)
  double tensile_eps;     // Monaghan (2000) tensile-instability correction epsilon (0: off)
  double tensile_dp;      // its reference spacing (the initial particle spacing)
  double pfloor;          // pressure floor (Pa): p = max(p, pfloor); -inf: none
  int boundary_type;      // atom type of boundary particles (no-slip drag only), 0: none
  double *rho0, *soundspeed;   // per type
  double **cut, **hsmooth, **viscosity;  // per type pair: support radius, h, dynamic viscosity

  double pressure(double rho, int type) const;
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
