"""sphsplat: SPH simulations of molten droplets impacting a substrate, run with LAMMPS."""

__version__ = "0.1.0"
