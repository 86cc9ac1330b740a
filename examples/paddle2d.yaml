# A paddle turning in a tank of water: a rigid wall body with a prescribed rotation
# (-paddle_motion ramp: the angular velocity rises from 0 to -paddle_angular_velocity over
# -paddle_motion_ramp_time, then stays), the torque the water puts on it (the summary's
# "bodies", <output_dir>/body_forces.csv every -sph_force_interval steps).
# The paddle's particles follow the rigid map exactly: x(t) = c + R(Theta(t)) (x(0) - c),
# Theta(t) = omega (t - T/2) after the ramp T (src/boundary/rigid.cpp).
sph:
  dim: 2
  domain_lower: -0.1,-0.1
  domain_upper: 0.7,0.5
  gravity: 0,-9.81
  dp: 0.01
  h_factor: 1.3
  av_alpha: 0.1
  end_time: 1.0
  output_interval: 0.05
  output_dir: output/paddle2d
  force_interval: 20
  bodies: water,paddle,tank
water:
  type: fluid
  lower: 0,0
  upper: 0.6,0.25
  density: 1000
  sound_speed: 25              # 10 sqrt(g H) = 15.7 m/s; the paddle tip moves at 0.4 m/s
  hydrostatic: true
  subtract: paddle
paddle:
  type: wall
  lower: 0.285,0.06
  upper: 0.315,0.22
  density: 1000
  wall_slip: noslip
  motion: ramp
  angular_velocity: 3.14159265358979 # rad/s: half a turn per second
  motion_ramp_time: 0.2
  rotation_centre: 0.3,0.14
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.6,0.4
  density: 1000
  wall_slip: noslip
