# A box floating in water: a free rigid wall body (-box_motion free) moved by the water's force and
# its weight (Newton-Euler: M dV/dt = F + M g, I dw/dt = M_z). Archimedes: a box of density 500
# kg/m^3, 0.2 m wide and 0.1 m high, floats with a draft of 0.05 m; the water (1.0 m wide) rises by
# 0.2 x 0.05 / 1.0 = 0.01 m, so the box's centre settles from 0.55 m to 0.51 m.
sph:
  dim: 2
  domain_lower: -0.1,-0.1
  domain_upper: 1.1,1.0
  gravity: 0,-9.81
  dp: 0.01
  h_factor: 1.3
  av_alpha: 0.1
  cfl: 0.5
  damping_coefficient: 5      # 1/s on the water: the heave dies out
  damping_end_time: 3.0
  end_time: 3.0
  output_interval: 0.1
  output_dir: output/floating_box2d
  force_interval: 50
  bodies: water,box,tank
water:
  type: fluid
  lower: 0,0
  upper: 1.0,0.5
  density: 1000
  sound_speed: 25
  hydrostatic: true
box:
  type: wall
  lower: 0.4,0.5
  upper: 0.6,0.6
  density: 1000               # the dummy particles' reference density (the water's)
  wall_slip: freeslip
  motion: free
  body_density: 500           # the box's own density: mass 10 kg/m, and its inertia, from its particles
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 1.0,0.8
  density: 1000
  wall_slip: noslip
