/* Fuzz target: a YAML case file (SPHOptionsInsertCase, the driver's -options_file_yaml) and the
   option readers and checks of SPHSetFromOptions on what it gives (every body, shape and material
   option, the case-wide checks). The particles are not created: the input chooses the spacing,
   and a lattice of 10^12 points is a case too big, not a bug. The seeds are the examples (their
   STL and height-map files found in the examples' directory). */
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***)
{
  FuzzInitialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const std::string path = FuzzWrite("case.yaml", data, size);
  FuzzOptions       opts("-sph_case_directory " GSPH_FUZZ_EXAMPLES); /* the examples' data files */
  SPH               sph = NULL;
  if (SPHOptionsInsertCase(PETSC_COMM_SELF, path.c_str(), 0, NULL)) return 0;
  if (!SPHCreate(PETSC_COMM_SELF, &sph)) {
    (void)SPHSetFromOptions(sph);
    (void)SPHDestroy(&sph);
  }
  return 0;
}
