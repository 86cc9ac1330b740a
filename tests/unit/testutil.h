/* Helpers shared by the unit tests (test_solver.cpp, test_halo_mpi.cpp, test_integrator.cpp, test_hourglass.cpp, test_options.cpp, test_kernel.cpp, test_refine_maps.cpp). */
#ifndef GSPH_TESTUTIL_H
#define GSPH_TESTUTIL_H
#include "../../src/sph/sphimpl.h"
#include <cstdint>
#include <string>
#include <vector>

namespace gsphtest {

/* Try(f, &msg): runs f with PETSc errors returned, not printed; f's error code, and the first
   error's message in msg ("" if none). */
inline PetscErrorCode KeepFirstError(MPI_Comm, int, const char *, const char *, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  std::string *msg = (std::string *)ctx;
  if (p == PETSC_ERROR_INITIAL && msg->empty()) *msg = mess ? mess : "";
  return n;
}
template <class F>
PetscErrorCode Try(F &&f, std::string *msg)
{
  msg->clear();
  PetscPushErrorHandler(KeepFirstError, msg);
  const PetscErrorCode ierr = f();
  PetscPopErrorHandler();
  return ierr;
}

/* A fresh options database, the default for this scope's life. */
class OptionsScope {
public:
  explicit OptionsScope(const std::string &s)
  {
    PetscOptionsCreate(&opt_);
    ok_ = PetscOptionsInsertString(opt_, s.c_str()) == 0 && PetscOptionsPush(opt_) == 0;
  }
  ~OptionsScope()
  {
    if (ok_) PetscOptionsPop();
    PetscOptionsDestroy(&opt_);
  }
  bool ok() const { return ok_; }

private:
  PetscOptions opt_ = NULL;
  bool         ok_  = false;
};

/* SplitMix64 (Steele, Lea & Flood 2014): a stateless hash, so random values depend only on ids. */
inline uint64_t SplitMix64(uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/* A pseudo-random number in [-1, 1) that depends only on the particle id and a channel k. */
inline PetscReal Uniform(PetscInt64 id, int k) { return 2.0 * (SplitMix64((uint64_t)id * 8 + (uint64_t)k) >> 11) * (1.0 / 9007199254740992.0) - 1.0; }

/* Fluid particles get random velocities |v_d| <= vmax and densities rho0 (1 + drho u), u in [-1, 1). */
inline PetscErrorCode Perturb(SPH sph, PetscReal vmax, PetscReal drho)
{
  PetscInt    n;
  PetscReal  *state;
  PetscInt64 *id;
  PetscInt   *body;
  const PetscInt dim = sph->dim, bs = sph->bs;

  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt p = 0; p < n; p++) {
    const SPHBodyParams *b = &sph->bparams[body[p]];
    if (b->kind != SPH_BODY_FLUID) continue;
    for (PetscInt d = 0; d < dim; d++) state[p * bs + dim + d] = vmax * Uniform(id[p], (int)d);
    state[p * bs + 2 * dim] = b->rho0 * (1.0 + drho * Uniform(id[p], 3));
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  sph->prepared = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* One evaluation of the right-hand side at the current state, as the TS does it. */
inline PetscErrorCode EvaluateRHS(SPH sph, std::vector<PetscReal> &rates)
{
  Vec                U, F;
  const PetscScalar *f;
  PetscInt           n;

  PetscFunctionBeginUser;
  PetscCall(SPHPrepareStep_Private(sph));
  PetscCall(DMSwarmCreateGlobalVectorFromField(sph->sw, SPH_FIELD_STATE, &U));
  PetscCall(VecDuplicate(U, &F));
  PetscCall(SPHRHSFunction_Private(sph->ts, sph->time, U, F, sph));
  PetscCall(VecGetLocalSize(F, &n));
  PetscCall(VecGetArrayRead(F, &f));
  rates.assign(f, f + n);
  PetscCall(VecRestoreArrayRead(F, &f));
  PetscCall(VecDestroy(&F));
  PetscCall(DMSwarmDestroyGlobalVectorFromField(sph->sw, SPH_FIELD_STATE, &U));
  PetscFunctionReturn(0);
}

} // namespace gsphtest

#endif
