# Tolerances of the capillary verification problems (src/sphsplat/verify/capillary.py, run by
# `make verify`; the quick rows by tests/test_capillary.py).  Each row name is a Result.name;
# judged_at is the level (particles across the drop's diameter) a tolerance is stated at;
# coarser levels feed the observed convergence order only.  Layout as tests/reference/verify.yaml.

tolerances:
  laplace_2d:
    tolerance: 0.02
    judged_at: 40
    measure: >
      |p - sigma/R| / (sigma/R), p = c^2 (rho - rho0) averaged over the particles within R/2
      of the centroid and over the last quarter of the run, R = sqrt(sum V_i / pi)
    source: >
      Exact answer: Young-Laplace for a cylinder, p_inside - p_outside = sigma / R (one
      principal curvature). Tolerance: 2% at 40 particles across the diameter, the bound
      asked of the surface-tension model.
  laplace_2d_quick:
    tolerance: 0.04
    judged_at: 20
    measure: as laplace_2d, at 20 particles across (make test)
    source: >
      The 2% bound at 40 particles across carried to 20 with the observed first order of the
      error (7.4% and 3.9% before the half-particle interface correction, 1.9% and 1.0% with
      it, measured 2026-12-18): 2% x 40/20.
  laplace_3d:
    tolerance: 0.05
    judged_at: 20
    measure: >
      |p - 2 sigma/R| / (2 sigma/R), as laplace_2d for a sphere, R = (3 sum V_i / (4 pi))^(1/3),
      20 particles across the diameter (simple cubic lattice at the start)
    source: >
      Exact answer: Young-Laplace for a sphere, p_inside - p_outside = 2 sigma / R.
      Tolerance: 5% at 20 particles across, the bound asked of the model in 3D.
  square_drop_2d:
    tolerance: 1.0
    judged_at: null
    measure: >
      spread of the outer radius over 36 angular bins, (r_max - r_min) / dx, of a square drop
      of the circle's area after 10 visco-capillary times mu R / sigma
    source: >
      Exact answer: a circle. Tolerance: one particle spacing, the resolution of an outline
      drawn with particles (the square starts at 3.7 dx at 20 across, 7.3 dx at 40).
  oscillating_drop_2d:
    tolerance: 0.03
    judged_at: 40
    measure: >
      |omega - omega_v| / omega_v, omega fitted to <x^2> - <y^2> over two periods,
      omega_v = sqrt(omega0^2 - gamma^2) the viscous frequency with gamma = 2 n (n-1) nu / R^2
    source: >
      Exact answer: Rayleigh's capillary oscillation of a cylinder, omega0^2 = (n^3 - n) sigma
      / (rho R^3) (Lamb 1932, Hydrodynamics, s. 275), mode n = 2, with the weak-damping rate
      2 n (n-1) nu / R^2 of the potential-flow dissipation. Tolerance: 3% at 40 across.
  oscillating_drop_2d_quick:
    tolerance: 0.06
    judged_at: 20
    measure: as oscillating_drop_2d, at 20 particles across (make test)
    source: >
      The 3% bound at 40 across carried to 20 at first order (the observed order is 1.4:
      6.2% and 2.4% against omega0, measured 2026-12-18): 3% x 40/20.
  sessile_60deg_2d: &sessile
    tolerance: 5.0
    judged_at: 40
    measure: >
      |theta - theta_wall| in degrees, theta = 2 atan(H / a) from the cap height H and base
      half-width a of the liquid on the no-slip substrate after 20 visco-capillary times
    source: >
      Exact answer: a drop at rest without gravity is a circular segment meeting the wall at
      the static contact angle; for a segment tan(theta/2) = H / a. Tolerance: 5 degrees at
      40 particles across, the bound asked of the wetting model.
  sessile_90deg_2d: *sessile
  sessile_120deg_2d: *sessile
