# The bar collapse used to compare run times with SPHinXsys (which takes 237 s for this run on the
# project's 2-core machine kind): a block 0.2 m x 0.1 m in a 0.5 m x 0.15 m box, dp = 2 mm,
# h = 1.3 dp, to t = 0.8 s; rho = 2040 kg/m^3, E = 5.84 MPa, nu = 0.3, phi = 21.9 deg, c = 0, psi = 0.
sph:
  dim: 2
  domain_lower: -0.04,-0.04
  domain_upper: 0.54,0.20
  gravity: 0,-9.81
  dp: 0.002              # 50 particles across the height
  h_factor: 1.3
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 0.8
  output_interval: 0.05
  output_dir: output/bar_collapse_sphinxsys2d
  monitor: 2000
  bodies: bars,box
bars:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 0.2,0.1
  density: 2040
  youngs_modulus: 5.84e6
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 21.9
  dilatancy_angle: 0
box:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.5,0.15
  density: 2040
  wall_slip: noslip       # the rough floor and wall of Bui 2008
