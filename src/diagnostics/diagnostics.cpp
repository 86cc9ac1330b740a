/*
   Diagnostics of a run, outside the step: the integral quantities (mass, energies, momentum), the
   surge front of a dam break, the deposit and the failure line of a soil collapse, the history of
   them at the output times, and the default progress monitor. The probe is in probe.cpp and the
   JSON summary in summary.cpp beside this file.
*/
#include "../sph/sphimpl.h"
#include "../sph/traverse.h"
#include <petscdmswarm.h>
#include <cmath>
#include <vector>

PetscErrorCode SPHGetDiagnostics(SPH sph, SPHDiagnostics *dg)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscInt    n, cnt[2] = {0, 0}, gcnt[2];
  PetscReal  *state, *mass, sum[6] = {0, 0, 0, 0, 0, 0}, gsum[6], mx[4], gmx[4];
  PetscInt   *body;
  const PetscInt dim = sph->dim, bs = sph->bs;

  PetscFunctionBegin;
  for (PetscInt d = 0; d < 4; d++) mx[d] = PETSC_MIN_REAL;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  cnt[0] = n;
  for (PetscInt p = 0; p < n; p++) {
    if (sph->bparams[body[p]].kind == SPH_BODY_WALL) continue;
    const PetscReal *u = state + p * bs;
    PetscReal        v2 = 0, pe = 0;
    cnt[1]++;
    for (PetscInt d = 0; d < dim; d++) {
      v2 += u[dim + d] * u[dim + d];
      if (!sph->periodic[d]) pe -= sph->gravity[d] * (u[d] - sph->domain_lo[d]); /* no potential along a period */
      sum[3 + d] += mass[p] * u[dim + d];
      mx[d] = PetscMax(mx[d], u[d]);
    }
    sum[0] += mass[p];
    sum[1] += 0.5 * mass[p] * v2;
    sum[2] += mass[p] * pe;
    mx[3] = PetscMax(mx[3], v2);
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(MPIU_Allreduce(cnt, gcnt, 2, MPIU_INT, MPI_SUM, comm));
  PetscCall(MPIU_Allreduce(sum, gsum, 6, MPIU_REAL, MPIU_SUM, comm));
  PetscCall(MPIU_Allreduce(mx, gmx, 4, MPIU_REAL, MPIU_MAX, comm));
  dg->time      = sph->time;
  dg->step      = sph->step;
  dg->nglobal   = gcnt[0];
  dg->nmoving   = gcnt[1];
  dg->mass      = gsum[0];
  dg->kinetic   = gsum[1];
  dg->potential = gsum[2];
  for (PetscInt d = 0; d < 3; d++) {
    dg->momentum[d] = d < dim ? gsum[3 + d] : 0;
    dg->max_x[d]    = d < dim ? gmx[d] : 0;
  }
  dg->max_speed = gcnt[1] ? PetscSqrtReal(gmx[3]) : 0;
  PetscFunctionReturn(0);
}

/* Front: particle i (not a wall) counts if it has a non-wall neighbour inside the support; the
   walk of i stops at the first. finish gives the coordinate of a counted particle (or the lowest
   real), so the sweep's max is the front. */
template <int DIM>
struct FrontPass {
  static constexpr bool      kF = false, kStop = true;
  static constexpr PetscReal kMax0 = PETSC_MIN_REAL;
  const PetscReal     *X;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscInt             bs, dir;

  struct Local {
    bool found;
  };
  bool      wantsW() const { return false; }
  bool      accept(PetscInt, PetscInt j) const { return bp[B[j]].kind != SPH_BODY_WALL; }
  bool      begin(PetscInt i, Local &L) const
  {
    L.found = false;
    return bp[B[i]].kind != SPH_BODY_WALL;
  }
  void      pair(PetscInt, const gsph::Pair<DIM> &, Local &L) const { L.found = true; }
  bool      done(const Local &L) const { return L.found; }
  PetscReal finish(PetscInt i, Local &L) const { return L.found ? X[(size_t)i * bs + dir] : PETSC_MIN_REAL; }
};

PetscErrorCode SPHComputeFront(SPH sph, PetscInt dir, PetscReal *front)
{
  PetscReal fl = PETSC_MIN_REAL, *state;

  PetscFunctionBegin;
  PetscCheck(dir >= 0 && dir < sph->dim, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "SPHComputeFront: direction %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", dir, sph->dim);
  PetscCheck(sph->prepared || sph->nbr_off.size() == (size_t)sph->nown + 1, PetscObjectComm((PetscObject)sph), PETSC_ERR_ORDER, "SPHComputeFront needs the neighbour lists of the current step");
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(SPHHaloUpdateState_Private(sph, state));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  gsph::WithKernel(sph, [&](auto K, auto D) {
    constexpr int  DIM = decltype(D)::value;
    FrontPass<DIM> pass{sph->X.data(), sph->B.data(), sph->bparams, sph->bs, dir};
    const gsph::SweepResult r = gsph::Traverse<DIM>(sph, gsph::StateSource(sph), K, pass);
    fl = r.max;
  });
  PetscCall(MPIU_Allreduce(&fl, front, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sph)));
  PetscFunctionReturn(0);
}

