/*
   Probe: one moving particle followed through the run (-sph_probe x,y[,z]), e.g. the tip of a
   cantilever. At set-up the non-wall particle nearest the point is chosen (ties: the smallest id);
   its displacement from its position at set-up is recorded after every step, and
   SPHAnalyzeOscillation reduces a sampled signal to its period, mean and amplitude (the summary's
   "probe" entry; gsph-post probe does the same from an output directory).
*/
#include "../sph/sphimpl.h"
#include <petscdmswarm.h>
#include <cmath>

/* Owned position of the probe particle (found by id: its local index changes with every sort). */
static PetscErrorCode SPHProbeLocate(SPH sph, PetscReal x[3])
{
  PetscInt    n;
  PetscReal  *state, loc[4] = {0, 0, 0, 0}, glob[4];
  PetscInt64 *id;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  for (PetscInt p = 0; p < n; p++)
    if (id[p] == sph->probe_id) {
      for (PetscInt d = 0; d < sph->dim; d++) loc[d] = state[p * sph->bs + d];
      loc[3] = 1;
      break;
    }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(MPIU_Allreduce(loc, glob, 4, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sph)));
  PetscCheck(glob[3] == 1, PetscObjectComm((PetscObject)sph), PETSC_ERR_PLIB, "probe particle id %" PetscInt64_FMT " is owned by %g ranks (it left the domain?)", sph->probe_id, (double)glob[3]);
  for (PetscInt d = 0; d < 3; d++) x[d] = glob[d];
  PetscFunctionReturn(0);
}

/* Choose the probe particle nearest sph->probe_point and record the first sample. */
PetscErrorCode SPHProbeSetUp_Private(SPH sph)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscInt    n;
  PetscReal  *state, best = PETSC_MAX_REAL, gbest;
  PetscInt64 *id, bid = INT64_MAX, gid;
  PetscInt   *body;

  PetscFunctionBegin;
  if (!sph->probe_set) PetscFunctionReturn(0);
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt p = 0; p < n; p++) {
    if (sph->bparams[body[p]].kind == SPH_BODY_WALL || sph->bparams[body[p]].fixed) continue;
    PetscReal d2 = 0;
    for (PetscInt d = 0; d < sph->dim; d++) d2 += PetscSqr(state[p * sph->bs + d] - sph->probe_point[d]);
    if (d2 < best || (d2 == best && id[p] < bid)) {
      best = d2;
      bid  = id[p];
    }
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(MPIU_Allreduce(&best, &gbest, 1, MPIU_REAL, MPIU_MIN, comm));
  PetscCheck(gbest < PETSC_MAX_REAL, comm, PETSC_ERR_ARG_WRONG, "-sph_probe: the case has no moving particle to follow");
  if (best != gbest) bid = INT64_MAX;
  PetscCallMPI(MPI_Allreduce(&bid, &gid, 1, MPIU_INT64, MPI_MIN, comm));
  sph->probe_id = gid;
  PetscCall(SPHProbeLocate(sph, sph->probe_x0));
  sph->probe_history.clear();
  PetscCall(SPHProbeRecord_Private(sph));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHProbeRecord_Private(SPH sph)
{
  PetscReal x[3];

  PetscFunctionBegin;
  if (!sph->probe_set) PetscFunctionReturn(0);
  PetscCall(SPHProbeLocate(sph, x));
  const size_t last = sph->probe_history.size(); /* the previous sample's displacement at last - 3 */
  sph->probe_history.push_back(sph->time);
  for (PetscInt d = 0; d < 3; d++) {
    PetscReal u = x[d] - sph->probe_x0[d];
    if (d < sph->dim && sph->periodic[d] && last) { /* a crossing of a periodic side: the displacement goes on */
      const PetscReal L = sph->domain_hi[d] - sph->domain_lo[d];
      u += PetscFloorReal((sph->probe_history[last - 3 + d] - u) / L + 0.5) * L;
    }
    sph->probe_history.push_back(u);
  }
  PetscFunctionReturn(0);
}

/*@C
  SPHGetProbe - the followed particle (-sph_probe) and its displacement history

  Output: id, x0 (its position at set-up), n (samples: one after set-up and one per step), and
  data (n records t, u_x, u_y, u_z), owned by the solver. n = 0 without a probe.
@*/
PetscErrorCode SPHGetProbe(SPH sph, PetscInt64 *id, PetscReal x0[3], PetscInt *n, const PetscReal **data)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  if (id) *id = sph->probe_set ? sph->probe_id : -1;
  if (x0)
    for (PetscInt d = 0; d < 3; d++) x0[d] = sph->probe_x0[d];
  if (n) *n = (PetscInt)(sph->probe_history.size() / 4);
  if (data) *data = sph->probe_history.data();
  PetscFunctionReturn(0);
}

