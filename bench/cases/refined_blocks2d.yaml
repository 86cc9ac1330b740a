# Neighbour-search benchmark (bench/gsph_bench.py --neighbours): three water blocks side by side
# along x, 0.4 m squares of spacing dp, dp/2 and dp/4 (h = 1.2 dp), the smoothing lengths of
# two levels of refinement with alpha = 1/2 (1600 + 6400 + 25600 particles). At rest, no gravity.
# -medium_dp and -fine_dp equal to -coarse_dp give the same blocks with one smoothing length.
sph:
  dim: 2
  domain_lower: -0.05,-0.05
  domain_upper: 1.25,0.45
  end_time: 1
  h_factor: 1.2
  output_interval: 0
  bodies: coarse,medium,fine
coarse:
  type: fluid
  material: fluid
  lower: 0,0
  upper: 0.4,0.4
  dp: 0.01
  density: 1000
  sound_speed: 20
medium:
  type: fluid
  material: fluid
  lower: 0.4,0
  upper: 0.8,0.4
  dp: 0.005
  density: 1000
  sound_speed: 20
fine:
  type: fluid
  material: fluid
  lower: 0.8,0
  upper: 1.2,0.4
  dp: 0.0025
  density: 1000
  sound_speed: 20