/* The floor the deposit and the failure line are measured from: the bottom of the first tank, or
   the domain's lower side. */
static PetscReal SPHFloor(SPH sph)
{
  const PetscInt up = sph->dim - 1;
  for (PetscInt b = 0; b < sph->nbodies; b++)
    if (sph->bodies[b].kind == SPH_BODY_WALL && sph->bodies[b].shape == SPH_SHAPE_TANK) return sph->bodies[b].lower[up];
  return sph->domain_lo[up];
}

PetscErrorCode SPHComputeDeposit(SPH sph, PetscReal dx, PetscReal hmin, SPHDeposit *dep)
{
  MPI_Comm   comm = PetscObjectComm((PetscObject)sph);
  PetscInt   n;
  PetscReal *state;
  PetscInt  *body;
  const PetscInt dim = sph->dim, bs = sph->bs, up = dim - 1;

  PetscFunctionBegin;
  PetscCheck(dx > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "SPHComputeDeposit: column width %g must be > 0", (double)dx);
  dep->dx    = dx;
  dep->x0    = sph->domain_lo[0];
  dep->floor = SPHFloor(sph);
  dep->ncol = (PetscInt)PetscCeilReal((sph->domain_hi[0] - sph->domain_lo[0]) / dx);
  PetscCall(PetscCalloc1(dep->ncol, &dep->profile_h));
  std::vector<PetscReal> top(dep->ncol, PETSC_MIN_REAL);
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt p = 0; p < n; p++) {
    if (sph->bparams[body[p]].kind == SPH_BODY_WALL) continue;
    const PetscReal *u = state + p * bs;
    PetscInt         c = (PetscInt)PetscFloorReal((u[0] - dep->x0) / dx);
    if (c < 0 || c >= dep->ncol) continue;
    top[c] = PetscMax(top[c], u[up] + 0.5 * dx);
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(MPIU_Allreduce(top.data(), dep->profile_h, (PetscMPIInt)dep->ncol, MPIU_REAL, MPIU_MAX, comm));
  dep->runout = 0;
  dep->core_height = 0;
  dep->max_height  = 0;
  PetscInt first = -1;
  for (PetscInt c = 0; c < dep->ncol; c++) {
    dep->profile_h[c] = dep->profile_h[c] > PETSC_MIN_REAL ? PetscMax(0.0, dep->profile_h[c] - dep->floor) : 0.0;
    if (dep->profile_h[c] >= hmin) {
      dep->runout = dep->x0 + (c + 1) * dx;
      if (first < 0) first = c;
    }
    dep->max_height = PetscMax(dep->max_height, dep->profile_h[c]);
  }
  if (first >= 0) dep->core_height = PetscMax(dep->profile_h[first], first + 1 < dep->ncol ? dep->profile_h[first + 1] : 0.0);
  PetscFunctionReturn(0);
}

