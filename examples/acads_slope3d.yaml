# The seed's 3D slope: the ACADS EX1(a) slope of examples/acads_slope2d.yaml (10 m high at 2:1 on a
# rough base, c' = 3 kPa, phi' = 19.6 deg, gamma = 20 kN/m^3) extruded across its width W along y,
# between two side walls (front, back). With free-slip sides the slope is in plane strain whatever
# its width (the sides are planes of symmetry), so its mid-plane must agree with the 2D run and its
# factor of safety with the 2D one (Drucker-Prager with the plane-strain cone, as in 2D, associated
# flow). With rough sides (-front_wall_slip noslip -back_wall_slip noslip) the sides carry part of
# the sliding mass: a narrow slope is more stable than a wide one (end effects; doc/validation.md
# 10). dp = 1 m (H/10), W = 4 m here; change -soil_extrusion_range 0,W and the walls' y extents
# together. The factor of safety:
#   gsph -options_file_yaml examples/acads_slope3d.yaml -sph_fos -sph_fos_bracket 0.8,1.3
sph:
  dim: 3
  domain_lower: 16,-3,16
  domain_upper: 74,7,38
  gravity: 0,0,-9.81
  dp: 1.0                 # H/10
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 8
  kinetic_damping: true
  damping_end_time: 8
  output_interval: 1
  output_dir: output/acads_slope3d
  monitor: 500
  fos_control_point: 40,2,30   # the middle of the face, mid-width
  probe: 40,2,30
  bodies: soil,base,left,right,front,back
soil:
  type: solid
  material: druckerprager
  dp_cone: planestrain
  shape: extrusion
  vertices: 20,20, 70,20, 70,35, 50,35, 30,25, 20,25    # (x, z)
  extrusion_axis: y
  extrusion_range: 0,4
  density: 2038.7
  youngs_modulus: 5.0e7
  poisson_ratio: 0.3
  cohesion: 3000
  friction_angle: 19.6
  dilatancy_angle: 19.6
base:
  type: wall
  lower: 17,-3,17
  upper: 73,7,20
  density: 2038.7
  wall_slip: noslip
left:
  type: wall
  lower: 17,0,20
  upper: 20,4,30
  density: 2038.7
  wall_slip: freeslip
right:
  type: wall
  lower: 70,0,20
  upper: 73,4,37
  density: 2038.7
  wall_slip: freeslip
front:
  type: wall
  lower: 17,-3,20
  upper: 73,0,37
  density: 2038.7
  wall_slip: freeslip
back:
  type: wall
  lower: 17,4,20
  upper: 73,7,37
  density: 2038.7
  wall_slip: freeslip
