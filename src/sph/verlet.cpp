/*
   TSSPHVERLET ("sphverlet"): a velocity-Verlet (kick-drift-kick turned inside out) time step for
   SPH, registered as a PETSc TS type so that it is chosen, viewed and reset like the built-in ones.

   The state splits into what the velocity moves, Q = (x, rho, and for solids sigma, eps, eps_p),
   and the velocity v. Sound waves and elastic waves live in the coupling of v with rho and sigma,
   so both rho and sigma belong with x on the "position" side; with this split the scheme is the
   Stoermer-Verlet (leapfrog) method of the acoustic system and stays stable up to omega dt < 2,
   against sqrt(3) for three evaluations of RK3. With D the drift rates (dx/dt = v, d rho/dt,
   d sigma/dt, ...) and A the accelerations:
     Q^{n+1/2} = Q^n + dt/2 D(x^n, rho^{n-1/2}, sigma^{n-1/2}, v^n)   (the previous step's last D)
     v^{n+1}   = v^n + dt A(Q^{n+1/2}, v^n)                             (kick)
     x^{n+1}   = x^{n+1/2} + dt/2 v^{n+1}
     (rho, sigma)^{n+1} = (rho, sigma)^{n+1/2} + dt/2 D(x^{n+1}, rho^{n+1/2}, sigma^{n+1/2}, v^{n+1})
   The positions are drifted first so that the last drift rates are those at the new positions and
   velocities: they are kept for the next step's first half (first same as last), giving one kick
   and one drift pair loop per step, each cheaper than a full right-hand side. The kept rates lag
   only in the density and stress they read (the delta-SPH term, the volumes m/rho, the Jaumann
   spin terms), not in x or v; with those terms absent the scheme is second order
   (tests/unit/test_integrator.cpp measures it). Keeping the rates of the kick's positions instead
   (one kernel evaluation per pair and step) lags x by dt/2 and is only first order.
   The kept rates are a field of the swarm (SPH_FIELD_DRIFT), so the sort, the migration and the
   removal of particles that left the domain carry them with their particles: a rebuild of the lists
   between steps changes no rate, and the trajectory does not depend on when the lists are rebuilt
   (on -sph_skin) beyond round-off. They are recomputed at the current state only where the
   particles themselves changed (added, removed, split, merged), where the velocities were reset
   (kinetic damping) and at the first step; a checkpoint stores them, so a restart continues bit
   for bit.
   Solid stresses are returned to the yield surface after each half drift (Bui et al. 2008 apply
   it after every stress update).
   Used with the same dt conditions as RK; the acoustic CFL can be about twice as large.
*/
#include "sphimpl.h"
#include <petsc/private/tsimpl.h>

/* The drift rates, kept from the end of the previous step, are the swarm field SPH_FIELD_DRIFT:
   the entries from the density on, bs - 2 dim a particle (RateLayout, src/sph/rates.cpp: entry
   k >= 2 dim of particle p at fd[p (bs - 2 dim) + k - 2 dim]); the position's rate is the state's
   v. sph->drift_kept says whether they belong to the current particles and state. */
typedef struct {
  Vec F; /* kick rates */
} TS_SPHVerlet;

static PetscErrorCode TSSPHVerletReturn(SPH sph, Vec U)
{
  PetscScalar *u;

  PetscFunctionBegin;
  if (!sph->has_solid) PetscFunctionReturn(0);
  PetscCall(VecGetArray(U, &u));
  PetscCall(SPHSolidReturn_Private(sph, u));
  PetscCall(VecRestoreArray(U, &u));
  PetscFunctionReturn(0);
}

/* The kick: v += dt a, on the velocity entries only (the kick rates are zero elsewhere). */
static PetscErrorCode TSSPHVerletKick(SPH sph, Vec U, PetscReal dt, Vec F)
{
  PetscScalar       *u;
  const PetscScalar *f;
  const PetscInt     dim = sph->dim, bs = sph->bs, n = sph->nown;

  PetscFunctionBegin;
  PetscCall(VecGetArray(U, &u));
  PetscCall(VecGetArrayRead(F, &f)); /* the kick's rates: dv/dt alone, dim a particle */
#pragma omp parallel
  {
    PetscInt p0, p1;
    SPHThreadRange(sph, n, &p0, &p1);
    for (PetscInt p = p0; p < p1; p++)
      for (PetscInt d = 0; d < dim; d++) u[(size_t)p * bs + dim + d] += dt * f[(size_t)p * dim + d];
  }
  PetscCall(VecRestoreArrayRead(F, &f));
  PetscCall(VecRestoreArray(U, &u));
  PetscFunctionReturn(0);
}