/*@C
  SPHComputeFailureLine - the failure line of a soil collapse from the accumulated plastic strain

  For rows of height dx above the floor (the deposit's), the smallest x of solid particles whose
  equivalent plastic strain exceeds eps: the boundary of the plastic zone on the side of the core.
  The angle is that of the least-squares line through the rows between 10% and 80% of the highest
  soil particle (the line's straight part, as gsph-post collapse). nrow rows, x = NaN where a row has
  no plastic particle; angle NaN with fewer than 3 rows in the fit.
@*/
PetscErrorCode SPHComputeFailureLine(SPH sph, PetscReal dx, PetscReal eps, SPHFailureLine *fl)
{
  MPI_Comm   comm = PetscObjectComm((PetscObject)sph);
  PetscInt   n;
  PetscReal *state, ztop = PETSC_MIN_REAL, gtop;
  PetscInt  *body;
  const PetscInt dim = sph->dim, bs = sph->bs, up = dim - 1;

  PetscFunctionBegin;
  PetscCheck(dx > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "SPHComputeFailureLine: row height %g must be > 0", (double)dx);
  PetscCheck(sph->has_solid, comm, PETSC_ERR_ARG_WRONGSTATE, "SPHComputeFailureLine: the case has no solid body");
  fl->dx    = dx;
  fl->eps   = eps;
  fl->floor = SPHFloor(sph);
  fl->nrow = (PetscInt)PetscCeilReal((sph->domain_hi[up] - fl->floor) / dx);
  PetscCall(PetscMalloc1(fl->nrow, &fl->x));
  std::vector<PetscReal> xmin(fl->nrow, PETSC_MAX_REAL);
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt p = 0; p < n; p++) {
    if (sph->bparams[body[p]].kind != SPH_BODY_SOLID) continue;
    const PetscReal *u = state + p * bs;
    ztop               = PetscMax(ztop, u[up] - fl->floor);
    const PetscInt ep = sph->bparams[body[p]].ep; /* the model's equivalent plastic strain */
    if (ep < 0 || !(u[ep] > eps)) continue;
    const PetscInt r = (PetscInt)PetscFloorReal((u[up] - fl->floor) / dx);
    if (r >= 0 && r < fl->nrow) xmin[r] = PetscMin(xmin[r], u[0]);
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(MPIU_Allreduce(xmin.data(), fl->x, (PetscMPIInt)fl->nrow, MPIU_REAL, MPIU_MIN, comm));
  PetscCall(MPIU_Allreduce(&ztop, &gtop, 1, MPIU_REAL, MPIU_MAX, comm));
  PetscReal sx = 0, sz = 0, sxx = 0, sxz = 0;
  PetscInt  m  = 0;
  for (PetscInt r = 0; r < fl->nrow; r++) {
    if (fl->x[r] == PETSC_MAX_REAL) {
      fl->x[r] = NAN;
      continue;
    }
    const PetscReal z = (r + 0.5) * dx;
    if (z <= 0.1 * gtop || z >= 0.8 * gtop) continue;
    sx += fl->x[r];
    sz += z;
    sxx += fl->x[r] * fl->x[r];
    sxz += fl->x[r] * z;
    m++;
  }
  fl->angle_deg = NAN;
  if (m >= 3) {
    const PetscReal den = m * sxx - sx * sx;
    fl->angle_deg = den != 0 ? PetscAtanReal(PetscAbsReal((m * sxz - sx * sz) / den)) * 180.0 / PETSC_PI : 90.0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SPHFailureLineDestroy(SPHFailureLine *fl)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(fl->x));
  fl->nrow = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHDepositDestroy(SPHDeposit *dep)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(dep->profile_h));
  dep->ncol = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMonitorDefault_Private(SPH sph)
{
  SPHDiagnostics dg;
  PetscLogDouble now;
  PetscReal      el, eta;

  PetscFunctionBegin;
  PetscCall(SPHGetDiagnostics(sph, &dg));
  PetscCall(PetscTime(&now));
  el  = (PetscReal)(now - sph->wall_start);
  eta = sph->time > 0 ? el * (sph->end_time - sph->time) / sph->time : 0;
  PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sph), "step %7" PetscInt_FMT " t %.6e dt %.3e N %" PetscInt_FMT " mass %.12e KE %.6e elapsed %.1f s ETA %.1f s\n", sph->step, (double)sph->time, (double)sph->dt, dg.nglobal, (double)dg.mass, (double)dg.kinetic, (double)el, (double)eta));
  PetscFunctionReturn(0);
}

/* the finest spacing of the solid bodies: the column width and row height of the soil diagnostics */
PetscReal SPHSolidSpacing_Private(SPH sph)
{
  PetscReal dpmin = PETSC_MAX_REAL;
  for (PetscInt b = 0; b < sph->nbodies; b++)
    if (sph->bodies[b].kind == SPH_BODY_SOLID) dpmin = PetscMin(dpmin, sph->bodies[b].dp);
  return dpmin;
}

/* Solid integrity: for every owned solid particle, the closest solid neighbour over the pair's mean
   spacing (a refined particle's own, d_L) and whether it has one inside its support. */
template <int DIM>
struct SolidStructurePass {
  static constexpr bool      kF = false, kStop = false;
  static constexpr PetscReal kMax0 = 0;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscReal           *ratio; /* per owned particle: the closest pair over its spacing, or +inf */
  const PetscReal     *S;     /* refinement: each owned and ghost particle's spacing (NULL: the body's dp) */

