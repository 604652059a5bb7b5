/* ----------------------------------------------------------------------
   sphsplat plugin: pair style sph/wcsph

   For each pair i,j within the kernel support (x_ij = x_i - x_j, v_ij = v_i - v_j,
   F_ij = (dW/dr)/r, so grad_i W_ij = F_ij x_ij):
     momentum (paper eq. 8, symmetric form)
       m_i dv_i/dt += -m_i m_j (p_i/rho_i^2 + p_j/rho_j^2) F_ij x_ij
     viscosity (Morris, Fox & Zhu 1997; dynamic viscosity mu per type pair)
       m_i dv_i/dt += m_i m_j 2 mu / (rho_i rho_j) F_ij r^2/(r^2 + 0.01 h^2) v_ij
     continuity (paper eq. 1)
       drho_i/dt += m_j F_ij (x_ij . v_ij)
     optional delta-SPH density diffusion (Molteni & Colagrossi 2009)
       drho_i/dt += 2 delta h c (rho_j - rho_i) (-F_ij) m_j / rho_j
     optional Monaghan artificial viscosity for approaching pairs
   viscosity tensor (keyword viscosity tensor; the paper's eqs. 8-9):
       eps_i^ab = sum_j V_j [v_ji^b d_a W_ij + v_ji^a d_b W_ij] - 2/3 delta^ab sum_j V_j v_ji . grad_i W_ij
       m_i dv_i^a/dt += m_i m_j mu (eps_i^ab / rho_i^2 + eps_j^ab / rho_j^2) F x_ij^b
     (a first pass over pairs builds eps; it is summed over ghosts and sent back to them)
   density summation (keyword density summation; the paper's eq. 7):
       rho_i = sum_j m_j W_ij (self included), recomputed every step; drho stays zero
   enthalpy model (keyword latent L Tm): esph is the specific enthalpy; T = esph/cv below
     cv Tm, Tm while the latent heat L is released, (esph - L)/cv above
   heat conduction (optional 7th pair_coeff argument k, W/m/K, per type; Cleary & Monaghan
   1999), with T = esph / cv of the SPH atom style:
       desph_i/dt += m_j 4 k_i k_j / (k_i + k_j) (T_i - T_j) F_ij / (rho_i rho_j)
     pairwise antisymmetric, so sum_i m_i esph_i is conserved; boundary particles conduct too.
   Optional tensile-instability correction (Monaghan 2000; keyword tensile eps dp):
       m_i dv_i/dt += -m_i m_j (R_i + R_j) (W(r)/W(dp))^4 F_ij x_ij,
       R_i = eps |p_i| / rho_i^2 where p_i < 0, else 0
     a short-range repulsion between particles under tension that stops them pairing
     into chains.
   Optional pressure floor (keyword pfloor P): p = max(p, P); pfloor 0 removes tension,
   which a liquid without surface tension cannot hold at a free surface.
   Equation of state: linear p = c^2 (rho - rho0) (artificial compressibility; the
   paper's eq. 3 with the reference density subtracted, so a free surface is at zero
   pressure) or Tait p = rho0 c^2 / 7 ((rho/rho0)^7 - 1).
   Frozen types (keyword frozen T ...): boundary particles as above that keep their pressure
   (from their density, frozen at capture) and continuity with the fluid, so liquid meeting
   a solidified particle is held off by pressure, as by the liquid it was.
   Optional boundary type (keyword boundary T): particles of type T take no part in
   pressure and continuity; a fluid particle within the support feels only the viscous
   drag towards their velocity, which makes the wall no-slip.  That velocity is
   extrapolated from the fluid (Adami, Hu & Adams 2012): v_b = 2 v_wall - sum_f v_f W_bf /
   sum_f W_bf, v_wall = the boundary particle's own (zero for a fixed substrate), so the
   no-slip plane lies midway between fluid and boundary particles.  Their mass should be
   rho0 times their own volume.
   Uses the SPH package's atom style (rho, drho, vest) and its fix sph integrator.
------------------------------------------------------------------------- */

#include "pair_sph_wcsph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

using namespace LAMMPS_NS;

// det M below which the tensor form's kernel-gradient correction is skipped (M = I inside the
// liquid on a lattice; one eigenvalue near 1/2 at a flat free surface, det about 1/2)
static constexpr double LCORR_MIN_DET = 0.25;

static constexpr double MY_PI = 3.14159265358979323846;

/* ---------------------------------------------------------------------- */

PairSPHWCSPH::PairSPHWCSPH(LAMMPS *lmp) : Pair(lmp)
{
  restartinfo = 0;
  single_enable = 0;
  kernel = CUBIC;
  eos = EOS_LINEAR;
  delta = 0.0;
  alpha = 0.0;
  isbnd = nullptr;
  nboundary = 0;
  latent = 0.0;
  tmelt = 0.0;
  pfloor = -HUGE_VAL;
  cavitate = 0;
  tensile_eps = 0.0;
  tensile_dp = 0.0;
  visc = VISC_MORRIS;
  density = DENSITY_CONTINUITY;
  commflag = COMM_RHO;
  nmax = 0;
  rhosum = nullptr;
  eps = nullptr;
  lcorr = nullptr;
  wallv = nullptr;
  pr2 = nullptr;
  invrho = nullptr;
  kinv = kdn = kw = nullptr;
  mu2 = eta2 = dcoef = kcond = nullptr;
  wallD = wallr0sq = nullptr;
  temp = nullptr;
  fastpath = 1;
  npairbuf = 0;
  pj = nullptr;
  pbuf = nullptr;
  npackin = npackout = 0;
  packin = packout = nullptr;
  nsplit_i = nsplit_j = 0;
  split_off = split_j = nullptr;
  split_ncalls = -1;
  split_list_ptr = nullptr;
  split_inum = -1;
  subskin = 0.0;
  subskin_set = 0.2;
  nsub_i = 0;
  nsub_j = nsub_x = 0;
  sub_off = sub_j = subw_off = nullptr;
  use_sub = 0;
  sub_x = nullptr;
  subw_F = nullptr;
  nsubw_F = 0;
  wallF_valid = 0;
  sub_valid = 0;
  nsub_builds = 0;
  nsph_run = nfl_run = nbd_run = nsph_max = 0;
  fl_run = nullptr;
  bd_run = nullptr;
  pack_ncalls = -1;
  split_maxff = 0;
  sph_run = nullptr;
  sph_ncalls = -1;
  sph_nlocal = sph_nall = -1;
  dim = 3;
  comm_forward = 6;
  comm_reverse = 6;
  rho0 = soundspeed = conductivity = nullptr;
  heat = 0;
  cut = hsmooth = viscosity = nullptr;
}

PairSPHWCSPH::~PairSPHWCSPH()
{
  memory->destroy(rhosum);
  memory->destroy(eps);
  memory->destroy(lcorr);
  memory->destroy(wallv);
  memory->destroy(pr2);
  memory->destroy(invrho);
  memory->destroy(temp);
  memory->destroy(pj);
  memory->destroy(pbuf);
  memory->destroy(packin);
  memory->destroy(packout);
  memory->destroy(split_off);
  memory->destroy(split_j);
  memory->destroy(sub_off);
  memory->destroy(subw_off);
  memory->destroy(sub_j);
  memory->destroy(sub_x);
  memory->destroy(subw_F);
  memory->destroy(sph_run);
  memory->destroy(fl_run);
  memory->destroy(bd_run);
  memory->destroy(isbnd);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(hsmooth);
    memory->destroy(viscosity);
    memory->destroy(kinv);
    memory->destroy(kdn);
    memory->destroy(kw);
    memory->destroy(mu2);
    memory->destroy(eta2);
    memory->destroy(dcoef);
    memory->destroy(kcond);
    memory->destroy(wallD);
    memory->destroy(wallr0sq);
    memory->destroy(rho0);
    memory->destroy(soundspeed);
    memory->destroy(conductivity);
  }
}

/* ----------------------------------------------------------------------
   kernels; both have support 2h
   cubic B-spline (paper eq. 10, Monaghan & Lattanzio 1985), S = r/h:
     W = a_d { 2/3 - S^2 + S^3/2 (S<1); (2-S)^3/6 (1<=S<2) },
     a_2 = 15/(7 pi h^2), a_3 = 3/(2 pi h^3)
   Lucy (1977) with support s = 2h, u = r/s:
     W = b_d (1 + 3u)(1 - u)^3, b_2 = 5/(pi s^2), b_3 = 105/(16 pi s^3)
------------------------------------------------------------------------- */

double PairSPHWCSPH::kernel_w(double r, double h) const
{
  return SPHSPLAT::Kernel::w(kernel, r, h, dim);
}

double PairSPHWCSPH::kernel_dwdr(double r, double h) const
{
  return SPHSPLAT::Kernel::dwdr(kernel, r, h, dim);
}

/* temperature of specific enthalpy e: solid below cv Tm, Tm through the latent heat, liquid above */

double PairSPHWCSPH::temperature(double e, double c) const
{
  if (latent <= 0.0) return e / c;
  const double es = c * tmelt;
  if (e <= es) return e / c;
  if (e < es + latent) return tmelt;
  return (e - latent) / c;
}

/* (dW/dr)/r for the main loop, with per-pair constants from init_one (no divisions but 1/r
   in the cubic spline's outer shell); equal to kernel_dwdr(r, h) / r */

/* eq. 13: f = D [(r0/r)^12 - (r0/r)^4] x_ij / r^2 per unit mass of the pair's fluid particle,
   for r < r0 (the force is 0 at r0); returns it times that mass, over |x_ij| factors: the
   force on i is this times x_ij */

inline double PairSPHWCSPH::wall_fpair(double rsq, int itype, int jtype) const
{
  if (!(rsq < wallr0sq[itype][jtype])) return 0.0;
  const double s2 = wallr0sq[itype][jtype] / rsq, s4 = s2 * s2;
  const double mf = atom->mass[isbnd[itype] ? jtype : itype];
  return mf * wallD[itype][jtype] * (s4 * s4 * s4 - s4) / rsq;
}

inline double PairSPHWCSPH::kernel_F(double r, int itype, int jtype) const
{
  const double q = r * kinv[itype][jtype];
  if (kernel == CUBIC) {
    if (q < 1.0) return kdn[itype][jtype] * kinv[itype][jtype] * (-2.0 + 1.5 * q);
    if (q < 2.0) return -kdn[itype][jtype] * 0.5 * (2.0 - q) * (2.0 - q) / r;
    return 0.0;
  }
  if (q >= 1.0) return 0.0;
  if (kernel == WENDLAND) return -kdn[itype][jtype] * kinv[itype][jtype] * (1.0 - q) * (1.0 - q) * (1.0 - q);
  return -kdn[itype][jtype] * kinv[itype][jtype] * (1.0 - q) * (1.0 - q);
}

