# A cutting blade (the seed's soil-tool case): a rigid plate at a rake angle alpha = 60 deg (its face
# against the horizontal direction of travel) pushed through a bed of cohesionless sand at a depth
# d = 0.1 m. The horizontal and vertical forces on it (the summary's bodies.blade, per metre of
# width) against the fundamental earth-moving equation (Reece 1964) with McKyes's (1985) planar
# wedge: P = gamma d^2 N_gamma per metre (c = 0, no surcharge), the blade's force acting at the
# interface friction angle delta from the face's normal, H = P sin(alpha + delta),
# V = P cos(alpha + delta), and
#   N_gamma = min over beta of (cot alpha + cot beta) / (2 [cos(alpha + delta) + sin(alpha + delta) cot(beta + phi)])
# (beta: the failure plane's angle from the horizontal). A rough blade (no-slip: the sand shears
# within itself at the face) has delta = phi; a smooth one (free-slip) delta = 0.
#   Sand phi = 30 deg, psi = 0, rho = 2000 kg/m^3, E = 10 MPa, nu = 0.3; geostatic start.
#   Blade 0.3 m long and 0.08 m thick, its tip at (0.3, 0.2) under the surface at 0.3, moving at
#   0.1 m/s in +x after a 0.1 s ramp (2 d of travel in 2 s).
sph:
  dim: 2
  domain_lower: -0.2,-0.1
  domain_upper: 1.7,0.8
  gravity: 0,-9.81
  dp: 0.0125
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 2.0
  output_interval: 0.25
  output_dir: output/blade2d
  force_interval: 100
  monitor: 2000
  bodies: sand,blade,tank
sand:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 1.5,0.3
  density: 2000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 30
  dilatancy_angle: 0
  subtract: blade
blade:
  type: wall
  shape: polygon
  vertices: 0.3,0.2,0.15,0.459808,0.057625,0.459808,0.207625,0.233632   # tip, top of the face, top back, back of the bottom edge, which rises 20 deg behind the tip (a sharpened edge with clearance)
  density: 2000
  wall_slip: noslip
  motion: ramp
  velocity: 0.1,0
  motion_ramp_time: 0.1
  rotation_centre: 0.3,0.2   # the moment about the tip
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 1.5,0.5
  density: 2000
  wall_slip: noslip
  open_top: true