/* Half a drift, threaded: of the positions (x: dx = dt/2 v, the state's velocity) and/or of the
   other drifted entries (density, solid state) with the drift rates fd. */
static PetscErrorCode TSSPHVerletHalfDrift(SPH sph, Vec U, PetscReal dt, PetscBool x, const PetscReal *fd)
{
  PetscScalar    *u;
  const PetscInt  dim = sph->dim, bs = sph->bs, n = sph->nown, nd = bs - 2 * dim;
  const PetscInt *B = sph->B.data();

  PetscFunctionBegin;
  PetscCall(VecGetArray(U, &u));
#pragma omp parallel
  {
    PetscInt p0, p1;
    SPHThreadRange(sph, n, &p0, &p1);
    for (PetscInt p = p0; p < p1; p++) {
      PetscScalar *up = u + (size_t)p * bs;
      if (x && !sph->bparams[B[p]].rigid) /* moving walls are placed by their motion law */
        for (PetscInt d = 0; d < dim; d++) up[d] += 0.5 * dt * up[dim + d];
      if (fd)
        for (PetscInt k = 2 * dim; k < bs; k++) up[k] += 0.5 * dt * fd[(size_t)p * nd + k - 2 * dim];
    }
  }
  PetscCall(VecRestoreArray(U, &u));
  PetscCall(PetscLogFlops(2.0 * n * (dim + (fd ? nd : 0))));
  PetscFunctionReturn(0);
}

/* The drift rates at U into fd, the swarm field SPH_FIELD_DRIFT of the current particles. */
static PetscErrorCode TSSPHVerletDriftRates(SPH sph, PetscReal t, Vec U, PetscReal *fd)
{
  const PetscScalar *u;
  PetscInt           nloc;

  PetscFunctionBegin;
  PetscCall(VecGetLocalSize(U, &nloc));
  PetscCheck(nloc == sph->nown * sph->bs, PETSC_COMM_SELF, PETSC_ERR_PLIB, "TS state has %" PetscInt_FMT " entries, expected %" PetscInt_FMT, nloc, sph->nown * sph->bs);
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(SPHComputeRates_Private(sph, t, u, fd, SPH_RATES_DRIFT));
  PetscCall(VecRestoreArrayRead(U, &u));
  sph->drift_kept = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* Moving walls (src/boundary/rigid.cpp) carried from t1 to t2, the times of the drifts. */
static PetscErrorCode TSSPHVerletPlace(SPH sph, Vec U, PetscReal t1, PetscReal t2)
{
  PetscScalar *u;

  PetscFunctionBegin;
  if (!SPHRigidAny_Private(sph)) PetscFunctionReturn(0);
  PetscCall(VecGetArray(U, &u));
  PetscCall(SPHRigidPlace_Private(sph, u, t1, t2));
  PetscCall(VecRestoreArray(U, &u));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSStep_SPHVerlet(TS ts)
{
  TS_SPHVerlet   *vt = (TS_SPHVerlet *)ts->data;
  Vec             U  = ts->vec_sol;
  const PetscReal t = ts->ptime, dt = ts->time_step;
  TSRHSFunction   fn;
  void           *ctx;
  SPH             sph;

  PetscFunctionBegin;
  PetscCall(TSGetRHSFunction(ts, NULL, &fn, &ctx));
  PetscCheck(fn == SPHRHSFunction_Private && ctx, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONGSTATE, "-ts_type %s is GSPH's own integrator: it runs only inside an SPH solver", TSSPHVERLET);
  sph = (SPH)ctx;
  PetscCheck(sph->ndrift == sph->bs - 2 * sph->dim, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONGSTATE, "-ts_type %s was chosen after SPHSetUp(): its drift rates have no swarm field", TSSPHVERLET);
  PetscReal *fd;
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_DRIFT, NULL, NULL, (void **)&fd));
  /* the same on every rank: only collective calls clear it (SPHRemoveParticles, SPHAddParticleCopies,
     the kinetic-damping reset, set-up and the checkpoint's read), and the recompute is collective */
  if (!sph->drift_kept) PetscCall(TSSPHVerletDriftRates(sph, t, U, fd));
  PetscCall(TSPreStage(ts, t));
  PetscCall(TSSPHVerletHalfDrift(sph, U, dt, PETSC_TRUE, fd)); /* Q^{n+1/2} = Q^n + dt/2 D */
  PetscCall(TSSPHVerletPlace(sph, U, t, t + 0.5 * dt));
  PetscCall(TSSPHVerletReturn(sph, U));
  PetscCall(SPHComputeRatesVec_Private(sph, t + 0.5 * dt, U, vt->F, SPH_RATES_KICK));
  PetscCall(TSSPHVerletKick(sph, U, dt, vt->F));
  PetscCall(SPHRigidKick_Private(sph, dt)); /* free walls: Newton-Euler with this kick's reaction */
  PetscCall(TSSPHVerletHalfDrift(sph, U, dt, PETSC_TRUE, NULL)); /* x^{n+1} = x^{n+1/2} + dt/2 v^{n+1}: exact */
  PetscCall(TSSPHVerletPlace(sph, U, t + 0.5 * dt, t + dt));
  PetscCall(TSSPHVerletDriftRates(sph, t + dt, U, fd));
  PetscCall(TSSPHVerletHalfDrift(sph, U, dt, PETSC_FALSE, fd)); /* the rest of Q with the rates at x^{n+1}, v^{n+1} */
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_DRIFT, NULL, NULL, (void **)&fd));
  PetscCall(TSSPHVerletReturn(sph, U));
  PetscCall(TSPostStage(ts, t + dt, 0, &U));
  ts->ptime += dt;
  PetscFunctionReturn(0);
}

