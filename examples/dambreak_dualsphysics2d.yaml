# DualSPHysics's own 2D dam break (CaseDambreakVal2D), for the time-to-solution comparison of
# doc/performance.md: a water column 1 m wide and 2 m high against the left wall of a closed tank
# 4 m x 3 m, dp = 0.01 m (20,000 water particles), Wendland C2 with h = 1.414 dp, c0 = 88.4 m/s,
# Monaghan artificial viscosity alpha = 0.02, delta-SPH 0.1, no-slip walls, to t = 0.4 s.
# Differences that remain: GSPH's walls are three layers of dummy particles (Adami et al. 2012)
# where DualSPHysics uses its dynamic boundary particles, and GSPH starts from the hydrostatic
# density (DualSPHysics from rho0). Time it with bench/gsph_bench.py --dualsphysics-case.
sph:
  dim: 2
  domain_lower: -0.15,-0.15
  domain_upper: 4.15,3.15
  gravity: 0,-9.81
  kernel_type: wendlandc2
  dp: 0.01
  h_factor: 1.414
  av_alpha: 0.02
  delta: 0.1
  cfl: 0.5
  end_time: 0.4
  output_interval: 0.1
  output_dir: output/dambreak_dualsphysics2d
  monitor: 500
  bodies: water,tank
water:
  type: fluid
  material: fluid
  lower: 0,0
  upper: 1.0,2.0
  density: 1000
  sound_speed: 88.4
  hydrostatic: true
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 4.0,3.0
  density: 1000
  wall_slip: noslip
