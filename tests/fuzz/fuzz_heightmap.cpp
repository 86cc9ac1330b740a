/* Fuzz target: the height-map reader (gsph::geom::ReadHeightMap, the text grid of a 3D ground) and,
   when it accepts the grid, the queries the fill makes. Seeds: examples/data/ground.txt and small
   grids, good and bad. */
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
  const std::string                  path = FuzzWrite("heightmap", data, size);
  std::unique_ptr<gsph::geom::Shape> s;
  const gsph::geom::Status           st = gsph::geom::ReadHeightMap(path, -1.0, s);
  if (!st.ok) return 0;
  const gsph::geom::Bounds b = s->bounds();
  for (int k = 0; k < 27; k++) {
    const gsph::geom::Point x = {b.lo[0] + (b.hi[0] - b.lo[0]) * (k % 3) / 2.0, b.lo[1] + (b.hi[1] - b.lo[1]) * (k / 3 % 3) / 2.0, b.lo[2] + (b.hi[2] - b.lo[2]) * (k / 9) / 2.0};
    if (std::isnan(s->signed_distance(x))) abort();
    (void)s->contains(x);
  }
  (void)s->measure();
  return 0;
}
