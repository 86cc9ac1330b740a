# A rigid strip footing pushed into undrained clay (phi = 0, c_u): the bearing pressure against
# Prandtl's q_u = (2 + pi) c_u (a smooth footing on a weightless Tresca soil; for phi = 0 the soil's
# weight adds nothing to a surface footing's capacity, N_gamma = 0, and a rough footing has the same
# (2 + pi) c_u in plane strain: Prandtl's mechanism has no shear on the footing's base).
#   Clay 1.0 m wide and 0.5 m deep (5 B by 2.5 B), c_u = 10 kPa, E = 5 MPa, nu = 0.45
#   (G/c_u = 172), gamma = 19.6 kN/m^3, geostatic start (K0 = 1 for phi = 0: isotropic).
#   Footing B = 0.2 m, smooth (free-slip), pushed down at 0.02 m/s (v/c_p = 2e-4: quasi-static):
#   the pressure q = -F_y/B (the summary's bodies.footing, per metre) rises to a plateau at
#   (2 + pi) c_u = 51.4 kPa once the settlement is a few percent of B.
#   Drucker-Prager with phi = 0 is von Mises, and Bui et al.'s plane-strain match (k_c = c) makes
#   its plane-strain strength Tresca's c_u.
sph:
  dim: 2
  domain_lower: -0.1,-0.1
  domain_upper: 1.1,0.7
  gravity: 0,-9.81
  dp: 0.01
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 1.5
  output_interval: 0.1
  output_dir: output/footing2d
  force_interval: 100
  monitor: 2000
  bodies: clay,footing,tank
clay:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 1.0,0.5
  density: 2000
  youngs_modulus: 5.0e6
  poisson_ratio: 0.45
  cohesion: 10000
  friction_angle: 0
  dilatancy_angle: 0
footing:
  type: wall
  lower: 0.4,0.5
  upper: 0.6,0.58
  density: 2000
  wall_slip: freeslip
  motion: ramp                 # from rest to 0.02 m/s over 0.05 s (no impact wave)
  velocity: 0,-0.02
  motion_ramp_time: 0.05
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 1.0,0.6
  density: 2000
  wall_slip: freeslip
  open_top: true
