sph:
  dim: 2
  bodies: [water
