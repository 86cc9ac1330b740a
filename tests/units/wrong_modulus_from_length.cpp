/* Young's modulus from a length. */
#include "common.h"
int wrong_modulus_from_length()
{
#ifdef RIGHT
  const Elastic e = MakeElastic(YoungModulus{0.2 * pascal}, PoissonRatio{0.3 * si::si_dimensionless});
#else
  const Elastic e = MakeElastic(YoungModulus{0.2 * meter}, PoissonRatio{0.3 * si::si_dimensionless});
#endif
  return SI(e.G()) > 0;
}
