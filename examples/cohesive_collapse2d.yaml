# The collapse of a block of c-phi soil, plane strain (Bui et al. 2008's cohesive case in spirit):
# the block of examples/soil_collapse2d.yaml (0.2 m long, 0.1 m high against a rough wall, on a
# rough floor), Drucker-Prager (plane-strain match) with phi = 20 deg, psi = 0 and a cohesion of
# 300 Pa. Rankine's critical height of a vertical face 4 c tan(45 + phi/2)/gamma = 0.094 m is just
# below the block's 0.1 m: the face fails, but cohesion holds a scarp far steeper than the
# cohesionless block (-soil_cohesion 0), and the soil behind the crest opens in tension (Drucker-
# Prager's tension cracking returns those stresses to the apex; the crack shows as a gap in the
# particles). doc/validation.md 10 compares c = 0 and 300 Pa at dp = 4 mm.
sph:
  dim: 2
  domain_lower: -0.04,-0.04
  domain_upper: 0.54,0.2
  gravity: 0,-9.81
  dp: 0.002
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 1.0
  output_interval: 0.05
  output_dir: output/cohesive_collapse2d
  monitor: 2000
  bodies: soil,box
soil:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 0.2,0.1
  density: 1850
  bulk_modulus: 1.5e6
  poisson_ratio: 0.3
  cohesion: 300
  friction_angle: 20
  dilatancy_angle: 0
box:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.5,0.15
  density: 1850
  wall_slip: noslip
