/* Drucker-Prager from Mohr-Coulomb with the friction angle and the cohesion swapped. */
#include "common.h"
int wrong_friction_angle_as_pressure()
{
#ifdef RIGHT
  const DruckerPrager dp = DruckerPragerFromMohrCoulomb(solid::DPCone::PlaneStrain, Degrees(30), Degrees(0), 1.0e3 * pascal);
#else
  const DruckerPrager dp = DruckerPragerFromMohrCoulomb(solid::DPCone::PlaneStrain, 1.0e3 * pascal, Degrees(0), Degrees(30));
#endif
  return SI(dp.k_c()) > 0;
}
