# A tall column of cohesionless soil (a = H/L = 4, phi = 45 deg) collapsing along a rough back wall
# (doc/validation.md section 13): the wall's interface friction angle delta = phi
# (-box_friction_angle) holds the soil only up to its strength, so nothing stays stuck to the wall
# above the deposit. With -box_wall_slip noslip and no friction angle (a bonded wall) a wedge of
# soil stays on the wall 3 cm above the deposit at 1.6 s.
#   Column 0.05 m x 0.2 m, rho = 1850 kg/m^3, K = 1.5 MPa, nu = 0.3, Drucker-Prager phi = 45 deg,
#   psi = 0, c = 0; dp = 4 mm.
sph:
  dim: 2
  domain_lower: -0.04,-0.04
  domain_upper: 0.64,0.30
  gravity: 0,-9.81
  dp: 0.004
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  end_time: 1.6
  output_interval: 0.2
  output_dir: output/column_rough_wall2d
  monitor: 2000
  bodies: soil,box
soil:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 0.05,0.2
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
  upper: 0.6,0.25
  density: 1850
  friction_angle: 45
