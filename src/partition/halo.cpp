/*
   Halo exchange by PetscSF: roots are the owned particles, leaves are ghost slots on every rank that
   owns a cell in the particle's 3^d cell neighbourhood (cell >= support + skin, so the ghost set is
   valid for a whole step). Built once per step after migration; each RK stage refreshes the ghosts'
   state with one PetscSFBcast. The ghost order is by source rank, then by the source's (Morton)
   order, so it is deterministic: a rerun gives the same sums bit for bit.
   Along a periodic direction the cell neighbourhood wraps (the period is a whole number of cells):
   a particle in the first or last cell layer is also sent, shifted by the period, to the owners of
   the cells across the side, its own rank included (a periodic image); the ghost slot keeps the
   shift and every state update moves the image's position by it.
*/
#include "../sph/sphimpl.h"
#include <algorithm>
#include <vector>

namespace {
struct FromInfo {
  PetscMPIInt rank;
  PetscInt    count, offset;
};
} // namespace

#define SPH_NO_SHIFT 13 /* the shift code of (0, 0, 0) */

/* The (rank, shift) pairs that need a copy of a particle in cell c: the owners of the cells of its
   3^d neighbourhood, each with the shift (code sum_d (s_d + 1) 3^d) that takes the particle next
   to that cell across a periodic side; `self` unshifted is left out. */
static PetscInt NeighbourOwners(SPH sph, const PetscInt c[3], PetscMPIInt self, PetscMPIInt *out, PetscInt *code)
{
  const SPHPartition *P   = &sph->part;
  const PetscInt      dim = sph->dim;
  PetscInt            n   = 0;
  const PetscInt      kz  = dim == 3 ? 1 : 0;

  for (PetscInt dz = -kz; dz <= kz; dz++)
    for (PetscInt dy = -1; dy <= 1; dy++)
      for (PetscInt dx = -1; dx <= 1; dx++) {
        PetscInt  cc[3] = {c[0] + dx, c[1] + dy, c[2] + dz}, s[3] = {0, 0, 0};
        PetscBool out_of_grid = PETSC_FALSE;
        for (PetscInt d = 0; d < 3; d++) {
          if (cc[d] >= 0 && cc[d] < P->nc[d]) continue;
          if (d < dim && sph->periodic[d]) { /* across the side: the image is shifted the other way */
            s[d] = cc[d] < 0 ? 1 : -1;
            cc[d] += s[d] * P->nc[d];
          } else out_of_grid = PETSC_TRUE;
        }
        if (out_of_grid) continue;
        const PetscInt    k = (s[0] + 1) + 3 * (s[1] + 1) + 9 * (s[2] + 1);
        const PetscMPIInt r = SPHKeyOwner_Private(P, SPHCellKey(dim, cc));
        if (r == self && k == SPH_NO_SHIFT) continue;
        PetscBool seen = PETSC_FALSE;
        for (PetscInt i = 0; i < n; i++)
          if (out[i] == r && code[i] == k) seen = PETSC_TRUE;
        if (!seen) {
          out[n]  = r;
          code[n] = k;
          n++;
        }
      }
  return n;
}

