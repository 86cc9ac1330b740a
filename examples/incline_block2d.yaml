# Interface friction (doc/validation.md section 13): an elastic block sliding down a rigid plane
# inclined at beta = 20 deg, with the plane's Coulomb friction angle delta = 10 deg
# (-floor_friction_angle). The plane is horizontal and gravity tilted (g sin beta along x,
# -g cos beta along y). A rigid block slides with
#   a = g (sin beta - cos beta tan delta)   (delta < beta; at rest for delta >= beta)
# = 1.730 m/s^2 here: 7.78 cm by 0.3 s, and the plane carries the friction F_x = tan(delta) F_y
# (F_y the block's weight normal to the plane, 184.4 N/m). delta = 0: a smooth plane (a = g sin
# beta, 15.1 cm by 0.3 s); delta = 25 deg: the block stays, F_x = tan(beta) F_y. With
# -floor_adhesion c_a the limit is c_a + tan(delta) sigma_n.
#   Block 0.2 m x 0.05 m, rho = 2000 kg/m^3 (20 kg/m), E = 5 MPa, nu = 0.3; dp = 5 mm.
sph:
  dim: 2
  domain_lower: -0.1,-0.1
  domain_upper: 1.0,0.3
  gravity: 3.35520,-9.21838
  dp: 0.005
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  end_time: 0.3
  output_interval: 0.05
  output_dir: output/incline_block2d
  force_interval: 50
  probe: 0.2,0.025
  bodies: block,floor
block:
  type: solid
  material: elastic
  lower: 0.1,0
  upper: 0.3,0.05
  density: 2000
  youngs_modulus: 5.0e6
  poisson_ratio: 0.3
floor:
  type: wall
  lower: -0.05,-0.03
  upper: 0.95,0
  density: 2000
  friction_angle: 10
