/*
   What goes out: the owned particles' fields by output name (SPHGetParticleField: the state's
   entries, the constant attributes, the pressure, and the history variables the material models
   declare), through which the VTK and HDF5 writers (vtk.cpp, hdf5.cpp) read every field; and the
   output of a step (SPHWriteOutput: the history record of the step, then the series).
*/
#include "io.h"
#include "../material/material.h"
#include <petscdmswarm.h>

PetscErrorCode SPHComputePressure_Private(SPH sph, PetscReal *p)
{
  PetscInt   n;
  PetscReal *state;
  PetscInt  *body;

  PetscFunctionBegin;
  PetscCall(SPHDerivedCurrent_Private(sph)); /* the walls' pressure of the current state */
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt i = 0; i < n; i++) {
    const SPHBodyParams *b = &sph->bparams[body[i]];
    if (b->kind == SPH_BODY_FLUID) p[i] = SPHTaitPressure(b, state[i * sph->bs + 2 * sph->dim]);
    else if (b->kind == SPH_BODY_SOLID) {
      const PetscReal *sig = state + i * sph->bs + SPH_SOFF(sph->dim);
      p[i]                 = -(sig[0] + sig[1] + sig[2]) / 3.0;
    }
    else p[i] = (sph->prepared || sph->D.size() >= (size_t)n * sph->nderived) && i < sph->nown ? sph->D[(size_t)i * sph->nderived] : 0.0;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHGetParticleField(SPH sph, const char name[], PetscInt *n, PetscInt *bs, const PetscReal **data)
{
  PetscInt   np, c = 1;
  PetscReal *state;
  PetscBool  match;
  const PetscInt dim = sph->dim, sbs = sph->bs;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &np));
  PetscCall(PetscStrcmp(name, "position", &match));
  if (!match) PetscCall(PetscStrcmp(name, "velocity", &match));
  if (!match) PetscCall(PetscStrcmp(name, "displacement", &match));
  if (match) c = dim;
  PetscCall(PetscStrcmp(name, "stress", &match));
  if (match) c = 6;
  sph->fieldbuf.resize((size_t)np * c);
  PetscReal *buf = sph->fieldbuf.data();
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(PetscStrcmp(name, "position", &match));
  if (match)
    for (PetscInt p = 0; p < np; p++)
      for (PetscInt d = 0; d < dim; d++) buf[p * dim + d] = state[p * sbs + d];
  PetscCall(PetscStrcmp(name, "velocity", &match));
  if (match)
    for (PetscInt p = 0; p < np; p++)
      for (PetscInt d = 0; d < dim; d++) buf[p * dim + d] = state[p * sbs + dim + d];
  PetscCall(PetscStrcmp(name, "density", &match));
  if (match)
    for (PetscInt p = 0; p < np; p++) buf[p] = state[p * sbs + 2 * dim];
  PetscCall(PetscStrcmp(name, "displacement", &match)); /* solids carry it; fluids and walls: 0 */
  if (match)
    for (PetscInt p = 0; p < np; p++)
      for (PetscInt d = 0; d < dim; d++) buf[p * dim + d] = sph->has_solid ? state[p * sbs + SPH_UOFF(dim) + d] : 0.0;
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  {
    static const char *simple[] = {"mass", "h"};
    static const char *fields[] = {SPH_FIELD_MASS, SPH_FIELD_H};
    for (int f = 0; f < 2; f++) {
      PetscCall(PetscStrcmp(name, simple[f], &match));
      if (!match) continue;
      PetscReal *v;
      PetscCall(DMSwarmGetField(sph->sw, fields[f], NULL, NULL, (void **)&v));
      for (PetscInt p = 0; p < np; p++) buf[p] = v[p];
      PetscCall(DMSwarmRestoreField(sph->sw, fields[f], NULL, NULL, (void **)&v));
    }
  }
  PetscCall(PetscStrcmp(name, "pressure", &match));
  if (match) PetscCall(SPHComputePressure_Private(sph, buf));
  PetscCall(PetscStrcmp(name, "id", &match));
  if (match) {
    PetscInt64 *id;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    for (PetscInt p = 0; p < np; p++) buf[p] = (PetscReal)id[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  }
  if (sph->refine) {
    PetscCall(PetscStrcmp(name, "level", &match));
    if (match) {
      PetscInt *l;
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&l));
      for (PetscInt p = 0; p < np; p++) buf[p] = (PetscReal)l[p];
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&l));
    }
    PetscCall(PetscStrcmp(name, "mother", &match));
    if (match) {
      PetscInt64 *m;
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&m));
      for (PetscInt p = 0; p < np; p++) buf[p] = (PetscReal)m[p];
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&m));
    }
  }
  PetscCall(PetscStrcmp(name, "body", &match));
  if (match) {
    PetscInt *b;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&b));
    for (PetscInt p = 0; p < np; p++) buf[p] = (PetscReal)b[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&b));
  }
  PetscCall(PetscStrcmp(name, "stress", &match));
  if (match) {
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    for (PetscInt p = 0; p < np; p++)
      for (PetscInt k = 0; k < 6; k++) buf[p * 6 + k] = sph->has_solid ? state[p * sbs + SPH_SOFF(dim) + k] : 0.0;
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  }
  {
    /* history variables of the materials: the equivalent plastic strain and the models' own outputs,
       each read where the particle's model keeps it (0 where it has none) */
    PetscInt  hsize = 0;
    PetscBool hist  = PETSC_FALSE;
    PetscCall(PetscStrcmp(name, "plastic_strain", &hist));
    if (hist) hsize = 1;
    for (const auto &o : sph->extra_outputs)
      if (!hist && o.first == name) {
        hist  = PETSC_TRUE;
        hsize = o.second;
      }
    if (hist) {
      PetscInt *body, off[SPH_MAX_BODIES], sz;
      c = hsize;
      sph->fieldbuf.assign((size_t)np * c, 0.0);
      buf = sph->fieldbuf.data();
      for (PetscInt b = 0; b < sph->nbodies; b++) SPHMaterialOutputOffset_Private(sph, b, name, &off[b], &sz);
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
      for (PetscInt p = 0; p < np; p++)
        if (off[body[p]] >= 0)
          for (PetscInt k = 0; k < c; k++) buf[p * c + k] = state[p * sbs + off[body[p]] + k];
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    }
  }
  PetscCall(PetscStrcmp(name, "kind", &match));
  if (match) {
    PetscInt *b;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&b));
    for (PetscInt p = 0; p < np; p++) buf[p] = (PetscReal)sph->bparams[b[p]].kind;
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&b));
  }
  PetscCall(PetscStrcmp(name, "rank", &match));
  if (match) {
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sph), &rank));
    for (PetscInt p = 0; p < np; p++) buf[p] = rank;
  }
  {
    PetscBool ok; /* the output fields, and the positions */
    PetscCall(PetscStrcmp(name, "position", &ok));
    for (PetscInt f = 0; f < SPHOutputNumberOfFields_Private(sph); f++) {
      PetscCall(PetscStrcmp(name, SPHOutputFieldName_Private(sph, f), &match));
      ok = (PetscBool)(ok || match);
    }
    PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "SPHGetParticleField: unknown field %s", name);
  }
  if (n) *n = np;
  if (bs) *bs = c;
  *data = buf;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHWriteOutput(SPH sph)
{
  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Output, 0, 0, 0, 0));
  PetscCall(SPHOutputCleanStale_Private(sph));
  PetscCall(SPHPrepareStep_Private(sph));
  PetscCall(SPHHistoryRecord_Private(sph));
  sph->output_times.push_back(sph->time);
  /* The pair records are packed afresh by every rate evaluation: released for the writers'
     buffers (the run's peak of memory would otherwise be an output step's). */
  std::vector<PetscReal>().swap(sph->Q);
  if (sph->output_vtk) PetscCall(SPHOutputVTK_Private(sph));
  if (sph->output_hdf5) PetscCall(SPHOutputHDF5_Private(sph));
  std::vector<PetscReal>().swap(sph->fieldbuf); /* the fields' copies are not kept between outputs (SPHGetParticleField's data is void after an output) */
  sph->output_count++;
  PetscCall(PetscLogEventEnd(SPH_Output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
