# The non-cohesive soil collapse of soil_collapse2d.yaml in 3D: the block 0.2 m long, 0.1 m high,
# 0.2 m wide (x: run-out, y: across, z: up) on a rough floor against a rough back wall, between two
# free-slip side walls, so that it collapses as the plane-strain block does and its mid-plane can
# be compared with the 2D run. Drucker-Prager with the plane-strain cone, as in 2D (-soil_dp_cone
# compression | extension | inscribed for the 3D matches of Mohr-Coulomb). The walls are blocks of
# wall particles 0.03 m thick (3 layers at dp = 0.01, 6 at 0.005), one body per condition.
sph:
  dim: 3
  domain_lower: -0.05,-0.05,-0.05
  domain_upper: 0.54,0.25,0.20
  gravity: 0,0,-9.81
  dp: 0.005
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 1.0
  output_interval: 0.05
  output_dir: output/soil_collapse3d
  monitor: 500
  bodies: soil,floor,back,sides_lo,sides_hi
soil:
  type: solid
  material: druckerprager
  dp_cone: planestrain
  lower: 0,0,0
  upper: 0.2,0.2,0.1
  density: 1850
  bulk_modulus: 1.5e6
  poisson_ratio: 0.3
  cohesion: 0
  friction_angle: 45
  dilatancy_angle: 0
floor:                    # rough floor, under the whole run-out length
  type: wall
  lower: -0.03,-0.03,-0.03
  upper: 0.5,0.23,0
  density: 1850
  wall_slip: noslip
back:                     # rough wall behind the block
  type: wall
  lower: -0.03,-0.03,0
  upper: 0,0.23,0.15
  density: 1850
  wall_slip: noslip
sides_lo:                 # free-slip side walls: no shear across the channel
  type: wall
  lower: 0,-0.03,0
  upper: 0.5,0,0.15
  density: 1850
  wall_slip: freeslip
sides_hi:
  type: wall
  lower: 0,0.2,0
  upper: 0.5,0.23,0.15
  density: 1850
  wall_slip: freeslip
