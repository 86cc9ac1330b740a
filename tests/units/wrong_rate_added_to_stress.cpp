/* A stress rate added to a stress without the time step. */
#include "common.h"
int wrong_rate_added_to_stress()
{
  const Time dt = 1.0e-5 * second;
#ifdef RIGHT
  const Stress s1 = s + dt * HookeStressRate(s, L, el);
#else
  const Stress s1 = s + HookeStressRate(s, L, el);
  (void)dt;
#endif
  return SI(s1(0, 0)) < 0;
}
