# 3D dam break on a dry bed: the Koshizuka & Oka column (L = 0.146 m, 2L high) extruded over a
# channel width L, in a tank 4L long. x: flow direction, y: across the channel, z: up.
sph:
  dim: 3
  domain_lower: -0.05,-0.05,-0.05
  domain_upper: 0.64,0.20,0.60
  gravity: 0,0,-9.81
  dp: 0.0073             # 40 particles across the column height
  h_factor: 1.3
  av_alpha: 0.1
  cfl: 0.5
  end_time: 0.3
  output_interval: 0.02
  output_dir: output/dambreak3d
  monitor: 100
  bodies: water,tank
water:
  type: fluid
  lower: 0,0,0
  upper: 0.146,0.146,0.292
  density: 1000
  sound_speed: 20
  hydrostatic: true
tank:
  type: wall
  shape: tank
  lower: 0,0,0
  upper: 0.584,0.146,0.5
  density: 1000
  wall_slip: noslip
