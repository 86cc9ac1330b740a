# A water column held by a gate: the force and moment of the water on a wall body (SPHGetBodyForce,
# the summary's "bodies", -sph_force_interval's CSV) against hydrostatics.
#   Water H = 0.3 m deep, rho = 1000 kg/m^3, between the gate (a wall block of its own, its face at
#   x = 0) and the right wall of the tank. At rest the gate carries, per metre of width,
#     F_x = -rho g H^2 / 2 = -441.45 N   (towards -x: the water pushes it out)
#   acting at H/3 above the floor, so about the gate's foot (-sph_gate_rotation_centre 0,0)
#     M_z = -(H/3) F_x = +44.145 N m.
#   The tank carries the rest of the weight rho g H L = 882.9 N (here L = 0.3 m) and the right
#   wall's +441.45 N: the forces on gate and tank add up to the water's weight (Newton's third law).
sph:
  dim: 2
  domain_lower: -0.1,-0.05
  domain_upper: 0.35,0.45
  gravity: 0,-9.81
  dp: 0.01
  h_factor: 1.3
  av_alpha: 0.1
  cfl: 0.5
  damping_coefficient: 100    # 1/s: relaxation to rest
  damping_end_time: 1.0
  end_time: 1.0
  output_interval: 0.1
  output_dir: output/hydrostatic_gate2d
  force_interval: 50
  bodies: water,gate,tank
water:
  type: fluid
  lower: 0,0
  upper: 0.3,0.3
  density: 1000
  sound_speed: 20
  hydrostatic: true
gate:
  type: wall
  lower: -0.03,0
  upper: 0,0.4
  density: 1000
  wall_slip: noslip
  rotation_centre: 0,0
tank:
  type: wall
  shape: tank
  lower: -0.03,0
  upper: 0.3,0.4
  density: 1000
  wall_slip: noslip
