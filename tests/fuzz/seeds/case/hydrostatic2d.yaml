# Hydrostatic water column at rest (REFERENCES.md section 2): p(y) = rho0 g (H - y).
# Starts from the hydrostatic density and damps the acoustic transients with a velocity damping
# over the whole run; the check at t = 1.0 s comes after 33 acoustic transit times 2H/c0 = 0.03 s.
sph:
  dim: 2
  domain_lower: -0.05,-0.05
  domain_upper: 0.35,0.45
  gravity: 0,-9.81
  dp: 0.01
  h_factor: 1.3
  av_alpha: 0.1
  cfl: 0.5
  damping_coefficient: 100    # 1/s: a relaxation time 0.01 s, 1/3 of an acoustic transit time
  damping_end_time: 1.0
  end_time: 1.0
  output_interval: 0.1
  output_dir: output/hydrostatic2d
  bodies: water,tank
water:
  type: fluid
  lower: 0,0
  upper: 0.3,0.3
  density: 1000
  sound_speed: 20             # 10 sqrt(g H) = 17.2 m/s
  hydrostatic: true
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.3,0.4
  density: 1000
  wall_slip: noslip