/* A Vec for the kick's rates of the owned particles: the accelerations alone, dim values a
   particle, not the state's bs (src/sph/rates.cpp, RateLayout). Collective. */
PetscErrorCode SPHCreateKickRates_Private(SPH sph, Vec *F)
{
  PetscFunctionBegin;
  PetscCall(VecCreate(PetscObjectComm((PetscObject)sph), F));
  PetscCall(VecSetSizes(*F, sph->nown * sph->dim, PETSC_DETERMINE));
  PetscCall(VecSetType(*F, VECSTANDARD));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSSetUp_SPHVerlet(TS ts)
{
  TS_SPHVerlet *vt = (TS_SPHVerlet *)ts->data;

  TSRHSFunction fn;
  void         *ctx;

  PetscFunctionBegin;
  PetscCall(TSGetRHSFunction(ts, NULL, &fn, &ctx));
  PetscCheck(fn == SPHRHSFunction_Private && ctx, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONGSTATE, "-ts_type %s is GSPH's own integrator: it runs only inside an SPH solver", TSSPHVERLET);
  PetscCall(SPHCreateKickRates_Private((SPH)ctx, &vt->F));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSReset_SPHVerlet(TS ts)
{
  TS_SPHVerlet *vt = (TS_SPHVerlet *)ts->data;

  PetscFunctionBegin;
  PetscCall(VecDestroy(&vt->F)); /* the kept drift rates are the swarm's: a reset of the sizes keeps them */
  PetscFunctionReturn(0);
}

static PetscErrorCode TSDestroy_SPHVerlet(TS ts)
{
  PetscFunctionBegin;
  PetscCall(TSReset_SPHVerlet(ts));
  PetscCall(PetscFree(ts->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSView_SPHVerlet(TS ts, PetscViewer viewer)
{
  PetscBool iascii;

  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &iascii));
  if (iascii) PetscCall(PetscViewerASCIIPrintf(viewer, "  Velocity Verlet with (x, rho, stress) drifted and v kicked; 1 kick + 1 drift pair loop per step\n"));
  PetscFunctionReturn(0);
}

PetscErrorCode TSCreate_SPHVerlet(TS ts)
{
  TS_SPHVerlet *vt;

  PetscFunctionBegin;
  PetscCall(PetscNew(&vt));
  ts->data         = (void *)vt;
  ts->ops->setup   = TSSetUp_SPHVerlet;
  ts->ops->step    = TSStep_SPHVerlet;
  ts->ops->reset   = TSReset_SPHVerlet;
  ts->ops->destroy = TSDestroy_SPHVerlet;
  ts->ops->view    = TSView_SPHVerlet;
  ts->usessnes     = PETSC_FALSE;
  PetscFunctionReturn(0);
}
