# Paper case 1 (Zhang, Zhang & Zheng, Fig. 3): 2D droplet with an oxide layer on a smooth substrate.
name: case1
description: 2D droplet with an oxide layer impacting a smooth substrate, Re = 10, Fr = 0.2
dimension: 2
droplet:
  radius_m: 1.0e-3
  oxide_layer: true
numbers:
  Re: 10            # V0 L / nu, the paper's eq. 8
  Fr: 0.2           # g L / V0^2
  reference_length: R
resolution:
  spacing_m: 5.0e-5                   # the paper's 2D spacing
  smoothing_length_over_spacing: 1.3  # the paper uses 1.0 (8 neighbours in 2D): unstable, see docs/physics.md
substrate:
  kind: smooth
wall:
  slip: no-slip   # see docs/validation.md: the free-slip reading of eq. 13 spreads the splat 3-4x past the paper
time:
  end_s: 0.030
  output_every_s: 5.0e-4
  snapshot_ms: [0.5, 7, 12, 30]
paper:
  spread_radius_30ms_mm: 2.91
  figure: 3
