/* Fuzz target: the STL reader (gsph::geom::ReadSTL, ASCII and binary) and, when it accepts the
   surface, the queries the fill makes (bounds, inside, distance). The seeds: the pier of
   examples/dambreak_pier3d.yaml in ASCII and binary, a cube, and surfaces ReadSTL refuses. */
#include "fuzz_common.h"
#include <gsphgeometry.h>
#include <cmath>

extern "C" int LLVMFuzzerInitialize(int *, char ***)
{
  FuzzInitialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const std::string                  path = FuzzWrite("stl", data, size);
  std::unique_ptr<gsph::geom::Shape> s;
  const gsph::geom::Status           st = gsph::geom::ReadSTL(path, 1.0, {0, 0, 0}, s);
  if (!st.ok) return 0;
  const gsph::geom::Bounds b = s->bounds();
  for (int k = 0; k < 27; k++) {
    const gsph::geom::Point x = {b.lo[0] + (b.hi[0] - b.lo[0]) * (k % 3) / 2.0, b.lo[1] + (b.hi[1] - b.lo[1]) * (k / 3 % 3) / 2.0, b.lo[2] + (b.hi[2] - b.lo[2]) * (k / 9) / 2.0};
    const double            d = s->signed_distance(x);
    if (std::isnan(d)) abort(); /* a distance is a number for every point of an accepted surface */
    (void)s->contains(x);
  }
  (void)s->measure();
  (void)s->describe();
  return 0;
}