double PairSPHWCSPH::density_at(double p, int type) const
{
  const double c2 = soundspeed[type] * soundspeed[type];
  if (eos == EOS_LINEAR) return rho0[type] + p / c2;
  const double b = 1.0 + 7.0 * p / (rho0[type] * c2);    // Tait holds no pressure below -rho0 c^2 / 7
  return b > 0.0 ? rho0[type] * pow(b, 1.0 / 7.0) : 0.0;
}

double PairSPHWCSPH::pressure(double rho, int type) const
{
  const double c2 = soundspeed[type] * soundspeed[type];
  double p;
  if (eos == EOS_LINEAR) {
    p = c2 * (rho - rho0[type]);
  } else {
    const double x = rho / rho0[type];
    const double x3 = x * x * x;
    p = rho0[type] * c2 / 7.0 * (x3 * x3 * x - 1.0);
  }
  return p > pfloor ? p : pfloor;
}

/* ---------------------------------------------------------------------- */

void PairSPHWCSPH::grow_work()
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(rhosum);
    memory->destroy(eps);
    memory->destroy(lcorr);
    memory->destroy(wallv);
    memory->destroy(pr2);
    memory->destroy(invrho);
    memory->destroy(temp);
    memory->create(temp, nmax, "pair:temp");
    memory->create(pr2, nmax, "pair:pr2");
    memory->create(invrho, nmax, "pair:invrho");
    memory->create(rhosum, nmax, "pair:rhosum");
    memory->create(eps, nmax, 6, "pair:eps");
    memory->create(lcorr, nmax, 6, "pair:lcorr");
    memory->create(wallv, nmax, 4, "pair:wallv");
  }
}

/* eq. 7: rho_i = sum_j m_j W_ij including i itself; boundary particles take no part */

template <class F> void PairSPHWCSPH::each_pair(F &&f)
{
  double **x = atom->x;
  const int *type = atom->type;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int itype = type[i];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq < cutsq[itype][jtype]) f(i, j, itype, jtype, dx, dy, dz, rsq);
    }
  }
}

void PairSPHWCSPH::compute_summation_density()
{
  double *rho = atom->rho;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  for (int i = 0; i < nall; i++) rhosum[i] = 0.0;
  for (int ii = 0; ii < list->inum; ii++) {    // each particle's own contribution
    const int i = list->ilist[ii];
    if (!isbnd[type[i]]) rhosum[i] += mass[type[i]] * kernel_w(0.0, hsmooth[type[i]][type[i]]);
  }
  each_pair([&](int i, int j, int itype, int jtype, double, double, double, double rsq) {
    if (isbnd[itype] || isbnd[jtype]) return;
    const double w = kernel_w(sqrt(rsq), hsmooth[itype][jtype]);
    rhosum[i] += mass[jtype] * w;
    if (newton_pair || j < nlocal) rhosum[j] += mass[itype] * w;
  });
  commflag = COMM_RHO;
  if (newton_pair) comm->reverse_comm(this, 1);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!isbnd[type[i]]) rho[i] = rhosum[i];
  }
  comm->forward_comm(this, 1);
}

/* eq. 9: the strain-rate tensor of every particle, from estimated velocities */

void PairSPHWCSPH::compute_strain_rate()
{
  double **v = atom->vest;
  const double *rho = atom->rho;
  const double *mass = atom->mass;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;

  // kernel-gradient correction: M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij = -sum_j V_j F x_ij (x) x_ij,
  // L_i = M_i^-1, so that sum_j V_j (x_j - x_i) (x) L_i grad_i W_ij = I: the strain rate of a
  // linear velocity field is exact (the plain sum is off by the kernel's lattice moment, about 1%
  // at h = 1.3 dx, and eq. 8 applies two such sums: measured 2.3% on Poiseuille flow)
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < 6; k++) lcorr[i][k] = 0.0;
  each_pair([&](int i, int j, int itype, int jtype, double dx, double dy, double dz, double rsq) {
    if (rsq == 0.0) return;
    const bool wall_pair = (isbnd[itype] != 0) != (isbnd[jtype] != 0);
    const double F = kernel_F(sqrt(rsq), itype, jtype);    // (dW/dr)/r from the cached constants
    const double m[6] = {-F * dx * dx, -F * dy * dy, -F * dz * dz, -F * dx * dy, -F * dx * dz, -F * dy * dz};
    const double Vj = mass[jtype] / rho[j], Vi = mass[itype] / rho[i];
    if (!isbnd[itype] || wall_pair)
      for (int k = 0; k < 6; k++) lcorr[i][k] += Vj * m[k];
    if ((newton_pair || j < nlocal) && (!isbnd[jtype] || wall_pair))
      for (int k = 0; k < 6; k++) lcorr[j][k] += Vi * m[k];
  });
  commflag = COMM_LCORR;
  if (newton_pair) comm->reverse_comm(this, 6);
  for (int ii = 0; ii < list->inum; ii++) {
    double *L = lcorr[list->ilist[ii]];
    const double a = L[0], b = L[1], c = L[2], d = L[3], e = L[4], f = L[5];    // xx yy zz xy xz yz
    // a deficient kernel (a particle near a free surface or in a fragment, det M small) keeps
    // the plain gradient: the inverse would amplify its one-sided sum
    if (dim == 2) {
      const double det = a * b - d * d;
      if (det > LCORR_MIN_DET) {
        L[0] = b / det; L[1] = a / det; L[3] = -d / det;
      } else {
        L[0] = L[1] = 1.0; L[3] = 0.0;
      }
      L[2] = 1.0; L[4] = L[5] = 0.0;
    } else {
      const double c00 = b * c - f * f, c01 = e * f - d * c, c02 = d * f - b * e;
      const double det = a * c00 + d * c01 + e * c02;
      if (det > LCORR_MIN_DET) {
        L[0] = c00 / det; L[1] = (a * c - e * e) / det; L[2] = (a * b - d * d) / det;
        L[3] = c01 / det; L[4] = c02 / det; L[5] = (d * e - a * f) / det;
      } else {
        L[0] = L[1] = L[2] = 1.0; L[3] = L[4] = L[5] = 0.0;
      }
    }
  }
  comm->forward_comm(this, 6);

  for (int i = 0; i < nall; i++)
    for (int k = 0; k < 6; k++) eps[i][k] = 0.0;
  each_pair([&](int i, int j, int itype, int jtype, double dx, double dy, double dz, double rsq) {
    if (rsq == 0.0) return;
    const double r = sqrt(rsq);
    const double F = kernel_F(r, itype, jtype);
    // a boundary particle shows the fluid its extrapolated velocity (Adami et al. 2012), as in
    // the laminar form, so the no-slip plane lies midway for the tensor form too
    const bool wall_pair = (isbnd[itype] != 0) != (isbnd[jtype] != 0);
    const double *vi = (wall_pair && isbnd[itype]) ? wallv[i] : v[i];
    const double *vj = (wall_pair && isbnd[jtype]) ? wallv[j] : v[j];
    const double ux = vi[0] - vj[0], uy = vi[1] - vj[1], uz = vi[2] - vj[2];
    // -F [u (x) g + g (x) u] + 2/3 delta F (u.g), g = L x_ij (L of the particle it is added to)
    auto add = [&](double *out, const double *L, double Vo) {
      const double gx = L[0] * dx + L[3] * dy + L[4] * dz;
      const double gy = L[3] * dx + L[1] * dy + L[5] * dz;
      const double gz = L[4] * dx + L[5] * dy + L[2] * dz;
      const double tr = 2.0 / 3.0 * (ux * gx + uy * gy + uz * gz);
      out[0] += Vo * (-F * (2.0 * ux * gx - tr));
      out[1] += Vo * (-F * (2.0 * uy * gy - tr));
      out[2] += Vo * (-F * (2.0 * uz * gz - tr));
      out[3] += Vo * (-F * (uy * gx + ux * gy));
      out[4] += Vo * (-F * (uz * gx + ux * gz));
      out[5] += Vo * (-F * (uz * gy + uy * gz));
    };
    const double Vj = mass[jtype] / rho[j], Vi = mass[itype] / rho[i];
    // a boundary particle's own strain rate is the fluid's next to it (from the fluid only)
    if (!isbnd[itype] || wall_pair) add(eps[i], lcorr[i], Vj);
    if ((newton_pair || j < nlocal) && (!isbnd[jtype] || wall_pair)) add(eps[j], lcorr[j], Vi);
  });
  commflag = COMM_EPS;
  if (newton_pair) comm->reverse_comm(this, 6);
  comm->forward_comm(this, 6);
}

/* Adami et al. (2012): the velocity a boundary particle shows the fluid */

void PairSPHWCSPH::compute_wall_velocity()
{
  // over the split list's pairs with a boundary particle only (the fluid-fluid pairs, most of
  // the list, cannot contribute), with the kernel from the cached constants: on the case 5
  // scene (3D, no-slip) this pass took 35% of the run over the whole list
  double **v = atom->vest;
  const double *x = atom->x[0];
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  split_refresh();
  sph_atoms();
  each_boundary([&](int i) {
    for (int k = 0; k < 4; k++) wallv[i][k] = 0.0;
  });
  // with the sub-list, each fluid-boundary pair's F is kept for the force loop (it would
  // compute the same square root and kernel again)
  double *keepF = nullptr;
  if (use_sub) {
    if (subw_off[inum] > nsubw_F) {
      nsubw_F = subw_off[inum] + subw_off[inum] / 4 + 64;
      memory->destroy(subw_F);
      memory->create(subw_F, nsubw_F, "pair:subw_F");
    }
    keepF = subw_F;
  }
  for (int ii = 0; ii < inum; ii++) {
    const int m0 = use_sub ? subw_off[ii] : split_off[2 * ii + 1];
    const int nw = use_sub ? subw_off[ii + 1] - m0 : split_off[2 * ii + 2] - m0;
    if (nw == 0) continue;    // most of a substrate, and the fluid away from it
    const int i = ilist[ii];
    const int itype = type[i];
    const int bi = isbnd[itype];
    const int *wj = use_sub ? sub_j + m0 : split_j + m0;
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    const double *cutsqi = cutsq[itype];
    // a boundary i sums its fluid neighbours in registers, a fluid i adds its velocity to its
    // boundary neighbours' sums (adding to wallv[i] pair by pair chained every pair through
    // memory)
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    const double vi0 = v[i][0], vi1 = v[i][1], vi2 = v[i][2];
    for (int jj = 0; jj < nw; jj++) {
      const int j = wj[jj];
      const int jtype = type[j];
      if ((bi != 0) == (isbnd[jtype] != 0)) continue;    // boundary-boundary
      const double dx = xi - x[3 * j], dy = yi - x[3 * j + 1], dz = zi - x[3 * j + 2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cutsqi[jtype]) continue;
      double w, F;
      kernel_wF(sqrt(rsq), itype, jtype, w, F);
      if (keepF) keepF[m0 + jj] = F;
      if (bi) {
        s[0] += v[j][0] * w;
        s[1] += v[j][1] * w;
        s[2] += v[j][2] * w;
        s[3] += w;
      } else if (newton_pair || j < nlocal) {    // (a ghost boundary's sum is not ours)
        double *wb = wallv[j];
        wb[0] += vi0 * w;
        wb[1] += vi1 * w;
        wb[2] += vi2 * w;
        wb[3] += w;
      }
    }
    if (bi)
      for (int k = 0; k < 4; k++) wallv[i][k] += s[k];
  }
  wallF_valid = keepF != nullptr;
  commflag = COMM_WALLV;
  if (newton_pair) comm->reverse_comm(this, 4);
  each_boundary([&](int i) {    // the local ones (the ghosts get theirs below)
    if (i >= nlocal) return;
    const double ws = wallv[i][3];
    for (int k = 0; k < 3; k++) wallv[i][k] = 2.0 * v[i][k] - (ws > 0.0 ? wallv[i][k] / ws : 0.0);
  });
  comm->forward_comm(this, 4);
}

