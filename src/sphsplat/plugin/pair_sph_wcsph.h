/* -*- c++ -*- ----------------------------------------------------------
   sphsplat plugin: pair style sph/wcsph
   Weakly compressible SPH for free-surface liquids (Zhang, Zhang & Zheng's
   formulation with the stabilisation options a droplet impact needs).
   See docs/styles/pair_sph_wcsph.md.
------------------------------------------------------------------------- */

#ifndef SPHSPLAT_PAIR_SPH_WCSPH_H
#define SPHSPLAT_PAIR_SPH_WCSPH_H

#include "pair.h"
#include "sph_kernel.h"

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
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  void finish() override;

  // kernel value and radial derivative dW/dr at distance r for smoothing length h
  // (public so a unit test can call them through the library interface)
  double kernel_w(double r, double h) const;
  double kernel_dwdr(double r, double h) const;
  enum { CUBIC = SPHSPLAT::Kernel::CUBIC, LUCY = SPHSPLAT::Kernel::LUCY, WENDLAND = SPHSPLAT::Kernel::WENDLAND };
  int kernel_kind() const { return kernel; }
  // the constants of kernel_wF for a type pair: 1/h (cubic) or 1/2h, the dW/dr and the W prefactors
  void kernel_consts(int itype, int jtype, double &ki, double &kd, double &a) const
  {
    ki = kinv[itype][jtype];
    kd = kdn[itype][jtype];
    a = kw[itype][jtype];
  }
  // W and (dW/dr)/r at r for a type pair, from the constants cached by init_one
  // (for fix sph/shift, which loops over the same pairs)
  void kernel_wF(double r, int itype, int jtype, double &w, double &F) const
  {
    const double ki = kinv[itype][jtype], kd = kdn[itype][jtype], a = kw[itype][jtype];
    const double q = r * ki;
    if (kernel == CUBIC) {
      if (q < 1.0) {
        w = a * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
        F = kd * ki * (-2.0 + 1.5 * q);
      } else if (q < 2.0) {
        const double t = 2.0 - q;
        w = a * t * t * t * (1.0 / 6.0);
        F = -kd * 0.5 * t * t / r;
      } else {
        w = F = 0.0;
      }
      return;
    }
    if (q >= 1.0) {
      w = F = 0.0;
      return;
    }
    const double t = 1.0 - q;
    if (kernel == WENDLAND) {
      w = a * t * t * t * t * (1.0 + 4.0 * q);
      F = -kd * ki * t * t * t;
    } else {
      w = a * (1.0 + 3.0 * q) * t * t * t;
      F = -kd * ki * t * t;
    }
  }

 protected:
  enum { EOS_LINEAR = 0, EOS_TAIT = 1 };
  enum { VISC_MORRIS = 0, VISC_TENSOR = 1 };
  enum { DENSITY_CONTINUITY = 0, DENSITY_SUMMATION = 1 };
  enum { COMM_RHO = 0, COMM_EPS = 1, COMM_WALLV = 2, COMM_VEST = 3, COMM_LCORR = 4 };
  enum { FLUID = 0, WALL = 1, FROZEN = 2 };
  int visc;               // VISC_MORRIS (laminar, Morris 1997) or VISC_TENSOR (paper eqs. 8-9)
  int density;            // DENSITY_CONTINUITY (eq. 1) or DENSITY_SUMMATION (eq. 7)
  int commflag;           // what pack/unpack currently move
  int nmax;               // allocated length of the per-atom work arrays
  double *rhosum;         // eq. 7 accumulator
  double **eps;           // strain-rate tensor eq. 9, 6 components xx yy zz xy xz yz
  double **lcorr;         // its kernel-gradient correction L = M^-1 (Bonet & Lok 1999), symmetric, 6 components
  double **wallv;         // boundary particles: sum_f v_f W, sum_f W, then the extrapolated velocity
  int kernel;             // CUBIC, LUCY or WENDLAND (C2)
  int eos;                // EOS_LINEAR or EOS_TAIT
  double delta;           // delta-SPH density diffusion coefficient (0: off)
  double alpha;           // Monaghan artificial viscosity coefficient (0: off)
  double tensile_eps;     // Monaghan (2000) tensile-instability correction epsilon (0: off)
  double tensile_dp;      // its reference spacing (the initial particle spacing)
  double pfloor;          // pressure floor (Pa): p = max(p, pfloor); -inf: none
  int cavitate;           // 1: keyword cavitation P, the pressure floor and the matching density floor
  double density_at(double p, int type) const;    // the equation of state's inverse
  int *isbnd;             // per type: FLUID, WALL (no-slip drag, heat) or FROZEN (also pressure)
  int nboundary;          // number of boundary types
  double latent, tmelt;   // latent heat (J/kg) and melting point (K) of the enthalpy model; latent 0: none
  double *rho0, *soundspeed;   // per type
  double *conductivity;        // per type thermal conductivity (W/m/K); 0 everywhere: no heat term
  int heat;                    // 1 if any conductivity > 0
  double **cut, **hsmooth, **viscosity;  // per type pair: support radius, h, dynamic viscosity

  double pressure(double rho, int type) const;
  int dim;                // spatial dimension, cached at init
  double *pr2;            // per atom (local + ghost): p / rho^2 of this step
  double *invrho;         // per atom: 1 / rho
  double **kinv, **kdn;   // per type pair: 1/h (cubic) or 1/(2h) (Lucy, Wendland), and the dW/dr prefactor
  double **kw;            // per type pair: W's prefactor
  double **mu2, **eta2;   // per type pair: 2 mu and the Morris regulariser 0.01 h^2
  double **dcoef;         // per type pair: 2 delta h (c_i + c_j) / 2 of the delta-SPH term
  double **kcond;         // per type pair: 4 k_i k_j / (k_i + k_j), 0 unless both conduct
  double **wallD;         // per type pair: the wall repulsion's D (paper eq. 13, m^2/s^2), 0: none
  double **wallr0sq;      // and its range r0, squared
  double *temp;           // per atom: temperature of this step (with heat conduction)
  int fastpath;           // 1: the fused, compile-time specialised loop where it applies
  // per-i pair buffers of the fused loop: j (pass 1, without a sub-list), then PB_N doubles per pair
  enum { PB_DX = 0, PB_DY, PB_DZ, PB_RSQ, PB_FX, PB_FY, PB_FZ, PB_DRHO, PB_DRHOI, PB_DE, PB_FPAIR, PB_N };
  int npairbuf;
  int *pj;
  double *pbuf;
  void grow_pairbuf(int n);
  // per-atom inputs and outputs of the fused loop, packed (one cache line per atom in 2D)
  size_t npackin, npackout;
  double *packin, *packout;
  bigint pack_ncalls;     // the neighbour build whose atom order the packed masses follow
  bool grow_pack(int n, int in_stride, int out_stride);    // true: reallocated
  // the neighbour list split into fluid-fluid and boundary pairs, redone after each build
  int nsplit_i;
  bigint nsplit_j;
  int *split_off, *split_j;
  bigint split_ncalls;
  int **split_list_ptr;
  int split_inum;
  int split_maxff;        // most fluid-fluid pairs of one i
  void split_list();
  void split_refresh();    // split_list() if the neighbour list was rebuilt since
  // the fused loop's own Verlet sub-list: the fluid-fluid pairs within support + subskin,
  // filtered from the split list and redone only when a particle has moved subskin/2 since
  // (complete by the triangle inequality, LAMMPS's list being complete within the support)
  double subskin;         // metres (init_style: subskin_set x the neighbour skin); 0: off
  double subskin_set;     // keyword subskin: a fraction of the neighbour skin
  int nsub_i;
  bigint nsub_j, nsub_x;
  int *sub_off, *sub_j;   // CSR: the fluid-fluid pairs, then (from subw_off) those with a boundary
  int *subw_off;
  double *sub_x;          // positions at the sub-lists' build, 3 per atom
  double *subw_F;         // (dW/dr)/r of each boundary sub-list pair, from the wall-velocity pass
  bigint nsubw_F;
  int wallF_valid;        // subw_F holds this step's values
  int use_sub;            // this step's fused loop runs on the sub-lists
  int sub_valid;          // 0: redo the sub-list at the next step (a split, a new run)
  bigint nsub_builds;     // sub-list builds in this run (printed by finish(), read by a test)
  void sub_update();      // rebuild the sub-lists if stale or a particle moved subskin/2
  void sub_build();
  // the local and ghost atoms of this style's types, redone after each neighbour build
  int nsph_run, nfl_run, nbd_run, nsph_max;
  int *sph_run;           // runs [start, end) of consecutive such atoms
  int *fl_run;            // the same for its fluid atoms (not boundary, not frozen)
  int *bd_run;            // and for its boundary and frozen atoms
  template <class F> static void each_in_runs(const int *run, int nrun, F &&f)
  {
    for (int r = 0; r < nrun; r++)
      for (int k = run[2 * r]; k < run[2 * r + 1]; k++) f(k);
  }
  template <class F> void each_fluid(F &&f) const { each_in_runs(fl_run, nfl_run, f); }
  template <class F> void each_sph(F &&f) const { each_in_runs(sph_run, nsph_run, f); }
  template <class F> void each_boundary(F &&f) const { each_in_runs(bd_run, nbd_run, f); }
  bigint sph_ncalls;
  int sph_nlocal, sph_nall;
  void sph_atoms();
  // the fluid-fluid pair constants when every fluid type pair shares them
  struct {
    double cutsq, kinv, kdn, mu2, eta2, dcoef, kcond;
  } uf;
  bool uniform_fluid();
  double general_pair(int i, int j, int itype, int jtype, double dx, double dy, double dz, double rsq,
                      double *acc);
  void eval_general();
  template <int EVFLAG> void eval_fast_dispatch();
  template <int KERNEL, int DIM, int HEAT, int EVFLAG> void eval_fast();
  double kernel_F(double r, int itype, int jtype) const;
  // eq. 13's force along x_ij on the pair's fluid particle, over r^2 (0 beyond r0 or without it)
  double wall_fpair(double rsq, int itype, int jtype) const;   // (dW/dr) / r, from the cached constants
  double temperature(double e, double cv) const;
  void grow_work();
  void compute_summation_density();
  void compute_strain_rate();
  void compute_wall_velocity();
  // calls f(i, j, itype, jtype, dx, dy, dz, rsq) for every listed pair within the cutoff
  template <class F> void each_pair(F &&f);
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
