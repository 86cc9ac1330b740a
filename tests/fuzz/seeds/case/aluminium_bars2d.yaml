# Collapse of aluminium bars, 2D plane strain (Bui, Fukagawa, Sako & Ohno 2008, IJNAMG 32:1537;
# REFERENCES.md section 3). A block 0.2 m long and 0.1 m high against the left wall on a rough
# floor, released at t = 0 from its geostatic stress. Drucker-Prager matched to Mohr-Coulomb in
# plane strain, c = 0, phi = 19.8 deg, psi = 0 (non-associated), K = 0.7 MPa, nu = 0.3.
sph:
  dim: 2
  domain_lower: -0.04,-0.04
  domain_upper: 0.54,0.20
  gravity: 0,-9.81
  dp: 0.002              # 50 particles across the height
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 1.0
  output_interval: 0.05
  output_dir: output/aluminium_bars2d
  monitor: 2000
  bodies: bars,box
bars:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 0.2,0.1
  density: 2650
  bulk_modulus: 0.7e6
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 19.8
  dilatancy_angle: 0
box:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.5,0.15
  density: 2650
  wall_slip: noslip       # the rough floor and wall of Bui 2008