int PairSPHWCSPH::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  if (commflag == COMM_RHO) {
    for (int i = 0; i < n; i++) buf[m++] = atom->rho[list_[i]];
  } else if (commflag == COMM_VEST) {
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 3; k++) buf[m++] = atom->vest[list_[i]][k];
  } else if (commflag == COMM_WALLV) {
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 4; k++) buf[m++] = wallv[list_[i]][k];
  } else {
    double **a6 = (commflag == COMM_LCORR) ? lcorr : eps;
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 6; k++) buf[m++] = a6[list_[i]][k];
  }
  return m;
}

void PairSPHWCSPH::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (commflag == COMM_RHO) {
    for (int i = first; i < first + n; i++) atom->rho[i] = buf[m++];
  } else if (commflag == COMM_VEST) {
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 3; k++) atom->vest[i][k] = buf[m++];
  } else if (commflag == COMM_WALLV) {
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 4; k++) wallv[i][k] = buf[m++];
  } else {
    double **a6 = (commflag == COMM_LCORR) ? lcorr : eps;
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 6; k++) a6[i][k] = buf[m++];
  }
}

int PairSPHWCSPH::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  if (commflag == COMM_RHO) {
    for (int i = first; i < first + n; i++) buf[m++] = rhosum[i];
  } else if (commflag == COMM_WALLV) {
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 4; k++) buf[m++] = wallv[i][k];
  } else {
    double **a6 = (commflag == COMM_LCORR) ? lcorr : eps;
    for (int i = first; i < first + n; i++)
      for (int k = 0; k < 6; k++) buf[m++] = a6[i][k];
  }
  return m;
}

void PairSPHWCSPH::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  if (commflag == COMM_RHO) {
    for (int i = 0; i < n; i++) rhosum[list_[i]] += buf[m++];
  } else if (commflag == COMM_WALLV) {
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 4; k++) wallv[list_[i]][k] += buf[m++];
  } else {
    double **a6 = (commflag == COMM_LCORR) ? lcorr : eps;
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 6; k++) a6[list_[i]][k] += buf[m++];
  }
}

double PairSPHWCSPH::memory_usage()
{
  return Pair::memory_usage() + (double) nmax * 20 * sizeof(double) +
      (double) npairbuf * (sizeof(int) + PB_N * sizeof(double)) +
      (double) (npackin + npackout) * sizeof(double) + (double) (2 * nsplit_i + nsplit_j) * sizeof(int) +
      (double) (2 * nsub_i + nsub_j + 2 * nsph_max) * sizeof(int) + (double) (nsub_x + nsubw_F) * sizeof(double);
}

/* the local and ghost atoms of this style's types (rho0 set by init_one), after each
   neighbour build (atoms are reordered and ghosts redone only then) */

void PairSPHWCSPH::sph_atoms()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  if (sph_ncalls == neighbor->ncalls && sph_nlocal == nlocal && sph_nall == nall) return;
  if (nall + 2 > nsph_max) {
    nsph_max = (atom->nmax > nall ? atom->nmax : nall) + 2;
    memory->destroy(sph_run);
    memory->destroy(fl_run);
    memory->create(sph_run, nsph_max, "pair:sph_run");
    memory->create(fl_run, nsph_max, "pair:fl_run");
    memory->create(bd_run, nsph_max, "pair:bd_run");
  }
  // runs [start, end) of consecutive atoms (sorted spatially, the liquid's are mostly
  // consecutive), so the per-atom passes are plain loops: all of this style's atoms, and its
  // fluid atoms (not boundary or frozen), the only ones the fused loop's packed data serves
  const int *type = atom->type;
  auto runs = [&](int *run, auto &&in) {
    int nr = 0, k = 0;
    while (k < nall) {
      while (k < nall && !in(type[k])) k++;
      if (k == nall) break;
      run[2 * nr] = k;
      while (k < nall && in(type[k])) k++;
      run[2 * nr + 1] = k;
      nr++;
    }
    return nr;
  };
  nsph_run = runs(sph_run, [&](int t) { return rho0[t] > 0.0; });
  nfl_run = runs(fl_run, [&](int t) { return rho0[t] > 0.0 && !isbnd[t]; });
  nbd_run = runs(bd_run, [&](int t) { return rho0[t] > 0.0 && isbnd[t]; });
  sph_ncalls = neighbor->ncalls;
  sph_nlocal = nlocal;
  sph_nall = nall;
}

/* after a run: how often the fused loop's sub-list was rebuilt (rank 0's count) */

void PairSPHWCSPH::finish()
{
  if (subskin > 0.0 && comm->me == 0 && nsub_builds > 0)
    utils::logmesg(lmp, "sph/wcsph: sub-list skin {:.4g} m, built {} times on rank 0\n", subskin, nsub_builds);
  nsub_builds = 0;
}

