# A 3D embankment on uneven ground, from an extrusion and a height map: a trapezoidal dam of
# cohesionless soil (crest 0.2 m wide and 0.2 m high, faces at 45 degrees, base 0.6 m wide; the
# cross-section in the (x, z) plane extruded 0.3 m along y) standing on a rough rigid ground whose
# surface is the height map examples/data/ground.txt (rising 2 cm along x, with a bump across y).
# The embankment's extrusion reaches below the ground and is cut by it (-soil_subtract ground), so
# its base follows the ground surface with half a spacing of clearance. Drucker-Prager (3D
# compression cone), c = 0, phi = 35 deg: the faces are steeper than phi, so the embankment slumps,
# the ends (y = 0 and 0.3 m, free) as well. Body geometry: doc/options.md (-<body>_shape extrusion,
# heightmap, -<body>_subtract).
sph:
  dim: 3
  domain_lower: -0.1,-0.1,-0.1
  domain_upper: 0.9,0.4,0.35
  gravity: 0,0,-9.81
  dp: 0.01
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 0.5
  output_interval: 0.05
  output_dir: output/embankment3d
  monitor: 200
  bodies: soil,ground
soil:
  type: solid
  material: druckerprager
  shape: extrusion
  vertices: 0.1,-0.01, 0.7,-0.01, 0.5,0.19, 0.3,0.19    # (x, z)
  extrusion_axis: y
  extrusion_range: 0,0.3
  subtract: ground
  density: 1850
  bulk_modulus: 1.5e6
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 35
  dilatancy_angle: 0
ground:
  type: wall
  shape: heightmap
  file: data/ground.txt   # relative to this file's directory
  base: -0.04
  density: 1850
  wall_slip: noslip
