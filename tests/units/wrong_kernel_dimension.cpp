/* A 2D kernel value (1/m^2) taken for a 3D one (1/m^3). */
#include "common.h"
int wrong_kernel_dimension()
{
#ifdef RIGHT
  const KernelValue<2> w = KernelW<2>(k, r, h);
#else
  const KernelValue<3> w = KernelW<2>(k, r, h);
#endif
  return SI(w) > 0;
}
