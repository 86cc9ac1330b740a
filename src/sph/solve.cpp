/*
   The step loop. One step:
     1. between steps (topology may change): remove particles that left the domain, rebalance the
        Morton partition if needed, migrate (BASIC), re-sort in Morton order every
        -sph_sort_interval steps, rebuild the halo SF and the Verlet lists;
     2. dt from the CFL, force and skin conditions (or -sph_dt);
     3. one TSSolve step on the zero-copy Vec of the swarm's "state" field; the RHS refreshes the
        ghosts at every stage;
     4. checks (non-finite state, blow-up, particles through walls), monitors, output, checkpoint.
   A change of the local particle count resets the TS work vectors (TSReset + DMClearGlobalVectors),
   as PETSc 3.18 requires.
*/
#include "sphimpl.h"
#include "../material/models.h"
#include "../io/io.h"
#include <petscdmswarm.h>
#include <cmath>

/* The zero-copy Vec of the swarm's state field for a step: one Vec without an array of its own,
   kept while the local sizes stay, the field placed in it. PETSc 3.18's
   DMSwarmCreateGlobalVectorFromField creates a standard Vec, which allocates and zeroes an array of
   the state's size, then places the field in it: on the 3D soil case (194k particles) 9% of a step
   went to that memset and its page faults. */
static PetscErrorCode SPHStateVecGet(SPH sph, Vec *U)
{
  PetscInt     n;
  PetscReal   *a;
  PetscMPIInt  size;
  const MPI_Comm comm = PetscObjectComm((PetscObject)sph->sw);

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  if (!sph->Ustate) { /* collective: every rank gets here together (after set-up or a reset of the sizes) */
    PetscCallMPI(MPI_Comm_size(comm, &size));
    if (size == 1) PetscCall(VecCreateSeqWithArray(comm, sph->bs, n * sph->bs, NULL, &sph->Ustate));
    else PetscCall(VecCreateMPIWithArray(comm, sph->bs, n * sph->bs, PETSC_DETERMINE, NULL, &sph->Ustate));
  } else {
    PetscInt nl;
    PetscCall(VecGetLocalSize(sph->Ustate, &nl));
    PetscCheck(nl == n * sph->bs, PETSC_COMM_SELF, PETSC_ERR_PLIB, "state Vec of %" PetscInt_FMT " entries for %" PetscInt_FMT " particles: the sizes changed without a rebuild", nl, n);
  }
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&a));
  PetscCall(VecPlaceArray(sph->Ustate, a));
  *U = sph->Ustate;
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHStateVecRestore(SPH sph, Vec *U)
{
  PetscReal *a = NULL;

  PetscFunctionBegin;
  PetscCall(VecResetArray(*U));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&a));
  *U = NULL;
  PetscFunctionReturn(0);
}

/* Between steps, when the topology may change: particles out of the domain removed, the partition
   rebalanced, migration, the Morton re-sort every -sph_sort_interval steps, the TS work vectors
   reset where the local sizes changed, halo and Verlet lists rebuilt. */
static PetscErrorCode SPHRebuild(SPH sph)
{
  PetscInt       n;
  const PetscInt dim = sph->dim, bs = sph->bs;

  PetscFunctionBegin;
  PetscCall(SPHRemoveOutside_Private(sph));
  PetscCall(SPHPartitionRebalance_Private(sph, PETSC_FALSE));
  PetscCall(SPHMigrate_Private(sph));
  if (sph->step >= sph->next_sort) {
    PetscCall(SPHSortMorton_Private(sph));
    sph->next_sort = sph->step + sph->sort_interval;
  }
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  /* Collective: every rank resets when any local size changed. A reset on some ranks only would
     make them create PETSc objects (the new TS work vectors) that the others do not, and the
     communicator's tag counters would then disagree: later PetscSF set-ups hang. */
  PetscInt changed = (n != sph->nlocal_ts), anychanged;
  PetscCall(MPIU_Allreduce(&changed, &anychanged, 1, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)sph)));
  if (anychanged) {
    DM tdm;
    PetscCall(TSReset(sph->ts));
    PetscCall(VecDestroy(&sph->Ustate));
    PetscCall(TSGetDM(sph->ts, &tdm));
    PetscCall(DMClearGlobalVectors(tdm));
    sph->nlocal_ts = n;
  }
  PetscCall(SPHHaloBuild_Private(sph));
  PetscCall(SPHNeighboursBuild_Private(sph));
  sph->X0.resize((size_t)n * dim);
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt d = 0; d < dim; d++) sph->X0[p * dim + d] = sph->X[p * bs + d];
  sph->rebuild = PETSC_FALSE;
  sph->nrebuild++; /* the Verlet step's kept drift rates went with their particles (SPH_FIELD_DRIFT) */
  PetscFunctionReturn(0);
}