void PairSPHWCSPH::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  grow_work();
  if (update->setupflag) {
    // fix sph sets vest = v of its local atoms in setup_pre_force, after the ghosts got theirs
    // (the data file's zero): without this, the setup forces see a velocity jump at every
    // processor cut and periodic face (measured: spurious drho, and np 2 differing from np 1)
    commflag = COMM_VEST;
    comm->forward_comm(this, 3);
  }
  // the fused loop for the cases' physics (Morris viscosity, continuity, optional delta-SPH,
  // heat and boundary types), specialised at compile time; anything else, and steps that
  // tally energy or virial, take the general loop.  Both give the same forces (tested).
  const bool fast = fastpath && visc == VISC_MORRIS && density == DENSITY_CONTINUITY && alpha == 0.0 &&
      tensile_eps == 0.0 && uniform_fluid();
  use_sub = fast && subskin > 0.0;
  if (use_sub) sub_update();
  if (density == DENSITY_SUMMATION) compute_summation_density();
  wallF_valid = 0;
  if (nboundary) compute_wall_velocity();
  if (visc == VISC_TENSOR) compute_strain_rate();
  {    // once per atom (ghosts' rho and esph are current: forward-communicated by the atom style):
       // 1/rho, p/rho^2 and, with heat conduction, the temperature
    // only for atoms of this style's types (the others, e.g. a substrate under hybrid, never
    // appear in its neighbour list): the list of them is redone after each neighbour build
    double *rho_ = atom->rho;
    const int *type_ = atom->type;
    sph_atoms();
    if (cavitate)    // the liquid holds no pressure below the floor: a receding neighbour opens a
                     // void instead of stretching the particle (its density stops at the floor's)
      each_sph([&](int k) {
        const int t = type_[k];
        if (rho0[t] > 0.0 && !isbnd[t]) {
          const double rmin = density_at(pfloor, t);
          if (rho_[k] < rmin) rho_[k] = rmin;
        }
      });
    each_sph([&](int k) {
      invrho[k] = 1.0 / rho_[k];
      // (a type changed since the build, by sph/capture, may have left this style)
      pr2[k] = rho0[type_[k]] > 0.0 ? pressure(rho_[k], type_[k]) * invrho[k] * invrho[k] : 0.0;
    });
    if (heat) each_sph([&](int k) { temp[k] = temperature(atom->esph[k], atom->cv[k]); });
  }

  if (!fast) {
    eval_general();
  } else if (vflag_either) {    // SPH pairs tally no energy: only a virial needs ev_tally
    eval_fast_dispatch<1>();
  } else {
    eval_fast_dispatch<0>();
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* one pair of the general loop: every option, every pair class (fluid, wall, frozen);
   adds i's share to acc (fx, fy, fz, drho) and writes j's share; returns fpair for ev_tally */

double PairSPHWCSPH::general_pair(int i, int j, int itype, int jtype, double dx, double dy, double dz,
                                  double rsq, double *acc)
{
  double **f = atom->f;
  double **v = atom->vest;
  const double *rho = atom->rho;
  double *drho = atom->drho;
  double *desph = atom->desph;
  const double *mass = atom->mass;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  const double mi = mass[itype], mj = mass[jtype];
  const double rhoi = rho[i], rhoj = rho[j];
  const double pi_rho2 = pr2[i], pj_rho2 = pr2[j];
  const double r = sqrt(rsq);
  const double h = hsmooth[itype][jtype];
  const double F = kernel_F(r, itype, jtype);    // grad_i W_ij = F x_ij, F < 0
  const bool wall_pair = (isbnd[itype] != 0) != (isbnd[jtype] != 0);
  // a frozen (solidified) particle keeps its pressure and continuity with the fluid
  const bool pressured = wall_pair && (isbnd[itype] == FROZEN || isbnd[jtype] == FROZEN);
  if (isbnd[itype] && isbnd[jtype]) {    // boundary-boundary: conduction only
    if (heat) {
      const double q = kcond[itype][jtype] * (temp[i] - temp[j]) * F * invrho[i] * invrho[j];
      desph[i] += mj * q;
      if (newton_pair || j < nlocal) desph[j] -= mi * q;
    }
    return 0.0;
  }
  const double *vi_ = (wall_pair && isbnd[itype]) ? wallv[i] : v[i];    // a boundary shows its
  const double *vj_ = (wall_pair && isbnd[jtype]) ? wallv[j] : v[j];    // extrapolated velocity
  const double dvx = vi_[0] - vj_[0], dvy = vi_[1] - vj_[1], dvz = vi_[2] - vj_[2];
  const double xv = dx * dvx + dy * dvy + dz * dvz;
  const double eta2 = 0.01 * h * h;

  // pressure, optional artificial viscosity: force along x_ij (none from a wall)
  double fpair = (wall_pair && !pressured) ? 0.0 : -mi * mj * (pi_rho2 + pj_rho2) * F;
  if (tensile_eps > 0.0 && !wall_pair) {
    const double Ri = pi_rho2 < 0.0 ? -tensile_eps * pi_rho2 : 0.0;
    const double Rj = pj_rho2 < 0.0 ? -tensile_eps * pj_rho2 : 0.0;
    if (Ri + Rj > 0.0) {
      const double fr = kernel_w(r, h) / kernel_w(tensile_dp, h);
      const double fr2 = fr * fr;
      fpair -= mi * mj * (Ri + Rj) * fr2 * fr2 * F;
    }
  }
  if (alpha > 0.0 && xv < 0.0 && !wall_pair) {
    const double cij = 0.5 * (soundspeed[itype] + soundspeed[jtype]);
    const double muij = h * xv / (rsq + eta2);
    const double piij = -alpha * cij * muij / (0.5 * (rhoi + rhoj));
    fpair -= mi * mj * piij * F;
  }
  if (wall_pair) fpair += wall_fpair(rsq, itype, jtype);    // eq. 13, if this pair has it
  double fx = dx * fpair, fy = dy * fpair, fz = dz * fpair;
  if (visc == VISC_MORRIS) {
    // laminar viscosity (Morris): force along v_ij
    const double fvisc = mi * mj * 2.0 * viscosity[itype][jtype] * invrho[i] * invrho[j] * F * rsq / (rsq + eta2);
    fx += dvx * fvisc;
    fy += dvy * fvisc;
    fz += dvz * fvisc;
  } else {
    // strain-rate tensor (paper eq. 8): m_i m_j mu (eps_i/rho_i^2 + eps_j/rho_j^2) . grad_i W
    const double ci = invrho[i] * invrho[i], cj = invrho[j] * invrho[j];
    double s[6];
    for (int k = 0; k < 6; k++) s[k] = eps[i][k] * ci + eps[j][k] * cj;
    const double pre = mi * mj * viscosity[itype][jtype] * F;
    fx += pre * (s[0] * dx + s[3] * dy + s[4] * dz);
    fy += pre * (s[3] * dx + s[1] * dy + s[5] * dz);
    fz += pre * (s[4] * dx + s[5] * dy + s[2] * dz);
  }

  // continuity, and delta-SPH diffusion of density (none with summation density)
  const bool by_continuity = (!wall_pair || pressured) && density == DENSITY_CONTINUITY;
  double di = (by_continuity && !isbnd[itype]) ? mj * F * xv : 0.0;
  double dj = (by_continuity && !isbnd[jtype]) ? mi * F * xv : 0.0;
  if (delta > 0.0 && by_continuity) {
    const double cij = 0.5 * (soundspeed[itype] + soundspeed[jtype]);
    const double psi = 2.0 * delta * h * cij * (rhoj - rhoi) * (-F);
    di += psi * mj * invrho[j];
    dj -= psi * mi * invrho[i];
  }
  acc[0] += fx;
  acc[1] += fy;
  acc[2] += fz;
  acc[3] += di;

  double dej = 0.0;
  if (heat) {
    const double q = kcond[itype][jtype] * (temp[i] - temp[j]) * F * invrho[i] * invrho[j];
    desph[i] += mj * q;
    dej = -mi * q;
  }
  if (newton_pair || j < nlocal) {
    f[j][0] -= fx;
    f[j][1] -= fy;
    f[j][2] -= fz;
    drho[j] += dj;
    if (heat) desph[j] += dej;
  }
  return fpair;
}

void PairSPHWCSPH::eval_general()
{
  double **x = atom->x;
  double **f = atom->f;
  double *drho = atom->drho;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int itype = type[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    double acc[4] = {0.0, 0.0, 0.0, 0.0};
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double dx = xi - x[j][0], dy = yi - x[j][1], dz = zi - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cutsq[itype][jtype] || rsq == 0.0) continue;
      const double fpair = general_pair(i, j, itype, jtype, dx, dy, dz, rsq, acc);
      if (evflag) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, fpair, dx, dy, dz);
    }
    f[i][0] += acc[0];
    f[i][1] += acc[1];
    f[i][2] += acc[2];
    drho[i] += acc[3];
  }
}

/* the fused loop.  For each particle i: its pairs with a boundary particle (fluid-wall inline,
   frozen and boundary-boundary pairs through general_pair); then its fluid-fluid pairs, from
   the Verlet sub-list (sub_update; with subskin 0, a branch-free pass keeps those within the
   support): their distances in a short SIMD loop, their forces, density rates and heat in a
   second one (the per-type-pair constants of init_one: 2 mu, 0.01 h^2, 2 delta h c, the
   harmonic conductivity; both shells of the cubic spline in one expression; one division
   for 1/r and 1/(r^2 + 0.01 h^2); every kernel 0 beyond the support); a last pass adds the
   j shares.  Only the fluid atoms have packed rows. */

template <int EVFLAG> void PairSPHWCSPH::eval_fast_dispatch()
{
  if (kernel == CUBIC) {
    if (dim == 2) heat ? eval_fast<CUBIC, 2, 1, EVFLAG>() : eval_fast<CUBIC, 2, 0, EVFLAG>();
    else heat ? eval_fast<CUBIC, 3, 1, EVFLAG>() : eval_fast<CUBIC, 3, 0, EVFLAG>();
  } else if (kernel == WENDLAND) {
    if (dim == 2) heat ? eval_fast<WENDLAND, 2, 1, EVFLAG>() : eval_fast<WENDLAND, 2, 0, EVFLAG>();
    else heat ? eval_fast<WENDLAND, 3, 1, EVFLAG>() : eval_fast<WENDLAND, 3, 0, EVFLAG>();
  } else {
    if (dim == 2) heat ? eval_fast<LUCY, 2, 1, EVFLAG>() : eval_fast<LUCY, 2, 0, EVFLAG>();
    else heat ? eval_fast<LUCY, 3, 1, EVFLAG>() : eval_fast<LUCY, 3, 0, EVFLAG>();
  }
}

bool PairSPHWCSPH::grow_pack(int n, int in_stride, int out_stride)
{
  if ((size_t) n * in_stride <= npackin && (size_t) n * out_stride <= npackout) return false;
  npackin = std::max(npackin, (size_t) (n + 256) * in_stride);
  npackout = std::max(npackout, (size_t) (n + 256) * out_stride);
  memory->destroy(packin);
  memory->destroy(packout);
  memory->create(packin, (bigint) npackin, "pair:packin");
  memory->create(packout, (bigint) npackout, "pair:packout");
  return true;
}

void PairSPHWCSPH::grow_pairbuf(int n)
{
  if (n <= npairbuf) return;
  npairbuf = n + 64;
  memory->destroy(pj);
  memory->destroy(pbuf);
  memory->create(pj, npairbuf, "pair:pj");
  memory->create(pbuf, PB_N * npairbuf, "pair:pbuf");
}

/* the fused loop needs one set of pair constants for all fluid types (the cases' liquid and
   oxide share them); it takes them from the first fluid type pair */

bool PairSPHWCSPH::uniform_fluid()
{
  const int nt = atom->ntypes;
  // fluid types: not boundary, with coefficients of this style (under hybrid, a type the
  // style is not set for never appears in its neighbour list)
  auto set = [&](int a, int b) { return setflag[std::min(a, b)][std::max(a, b)] != 0; };
  int first = 0;
  for (int t = 1; t <= nt && !first; t++)
    if (!isbnd[t] && set(t, t)) first = t;
  if (!first) return false;
  for (int a = 1; a <= nt; a++) {
    if (isbnd[a]) continue;
    for (int b = 1; b <= nt; b++) {
      if (isbnd[b] || !set(a, b)) continue;
      if (cutsq[a][b] != cutsq[first][first] || kinv[a][b] != kinv[first][first] ||
          kdn[a][b] != kdn[first][first] || mu2[a][b] != mu2[first][first] ||
          eta2[a][b] != eta2[first][first] || dcoef[a][b] != dcoef[first][first] ||
          kcond[a][b] != kcond[first][first])
        return false;
    }
  }
  uf.cutsq = cutsq[first][first];
  uf.kinv = kinv[first][first];
  uf.kdn = kdn[first][first];
  uf.mu2 = mu2[first][first];
  uf.eta2 = eta2[first][first];
  uf.dcoef = dcoef[first][first];
  uf.kcond = kcond[first][first];
  return true;
}

/* after every neighbour-list build: each i's neighbours split into fluid-fluid pairs (first)
   and pairs with a boundary or frozen particle (after them), in one CSR array */

void PairSPHWCSPH::split_list()
{
  const int *type = atom->type;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  bigint total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
  if (inum + 1 > nsplit_i) {
    nsplit_i = inum + 64;
    memory->destroy(split_off);
    memory->create(split_off, 2 * nsplit_i, "pair:split_off");
  }
  if (total > nsplit_j) {
    nsplit_j = total + total / 4 + 64;
    memory->destroy(split_j);
    memory->create(split_j, nsplit_j, "pair:split_j");
  }
  int m = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int bi = isbnd[type[i]];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    split_off[2 * ii] = m;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(bi | isbnd[type[j]])) split_j[m++] = j;
    }
    split_off[2 * ii + 1] = m;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (bi | isbnd[type[j]]) split_j[m++] = j;
    }
  }
  split_off[2 * inum] = m;
  split_maxff = 0;
  for (int ii = 0; ii < inum; ii++) split_maxff = std::max(split_maxff, split_off[2 * ii + 1] - split_off[2 * ii]);
  split_ncalls = neighbor->ncalls;
  split_list_ptr = list->firstneigh;
  split_inum = inum;
  sub_valid = 0;    // the sub-list's atom indices are stale
}

void PairSPHWCSPH::split_refresh()
{
  if (split_ncalls != neighbor->ncalls || split_list_ptr != list->firstneigh || split_inum != list->inum) split_list();
}

/* the sub-list: redone after a split, or once any particle (local or ghost) has moved
   subskin/2 since the last build.  A pair within the support now was then within
   support + subskin, and LAMMPS's list holds every pair within the support, so filtering
   that list at support + subskin misses none.  Each rank decides for itself: the list is
   complete either way, and the forces do not depend on when it was built. */

