# A column of cohesionless soil at rest in a tank whose floor and walls are all free-slip (smooth):
# 0.2 m wide and 0.2 m high, Drucker-Prager c = 0, phi = 30 deg, from its geostatic stress
# (K0 = 1 - sin phi). Smooth walls hold a soil at rest as rough ones do: its kinetic energy stays at
# the noise level (~1e-6 J against 73 J of potential energy). Before the free-slip wall mirrored the
# normal part of the soil's velocity (src/boundary/wall.cpp), this column started bouncing (0.24 J
# within 0.5 s). A test runs it free-slip and no-slip, Drucker-Prager and elastic, at half the time
# step and with velocity damping.
sph:
  dim: 2
  domain_lower: -0.05,-0.05
  domain_upper: 0.25,0.35
  gravity: 0,-9.81
  dp: 0.005
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 0.5
  output_interval: 0.05
  output_dir: output/soil_column2d
  monitor: 1000
  bodies: soil,box
soil:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 0.2,0.2
  density: 1850
  bulk_modulus: 1.5e6
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 30
box:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.2,0.3
  density: 1850
  wall_slip: freeslip