/* The step's size from the CFL, viscous, force and skin conditions (or -sph_dt), over the swarm's
   particles as they are now (the lists need not be current: the skin test asks for it first). */
static PetscErrorCode SPHComputeTimeStep(SPH sph, PetscReal *dt)
{
  const PetscInt dim = sph->dim, bs = sph->bs;
  PetscInt       n;
  PetscReal     *X, *H;
  PetscInt      *B;
  PetscReal      loc[3] = {PETSC_MAX_REAL, PETSC_MAX_REAL, 0}, glob[3]; /* cfl dt, h_min, v_max */

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&X));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&H));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&B));
  {
    PetscReal l0 = PETSC_MAX_REAL, l1 = PETSC_MAX_REAL, l2 = 0; /* min and max are exact in any order */
#pragma omp parallel reduction(min : l0, l1) reduction(max : l2)
    {
      PetscInt i0, i1;
      SPHThreadRange(sph, n, &i0, &i1);
      for (PetscInt i = i0; i < i1; i++) {
        const SPHBodyParams *b = &sph->bparams[B[i]];
        PetscReal            v2 = 0;
        for (PetscInt d = 0; d < dim; d++) v2 += X[i * bs + dim + d] * X[i * bs + dim + d];
        const PetscReal v = PetscSqrtReal(v2);
        if (b->kind == SPH_BODY_WALL) { /* a moving wall enters the skin condition only */
          l2 = PetscMax(l2, v);
          continue;
        }
        l0 = PetscMin(l0, H[i] / (b->c0 + v));
        l1 = PetscMin(l1, H[i]);
        l2 = PetscMax(l2, v);
      }
    }
    loc[0] = l0;
    loc[1] = l1;
    loc[2] = l2;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&B));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&H));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&X));
  loc[2] = -loc[2];
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MIN, PetscObjectComm((PetscObject)sph)));
  glob[2]               = -glob[2];
  const PetscReal skin  = sph->skin * sph->kernel.kappa * sph->hmax;
  PetscReal       dtc   = sph->cfl * glob[0];
  /* viscous condition dt <= 0.125 h^2/nu with the kinematic viscosity equivalent to the artificial
     viscosity, nu = alpha h c / 8 (Monaghan 2005, Rep. Prog. Phys. 68:1703, sec. 4.2): dt <= h/(alpha c) */
  PetscReal dtv = sph->av_alpha > 0 ? glob[0] / sph->av_alpha : PETSC_MAX_REAL;
  PetscReal       dtf   = sph->amax > 0 ? sph->cfl_force * PetscSqrtReal(glob[1] / sph->amax) : PETSC_MAX_REAL;
  /* no particle may move more than a quarter of the skin in a step (pairs move at most half) */
  PetscReal dts = PETSC_MAX_REAL;
  {
    const PetscReal a = sph->amax, v = glob[2], s = 0.25 * skin;
    if (a > 0) dts = (-v + PetscSqrtReal(v * v + 2 * a * s)) / a;
    else if (v > 0) dts = s / v;
  }
  PetscReal dtm = PetscMin(PetscMin(PetscMin(dtc, dtv), dtf), PetscMin(dts, sph->dt_max));
  if (sph->dt_fixed > 0) dtm = sph->dt_fixed;
  PetscCheck(dtm > 0 && PetscIsNormalReal(dtm), PetscObjectComm((PetscObject)sph), PETSC_ERR_FP, "time step %g at step %" PetscInt_FMT " is not positive (CFL %g, force %g, skin %g)", (double)dtm, sph->step, (double)dtc, (double)dtf, (double)dts);
  *dt = dtm;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHPrepareStep_Private(SPH sph)
{
  PetscInt   n;
  PetscReal *state;
  PetscBool  rebuild = sph->rebuild;
  const PetscInt dim = sph->dim, bs = sph->bs;

  PetscFunctionBegin;
  if (sph->prepared) PetscFunctionReturn(0);
  sph->dt_next = -1;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  if (!rebuild && sph->amax < 0) rebuild = PETSC_TRUE; /* no acceleration known yet to bound the step's motion */
  if (!rebuild) {
    /* Verlet skin: the lists stay valid while no pair has closed in by more than the skin, i.e.
       while every particle stays within half of it of where the lists were built. So they serve
       the coming step if every particle, moved there by |x - x0| already, moves at most the rest
       in it: |x - x0| + |v| dt + a dt^2 <= skin/2, with dt the step's own and a twice the last
       step's largest acceleration (a step moves a particle by v dt + a' dt^2/2). The step's skin
       condition keeps |v| dt + a dt^2/2 within a quarter of the skin, so fresh lists always serve. */
    PetscReal dt, dmax = 0, gmax;
    PetscCall(SPHComputeTimeStep(sph, &dt));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    const PetscReal *X0 = sph->X0.data();
#pragma omp parallel reduction(max : dmax) /* a max: the same in any order */
    {
      PetscInt p0, p1;
      SPHThreadRange(sph, n, &p0, &p1);
      for (PetscInt p = p0; p < p1; p++) {
        PetscReal d2 = 0, v2 = 0;
        for (PetscInt d = 0; d < dim; d++) {
          d2 += (state[p * bs + d] - X0[p * dim + d]) * (state[p * bs + d] - X0[p * dim + d]);
          v2 += state[p * bs + dim + d] * state[p * bs + dim + d];
        }
        dmax = PetscMax(dmax, PetscSqrtReal(d2) + PetscSqrtReal(v2) * dt);
      }
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(MPIU_Allreduce(&dmax, &gmax, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sph)));
    rebuild = (PetscBool)(gmax + sph->amax * dt * dt > 0.5 * sph->skin * sph->kernel.kappa * sph->hmax);
    if (!rebuild) sph->dt_next = dt; /* the state stays as it is: SPHStep's step is this one */
  }
  if (rebuild) PetscCall(SPHRebuild(sph));
  else {
    PetscCall(SPHThreadBalance_Private(sph));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(SPHHaloUpdateState_Private(sph, state));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  }
  if (sph->refine && sph->refine_checked != sph->step) { /* dynamic refinement: split where the criteria fire, then rebuild */
    PetscInt64 nsplit;
    sph->refine_checked = sph->step;
    PetscCall(SPHRefineApply_Private(sph, &nsplit));
    if (nsplit) {
      PetscCall(SPHRebuild(sph));
      sph->dt_next = -1;
    }
  }
  sph->prepared        = PETSC_TRUE;
  sph->derived_current = PETSC_FALSE;
  if (sph->amax < 0) { /* first step of a fresh run: the force condition needs the initial accelerations */
    Vec U, F;
    PetscCall(SPHStateVecGet(sph, &U));
    /* the accelerations alone (the kick's rates, dim a particle): the same pair sums and max as
       the whole right-hand side, without a state-sized temporary at the run's peak of memory */
    PetscCall(SPHCreateKickRates_Private(sph, &F));
    PetscCall(SPHComputeRatesVec_Private(sph, sph->time, U, F, SPH_RATES_KICK));
    PetscCall(VecDestroy(&F));
    PetscCall(SPHStateVecRestore(sph, &U));
    PetscReal a = sph->amax;
    PetscCall(MPIU_Allreduce(&a, &sph->amax, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sph)));
  }
  /* the derived quantities of the state between steps (the walls' pressure) are computed where they
     are read, by the output (SPHDerivedCurrent_Private): a step computes its own at each stage */
  PetscFunctionReturn(0);
}

