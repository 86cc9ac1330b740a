# Collapse of a non-cohesive soil block, 2D plane strain (the seed's second case, REFERENCES.md 4):
# rho = 1850 kg/m^3, nu = 0.3, K = 1.5 MPa, c = 0, phi = 45 deg, psi = 0. Block 0.2 m x 0.1 m
# against the left wall of a box with a rough floor, released from its geostatic stress.
sph:
  dim: 2
  domain_lower: -0.04,-0.04
  domain_upper: 0.54,0.20
  gravity: 0,-9.81
  dp: 0.002
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 1.0
  output_interval: 0.05
  output_dir: output/soil_collapse2d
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
  cohesion: 0
  friction_angle: 45
  dilatancy_angle: 0
box:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.5,0.15
  density: 1850
  wall_slip: noslip
