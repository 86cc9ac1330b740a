# Passive earth pressure: a smooth vertical wall pushed slowly into cohesionless sand. The force on
# the wall (the summary's bodies.wall, per metre) rises from the at-rest K0 gamma H^2/2 to a plateau
# at Rankine's passive thrust
#   P_p = K_p gamma H^2 / 2,  K_p = (1 + sin phi)/(1 - sin phi) = 3 for phi = 30 deg
# (a smooth wall on a horizontal surface: Rankine and Coulomb agree).
#   Sand H = 0.5 m deep and 2.0 m long (the passive wedge reaches H/tan(45 - phi/2) = 0.87 m),
#   rho = 2000 kg/m^3 (gamma = 19.62 kN/m^3), phi = 30 deg, psi = 0, E = 10 MPa, nu = 0.3,
#   geostatic start with K0 = 1 - sin phi = 0.5: at rest P_0 = 1226 N/m, passive P_p = 7358 N/m.
#   The wall (free-slip: smooth) moves at 0.01 m/s after a 0.1 s ramp: 2.5% of H by 1.3 s.
sph:
  dim: 2
  domain_lower: -0.4,-0.3
  domain_upper: 2.4,1.0
  gravity: 0,-9.81
  dp: 0.025
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 3.0
  output_interval: 0.25
  output_dir: output/passive_wall2d
  force_interval: 100
  monitor: 2000
  bodies: sand,wall,tank
sand:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 2.0,0.5
  density: 2000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 30
  dilatancy_angle: 0
wall:
  type: wall
  lower: -0.15,0
  upper: 0,0.7
  density: 2000
  wall_slip: freeslip
  motion: ramp                 # from rest to 0.01 m/s over 0.1 s: a sudden start would load the sand
  velocity: 0.01,0             # by rho c v ~ 1.6 kPa at once (a stress wave), not quasi-statically
  motion_ramp_time: 0.1
tank:
  type: wall
  shape: tank
  lower: -0.15,0
  upper: 2.0,0.7
  density: 2000
  wall_slip: freeslip
  open_top: true
