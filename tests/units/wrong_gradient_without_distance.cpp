/* F = (dW/dr)/r taken for the gradient: grad W = F x_ij needs the distance. */
#include "common.h"
int wrong_gradient_without_distance()
{
#ifdef RIGHT
  const KernelGradient<2> g = KernelFOverR<2>(k, r, h) * r;
#else
  const KernelGradient<2> g = KernelFOverR<2>(k, r, h);
#endif
  return SI(g) < 0;
}
