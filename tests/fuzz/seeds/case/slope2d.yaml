# A 2D (plane strain) slope of cohesionless soil on a rough base, from a polygon: a crest 0.2 m high
# and 0.24 m wide, a face at 45 degrees down to a berm 0.04 m high, in a tank of wall particles
# (rough floor, left and right walls). Mohr-Coulomb with its corners, c = 0, phi = 30 deg, psi = 0:
# the face is steeper than phi (the infinite-slope factor of safety tan(phi)/tan(beta) = 0.58), so
# the slope fails and runs out along the berm. The geostatic start takes each particle's own
# overburden below the sloping surface. Body geometry: doc/options.md (-<body>_shape polygon).
sph:
  dim: 2
  domain_lower: -0.05,-0.05
  domain_upper: 0.85,0.35
  gravity: 0,-9.81
  dp: 0.005
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 0.6
  output_interval: 0.05
  output_dir: output/slope2d
  monitor: 1000
  bodies: soil,tank
soil:
  type: solid
  material: mohrcoulomb
  shape: polygon
  vertices: 0,0, 0.8,0, 0.8,0.04, 0.4,0.04, 0.24,0.2, 0,0.2
  density: 1850
  bulk_modulus: 1.5e6
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 30
  dilatancy_angle: 0
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.8,0.3
  density: 1850
  wall_slip: noslip