  struct Local {
    PetscReal best;
  };
  bool      wantsW() const { return false; }
  bool      done(const Local &) const { return false; }
  bool      accept(PetscInt, PetscInt j) const { return bp[B[j]].kind == SPH_BODY_SOLID; }
  bool      begin(PetscInt i, Local &L) const
  {
    L.best   = PETSC_MAX_REAL;
    ratio[i] = -1; /* not a solid */
    return bp[B[i]].kind == SPH_BODY_SOLID;
  }
  void      pair(PetscInt i, const gsph::Pair<DIM> &p, Local &L) const { L.best = PetscMin(L.best, p.rij / (S ? 0.5 * (S[i] + S[p.j]) : 0.5 * (bp[B[i]].dp + bp[B[p.j]].dp))); }
  PetscReal finish(PetscInt i, Local &L) const
  {
    ratio[i] = L.best;
    return 0;
  }
};

PetscErrorCode SPHComputeSolidStructure(SPH sph, PetscReal *min_ratio, PetscInt *isolated)
{
  MPI_Comm               comm = PetscObjectComm((PetscObject)sph);
  std::vector<PetscReal> ratio((size_t)sph->nown);
  PetscReal              lmin = PETSC_MAX_REAL;
  PetscInt               liso = 0;
  PetscReal             *state;

  PetscFunctionBegin;
  PetscCheck(sph->prepared || sph->nbr_off.size() == (size_t)sph->nown + 1, comm, PETSC_ERR_ORDER, "SPHComputeSolidStructure needs the neighbour lists of the current step");
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(SPHHaloUpdateState_Private(sph, state));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  std::vector<PetscReal> spacing; /* refined particles are closer than their body's dp: their own spacing */
  if (sph->refine) {
    const PetscInt nt = sph->nown + sph->nghost;
    spacing.resize(nt);
    for (PetscInt p = 0; p < nt; p++) spacing[p] = SPHRefineParticleSpacing_Private(sph, &sph->bodies[sph->B[p]], sph->H[p]);
  }
  gsph::WithKernel(sph, [&](auto K, auto D) {
    constexpr int           DIM = decltype(D)::value;
    SolidStructurePass<DIM> pass{sph->B.data(), sph->bparams, ratio.data(), spacing.empty() ? NULL : spacing.data()};
    gsph::Traverse<DIM>(sph, gsph::StateSource(sph), K, pass);
  });
  for (PetscInt i = 0; i < sph->nown; i++) {
    if (ratio[i] < 0) continue;
    if (ratio[i] == PETSC_MAX_REAL) liso++;
    else lmin = PetscMin(lmin, ratio[i]);
  }
  PetscCall(MPIU_Allreduce(&lmin, min_ratio, 1, MPIU_REAL, MPIU_MIN, comm));
  PetscCall(MPIU_Allreduce(&liso, isolated, 1, MPIU_INT, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

/* One record of the history (t, kinetic and potential energy, surge front, failure-line angle) at
   the current step: the output times' series of SPHGetHistory and of the summary. */
PetscErrorCode SPHHistoryRecord_Private(SPH sph)
{
  PetscReal      front = 0, angle = NAN;
  SPHDiagnostics dg;

  PetscFunctionBegin;
  PetscCall(SPHGetDiagnostics(sph, &dg));
  if (dg.nmoving) PetscCall(SPHComputeFront(sph, 0, &front));
  if (sph->has_solid) { /* the failure line as it develops: the primary failure plane, then its retrogression */
    SPHFailureLine fl = {0, 0, 0, 0, NULL, 0};
    PetscCall(SPHComputeFailureLine(sph, SPHSolidSpacing_Private(sph), sph->failure_eps, &fl));
    angle = fl.angle_deg;
    PetscCall(SPHFailureLineDestroy(&fl));
  }
  sph->history.push_back(sph->time);
  sph->history.push_back(dg.kinetic);
  sph->history.push_back(dg.potential);
  PetscReal ratio = NAN, niso = NAN;
  if (sph->has_solid) {
    PetscInt iso;
    PetscCall(SPHComputeSolidStructure(sph, &ratio, &iso));
    niso = (PetscReal)iso;
  }
  sph->history.push_back(front);
  sph->history.push_back(angle);
  sph->history.push_back(ratio);
  sph->history.push_back(niso);
  PetscFunctionReturn(0);
}

/*@C
  SPHGetHistory - the diagnostics recorded at every output time

  Output: n (records), record (values per record, 7) and data (n * record values: t, kinetic and
  potential energy, surge front, failure-line angle [deg] or NaN, the closest solid pair over its
  spacing and the number of isolated solid particles (SPHComputeSolidStructure) or NaN without
  solids), owned by the solver.
@*/
PetscErrorCode SPHGetHistory(SPH sph, PetscInt *n, PetscInt *record, const PetscReal **data)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  if (n) *n = (PetscInt)(sph->history.size() / SPH_HISTORY_RECORD);
  if (record) *record = SPH_HISTORY_RECORD;
  if (data) *data = sph->history.data();
  PetscFunctionReturn(0);
}
