/*
   Access for applications and bindings (the Python module, python/): the end time, the names of
   the particle fields, and where a field's values lie in the solver's own arrays, so that a binding
   can show them without a copy.
*/
#include "sphimpl.h"
#include "../io/io.h"
#include "../material/material.h"
#include <cstring>

PetscErrorCode SPHSetEndTime(SPH sph, PetscReal t)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(t > 0 && PetscIsNormalReal(t), PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "end time %g s must be finite and > 0", (double)t);
  sph->end_time = t;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHGetEndTime(SPH sph, PetscReal *t)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  *t = sph->end_time;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHGetNumberOfParticleFields(SPH sph, PetscInt *n)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  *n = 1 + SPHOutputNumberOfFields_Private(sph);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHGetParticleFieldName(SPH sph, PetscInt i, const char *name[])
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(i >= 0 && i <= SPHOutputNumberOfFields_Private(sph), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "particle field %" PetscInt_FMT " is not in [0, %" PetscInt_FMT "]", i, SPHOutputNumberOfFields_Private(sph));
  *name = i == 0 ? "position" : SPHOutputFieldName_Private(sph, i - 1);
  PetscFunctionReturn(0);
}

/* A pointer into a swarm field that outlives the Get/Restore pair: the swarm's storage, which stays
   in place until the particles change (a step migrates, sorts and removes; SPHRemoveParticles and
   SPHAddParticleCopies resize). The pair is kept in this function, so no field stays locked. */
static PetscErrorCode FieldPointer(SPH sph, const char field[], void **ptr)
{
  void *tmp;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetField(sph->sw, field, NULL, NULL, &tmp));
  *ptr = tmp;
  PetscCall(DMSwarmRestoreField(sph->sw, field, NULL, NULL, &tmp));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHGetParticleFieldArray(SPH sph, const char name[], PetscInt *n, PetscInt *bs, PetscInt *stride, PetscDataType *type, const void **data)
{
  const PetscInt dim = sph->dim;
  PetscInt       np, c = 1, s = 1, off = -1;
  PetscDataType  t     = PETSC_REAL;
  const char    *field = SPH_FIELD_STATE;
  PetscBool      known = PETSC_FALSE;
  void          *ptr   = NULL;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(sph->setupcalled, PetscObjectComm((PetscObject)sph), PETSC_ERR_ORDER, "SPHGetParticleFieldArray: call SPHSetUp() first");
  for (PetscInt f = 0; f <= SPHOutputNumberOfFields_Private(sph) && !known; f++) known = (PetscBool)!strcmp(name, f ? SPHOutputFieldName_Private(sph, f - 1) : "position");
  PetscCheck(known, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "SPHGetParticleFieldArray: unknown field %s", name);
  PetscCall(DMSwarmGetLocalSize(sph->sw, &np));
  if (!strcmp(name, "position")) { c = dim; s = sph->bs; off = 0; }
  else if (!strcmp(name, "velocity")) { c = dim; s = sph->bs; off = dim; }
  else if (!strcmp(name, "density")) { s = sph->bs; off = 2 * dim; }
  else if (!strcmp(name, "displacement") && sph->has_solid) { c = dim; s = sph->bs; off = SPH_UOFF(dim); }
  else if (!strcmp(name, "stress") && sph->has_solid) { c = 6; s = sph->bs; off = SPH_SOFF(dim); }
  else if (!strcmp(name, "mass")) { field = SPH_FIELD_MASS; off = 0; }
  else if (!strcmp(name, "h")) { field = SPH_FIELD_H; off = 0; }
  else if (!strcmp(name, "id")) { field = SPH_FIELD_ID; t = PETSC_INT64; off = 0; }
  else if (!strcmp(name, "body")) { field = SPH_FIELD_BODY; t = PETSC_INT; off = 0; }
  else if (!strcmp(name, "level")) { field = SPH_FIELD_LEVEL; t = PETSC_INT; off = 0; }
  else if (!strcmp(name, "mother")) { field = SPH_FIELD_MOTHER; t = PETSC_INT64; off = 0; }
  else if (sph->has_solid && strcmp(name, "pressure") && strcmp(name, "kind") && strcmp(name, "rank")) {
    /* a material's history output: in place when every body keeps it at the same offset */
    PetscInt o, sz;
    for (PetscInt b = 0; b < sph->nbodies; b++) {
      SPHMaterialOutputOffset_Private(sph, b, name, &o, &sz);
      if (b == 0) { off = o; c = sz; }
      if (o < 0 || o != off || sz != c) { off = -1; break; }
    }
    s = sph->bs;
  }
  if (off >= 0) {
    PetscCall(FieldPointer(sph, field, &ptr));
    if (ptr) {
      size_t size;
      PetscCall(PetscDataTypeGetSize(t, &size));
      ptr = (char *)ptr + (size_t)off * size;
    }
  } else {
    c = 0;
    s = 0;
  }
  if (n) *n = np;
  if (bs) *bs = c;
  if (stride) *stride = s;
  if (type) *type = t;
  *data = ptr;
  PetscFunctionReturn(0);
}