/* Bui et al. (2008): after each stress update, soil stresses beyond the apex crack back to it and
   stresses outside the cone are scaled back onto it. state: the owned state blocks. */
PetscErrorCode SPHSolidReturn_Private(SPH sph, PetscReal *state)
{
  PetscInt  n;
  PetscInt *body;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
#pragma omp parallel
  {
    PetscInt p0, p1;
    SPHThreadRange(sph, n, &p0, &p1);
    for (PetscInt p = p0; p < p1; p++) {
      const SPHBodyParams *b = &sph->bparams[body[p]];
      if (b->kind == SPH_BODY_SOLID) gsph::material::Return(b, state + p * sph->bs + SPH_SOFF(sph->dim), state + p * sph->bs + SPH_HOFF(sph->dim));
    }
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscFunctionReturn(0);
}

/* Kinetic damping (dynamic relaxation, Cundall 1987's kinetic damping; Bui et al. 2011 use damping
   to bring slopes to equilibrium): until -sph_damping_end_time, when the total kinetic energy of
   the moving particles has passed a peak (it fell in this step), every velocity is set to zero.
   An elastic body then converges to its static equilibrium without a damping rate to choose; a
   mechanism that fails keeps accelerating from rest after every reset. The Verlet step's kept
   drift rates are recomputed after a reset (they depend on v). */
static PetscErrorCode SPHKineticDamping(SPH sph)
{
  SPHDiagnostics dg;

  PetscFunctionBegin;
  if (!sph->kinetic_damping || sph->time > sph->damping_end) PetscFunctionReturn(0);
  PetscCall(SPHGetDiagnostics(sph, &dg));
  if (dg.kinetic < sph->ke_prev) {
    PetscInt   n;
    PetscReal *state;
    PetscInt  *body;
    PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    for (PetscInt p = 0; p < n; p++)
      if (sph->bparams[body[p]].kind != SPH_BODY_WALL)
        for (PetscInt d = 0; d < sph->dim; d++) state[(size_t)p * sph->bs + sph->dim + d] = 0.0;
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    sph->drift_kept = PETSC_FALSE; /* the kept drift rates read v */
    sph->ke_prev    = 0;
    sph->nresets++;
  } else sph->ke_prev = dg.kinetic;
  PetscFunctionReturn(0);
}

/* After a step: no NaN, no blow-up (|v| >= c0), count fluid particles outside the tanks. */
static PetscErrorCode SPHCheckState(SPH sph)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscInt    n, outside = 0, gout;
  PetscReal  *state;
  PetscInt64 *id, bad = INT64_MAX, gbad;
  PetscInt   *body;
  const PetscInt dim = sph->dim, bs = sph->bs;
  PetscReal   badv = -1, gbadv;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  /* the smallest id of a bad particle and the number outside a tank (exact in any order); the
     -info lines of the particles outside, rare, in a serial pass of their own */
  const auto outside_tank = [&](PetscInt p, const SPHBody **which) {
    const PetscReal *u = state + p * bs;
    if (sph->bparams[body[p]].kind == SPH_BODY_WALL) return false;
    for (PetscInt w = 0; w < sph->nbodies; w++) {
      const SPHBody *wb = &sph->bodies[w];
      if (wb->kind != SPH_BODY_WALL || wb->shape != SPH_SHAPE_TANK) continue;
      for (PetscInt d = 0; d < dim; d++) {
        const PetscBool top = (PetscBool)(d == dim - 1 && wb->open_top);
        if (u[d] < wb->lower[d] || (!top && u[d] > wb->upper[d])) {
          *which = wb;
          return true;
        }
      }
    }
    return false;
  };
#pragma omp parallel reduction(min : bad) reduction(+ : outside)
  {
    PetscInt p0, p1;
    SPHThreadRange(sph, n, &p0, &p1);
    for (PetscInt p = p0; p < p1; p++) {
      const SPHBodyParams *b = &sph->bparams[body[p]];
      const PetscReal     *u = state + p * bs;
      PetscBool            ok = PETSC_TRUE;
      PetscReal            v2 = 0;
      const SPHBody       *wb = NULL;
      for (PetscInt k = 0; k < bs; k++)
        if (!std::isfinite(u[k])) ok = PETSC_FALSE;
      for (PetscInt d = 0; d < dim; d++) v2 += u[dim + d] * u[dim + d];
      if (b->kind != SPH_BODY_WALL && (v2 >= b->c0 * b->c0 || !(u[2 * dim] > 0))) ok = PETSC_FALSE;
      if (!ok && id[p] < bad) bad = id[p];
      if (outside_tank(p, &wb)) outside++;
    }
  }
  for (PetscInt p = 0; p < n && (bad != INT64_MAX || outside); p++) {
    const PetscReal *u  = state + p * bs;
    const SPHBody   *wb = NULL;
    if (id[p] == bad) {
      PetscReal v2 = 0;
      for (PetscInt d = 0; d < dim; d++) v2 += u[dim + d] * u[dim + d];
      badv = PetscSqrtReal(v2);
    }
    if (outside && outside_tank(p, &wb)) PetscCall(PetscInfo(sph, "step %" PetscInt_FMT ": fluid particle id %" PetscInt64_FMT " at (%g, %g, %g) is outside tank %s\n", sph->step, id[p], (double)u[0], (double)u[1], dim == 3 ? (double)u[2] : 0.0, wb->name));
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCallMPI(MPI_Allreduce(&bad, &gbad, 1, MPIU_INT64, MPI_MIN, comm));
  if (gbad != INT64_MAX) {
    if (bad != gbad) badv = -1;
    PetscCall(MPIU_Allreduce(&badv, &gbadv, 1, MPIU_REAL, MPIU_MAX, comm));
    if (sph->dt_fixed > 0) SETERRQ(comm, PETSC_ERR_FP, "blow-up at step %" PetscInt_FMT " (t = %g s): particle id %" PetscInt64_FMT " has a non-finite state, non-positive density or speed %g m/s at or above its sound speed; reduce the fixed time step -sph_dt %g s (or leave it out: dt then follows the CFL condition)", sph->step, (double)sph->time, gbad, (double)gbadv, (double)sph->dt_fixed);
    SETERRQ(comm, PETSC_ERR_FP, "blow-up at step %" PetscInt_FMT " (t = %g s): particle id %" PetscInt64_FMT " has a non-finite state, non-positive density or speed %g m/s at or above its sound speed; reduce -sph_cfl or raise the sound speed", sph->step, (double)sph->time, gbad, (double)gbadv);
  }
  PetscCall(MPIU_Allreduce(&outside, &gout, 1, MPIU_INT, MPI_SUM, comm));
  sph->wall_violations = PetscMax(sph->wall_violations, gout);
  PetscFunctionReturn(0);
}

/* The monitors of SPHMonitorSet, once per step (SPHStep calls them, and SPHSolve through it). */
static PetscErrorCode SPHMonitorCall(SPH sph)
{
  PetscFunctionBegin;
  if (sph->monitored_step == sph->step) PetscFunctionReturn(0);
  sph->monitored_step = sph->step;
  for (PetscInt i = 0; i < sph->nmon; i++) PetscCall((*sph->mon[i])(sph, sph->step, sph->time, sph->monctx[i]));
  PetscFunctionReturn(0);
}

static PetscBool SPHEndReached(SPH sph) { return (PetscBool)(sph->time >= sph->end_time * (1 - 1e-12)); }

/* The interface normal stress of the friction law at the start (src/sph/rates.cpp): the
   interface's own, not 0, which would let a block that friction holds slide until it has relaxed. */
static PetscErrorCode SPHFrictionInitialise(SPH sph, Vec U)
{
  const PetscInt         nd = sph->bs - 2 * sph->dim; /* the drift's layout (src/sph/rates.cpp, RateLayout) */
  std::vector<PetscReal> f((size_t)sph->nown * nd);
  PetscScalar           *u;

  PetscFunctionBegin;
  PetscCall(VecGetArray(U, &u));
  sph->friction_init = PETSC_TRUE;
  PetscCall(SPHComputeRates_Private(sph, sph->time, u, f.data(), SPH_RATES_DRIFT));
  sph->friction_init = PETSC_FALSE;
  for (PetscInt p = 0; p < sph->nown; p++) u[(size_t)p * sph->bs + sph->friction_slot] = f[(size_t)p * nd + sph->friction_slot - 2 * sph->dim];
  PetscCall(VecRestoreArray(U, &u));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHStep(SPH sph)
{
  Vec      U;
  PetscInt k;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  if (!sph->setupcalled) PetscCall(SPHSetUp(sph));
  /* a step past the end time would be a sliver of a step (dt clipped to what is left), and the next
     one another: refuse it */
  PetscCheck(!SPHEndReached(sph), PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONGSTATE, "SPHStep at t = %.10g s, step %" PetscInt_FMT ": the end time -sph_end_time %g s is reached (raise it to go on)", (double)sph->time, sph->step, (double)sph->end_time);
  if (sph->step == 0 && !sph->restart_file[0]) PetscCall(SPHMonitorCall(sph)); /* once after set-up, with step 0 */
  {
    const PetscBool was = sph->prepared; /* prepared before: its step may be stale */
    PetscCall(SPHPrepareStep_Private(sph));
    if (!was && sph->dt_next > 0) sph->dt = sph->dt_next; /* computed by the skin test from this state */
    else PetscCall(SPHComputeTimeStep(sph, &sph->dt));
  }
  if (sph->time + sph->dt > sph->end_time) sph->dt = PetscMax(sph->end_time - sph->time, PETSC_SMALL * sph->dt);
  PetscCall(SPHStateVecGet(sph, &U));
  if (sph->friction && sph->step == 0 && !sph->restart_file[0]) PetscCall(SPHFrictionInitialise(sph, U));
  PetscCall(TSGetStepNumber(sph->ts, &k));
  PetscCall(TSSetTime(sph->ts, sph->time));
  PetscCall(TSSetTimeStep(sph->ts, sph->dt));
  PetscCall(TSSetMaxSteps(sph->ts, k + 1));
  PetscCall(TSSolve(sph->ts, U));
  PetscCall(TSGetTime(sph->ts, &sph->time));
  PetscCall(SPHStateVecRestore(sph, &U));
  if (sph->has_solid) { /* the Verlet step returns after each of its stress updates itself */
    PetscBool verlet;
    PetscCall(PetscObjectTypeCompare((PetscObject)sph->ts, TSSPHVERLET, &verlet));
    if (!verlet) {
      PetscReal *state;
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
      PetscCall(SPHSolidReturn_Private(sph, state));
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    }
  }
  {
    PetscReal a = sph->amax;
    PetscCall(MPIU_Allreduce(&a, &sph->amax, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sph)));
  }
  sph->step++;
  sph->prepared = PETSC_FALSE;
  PetscCall(SPHRigidRecord_Private(sph));
  PetscCall(SPHCheckState(sph));
  PetscCall(SPHKineticDamping(sph));
  PetscCall(SPHProbeRecord_Private(sph));
  PetscCall(SPHMonitorCall(sph));
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHAfterStep(SPH sph)
{
  PetscFunctionBegin;
  PetscCall(SPHMonitorCall(sph));
  if (sph->monitor_interval > 0 && (sph->step % sph->monitor_interval == 0 || sph->time >= sph->end_time)) PetscCall(SPHMonitorDefault_Private(sph));
  if (sph->output_interval > 0 && sph->time >= sph->next_output * (1 - 1e-12)) {
    PetscCall(SPHWriteOutput(sph));
    while (sph->next_output <= sph->time * (1 + 1e-12)) sph->next_output += sph->output_interval;
  }
  if (sph->checkpoint_interval > 0 && sph->step > 0 && sph->step % sph->checkpoint_interval == 0) {
    char file[PETSC_MAX_PATH_LEN];
    PetscCall(PetscSNPrintf(file, sizeof(file), "%s/checkpoint_%08" PetscInt_FMT ".h5", sph->output_dir, sph->step));
    PetscCall(SPHWriteCheckpoint(sph, file));
    /* a restart rebuilds and re-sorts at its first step: do the same here so both runs agree bit for bit */
    sph->rebuild   = PETSC_TRUE;
    sph->prepared  = PETSC_FALSE;
    sph->next_sort = sph->step;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SPHSolve(SPH sph)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  if (!sph->setupcalled) PetscCall(SPHSetUp(sph));
  PetscCall(PetscTime(&sph->wall_start));
  if (sph->output_interval > 0 || sph->checkpoint_interval > 0) PetscCall(SPHOutputCleanStale_Private(sph));
  if (sph->step == 0 && !sph->restart_file[0]) {
    PetscCall(SPHAfterStep(sph));
  }
  while (!SPHEndReached(sph) && sph->step < sph->max_steps) {
    PetscCall(SPHStep(sph));
    PetscCall(SPHAfterStep(sph));
  }
  /* the final state is always part of the output series */
  if (sph->output_interval > 0 && (sph->output_times.empty() || sph->output_times.back() < sph->time)) PetscCall(SPHWriteOutput(sph));
  if (sph->summary_file[0]) PetscCall(SPHWriteSummary(sph, sph->summary_file));
  PetscFunctionReturn(0);
}
