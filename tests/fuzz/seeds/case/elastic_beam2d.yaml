# 2D (plane strain) elastic cantilever under its own weight, with the hourglass stiffness of solids
# (doc/validation.md section 6). The plane-strain companion of elastic_beam3d.yaml: a beam of depth
# H = 0.02 m and free length L = 0.2 m (x), built into a clamp of the same material over -4 dp < x < 0
# whose particles are held in place (-clamp_fixed). Elastic: E = 10 MPa, nu = 0.3, rho = 1000 kg/m^3.
# Gravity (y down) is switched on at t = 0 with the beam straight and stress-free; with the plane-
# strain modulus E' = E/(1 - nu^2) the tip oscillates about q L^4 / (8 E' I) = 5.357 mm
# (q = rho g H, I = H^3/12) with the first-mode period 1/f1 = 0.1181 s,
# f1 = 1.875104^2 / (2 pi L^2) sqrt(E' I / (rho H)).
# Without -sph_hourglass this beam does not converge: refined, it gets softer (mean deflection +58%
# at 6 particles across, +115% at 12, +184% at 16) by a load-dependent softening through the
# zigzag (zero-energy) modes of the SPH gradient; with xi = 0.01 it converges (+6.8% at 6 across,
# -1.2% at 12). 6 particles across the section (dp = H/6); the probe follows the tip particle
# nearest (L, H/2).
sph:
  dim: 2
  domain_lower: -0.03,-0.05
  domain_upper: 0.23,0.03
  gravity: 0,-9.81
  kernel_type: cubic
  dp: 0.0033333333333333335
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0
  hourglass: 0.01
  cfl: 0.5
  end_time: 0.3
  output_interval: 0.005
  output_dir: output/elastic_beam2d
  monitor: 1000
  probe: 0.2,0.01
  bodies: beam,clamp
beam:
  type: solid
  material: elastic
  geostatic: false
  lower: 0,0
  upper: 0.2,0.02
  density: 1000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
clamp:
  type: solid
  material: elastic
  fixed: true
  geostatic: false
  lower: -0.013333333333333334,0
  upper: 0,0.02
  density: 1000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
