# 3D dam break against a bridge pier imported from an STL file: the Koshizuka & Oka column
# (L = 0.146 m, 2L high) released in a channel 0.3 m wide, where the surge hits a round pier of
# radius 30 mm standing on the floor 0.4 m downstream (examples/data/pier.stl, a 16-sided prism
# in millimetres, read with -pier_scale 0.001 and placed with -pier_translate). The pier is a wall
# body: its dummy particles fill it within -pier_layers spacings of its surface (here all of it).
# x: flow direction, y: across the channel, z: up. Body geometry: doc/options.md (-<body>_shape stl).
sph:
  dim: 3
  domain_lower: -0.05,-0.05,-0.05
  domain_upper: 0.65,0.35,0.50
  gravity: 0,0,-9.81
  dp: 0.0073             # 40 particles across the column height
  h_factor: 1.3
  av_alpha: 0.1
  cfl: 0.5
  end_time: 0.4
  output_interval: 0.02
  output_dir: output/dambreak_pier3d
  monitor: 100
  bodies: water,tank,pier
water:
  type: fluid
  lower: 0,0,0
  upper: 0.146,0.3,0.292
  density: 1000
  sound_speed: 20
  hydrostatic: true
tank:
  type: wall
  shape: tank
  lower: 0,0,0
  upper: 0.584,0.3,0.4
  density: 1000
  wall_slip: noslip
pier:
  type: wall
  shape: stl
  file: data/pier.stl    # relative to this file's directory
  scale: 0.001
  translate: 0.4,0.15,0
  density: 1000
  wall_slip: noslip
