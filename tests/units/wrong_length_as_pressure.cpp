/* A length is not a pressure. */
#include "common.h"
int wrong_length_as_pressure()
{
#ifdef RIGHT
  const Pressure p = 2.0 * pascal;
#else
  const Pressure p = 2.0 * meter;
#endif
  return SI(p) > 0;
}
