# The oscillating plate of Gray, Monaghan & Swift (2001), CMAME 190:6641 (REFERENCES.md 5): an
# elastic cantilever plate in plane strain, L = 0.2 m free length, H = 0.02 m thick, clamped over
# 0.06 m between wall particles, set moving in its first bending mode,
#   v_y(x) = V_f c0 f(x), f the Euler-Bernoulli mode (kL = 1.875104) scaled to 1 at the tip,
#   V_f = 0.01, c0 = sqrt(K/rho) = 57.03 m/s, so the tip starts at 0.5703 m/s (-plate_mode_velocity).
# Thin-plate theory: omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), period 0.2541 s, first amplitude
# V_f c0/omega = 23.1 mm. E = 2 MPa, nu = 0.3975, rho = 1000 kg/m^3, dx = H/10, cubic spline.
# The artificial stress of Monaghan (2000) and Gray et al. (2001), epsilon = 0.3, n = 4 with
# f = W(r)/W(dx), keeps the bending plate from the tensile instability: without it (and without
# the hourglass stiffness) the particles on the side in tension clump. The hourglass stiffness
# xi = 0.02 removes the softness of collocation SPH in bending (its zigzag modes) and what the
# artificial stress takes from the fibres in tension; with h = 1.2 dx (the paper's 1.3 dx leaves
# the plate 8-9% too slow at dx = H/10 and H/14) the period and first amplitude are within 2-3% at
# H/6, H/10 and H/14 (doc/validation.md 5). No gravity, no geostatic start; the probe follows the
# tip (x = 0.2 m, the middle of the thickness).
sph:
  dim: 2
  domain_lower: -0.1,-0.08
  domain_upper: 0.25,0.08
  gravity: 0,0
  kernel_type: cubic
  dp: 0.002
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0
  artificial_stress: 0.3
  artificial_stress_n: 4
  hourglass: 0.02
  cfl: 0.5
  end_time: 0.6
  output_interval: 0.01
  output_dir: output/oscillating_plate2d
  monitor: 2000
  probe: 0.2,0
  bodies: plate,jaw_lo,jaw_hi
plate:
  type: solid
  material: elastic
  geostatic: false
  lower: -0.06,-0.01
  upper: 0.2,0.01
  density: 1000
  youngs_modulus: 2.0e6
  poisson_ratio: 0.3975
  mode_velocity: 0.5703     # V_f c0
  mode_root: 0
  mode_length: 0.2
jaw_lo:                     # the clamp: wall particles below and above the plate over -0.06 < x < 0
  type: wall
  lower: -0.06,-0.02
  upper: 0,-0.01
  density: 1000
  wall_slip: noslip
jaw_hi:
  type: wall
  lower: -0.06,0.01
  upper: 0,0.02
  density: 1000
  wall_slip: noslip