void PairSPHWCSPH::sub_update()
{
  split_refresh();
  sph_atoms();
  const double *x = atom->x[0];
  if (sub_valid) {
    double dmax = 0.0;
    for (int r = 0; r < nsph_run; r++) {
      const int k0 = sph_run[2 * r], k1 = sph_run[2 * r + 1];
#pragma omp simd reduction(max : dmax)
      for (int k = k0; k < k1; k++) {
        double d2 = 0.0;
        for (int d = 0; d < 3; d++) {
          const double e = x[3 * k + d] - sub_x[3 * (size_t) k + d];
          d2 += e * e;
        }
        dmax = d2 > dmax ? d2 : dmax;
      }
    }
    if (dmax <= 0.25 * subskin * subskin) return;
  }
  sub_build();
}

/* both sub-lists from the split list: its fluid-fluid pairs within the support + subskin,
   and its pairs with a boundary particle within their type pair's support + subskin */

void PairSPHWCSPH::sub_build()
{
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *type = atom->type;
  const int nall = atom->nlocal + atom->nghost;
  const double *x = atom->x[0];
  if (inum + 1 > nsub_i) {
    nsub_i = inum + 64;
    memory->destroy(sub_off);
    memory->destroy(subw_off);
    memory->create(sub_off, nsub_i, "pair:sub_off");
    memory->create(subw_off, nsub_i, "pair:subw_off");
  }
  const bigint total = split_off[2 * inum] + 1;
  if (total > nsub_j) {
    nsub_j = total + total / 4 + 64;
    memory->destroy(sub_j);
    memory->create(sub_j, nsub_j, "pair:sub_j");
  }
  if ((bigint) nall * 3 > nsub_x) {
    nsub_x = (bigint) (atom->nmax > nall ? atom->nmax : nall) * 3;
    memory->destroy(sub_x);
    memory->create(sub_x, nsub_x, "pair:sub_x");
  }
  const double rs = sqrt(uf.cutsq) + subskin;
  const double cut2 = rs * rs;
  auto rsq_of = [&](int i, int j) {
    const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1], dz = x[3 * i + 2] - x[3 * j + 2];
    return dx * dx + dy * dy + dz * dz;
  };
  int m = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *fj = split_j + split_off[2 * ii];
    const int nff = split_off[2 * ii + 1] - split_off[2 * ii];
    sub_off[ii] = m;
    for (int jj = 0; jj < nff; jj++) {    // branch-free compaction
      const int j = fj[jj];
      sub_j[m] = j;
      m += rsq_of(i, j) < cut2;
    }
  }
  sub_off[inum] = m;
  // the pairs with a boundary particle follow in the same array
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const int *wj = split_j + split_off[2 * ii + 1];
    const int nw = split_off[2 * ii + 2] - split_off[2 * ii + 1];
    subw_off[ii] = m;
    for (int jj = 0; jj < nw; jj++) {
      const int j = wj[jj];
      const double r = sqrt(cutsq[itype][type[j]]) + subskin;
      sub_j[m] = j;
      m += rsq_of(i, j) < r * r;
    }
  }
  subw_off[inum] = m;
  each_sph([&](int k) {
    for (int d = 0; d < 3; d++) sub_x[3 * (size_t) k + d] = x[3 * k + d];
  });
  sub_valid = 1;
  nsub_builds++;
}

#if defined(__SSE2__)
namespace {
/* The fluid-fluid pairs of one i, two at a time in SSE2 vectors (2D and 3D, without heat and
   without the virial). A packed row (2D: x y vx vy p/rho^2 m/rho c_rho m; 3D: x y z vx vy vz
   p/rho^2 m/rho c_rho m) holds its values in adjacent pairs, so two rows give two lanes of two
   values by one load each and an unpack, where the compiler's own vectorisation loads every
   value of every lane by itself. An odd last pair runs with its j in both lanes; the buffers
   have room for the second lane's results, and nothing reads them. The arithmetic is that of
   the generic loop in eval_fast, term by term. */

using v2d = __m128d;
inline v2d lo(v2d a, v2d b) { return _mm_unpacklo_pd(a, b); }
inline v2d hi(v2d a, v2d b) { return _mm_unpackhi_pd(a, b); }
inline v2d ld(const double *p) { return _mm_loadu_pd(p); }
inline v2d bc(double a) { return _mm_set1_pd(a); }

// brsq, bdx, bdy (bdz) of n pairs, clamped at rsq_min as the generic loop
template <int DIM>
void distances_x2(int n, const int *bj, const double *pk, const double *xi, double rsq_min,
                  double *brsq, double *bdx, double *bdy, double *bdz)
{
  constexpr int PI = (DIM == 2) ? 8 : 16;
  const v2d xi2 = bc(xi[0]), yi2 = bc(xi[1]), zi2 = bc(DIM == 3 ? xi[2] : 0.0), rmin = bc(rsq_min);
  for (int k = 0; k < n; k += 2) {
    const int j0 = bj[k], j1 = (k + 1 < n) ? bj[k + 1] : j0;
    const double *q0 = pk + PI * (size_t) j0, *q1 = pk + PI * (size_t) j1;
    const v2d a0 = ld(q0), a1 = ld(q1);
    const v2d dx = xi2 - lo(a0, a1), dy = yi2 - hi(a0, a1);
    v2d rsq = dx * dx + dy * dy;
    if (DIM == 3) {
      const v2d dz = zi2 - lo(ld(q0 + 2), ld(q1 + 2));
      rsq = rsq + dz * dz;
      _mm_storeu_pd(bdz + k, dz);
    }
    _mm_storeu_pd(brsq + k, _mm_max_pd(rsq, rmin));
    _mm_storeu_pd(bdx + k, dx);
    _mm_storeu_pd(bdy + k, dy);
  }
}

struct PairI {    // what the pairs of one i share
  double vi[3], crhoi, pr2i, Vi, mi, mu2Vi;
  double ki, kdn, eta2;
};

template <int DIM, int KERNEL>
void pairs_x2(int n, const int *bj, const double *pk, const double *brsq, const double *bdx,
              const double *bdy, const double *bdz, const PairI &c, double *bfx, double *bfy,
              double *bfz, double *bdr, double *bdi)
{
  constexpr int PI = (DIM == 2) ? 8 : 16;
  constexpr int P2 = 2 * DIM;    // p/rho^2 m/rho, then c_rho m
  const v2d vxi = bc(c.vi[0]), vyi = bc(c.vi[1]), vzi = bc(c.vi[2]);
  const v2d crhoi = bc(c.crhoi), pr2i = bc(c.pr2i);
  const v2d Vi = bc(c.Vi), mi = bc(c.mi), mu2Vi = bc(c.mu2Vi);
  const v2d ki = bc(c.ki), eta2 = bc(c.eta2), zero = _mm_setzero_pd();
  const v2d kdn2 = bc(2.0 * c.kdn), kdn05 = bc(0.5 * c.kdn), kw = bc(-c.kdn * c.ki);
  for (int k = 0; k < n; k += 2) {
    const int j0 = bj[k], j1 = (k + 1 < n) ? bj[k + 1] : j0;
    const double *q0 = pk + PI * (size_t) j0, *q1 = pk + PI * (size_t) j1;
    const v2d rsq = ld(brsq + k), dx = ld(bdx + k), dy = ld(bdy + k);
    const v2d r = _mm_sqrt_pd(rsq);
    const v2d q = r * ki;
    const v2d e2 = rsq + eta2;
    v2d F, FG;    // F and F G (see the generic loop)
    if (KERNEL == PairSPHWCSPH::CUBIC) {
      const v2d t = _mm_max_pd(bc(2.0) - q, zero), u = _mm_max_pd(bc(1.0) - q, zero);
      const v2d Pd = (kdn2 * u * u - kdn05 * t * t) / (r * e2);
      F = Pd * e2;
      FG = Pd * rsq;
    } else if (KERNEL == PairSPHWCSPH::WENDLAND) {
      const v2d t = _mm_max_pd(bc(1.0) - q, zero);
      F = kw * t * t * t;
      FG = F * rsq / e2;
    } else {
      const v2d t = _mm_max_pd(bc(1.0) - q, zero);
      F = kw * t * t;
      FG = F * rsq / e2;
    }
    v2d dvx, dvy, dvz = zero;
    if (DIM == 2) {
      const v2d v0 = ld(q0 + 2), v1 = ld(q1 + 2);
      dvx = vxi - lo(v0, v1);
      dvy = vyi - hi(v0, v1);
    } else {
      const v2d b0 = ld(q0 + 2), b1 = ld(q1 + 2), c0 = ld(q0 + 4), c1 = ld(q1 + 4);
      dvx = vxi - hi(b0, b1);
      dvy = vyi - lo(c0, c1);
      dvz = vzi - hi(c0, c1);
    }
    const v2d w0 = ld(q0 + P2), w1 = ld(q1 + P2);
    const v2d p2j = lo(w0, w1), Vj = hi(w0, w1);
    const v2d s0 = ld(q0 + P2 + 2), s1 = ld(q1 + P2 + 2);
    const v2d crj = lo(s0, s1), mj = hi(s0, s1);
    const v2d fpn = (mi * mj) * (pr2i + p2j) * F;
    const v2d fvisc = (mu2Vi * Vj) * FG;
    v2d xv = dx * dvx + dy * dvy;
    if (DIM == 3) {
      const v2d dz = ld(bdz + k);
      xv = xv + dz * dvz;
      _mm_storeu_pd(bfz + k, dvz * fvisc - dz * fpn);
    }
    const v2d Fxv = F * xv;
    const v2d psi = (crj - crhoi) * F;
    _mm_storeu_pd(bdi + k, mj * Fxv - psi * Vj);
    _mm_storeu_pd(bfx + k, dvx * fvisc - dx * fpn);
    _mm_storeu_pd(bfy + k, dvy * fvisc - dy * fpn);
    _mm_storeu_pd(bdr + k, mi * Fxv + psi * Vi);
  }
}

/* j's shares of the pairs of one i (packout rows: fx fy [fz] drho de), and i's sums; j >= jend
   (a ghost without newton) gets nothing.  (fx, fy) of a pair is one vector, and in 3D so is
   (-fz, drho). */
template <int DIM>
void scatter_x2(int n, const int *bj, double *po, const double *bfx, const double *bfy,
                const double *bfz, const double *bdr, const double *bdi, int jend, double *fi,
                double &drhoi)
{
  constexpr int PO = (DIM == 2) ? 4 : 8;
  const v2d sign = _mm_set_pd(1.0, -1.0);    // (-fz, +drho)
  v2d sf = _mm_setzero_pd(), sz = _mm_setzero_pd(), sd = _mm_setzero_pd();
  int k = 0;
  for (; k + 1 < n; k += 2) {
    const v2d fx2 = ld(bfx + k), fy2 = ld(bfy + k);
    const v2d a = lo(fx2, fy2), b = hi(fx2, fy2);    // (fx, fy) of pairs k and k + 1
    sf = sf + (a + b);
    sd = sd + ld(bdi + k);
    v2d za = _mm_setzero_pd(), zb = za;
    if (DIM == 3) {
      const v2d fz2 = ld(bfz + k), dr2 = ld(bdr + k);
      za = lo(fz2, dr2) * sign;
      zb = hi(fz2, dr2) * sign;
      sz = sz + fz2;
    }
    const int j0 = bj[k], j1 = bj[k + 1];
    if (j0 < jend) {
      double *o = po + PO * (size_t) j0;
      _mm_storeu_pd(o, ld(o) - a);
      if (DIM == 3) _mm_storeu_pd(o + 2, ld(o + 2) + za);
      else o[2] += bdr[k];
    }
    if (j1 < jend) {
      double *o = po + PO * (size_t) j1;
      _mm_storeu_pd(o, ld(o) - b);
      if (DIM == 3) _mm_storeu_pd(o + 2, ld(o + 2) + zb);
      else o[2] += bdr[k + 1];
    }
  }
  auto h0 = [](v2d v) { return _mm_cvtsd_f64(v); };
  auto h1 = [](v2d v) { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); };
  double fx = h0(sf), fy = h1(sf), fz = h0(sz) + h1(sz), dr = h0(sd) + h1(sd);
  if (k < n) {
    fx += bfx[k];
    fy += bfy[k];
    if (DIM == 3) fz += bfz[k];
    dr += bdi[k];
    const int j = bj[k];
    if (j < jend) {
      double *o = po + PO * (size_t) j;
      o[0] -= bfx[k];
      o[1] -= bfy[k];
      if (DIM == 3) o[2] -= bfz[k];
      o[DIM] += bdr[k];
    }
  }
  fi[0] += fx;
  fi[1] += fy;
  if (DIM == 3) fi[2] += fz;
  drhoi += dr;
}
}    // namespace
#endif

