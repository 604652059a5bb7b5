"""Postprocessing: LAMMPS dumps and logs to metrics, VTU series and figures.

Modules: ``dumps`` (frames via MDAnalysis), ``logs`` (thermo blocks), ``case``
(case.json fields), ``metrics`` (pure array metrics), ``vtk`` (meshio VTU + PVD),
``figures`` (matplotlib PNGs), ``analyze`` (one run folder -> metrics.json; CLI).
"""