PetscErrorCode SPHHaloBuild_Private(SPH sph)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt size, rank;
  PetscInt    n;
  const PetscInt dim = sph->dim, bs = sph->bs;
  PetscReal  *state, *mass, *h;
  PetscInt   *body;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Halo, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(PetscSFDestroy(&sph->halo));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));

  /* 1. Destinations of each owned particle, as a send list grouped by rank. */
  const PetscBool          periodic = (PetscBool)(sph->periodic[0] || sph->periodic[1] || sph->periodic[2]);
  std::vector<PetscInt>    sendcount(size, 0);
  std::vector<PetscMPIInt> pdest;   /* flattened destinations */
  std::vector<PetscInt>    pcode;   /* ... and their shifts (periodic only) */
  std::vector<PetscInt>    pdoff(n + 1, 0);
  if (size > 1 || periodic) {
    const SPHPartition *P = &sph->part;
    PetscInt   lastc[3] = {-1, -1, -1}, nlast = 0, lastcode[27];
    PetscMPIInt last[27];
    pdest.reserve(n / 4 + 16);
    for (PetscInt p = 0; p < n; p++) {
      PetscInt c[3] = {0, 0, 0};
      for (PetscInt d = 0; d < dim; d++) {
        PetscInt cd = (PetscInt)PetscFloorReal((state[p * bs + d] - P->lo[d]) / P->csd[d]);
        c[d]        = cd < 0 ? 0 : (cd >= P->nc[d] ? P->nc[d] - 1 : cd);
      }
      if (c[0] != lastc[0] || c[1] != lastc[1] || c[2] != lastc[2]) {
        nlast = NeighbourOwners(sph, c, rank, last, lastcode);
        for (PetscInt d = 0; d < 3; d++) lastc[d] = c[d];
      }
      for (PetscInt i = 0; i < nlast; i++) {
        pdest.push_back(last[i]);
        if (periodic) pcode.push_back(lastcode[i]);
        sendcount[last[i]]++;
      }
      pdoff[p + 1] = (PetscInt)pdest.size();
    }
  }
  std::vector<PetscInt> sendoff(size + 1, 0);
  for (PetscMPIInt r = 0; r < size; r++) sendoff[r + 1] = sendoff[r] + sendcount[r];
  std::vector<PetscInt> sendlist(sendoff[size]), sendcode(periodic ? sendoff[size] : 0);
  {
    std::vector<PetscInt> fill(sendoff.begin(), sendoff.end() - 1);
    for (PetscInt p = 0; p < n; p++)
      for (PetscInt k = pdoff[p]; k < pdoff[p + 1]; k++) {
        if (periodic) sendcode[fill[pdest[k]]] = pcode[k];
        sendlist[fill[pdest[k]]++] = p;
      }
  }

  /* 2. Tell each destination how many ghosts it gets and where they sit in our send list.
        (An all-to-all of two integers per rank pair: deterministic, and measured more robust here
        than PetscCommBuildTwoSided, which hung on oversubscribed Open MPI runs.) */
  std::vector<FromInfo> from;
  if (size > 1 || periodic) {
    std::vector<PetscInt> rcount(size), roff(size);
    PetscCallMPI(MPI_Alltoall(sendcount.data(), 1, MPIU_INT, rcount.data(), 1, MPIU_INT, comm));
    PetscCallMPI(MPI_Alltoall(sendoff.data(), 1, MPIU_INT, roff.data(), 1, MPIU_INT, comm));
    for (PetscMPIInt r = 0; r < size; r++)
      if (rcount[r]) from.push_back({r, rcount[r], roff[r]});
  }
  PetscInt nghost = 0;
  for (auto &f : from) nghost += f.count;

  /* 3. A first SF over send-list slots tells each ghost its owner's local index. */
  std::vector<PetscSFNode> remote(nghost);
  {
    PetscInt k = 0;
    for (auto &f : from)
      for (PetscInt j = 0; j < f.count; j++) remote[k++] = {f.rank, f.offset + j};
  }
  std::vector<PetscInt> rootidx(nghost), ghostcode(periodic ? nghost : 0);
  {
    PetscSF sf1;
    PetscCall(PetscSFCreate(comm, &sf1));
    PetscCall(PetscSFSetGraph(sf1, (PetscInt)sendlist.size(), nghost, NULL, PETSC_COPY_VALUES, remote.data(), PETSC_COPY_VALUES));
    PetscCall(PetscSFSetUp(sf1));
    PetscCall(PetscSFBcastBegin(sf1, MPIU_INT, sendlist.data(), rootidx.data(), MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(sf1, MPIU_INT, sendlist.data(), rootidx.data(), MPI_REPLACE));
    if (periodic) {
      PetscCall(PetscSFBcastBegin(sf1, MPIU_INT, sendcode.data(), ghostcode.data(), MPI_REPLACE));
      PetscCall(PetscSFBcastEnd(sf1, MPIU_INT, sendcode.data(), ghostcode.data(), MPI_REPLACE));
    }
    PetscCall(PetscSFDestroy(&sf1));
  }
  sph->ghost_shift.clear();
  for (PetscInt k = 0; k < (PetscInt)ghostcode.size(); k++)
    if (ghostcode[k] != SPH_NO_SHIFT) sph->ghost_shift.emplace_back(k, ghostcode[k]);
  for (PetscInt k = 0; k < nghost; k++) remote[k].index = rootidx[k];

  /* 4. The halo: roots = owned particles, leaves = ghost slots. */
  PetscCall(PetscSFCreate(comm, &sph->halo));
  PetscCall(PetscSFSetGraph(sph->halo, n, nghost, NULL, PETSC_COPY_VALUES, remote.data(), PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(sph->halo));
  sph->nown   = n;
  sph->nghost = nghost;

  /* 5. Constant particle attributes for owned + ghost, and the state at the start of the step. */
  const PetscInt nt = n + nghost;
  sph->X.resize((size_t)nt * bs);
  sph->D.resize((size_t)nt * sph->nderived);
  sph->M.resize(nt);
  sph->H.resize(nt);
  sph->B.resize(nt);
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  std::copy(mass, mass + n, sph->M.begin());
  std::copy(h, h + n, sph->H.begin());
  std::copy(body, body + n, sph->B.begin());
  PetscCall(PetscSFBcastBegin(sph->halo, MPIU_REAL, mass, sph->M.data() + n, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sph->halo, MPIU_REAL, mass, sph->M.data() + n, MPI_REPLACE));
  PetscCall(PetscSFBcastBegin(sph->halo, MPIU_REAL, h, sph->H.data() + n, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sph->halo, MPIU_REAL, h, sph->H.data() + n, MPI_REPLACE));
  PetscCall(PetscSFBcastBegin(sph->halo, MPIU_INT, body, sph->B.data() + n, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sph->halo, MPIU_INT, body, sph->B.data() + n, MPI_REPLACE));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(PetscLogEventEnd(SPH_Halo, 0, 0, 0, 0));
  PetscCall(SPHHaloUpdateState_Private(sph, state));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscFunctionReturn(0);
}

/* Owned state u (nown*bs) into X, and the ghosts' state from their owners. */
PetscErrorCode SPHHaloUpdateState_Private(SPH sph, const PetscReal *u)
{
  const size_t nb = (size_t)sph->nown * sph->bs;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Halo, 0, 0, 0, 0));
  if (u != sph->X.data()) { /* a memory-bound copy of the whole owned state: each thread its own particles' */
    PetscReal *X = sph->X.data();
#pragma omp parallel
    {
      PetscInt p0, p1;
      SPHThreadRange(sph, sph->nown, &p0, &p1);
      std::copy(u + (size_t)p0 * sph->bs, u + (size_t)p1 * sph->bs, X + (size_t)p0 * sph->bs);
    }
  }
  PetscCall(PetscSFBcastBegin(sph->halo, sph->unit_state, u, sph->X.data() + nb, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sph->halo, sph->unit_state, u, sph->X.data() + nb, MPI_REPLACE));
  if (!sph->ghost_shift.empty()) { /* periodic images: their owners' positions moved by the period */
    PetscReal *G = sph->X.data() + nb, L[3];
    for (PetscInt d = 0; d < 3; d++) L[d] = sph->domain_hi[d] - sph->domain_lo[d];
    for (const auto &g : sph->ghost_shift)
      for (PetscInt d = 0, k = g.second; d < sph->dim; d++, k /= 3) G[(size_t)g.first * sph->bs + d] += (k % 3 - 1) * L[d];
  }
  PetscCall(PetscLogEventEnd(SPH_Halo, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* A per-particle array v of (nown + nghost) records of `per` values (MPI type unit): the owned
   records to the ghost slots after them. */
static PetscErrorCode HaloUpdateRecords(SPH sph, MPI_Datatype unit, PetscReal *v, size_t per)
{
  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Halo, 0, 0, 0, 0));
  PetscCall(PetscSFBcastBegin(sph->halo, unit, v, v + (size_t)sph->nown * per, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sph->halo, unit, v, v + (size_t)sph->nown * per, MPI_REPLACE));
  PetscCall(PetscLogEventEnd(SPH_Halo, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHHaloUpdateDerived_Private(SPH sph)
{
  PetscFunctionBegin;
  PetscCall(HaloUpdateRecords(sph, sph->unit_derived, sph->D.data(), (size_t)sph->nderived));
  PetscFunctionReturn(0);
}

/* The solids' displacement gradients (9 per particle, hourglass stiffness) of the owned particles
   to the ghost slots. */
PetscErrorCode SPHHaloUpdateGradient_Private(SPH sph)
{
  PetscFunctionBegin;
  PetscCall(HaloUpdateRecords(sph, sph->unit_grad, sph->Ug.data(), 9));
  PetscFunctionReturn(0);
}