template <int KERNEL, int DIM, int HEAT, int EVFLAG> void PairSPHWCSPH::eval_fast()
{
  double *drho = atom->drho;
  double *desph = atom->desph;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const double *temp_ = temp;
  double **vest_ = atom->vest, **f_ = atom->f;
  const double *xa = atom->x[0];
  split_refresh();

  // what a pair reads of j, packed into one cache line per atom (2D: x y vx vy p/rho^2 m/rho
  // 2 delta h c rho, m; 3D: x y z vx vy vz p/rho^2 m/rho 2 delta h c rho, m), and what it adds to j (fx fy [fz] drho de).
  // The mass is written only when the atoms' order may have changed (a neighbour build).
  constexpr int PI = (DIM == 2) ? 8 : 16, PO = (DIM == 2) ? 4 : 8;
  constexpr int X = 0, V = DIM, P2 = 2 * DIM, VOL = 2 * DIM + 1, RH = 2 * DIM + 2, M = 2 * DIM + 3;
  constexpr int OD = DIM, OE = DIM + 1;
  const bool repack = grow_pack(nall, PI, PO) || pack_ncalls != sph_ncalls;
  double *pk = packin, *po = packout;
  const double dcf = uf.dcoef;
  {
    const double *xx = atom->x[0], *vv = atom->vest[0], *rho = atom->rho;
    // rows of this style's fluid atoms only: the others are never a fluid-fluid neighbour
    // (the pairs with a boundary read the atom arrays)
    for (int r = 0; r < nfl_run; r++) {
      const int k0 = fl_run[2 * r], k1 = fl_run[2 * r + 1];
      for (int k = k0; k < k1; k++) {
        double *q = pk + (size_t) PI * k;
        for (int d = 0; d < DIM; d++) {
          q[X + d] = xx[3 * k + d];
          q[V + d] = vv[3 * k + d];
        }
        q[P2] = pr2[k];
        q[RH] = dcf * rho[k];    // scaled by the delta-SPH coefficient: one product less per pair
        if (repack) q[M] = mass[type[k]];
        q[VOL] = q[M] * invrho[k];
      }
      std::fill(po + (size_t) PO * k0, po + (size_t) PO * k1, 0.0);
    }
    pack_ncalls = sph_ncalls;
  }
  const double cutsq_ff = uf.cutsq, ki = uf.kinv, kdn_ = uf.kdn, mu2_ = uf.mu2, eta2_ = uf.eta2;
  const double kc = uf.kcond;
  const double kdn2 = 2.0 * kdn_, kdn05 = 0.5 * kdn_, kw = -kdn_ * ki;    // kernel constants
  const double rsq_min = 1e-24 * cutsq_ff;    // r >= 1e-12 support

  grow_pairbuf(split_maxff);
  double *bdx = pbuf + PB_DX * npairbuf, *bdy = pbuf + PB_DY * npairbuf, *bdz = pbuf + PB_DZ * npairbuf;
  double *bfx = pbuf + PB_FX * npairbuf, *bfy = pbuf + PB_FY * npairbuf, *bfz = pbuf + PB_FZ * npairbuf;
  double *bdr = pbuf + PB_DRHO * npairbuf, *bde = pbuf + PB_DE * npairbuf, *bfp = pbuf + PB_FPAIR * npairbuf;
  double *brsq = pbuf + PB_RSQ * npairbuf, *bdi = pbuf + PB_DRHOI * npairbuf;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const int ibnd = isbnd[itype];
    const int *wj = use_sub ? sub_j + subw_off[ii] : split_j + split_off[2 * ii + 1];
    const int nw = use_sub ? subw_off[ii + 1] - subw_off[ii] : split_off[2 * ii + 2] - split_off[2 * ii + 1];
    // a boundary particle with no fluid pair (most of a substrate): nothing to do, and nothing
    // to add to its force (3D case 5 scene, 600 steps: pair time 1.35 -> 1.29 s)
    if (ibnd && nw == 0) continue;
    const double xi = xa[3 * i], yi = xa[3 * i + 1], zi = (DIM == 3) ? xa[3 * i + 2] : 0.0;
    const double mi = mass[itype];
    const double Ti = HEAT ? temp_[i] : 0.0;
    const int *fj = split_j + split_off[2 * ii];
    const int nff = split_off[2 * ii + 1] - split_off[2 * ii];
    double acc[4] = {0.0, 0.0, 0.0, 0.0};    // from general_pair (pairs with a boundary)

    // pairs with a boundary or frozen particle: the general code (positions from the atom
    // arrays: a boundary particle has no packed row)
    for (int jj = 0; jj < nw; jj++) {
      const int j = wj[jj];
      const int jtype = type[j];
      const double dx = xi - xa[3 * j], dy = yi - xa[3 * j + 1];
      const double dz = (DIM == 3) ? zi - xa[3 * j + 2] : 0.0;
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cutsq[itype][jtype] || rsq == 0.0) continue;
      const int bi = isbnd[itype], bj2 = isbnd[jtype];
      if ((bi == WALL && bj2 == FLUID) || (bi == FLUID && bj2 == WALL)) {
        // fluid-wall, the no-slip substrate of the cases: only the viscous drag towards the
        // wall's extrapolated velocity (and heat), inline; as general_pair computes it
        const double F = wallF_valid ? subw_F[subw_off[ii] + jj] : kernel_F(sqrt(rsq), itype, jtype);
        const double *vi_ = bi ? wallv[i] : vest_[i];
        const double *vj_ = bj2 ? wallv[j] : vest_[j];
        const double dvx = vi_[0] - vj_[0], dvy = vi_[1] - vj_[1];
        const double dvz = (DIM == 3) ? vi_[2] - vj_[2] : 0.0;
        const double mj = mass[jtype], ir = invrho[i] * invrho[j];
        const double fvisc = mi * mj * mu2[itype][jtype] * ir * F * rsq / (rsq + eta2[itype][jtype]);
        const double frep = wall_fpair(rsq, itype, jtype);    // eq. 13's repulsion, if any
        const double fx = dvx * fvisc + dx * frep, fy = dvy * fvisc + dy * frep;
        const double fz = (DIM == 3) ? dvz * fvisc + dz * frep : 0.0;
        acc[0] += fx;
        acc[1] += fy;
        acc[2] += fz;
        const bool jown = newton_pair || j < nlocal;
        if (jown) {
          f_[j][0] -= fx;
          f_[j][1] -= fy;
          if (DIM == 3) f_[j][2] -= fz;
        }
        if (HEAT) {
          const double qh = kcond[itype][jtype] * (temp_[i] - temp_[j]) * F * ir;
          desph[i] += mj * qh;
          if (jown) desph[j] -= mi * qh;
        }
        if (EVFLAG) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, frep, dx, dy, dz);
        continue;
      }
      const double fp = general_pair(i, j, itype, jtype, dx, dy, dz, rsq, acc);
      if (EVFLAG) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, fp, dx, dy, dz);
    }
    if (ibnd) {    // a boundary or frozen i has no fluid-fluid pairs and no packed row
      for (int d = 0; d < DIM; d++) f_[i][d] += acc[d];
      drho[i] += acc[3];
      continue;
    }
    const double *qi = pk + (size_t) PI * i;
    const double vxi = qi[V], vyi = qi[V + 1], vzi = (DIM == 3) ? qi[V + 2] : 0.0;
    const double crhoi = qi[RH], pr2i = qi[P2], Vi = qi[VOL];
    const double irhoi = HEAT ? invrho[i] : 0.0;
    const double mu2Vi = mu2_ * Vi;

    // the fluid-fluid pairs: those of the sub-list, or (without one) pass 1 keeps those
    // within the support (branch-free compaction)
    int n = 0;
    const int *bj = pj;
    if (use_sub) {
      bj = sub_j + sub_off[ii];
      n = sub_off[ii + 1] - sub_off[ii];
    } else {
      for (int jj = 0; jj < nff; jj++) {
        const int j = fj[jj];
        const double *qj = pk + (size_t) PI * j;
        const double dx = xi - qj[X], dy = yi - qj[X + 1];
        const double dz = (DIM == 3) ? zi - qj[X + 2] : 0.0;
        const double rsq = (DIM == 3) ? dx * dx + dy * dy + dz * dz : dx * dx + dy * dy;
        pj[n] = j;
        brsq[n] = rsq > rsq_min ? rsq : rsq_min;
        bdx[n] = dx;
        bdy[n] = dy;
        if (DIM == 3) bdz[n] = dz;
        n += (rsq < cutsq_ff) & (rsq > 0.0);
      }
    }

    // pass 2: the distances first, in a short SIMD loop of their own (so that the main loop's
    // long sqrt and division chain starts at once from a contiguous load, not after the
    // gathers: 0.54 against 0.63 s on the bench scene)
