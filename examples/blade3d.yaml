# A narrow cutting blade in 3D (the seed's soil-tool case with its side effects): the blade of
# examples/blade2d.yaml (rake alpha = 60 deg, 0.08 m thick with a sharpened edge, depth d = 0.1 m,
# 0.1 m/s after a 0.1 s ramp) cut to a width w = 0.1 m = d, rough (-blade_friction_angle 30:
# delta = phi), pushed through a bed of the same sand, here Mohr-Coulomb (phi = 30 deg, psi = 0,
# rho = 2000 kg/m^3, E = 10 MPa, nu = 0.3, geostatic start): the earth-moving equation is a
# Mohr-Coulomb limit equilibrium, and in 3D no Drucker-Prager cone matches it in every stress state.
# The soil ahead of a narrow blade fails in a wedge across its width and in two side crescents
# (McKyes and Ali 1977): P = gamma d^2 w N_gamma with
#   N_gamma = min over beta of (r / 2d) [1 + (2 r / 3 w) sin rho] / [cos(alpha + delta) + sin(alpha + delta) cot(beta + phi)],
#   r = d (cot alpha + cot beta), cos rho = d cot alpha / r;
# H = P sin(alpha + delta), V = P cos(alpha + delta) (doc/validation.md 13). This blade:
# N_gamma = 4.895 at beta = 33.8 deg (1.943 in plane strain), P = H = 96.0 N, V = 0; the crescents
# reach r sin rho = 0.20 m beside the blade and d cot beta = 0.15 m ahead of its tip.
#   Bed 0.75 m x 0.7 m x 0.2 m, the blade in the middle of its width (y = -0.05 to 0.05), its tip
#   at x = 0.3 m, 0.1 m under the surface at z = 0.3; the walls 0.3 m from the blade's sides.
#   The whole blade is modelled: a smooth or free-slip plane of symmetry through its middle would
#   not be one (doc/validation.md 13).
sph:
  dim: 3
  domain_lower: -0.1,-0.45,0.0
  domain_upper: 0.85,0.45,0.7
  gravity: 0,0,-9.81
  dp: 0.0125              # d/8
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 0.35
  output_interval: 0.05
  output_dir: output/blade3d
  force_interval: 100
  monitor: 500
  bodies: sand,blade,base,left,right,front,back
sand:
  type: solid
  material: mohrcoulomb
  lower: 0,-0.35,0.1
  upper: 0.75,0.35,0.3
  density: 2000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 30
  dilatancy_angle: 0
  subtract: blade
blade:
  type: wall
  shape: extrusion
  vertices: 0.3,0.2, 0.15,0.459808, 0.057625,0.459808, 0.207625,0.233632   # (x, z), as in blade2d.yaml
  extrusion_axis: y
  extrusion_range: -0.05,0.05
  density: 2000
  wall_slip: noslip
  friction_angle: 30
  motion: ramp
  velocity: 0.1,0,0
  motion_ramp_time: 0.1
  rotation_centre: 0.3,0,0.2   # the moment about the tip's middle
base:
  type: wall
  lower: -0.0375,-0.3875,0.0625
  upper: 0.7875,0.3875,0.1
  density: 2000
  wall_slip: noslip
left:
  type: wall
  lower: -0.0375,-0.35,0.1
  upper: 0,0.35,0.35
  density: 2000
  wall_slip: noslip
right:
  type: wall
  lower: 0.75,-0.35,0.1
  upper: 0.7875,0.35,0.35
  density: 2000
  wall_slip: noslip
front:
  type: wall
  lower: -0.0375,-0.3875,0.1
  upper: 0.7875,-0.35,0.35
  density: 2000
  wall_slip: noslip
back:
  type: wall
  lower: -0.0375,0.35,0.1
  upper: 0.7875,0.3875,0.35
  density: 2000
  wall_slip: noslip
