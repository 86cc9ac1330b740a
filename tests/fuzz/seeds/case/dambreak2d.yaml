# 2D dam break on a dry bed (Koshizuka & Oka 1996 geometry; REFERENCES.md section 1).
# Water column L = 0.146 m wide and 2L = 0.292 m high against the left wall of a tank 4L wide.
# Weakly compressible SPH: Tait EOS with c0 > 10 sqrt(g 2L), Monaghan artificial viscosity,
# Adami et al. (2012) dummy-particle walls. Front: gsph-post front OUTPUT_DIR.
sph:
  dim: 2
  domain_lower: -0.05,-0.05
  domain_upper: 0.64,0.70
  gravity: 0,-9.81
  kernel_type: cubic
  dp: 0.00365            # 80 particles across the column height
  h_factor: 1.3
  av_alpha: 0.1
  cfl: 0.5
  end_time: 0.4          # T = t sqrt(2g/L) = 4.6
  output_interval: 0.01
  output_dir: output/dambreak2d
  monitor: 200
  bodies: water,tank
water:
  type: fluid
  material: fluid
  lower: 0,0
  upper: 0.146,0.292
  density: 1000
  sound_speed: 20
  hydrostatic: true
tank:
  type: wall
  shape: tank
  lower: 0,0
  upper: 0.584,0.6
  density: 1000
  wall_slip: noslip