#if defined(__SSE2__)
    constexpr bool X2 = !HEAT && !EVFLAG;    // the two-lane loops above
#else
    constexpr bool X2 = false;
#endif
    if (X2 && use_sub) {
#if defined(__SSE2__)
      const double xyz[3] = {xi, yi, zi};
      distances_x2<DIM>(n, bj, pk, xyz, rsq_min, brsq, bdx, bdy, bdz);
#endif
    } else if (use_sub) {
#pragma omp simd
      for (int k = 0; k < n; k++) {
        const int jo = PI * bj[k];
        const double dx = xi - pk[jo + X], dy = yi - pk[jo + X + 1];
        const double dz = (DIM == 3) ? zi - pk[jo + X + 2] : 0.0;
        // every kernel below is 0 beyond the support, where the sub-list's extra pairs lie; a
        // (never seen) coincident pair gives its r -> 0 limit, not a division by 0
        const double rsq = (DIM == 3) ? dx * dx + dy * dy + dz * dz : dx * dx + dy * dy;
        brsq[k] = rsq > rsq_min ? rsq : rsq_min;
        bdx[k] = dx;
        bdy[k] = dy;
        if (DIM == 3) bdz[k] = dz;
      }
    }
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, drhoi = 0.0, dei = 0.0;
#if defined(__SSE2__)
    if (X2) {
      if (n & 1) {    // the odd last pair's second lane: a copy of its first
        brsq[n] = brsq[n - 1];
        bdx[n] = bdx[n - 1];
        bdy[n] = bdy[n - 1];
        if (DIM == 3) bdz[n] = bdz[n - 1];
      }
      const PairI c = {{vxi, vyi, vzi}, crhoi, pr2i, Vi, mi, mu2Vi, ki, kdn_, eta2_};
      pairs_x2<DIM, KERNEL>(n, bj, pk, brsq, bdx, bdy, bdz, c, bfx, bfy, bfz, bdr, bdi);
    }
#endif
#pragma omp simd reduction(+ : dei)
    for (int k = 0; k < (X2 ? 0 : n); k++) {
      const int jo = PI * bj[k];    // int offsets: gathers
      const double rsq = brsq[k];
      const double dx = bdx[k], dy = bdy[k];
      const double dz = (DIM == 3) ? bdz[k] : 0.0;
      const double r = sqrt(rsq);
      const double q = r * ki;
      const double e2 = rsq + eta2_;
      // F = (dW/dr)/r and F G, G the Morris factor r^2 / (r^2 + 0.01 h^2)
      double F, FG;
      if (KERNEL == CUBIC) {
        // W = a [(2 - q)^3 - 4 (1 - q)_+^3] / 6, so dW/dr = (a/h) [2 (1 - q)_+^2 - (2 - q)^2 / 2]
        // = P: then F = P / r = (P / (r e2)) e2 and F G = (P / (r e2)) r^2, one division
        const double t1 = 2.0 - q, u1 = 1.0 - q;
        const double t = t1 < 0.0 ? 0.0 : t1;    // the form that compiles to one max
        const double u = u1 < 0.0 ? 0.0 : u1;
        const double Pd = (kdn2 * u * u - kdn05 * t * t) / (r * e2);
        F = Pd * e2;
        FG = Pd * rsq;
      } else if (KERNEL == WENDLAND) {
        const double t1 = 1.0 - q;
        const double t = t1 < 0.0 ? 0.0 : t1;
        F = kw * t * t * t;
        FG = F * rsq / e2;
      } else {
        const double t1 = 1.0 - q;
        const double t = t1 < 0.0 ? 0.0 : t1;
        F = kw * t * t;
        FG = F * rsq / e2;
      }
      const double mj = pk[jo + M];
      const double dvx = vxi - pk[jo + V], dvy = vyi - pk[jo + V + 1];
      const double dvz = (DIM == 3) ? vzi - pk[jo + V + 2] : 0.0;
      const double Vj = pk[jo + VOL];
      // m_i m_j 2 mu / (rho_i rho_j) = 2 mu V_i V_j; delta-SPH: psi m_j / rho_j = psi V_j
      // (in 2D no z terms at all: 0 * dvz + ... is not folded away, -0 + 0 being +0)
      const double fpn = (mi * mj) * (pr2i + pk[jo + P2]) * F;    // minus the pressure pair force
      const double fvisc = (mu2Vi * Vj) * FG;
      const double fx = dvx * fvisc - dx * fpn;
      const double fy = dvy * fvisc - dy * fpn;
      const double fz = (DIM == 3) ? dvz * fvisc - dz * fpn : 0.0;
      const double Fxv = F * ((DIM == 3) ? dx * dvx + dy * dvy + dz * dvz : dx * dvx + dy * dvy);
      const double psi = (pk[jo + RH] - crhoi) * F;    // 2 delta h c (rho_j - rho_i) F
      bdi[k] = mj * Fxv - psi * Vj;
      bfx[k] = fx;
      bfy[k] = fy;
      if (DIM == 3) bfz[k] = fz;
      bdr[k] = mi * Fxv + psi * Vi;
      if (HEAT) {
        const double qh = kc * (Ti - temp_[bj[k]]) * F * irhoi * invrho[bj[k]];
        dei += mj * qh;
        bde[k] = -mi * qh;
      }
      if (EVFLAG) bfp[k] = -fpn;
    }

    // pass 3: j's shares
#if defined(__SSE2__)
    if (X2) {
      double fi[3] = {0.0, 0.0, 0.0};
      scatter_x2<DIM>(n, bj, po, bfx, bfy, bfz, bdr, bdi, newton_pair ? nall : nlocal, fi, drhoi);
      fxi = fi[0];
      fyi = fi[1];
      fzi = fi[2];
    }
#endif
    for (int k = 0; k < (X2 ? 0 : n); k++) {
      const int j = bj[k];
      // i's sums, here and not in the main loop: reductions there hold registers (with them
      // it spills, and takes 0.48 against 0.45 s on the bench scene)
      fxi += bfx[k];
      fyi += bfy[k];
      if (DIM == 3) fzi += bfz[k];
      drhoi += bdi[k];
      if (newton_pair || j < nlocal) {
        double *o = po + (size_t) PO * j;
        o[0] -= bfx[k];
        o[1] -= bfy[k];
        if (DIM == 3) o[2] -= bfz[k];
        o[OD] += bdr[k];
        if (HEAT) o[OE] += bde[k];
      }
      if (EVFLAG) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, bfp[k], bdx[k], bdy[k], bdz[k]);
    }
    double *o = po + (size_t) PO * i;
    o[0] += fxi + acc[0];
    o[1] += fyi + acc[1];
    if (DIM == 3) o[2] += fzi + acc[2];
    o[OD] += drhoi + acc[3];
    if (HEAT) o[OE] += dei;
  }

  double *ff = atom->f[0];
  each_fluid([&](int k) {
    const double *o = po + (size_t) PO * k;
    for (int d = 0; d < DIM; d++) ff[3 * k + d] += o[d];
    drho[k] += o[OD];
    if (HEAT) desph[k] += o[OE];
  });
}

/* ----------------------------------------------------------------------
   pair_style sph/wcsph cubic|lucy|wendland [eos linear|tait] [delta d] [alpha a] [viscosity morris|tensor] [density continuity|summation]
                   [tensile eps dp] [pfloor P] [boundary T ...] [frozen T ...] [latent L Tm]
------------------------------------------------------------------------- */

