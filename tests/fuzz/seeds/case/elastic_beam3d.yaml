# 3D elastic cantilever under its own weight (the seed's slide 28; REFERENCES.md section 6).
# A beam of square section H x H = 0.02 m x 0.02 m and free length L = 0.2 m (x), built into a clamp
# of the same material over -4 dp < x < 0 whose particles are held in place (-clamp_fixed) while
# their stress follows the beam. Elastic (plasticity off): E = 10 MPa, nu = 0.3, rho = 1000 kg/m^3.
# Gravity (z down) is switched on at t = 0 with the beam straight and stress-free, so the tip
# oscillates about the static deflection of Euler-Bernoulli theory,
#   q L^4 / (8 E I) = 5.886 mm      (q = rho g H^2, I = H^4 / 12),
# with the first-mode period 1/f1, f1 = 1.875104^2 / (2 pi L^2) sqrt(E I / (rho A)):  T = 0.1238 s.
# 8 particles across the section (dp = H/8) with the hourglass stiffness xi = 0.005: without it the
# beam gets softer as it is refined (doc/validation.md section 6). The probe follows the tip
# particle nearest (L, H/2, H/2); the summary's "probe" holds its period and mean deflection;
# gsph-post probe reads the same from the output directory.
sph:
  dim: 3
  domain_lower: -0.03,-0.01,-0.05
  domain_upper: 0.23,0.03,0.03
  gravity: 0,0,-9.81
  kernel_type: cubic
  dp: 0.0025
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0
  hourglass: 0.005
  cfl: 0.5
  end_time: 0.22
  output_interval: 0.0025
  output_dir: output/elastic_beam3d
  monitor: 1000
  probe: 0.2,0.01,0.01
  bodies: beam,clamp
beam:
  type: solid
  material: elastic
  geostatic: false
  lower: 0,0,0
  upper: 0.2,0.02,0.02
  density: 1000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
clamp:
  type: solid
  material: elastic
  fixed: true
  geostatic: false
  lower: -0.01,0,0
  upper: 0,0.02,0.02
  density: 1000
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
