# Neighbour-search benchmark (bench/gsph_bench.py --neighbours): three water blocks side by side
# along x, 0.2 m cubes of spacing dp, dp/2 and dp/4 (h = 1.2 dp), the smoothing lengths of
# two levels of refinement with alpha = 1/2 (1000 + 8000 + 64000 particles). At rest, no gravity.
# -medium_dp and -fine_dp equal to -coarse_dp give the same blocks with one smoothing length.
sph:
  dim: 3
  domain_lower: -0.05,-0.05,-0.05
  domain_upper: 0.65,0.25,0.25
  end_time: 1
  h_factor: 1.2
  output_interval: 0
  bodies: coarse,medium,fine
coarse:
  type: fluid
  material: fluid
  lower: 0,0,0
  upper: 0.2,0.2,0.2
  dp: 0.02
  density: 1000
  sound_speed: 20
medium:
  type: fluid
  material: fluid
  lower: 0.2,0,0
  upper: 0.4,0.2,0.2
  dp: 0.01
  density: 1000
  sound_speed: 20
fine:
  type: fluid
  material: fluid
  lower: 0.4,0,0
  upper: 0.6,0.2,0.2
  dp: 0.005
  density: 1000
  sound_speed: 20