void PairSPHWCSPH::settings(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "Illegal pair_style sph/wcsph command: expected a kernel (cubic, lucy or wendland)");
  memory->destroy(isbnd);
  memory->create(isbnd, atom->ntypes + 1, "pair:isbnd");
  for (int t = 0; t <= atom->ntypes; t++) isbnd[t] = 0;
  nboundary = 0;
  if (strcmp(arg[0], "cubic") == 0) kernel = CUBIC;
  else if (strcmp(arg[0], "lucy") == 0) kernel = LUCY;
  else if (strcmp(arg[0], "wendland") == 0) kernel = WENDLAND;
  else error->all(FLERR, "Unknown sph/wcsph kernel {}: expected cubic, lucy or wendland", arg[0]);
  int iarg = 1;
  while (iarg < narg) {
    if (iarg + 2 > narg) error->all(FLERR, "Missing value for pair_style sph/wcsph keyword {}", arg[iarg]);
    if (strcmp(arg[iarg], "eos") == 0) {
      if (strcmp(arg[iarg + 1], "linear") == 0) eos = EOS_LINEAR;
      else if (strcmp(arg[iarg + 1], "tait") == 0) eos = EOS_TAIT;
      else error->all(FLERR, "Unknown sph/wcsph eos {}: expected linear or tait", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "delta") == 0) {
      delta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (delta < 0.0) error->all(FLERR, "sph/wcsph delta {} must be >= 0", delta);
    } else if (strcmp(arg[iarg], "viscosity") == 0) {
      if (strcmp(arg[iarg + 1], "morris") == 0) visc = VISC_MORRIS;
      else if (strcmp(arg[iarg + 1], "tensor") == 0) visc = VISC_TENSOR;
      else error->all(FLERR, "Unknown sph/wcsph viscosity {}: expected morris or tensor", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "density") == 0) {
      if (strcmp(arg[iarg + 1], "continuity") == 0) density = DENSITY_CONTINUITY;
      else if (strcmp(arg[iarg + 1], "summation") == 0) density = DENSITY_SUMMATION;
      else error->all(FLERR, "Unknown sph/wcsph density {}: expected continuity or summation", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "tensile") == 0) {
      if (iarg + 3 > narg) error->all(FLERR, "pair_style sph/wcsph tensile needs eps and dp");
      tensile_eps = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      tensile_dp = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (tensile_eps < 0.0 || tensile_dp <= 0.0)
        error->all(FLERR, "sph/wcsph tensile: expected eps >= 0 and dp > 0");
      iarg += 1;
    } else if (strcmp(arg[iarg], "subskin") == 0) {
      subskin_set = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (subskin_set < 0.0 || subskin_set > 1.0)
        error->all(FLERR, "sph/wcsph subskin {} must be a fraction of the neighbour skin, 0 to 1 (0: off)", subskin_set);
    } else if (strcmp(arg[iarg], "fastpath") == 0) {
      fastpath = utils::logical(FLERR, arg[iarg + 1], false, lmp);
    } else if (strcmp(arg[iarg], "cavitation") == 0) {
      pfloor = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      cavitate = 1;
    } else if (strcmp(arg[iarg], "pfloor") == 0) {
      pfloor = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (strcmp(arg[iarg], "boundary") == 0 || strcmp(arg[iarg], "frozen") == 0) {
      // one or more types
      int k = iarg + 1;
      while (k < narg && utils::is_integer(arg[k])) {
        const int t = utils::inumeric(FLERR, arg[k], false, lmp);
        if (t < 1 || t > atom->ntypes) error->all(FLERR, "sph/wcsph boundary type {} is not an atom type", t);
        if (!isbnd[t]) nboundary++;
        isbnd[t] = (strcmp(arg[iarg], "frozen") == 0) ? FROZEN : WALL;
        k++;
      }
      iarg = k - 2;
    } else if (strcmp(arg[iarg], "latent") == 0) {
      if (iarg + 3 > narg) error->all(FLERR, "pair_style sph/wcsph latent needs L and Tm");
      latent = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      tmelt = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (latent < 0.0 || tmelt <= 0.0) error->all(FLERR, "sph/wcsph latent: expected L >= 0 and Tm > 0");
      iarg += 1;
    } else if (strcmp(arg[iarg], "alpha") == 0) {
      alpha = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (alpha < 0.0) error->all(FLERR, "sph/wcsph alpha {} must be >= 0", alpha);
    } else {
      error->all(FLERR, "Unknown pair_style sph/wcsph keyword {}", arg[iarg]);
    }
    iarg += 2;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J rho0 c mu h [k]
   rho0 (kg/m^3), c (m/s) and the conductivity k (W/m/K) are taken per type from the I types; mu is the
   dynamic viscosity (Pa s) and h the smoothing length (m) of the pair; the
   cutoff is the kernel support 2h.
------------------------------------------------------------------------- */

void PairSPHWCSPH::coeff(int narg, char **arg)
{
  if (narg < 3) error->all(FLERR, "Incorrect args for pair_coeff sph/wcsph: expected I J rho0 c mu h [k] [wall D r0] or I J none");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  if (strcmp(arg[2], "none") == 0) {    // a type pair with no interaction (e.g. substrate-substrate)
    if (narg != 3) error->all(FLERR, "pair_coeff sph/wcsph I J none takes no more arguments");
    int count = 0;
    for (int i = ilo; i <= ihi; i++)
      for (int j = MAX(jlo, i); j <= jhi; j++) {
        viscosity[i][j] = hsmooth[i][j] = cut[i][j] = 0.0;
        wallD[i][j] = wallr0sq[i][j] = 0.0;
        setflag[i][j] = 1;
        count++;
      }
    if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
    return;
  }
  // the optional wall repulsion (paper eq. 13) at the end: wall D r0
  double wD = 0.0, wr0 = 0.0;
  if (narg >= 9 && strcmp(arg[narg - 3], "wall") == 0) {
    wD = utils::numeric(FLERR, arg[narg - 2], false, lmp);
    wr0 = utils::numeric(FLERR, arg[narg - 1], false, lmp);
    if (wD <= 0.0 || wr0 <= 0.0) error->all(FLERR, "pair_coeff sph/wcsph wall: expected D > 0 and r0 > 0, got {} {}", wD, wr0);
    narg -= 3;
  }
  if (narg != 6 && narg != 7)
    error->all(FLERR, "Incorrect args for pair_coeff sph/wcsph: expected I J rho0 c mu h [k] [wall D r0] or I J none");
  const double rho0_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double c_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double mu_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double h_one = utils::numeric(FLERR, arg[5], false, lmp);
  const double k_one = (narg == 7) ? utils::numeric(FLERR, arg[6], false, lmp) : -1.0;
  if (narg == 7 && k_one < 0.0) error->all(FLERR, "pair_coeff sph/wcsph: expected k >= 0");
  if (rho0_one <= 0.0 || c_one <= 0.0 || mu_one < 0.0 || h_one <= 0.0)
    error->all(FLERR, "pair_coeff sph/wcsph: expected rho0 > 0, c > 0, mu >= 0, h > 0");

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    rho0[i] = rho0_one;
    soundspeed[i] = c_one;
    if (k_one >= 0.0) conductivity[i] = k_one;
    if (k_one > 0.0) heat = 1;
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      viscosity[i][j] = mu_one;
      hsmooth[i][j] = h_one;
      cut[i][j] = 2.0 * h_one;
      wallD[i][j] = wD;
      wallr0sq[i][j] = wr0 * wr0;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairSPHWCSPH::init_style()
{
  if (!atom->rho_flag || !atom->vest_flag)
    error->all(FLERR, "Pair style sph/wcsph requires atom style sph (rho, drho, vest)");
  dim = domain->dimension;
  neighbor->add_request(this);
  subskin = subskin_set * neighbor->skin;
  sub_valid = 0;
  pack_ncalls = -1;    // masses may have changed between runs
}

double PairSPHWCSPH::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair sph/wcsph coeffs are not set ({} {})", i, j);
  if (hsmooth[i][j] == 0.0) {    // pair_coeff I J none
    cut[j][i] = hsmooth[j][i] = viscosity[j][i] = 0.0;
    kinv[i][j] = kinv[j][i] = kdn[i][j] = kdn[j][i] = kw[i][j] = kw[j][i] = 0.0;
    mu2[i][j] = mu2[j][i] = eta2[i][j] = eta2[j][i] = 0.0;
    dcoef[i][j] = dcoef[j][i] = kcond[i][j] = kcond[j][i] = 0.0;
    wallD[j][i] = wallr0sq[j][i] = 0.0;
    return 0.0;
  }
  if (wallD[i][j] > 0.0 && (isbnd[i] != 0) == (isbnd[j] != 0))
    error->all(FLERR, "pair_coeff sph/wcsph {} {} wall: the repulsion acts between a fluid type and a boundary type "
               "(pair_style ... boundary T)", i, j);
  wallD[j][i] = wallD[i][j];
  wallr0sq[j][i] = wallr0sq[i][j];
  // a boundary or frozen type named only as J (pair_coeff fluid solid ...) has the fluid's rho0 and c,
  // so a frozen particle's pressure is that of the liquid it was
  if (rho0[j] <= 0.0 && rho0[i] > 0.0) {
    rho0[j] = rho0[i];
    soundspeed[j] = soundspeed[i];
  }
  cut[j][i] = cut[i][j];
  hsmooth[j][i] = hsmooth[i][j];
  viscosity[j][i] = viscosity[i][j];
  const double h = hsmooth[i][j];
  if (kernel == CUBIC) {    // dW/dr = (a_d / h) (-2 q + 1.5 q^2) or -(a_d / h) (2 - q)^2 / 2, q = r/h
    const double a = (dim == 2) ? 15.0 / (7.0 * MY_PI * h * h) : 3.0 / (2.0 * MY_PI * h * h * h);
    kinv[i][j] = 1.0 / h;
    kdn[i][j] = a / h;
  } else if (kernel == WENDLAND) {    // dW/dr = -(20 A_d / s) u (1 - u)^3, u = r/s, s = 2h
    const double sup = 2.0 * h;
    const double A = (dim == 2) ? 7.0 / (MY_PI * sup * sup) : 21.0 / (2.0 * MY_PI * sup * sup * sup);
    kinv[i][j] = 1.0 / sup;
    kdn[i][j] = 20.0 * A / sup;
  } else {                  // dW/dr = -(12 b_d / s) u (1 - u)^2, u = r/s, s = 2h
    const double sup = 2.0 * h;
    const double b = (dim == 2) ? 5.0 / (MY_PI * sup * sup) : 105.0 / (16.0 * MY_PI * sup * sup * sup);
    kinv[i][j] = 1.0 / sup;
    kdn[i][j] = 12.0 * b / sup;
  }
  // W's prefactor: a = kdn h (cubic), A = kdn s / 20 (Wendland), b = kdn s / 12 (Lucy)
  kw[i][j] = kw[j][i] = kdn[i][j] / kinv[i][j] / (kernel == CUBIC ? 1.0 : (kernel == WENDLAND ? 20.0 : 12.0));
  kinv[j][i] = kinv[i][j];
  kdn[j][i] = kdn[i][j];
  mu2[i][j] = mu2[j][i] = 2.0 * viscosity[i][j];
  eta2[i][j] = eta2[j][i] = 0.01 * h * h;
  dcoef[i][j] = dcoef[j][i] = 2.0 * delta * h * 0.5 * (soundspeed[i] + soundspeed[j]);
  const double ki = conductivity[i], kj = conductivity[j];
  kcond[i][j] = kcond[j][i] = (ki > 0.0 && kj > 0.0) ? 4.0 * ki * kj / (ki + kj) : 0.0;
  // the kernels are 0 beyond the support, so a longer wall range only adds the repulsion
  return std::max(cut[i][j], sqrt(wallr0sq[i][j]));
}

void *PairSPHWCSPH::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "cut") == 0) return (void *) cut;
  if (strcmp(str, "h") == 0) return (void *) hsmooth;
  dim = 1;
  if (strcmp(str, "rho0") == 0) return (void *) rho0;
  if (strcmp(str, "c") == 0) return (void *) soundspeed;
  return nullptr;
}

void PairSPHWCSPH::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(cut, n, n, "pair:cut");
  memory->create(hsmooth, n, n, "pair:hsmooth");
  memory->create(viscosity, n, n, "pair:viscosity");
  memory->create(kinv, n, n, "pair:kinv");
  memory->create(kdn, n, n, "pair:kdn");
  memory->create(kw, n, n, "pair:kw");
  memory->create(mu2, n, n, "pair:mu2");
  memory->create(eta2, n, n, "pair:eta2");
  memory->create(dcoef, n, n, "pair:dcoef");
  memory->create(kcond, n, n, "pair:kcond");
  memory->create(wallD, n, n, "pair:wallD");
  memory->create(wallr0sq, n, n, "pair:wallr0sq");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) wallD[i][j] = wallr0sq[i][j] = 0.0;
  memory->create(rho0, n, "pair:rho0");
  memory->create(conductivity, n, "pair:conductivity");
  memory->create(soundspeed, n, "pair:soundspeed");
  for (int i = 0; i < n; i++) {
    conductivity[i] = 0.0;
    rho0[i] = -1.0;    // unset: a type that is only ever the J of a pair takes its partner's (init_one)
    soundspeed[i] = 0.0;
  }
}
