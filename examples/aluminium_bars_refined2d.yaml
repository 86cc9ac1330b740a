# The aluminium-bar collapse of examples/aluminium_bars2d.yaml with dynamic refinement (the seed's
# experiment, REFERENCES.md section 8; doc/validation.md section 12): a coarse start at dp = 4 mm
# whose particles split into 4 daughters at 2 mm where the seed's strain criterion
# eps_xx^2 + eps_yy^2 + eps_zz^2 > eps_max fires. Against a uniform 2 mm run to t = 0.6 s: run-out
# within 0.5%, free surface within 3% of the block height, with 60% of its particles.
sph:
  dim: 2
  domain_lower: -0.04,-0.04
  domain_upper: 0.54,0.20
  gravity: 0,-9.81
  dp: 0.004              # 25 particles across the height, refined to 2 mm
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 1.0
  output_interval: 0.05
  output_dir: output/aluminium_bars_refined2d
  monitor: 2000
  bodies: bars,box
  refine_pattern: lattice # 4 daughters on a square, eps dp apart, h = alpha h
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
  refine: strain          # the seed's criterion
  refine_threshold: 1e-2  # eps_max on eps_xx^2 + eps_yy^2 + eps_zz^2 [-]
  refine_max_level: 1
box:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.5,0.15
  density: 2650
  wall_slip: noslip       # the rough floor and wall of Bui 2008
