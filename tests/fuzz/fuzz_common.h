/* Shared by the fuzz targets (libFuzzer, clang -fsanitize=fuzzer): PETSc started once without
   arguments (libFuzzer's own flags are not PETSc options), errors returned silently (a refused input
   is the expected outcome, not a finding: the findings are crashes, hangs and sanitizer reports),
   HDF5's diagnostics off, and each input written to a file of this process's own. */
#ifndef GSPH_FUZZ_COMMON_H
#define GSPH_FUZZ_COMMON_H
#include <gsph.h>
#include <hdf5.h>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

static inline void FuzzInitialize(void)
{
  if (PetscInitializeNoArguments()) abort();
  if (PetscPushErrorHandler(PetscReturnErrorHandler, NULL)) abort();
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

/* The input as a file; its path. */
static inline std::string FuzzWrite(const char *tag, const uint8_t *data, size_t size)
{
  char path[256];
  snprintf(path, sizeof(path), "/tmp/gsph_fuzz_%d_%s", (int)getpid(), tag);
  FILE *fp = fopen(path, "wb");
  if (!fp) abort();
  if (size && fwrite(data, 1, size, fp) != size) abort();
  fclose(fp);
  return path;
}

/* A fresh options database with the given options as the default for the caller's scope. */
class FuzzOptions {
public:
  explicit FuzzOptions(const char *opts)
  {
    if (PetscOptionsCreate(&o_) || PetscOptionsInsertString(o_, opts) || PetscOptionsPush(o_)) abort();
  }
  ~FuzzOptions()
  {
    PetscOptionsPop();
    PetscOptionsDestroy(&o_);
  }
  PetscOptions get() const { return o_; }

private:
  PetscOptions o_ = NULL;
};
#endif
