# The oscillating plate of Gray, Monaghan & Swift (2001) (REFERENCES.md 5) in 3D: the plate of
# examples/oscillating_plate2d.yaml, L = 0.2 m free length (x), H = 0.02 m thick (z), extruded in
# depth over W = 8 dx = 0.04 m (y), clamped over -0.06 < x < 0 between wall jaws above and below,
# set moving in its first bending mode along z (the last axis; no gravity),
#   v_z(x) = V_f c0 f(x), f the Euler-Bernoulli mode (kL = 1.875104) scaled to 1 at the tip,
#   V_f = 0.01, c0 = sqrt(K/rho) = 57.03 m/s, so the tip starts at 0.5703 m/s (-plate_mode_velocity).
# The sides are periodic in y (-sph_periodic y; the plate and the jaws span the period exactly, a
# whole number of spacings, and the period 8 dx holds 3 cells of the support and skin, 2.64 dx):
# every section in y is the same, the plate bends about y in plane strain (eps_yy = 0), as a plate
# wide enough that the anticlastic curvature of its free sides does not matter. Thin-plate theory:
#   omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), k = 1.875104/L:  period 0.2541 s,
#   first amplitude V_f c0/omega = 23.1 mm,
# with E = 2 MPa, nu = 0.3975, rho = 1000 kg/m^3 (the same as the 2D case; a narrow beam with free
# sides would bend with E instead of E/(1 - nu^2): 0.2541 sqrt(1 - nu^2) = 0.2332 s).
# dx = H/4 (4 particles through the thickness, 2240 particles), cubic spline, h = 1.2 dx. The
# artificial stress (epsilon = 0.3, n = 4) keeps the side in tension from clumping: without it and
# without the hourglass stiffness (plain SPH) the closest solid pair falls to 0.48 dx by t = 0.28 s
# (the top fibre at the root, inside the clamp), with the artificial stress alone it stays at
# 0.82 dx. The hourglass stiffness xi = 0.02 (the 2D plate's value) removes the softness of the
# coarse plate in bending: at H/4 xi = 0.005 (the 3D beam's value at H/8) leaves the plate 21% too
# slow (0.309 s, 26.5 mm), xi = 0.01 13% (0.288 s, 24.8 mm); xi = 0.02 gives 0.263 s (+3.5%) and
# 22.35 mm (-3.2%), as the 2D plate at H/4 (0.268 s, 22.9 mm): the periodic 3D plate is the 2D plate.
# These figures hold at H/4; at H/5 (an odd number of layers) with xi = 0.005 the plate came out
# 18% too fast instead (0.209 s, 17.4 mm): coarse SPH plates are not monotone in dx here.
# The probe follows the tip (x = 0.2 m, mid-width, the middle of the thickness).
sph:
  dim: 3
  periodic: y
  domain_lower: -0.1,0,-0.08
  domain_upper: 0.25,0.04,0.08
  gravity: 0,0,0
  kernel_type: cubic
  dp: 0.005                      # H/4
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0
  artificial_stress: 0.3
  artificial_stress_n: 4
  hourglass: 0.02
  cfl: 0.5
  end_time: 0.6
  output_interval: 0.01
  output_dir: output/oscillating_plate3d
  monitor: 1000
  probe: 0.2,0.02,0
  bodies: plate,jaw_lo,jaw_hi
plate:
  type: solid
  material: elastic
  geostatic: false
  lower: -0.06,0,-0.01
  upper: 0.2,0.04,0.01
  density: 1000
  youngs_modulus: 2.0e6
  poisson_ratio: 0.3975
  mode_velocity: 0.5703     # V_f c0
  mode_root: 0
  mode_length: 0.2
  mode_direction: z
jaw_lo:                     # the clamp: wall particles below and above the plate over -0.06 < x < 0, 3 dx thick
  type: wall
  lower: -0.06,0,-0.025
  upper: 0,0.04,-0.01
  density: 1000
  wall_slip: noslip
jaw_hi:
  type: wall
  lower: -0.06,0,0.01
  upper: 0,0.04,0.025
  density: 1000
  wall_slip: noslip
