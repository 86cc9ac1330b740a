# A c-phi slope whose factor of safety is known: the ACADS EX1(a) slope (Giam & Donald 1989, the
# Australian survey of slope stability programs), plane strain. A 10 m high slope at 2:1 (26.6 deg)
# from a toe at y = 25 m to a crest at y = 35 m, on a rigid rough base at y = 20 m, between smooth
# vertical sides at x = 20 m and x = 70 m; c' = 3 kPa, phi' = 19.6 deg, gamma = 20 kN/m^3, dry.
# Referee factor of safety 1.00; Bishop's simplified method with a circle search 0.99
# (tools/gsph-bishop: 0.985, the command below). Here Drucker-Prager (plane-strain match) with
# associated flow, so that the continuum's collapse is the limit-equilibrium one; geostatic start
# below the sloping surface, kinetic damping to equilibrium. The factor of safety by strength
# reduction (doc/validation.md 10):
#   gsph -options_file_yaml examples/acads_slope2d.yaml -sph_fos -sph_fos_bracket 0.8,1.3
#   tools/gsph-bishop --case examples/acads_slope2d.yaml --body soil
#   tools/gsph-bishop --surface 20,25,30,25,50,35,70,35 --base 20 --gamma 20e3 --cohesion 3e3 --phi 19.6
sph:
  dim: 2
  domain_lower: 17,17
  domain_upper: 73,38
  gravity: 0,-9.81
  dp: 0.5                 # H/20
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 8
  kinetic_damping: true
  damping_end_time: 8
  output_interval: 0.5
  output_dir: output/acads_slope2d
  monitor: 1000
  fos_control_point: 40,30   # the middle of the face
  fos_displacement: 0.2         # 2% of H: failed once the face moved 0.2 m (the knee of displacement against F)
  probe: 40,30
  bodies: soil,base,left,right
soil:
  type: solid
  material: druckerprager
  shape: polygon
  vertices: 20,20, 70,20, 70,35, 50,35, 30,25, 20,25
  density: 2038.7         # gamma = 20 kN/m^3
  youngs_modulus: 5.0e7
  poisson_ratio: 0.3
  cohesion: 3000
  friction_angle: 19.6
  dilatancy_angle: 19.6
base:
  type: wall
  lower: 18.5,18.5
  upper: 71.5,20
  density: 2038.7
  wall_slip: noslip
left:
  type: wall
  lower: 18.5,20
  upper: 20,30
  density: 2038.7
  wall_slip: freeslip
right:
  type: wall
  lower: 70,20
  upper: 71.5,37
  density: 2038.7
  wall_slip: freeslip