/* Parabola through three equally spaced samples: offset of the vertex in samples, and its value. */
static void Vertex(PetscReal ym, PetscReal y0, PetscReal yp, PetscReal *off, PetscReal *yv)
{
  const PetscReal den = ym - 2 * y0 + yp;
  PetscReal       d   = den != 0 ? 0.5 * (ym - yp) / den : 0.0;
  d                   = PetscMax(-0.5, PetscMin(0.5, d));
  *off                = d;
  *yv                 = y0 - 0.25 * (ym - yp) * d;
}

/*@C
  SPHAnalyzeOscillation - period, mean and amplitude of a sampled oscillation

  Input: n samples t[k], y[k * stride].
  The extrema are found with a hysteresis of a quarter of the signal's range (higher modes and
  noise make no extrema), each refined by the parabola through its sample and the two beside it.
  The first sample is not an extremum, and the first one counted lies beyond the hysteresis from
  it (a small fast mode at the start makes none). period: the mean spacing of successive maxima and of
  successive minima (twice the max-min spacing when there is one of each); mean: the average of
  (y_a + y_b)/2 over successive extrema a, b; amplitude: |y_a - y_b|/2 of the first two extrema.
  Fields are 0 when the signal has fewer than two extrema.
@*/
PetscErrorCode SPHAnalyzeOscillation(PetscInt n, const PetscReal t[], const PetscReal y[], PetscInt stride, SPHOscillation *osc)
{
  PetscReal ext_t[256], ext_y[256];
  PetscInt  ext_max[256], ne = 0;

  PetscFunctionBegin;
  PetscValidPointer(osc, 5);
  PetscCall(PetscMemzero(osc, sizeof(*osc)));
  if (n < 3) PetscFunctionReturn(0);
  PetscReal lo = y[0], hi = y[0];
  for (PetscInt k = 1; k < n; k++) {
    lo = PetscMin(lo, y[k * stride]);
    hi = PetscMax(hi, y[k * stride]);
  }
  const PetscReal thr = 0.25 * (hi - lo);
  if (!(thr > 0)) PetscFunctionReturn(0);
  PetscInt  cand = 0, dir = 0; /* dir: 0 until the signal has left y[0] by thr, then 1 looking for a maximum, -1 for a minimum */
  PetscBool up   = PETSC_FALSE;
  for (PetscInt k = 1; k < n && ne < 256; k++) {
    const PetscReal yk = y[k * stride], yc = y[cand * stride];
    if (!dir) {
      if (PetscAbsReal(yk - y[0]) > thr) {
        dir  = 1;
        up   = (PetscBool)(yk > y[0]);
        cand = k;
      }
      continue;
    }
    if (up ? yk > yc : yk < yc) cand = k;
    else if (up ? yc - yk > thr : yk - yc > thr) {
      if (cand > 0 && cand < n - 1) {
        PetscReal off, yv;
        Vertex(y[(cand - 1) * stride], yc, y[(cand + 1) * stride], &off, &yv);
        ext_t[ne]   = t[cand] + off * 0.5 * (t[cand + 1] - t[cand - 1]);
        ext_y[ne]   = yv;
        ext_max[ne] = up;
        ne++;
      }
      up   = (PetscBool)!up;
      cand = k;
    }
  }
  osc->nmax = osc->nmin = 0;
  for (PetscInt e = 0; e < ne; e++) (ext_max[e] ? osc->nmax : osc->nmin)++;
  if (ne < 2) PetscFunctionReturn(0);
  PetscReal sum = 0;
  PetscInt  cnt = 0;
  for (PetscInt e = 2; e < ne; e++) { /* same-type spacings */
    sum += ext_t[e] - ext_t[e - 2];
    cnt++;
  }
  osc->period = cnt ? sum / cnt : 2 * (ext_t[1] - ext_t[0]);
  sum         = 0;
  for (PetscInt e = 1; e < ne; e++) sum += 0.5 * (ext_y[e] + ext_y[e - 1]);
  osc->mean      = sum / (ne - 1);
  osc->amplitude = 0.5 * PetscAbsReal(ext_y[1] - ext_y[0]);
  osc->first_extremum_time = ext_t[0];
  PetscFunctionReturn(0);
}
