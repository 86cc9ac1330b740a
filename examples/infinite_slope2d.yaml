# An infinite slope: a c-phi soil layer 1 m thick on a rough rigid base, periodic along the
# slope, plane strain. The layer is drawn horizontal, periodic in x over 1 m, and gravity is tilted
# by the slope angle beta = 30 deg (g = 9.81 (sin beta, -cos beta)): every section along the slope is
# the same, as in the infinite slope of limit equilibrium. Drucker-Prager (plane-strain match) with
# associated flow, phi = psi = 20 deg, c = 7891 Pa, rho = 1850 kg/m^3. The slip plane is the base, at
# the depth H = 1 m normal to the slope (z = H / cos(beta) measured vertically), and
#   F = c / (gamma H sin(beta)) + tan(phi) / tan(beta) = 0.870 + 0.630 = 1.50.
# Associated flow: with psi < phi the layer shears at the strength Davis (1968) gives for
# non-associated plasticity in simple shear, c cos(phi) + sigma sin(phi), below Coulomb's (doc/
# validation.md 10). Geostatic start (for gravity tilted off the last axis a plain block starts
# from the layer's exact equilibrium, with the shear), kinetic damping; the factor of safety with
#   gsph -options_file_yaml examples/infinite_slope2d.yaml -sph_fos -sph_fos_bracket 1.2,1.8
sph:
  dim: 2
  periodic: x
  domain_lower: 0,-0.25
  domain_upper: 1,1.5
  gravity: 4.905,-8.495709211   # 9.81 (sin 30, -cos 30)
  dp: 0.05                      # z/20
  h_factor: 1.2
  av_alpha: 0.1
  av_beta: 0.1
  delta: 0
  cfl: 0.5
  end_time: 2
  kinetic_damping: true
  damping_end_time: 2
  output_interval: 0.1
  output_dir: output/infinite_slope2d
  monitor: 1000
  fos_control_point: 0.525,0.975  # the surface
  probe: 0.525,0.975
  bodies: soil,base
soil:
  type: solid
  material: druckerprager
  lower: 0,0
  upper: 1,1
  density: 1850
  youngs_modulus: 1.0e7
  poisson_ratio: 0.3
  cohesion: 7891
  friction_angle: 20
  dilatancy_angle: 20
base:
  type: wall
  lower: 0,-0.2
  upper: 1,0
  density: 1850
  wall_slip: noslip
