/*
   Neighbour lists: a counting-sort cell-linked list over owned + ghost particles (cells of the
   global grid, >= support + skin), then a Verlet list per owned particle holding every particle
   within kappa h_ij + skin. Built once per step, it stays valid for all RK stages of the step
   because no particle moves more than half the skin in a step (the time step enforces it).
   Two passes (count, fill) so the OpenMP threads write disjoint parts with no atomics. A wall
   particle only needs its fluid neighbours (for the pressure extrapolation), so wall-wall pairs
   are left out: walls are most of the particles of a small tank in 3D.
*/
#include "../sph/sphimpl.h"

PetscErrorCode SPHNeighboursBuild_Private(SPH sph)
{
  const PetscInt      dim = sph->dim, bs = sph->bs, n = sph->nown, nt = sph->nown + sph->nghost;
  const SPHPartition *P   = &sph->part;
  const PetscReal     ics[3] = {1.0 / P->csd[0], 1.0 / P->csd[1], 1.0 / P->csd[2]}, kappa = sph->kernel.kappa, skin = sph->skin * kappa * sph->hmax;
  const PetscReal    *X = sph->X.data(), *H = sph->H.data();
  const PetscInt     *B = sph->B.data();
  PetscInt            cmin[3] = {0, 0, 0}, cmax[3] = {0, 0, 0}, ext[3] = {1, 1, 1};

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Neighbours, 0, 0, 0, 0));
  /* global cell coordinates of every particle, and the bounding box of cells in use */
  std::vector<PetscInt> &cell = sph->tmpi;
  cell.resize((size_t)nt * 3);
  for (PetscInt d = 0; d < dim; d++) {
    cmin[d] = PETSC_MAX_INT;
    cmax[d] = -1;
  }
  for (PetscInt p = 0; p < nt; p++)
    for (PetscInt d = 0; d < dim; d++) {
      PetscInt c = (PetscInt)PetscFloorReal((X[p * bs + d] - P->lo[d]) * ics[d]);
      c          = c < 0 ? 0 : (c >= P->nc[d] ? P->nc[d] - 1 : c);
      cell[p * 3 + d] = c;
      cmin[d]         = PetscMin(cmin[d], c);
      cmax[d]         = PetscMax(cmax[d], c);
    }
  if (nt == 0)
    for (PetscInt d = 0; d < dim; d++) cmin[d] = cmax[d] = 0;
  for (PetscInt d = 0; d < dim; d++) ext[d] = cmax[d] - cmin[d] + 1;
  const PetscInt64 ncell = (PetscInt64)ext[0] * ext[1] * ext[2];
  PetscCheck(ncell < PETSC_MAX_INT, PETSC_COMM_SELF, PETSC_ERR_SUP, "Local cell box of %" PetscInt64_FMT " cells is too large", ncell);
  auto lcell = [&](PetscInt cx, PetscInt cy, PetscInt cz) { return (cx - cmin[0]) + ext[0] * ((cy - cmin[1]) + ext[1] * (cz - cmin[2])); };

  /* counting sort of particles by local cell */
  std::vector<PetscInt> &off = sph->cell_off, &idx = sph->cell_idx;
  off.assign(ncell + 1, 0);
  idx.resize(nt);
  for (PetscInt p = 0; p < nt; p++) off[lcell(cell[3 * p], cell[3 * p + 1], dim == 3 ? cell[3 * p + 2] : 0) + 1]++;
  for (PetscInt64 c = 0; c < ncell; c++) off[c + 1] += off[c];
  {
    std::vector<PetscInt> fill(off.begin(), off.end() - 1);
    for (PetscInt p = 0; p < nt; p++) idx[fill[lcell(cell[3 * p], cell[3 * p + 1], dim == 3 ? cell[3 * p + 2] : 0)]++] = p;
  }

  /* Verlet lists of owned particles: count, prefix sum, fill */
  std::vector<PetscInt> &noff = sph->nbr_off, &nidx = sph->nbr_idx;
  noff.resize(n + 1);
  noff[0]         = 0;
  const PetscInt kz = dim == 3 ? 1 : 0;
  for (PetscInt pass = 0; pass < 2; pass++) {
#pragma omp parallel for schedule(dynamic, 256)
    for (PetscInt i = 0; i < n; i++) {
      const PetscReal *xi = X + (size_t)i * bs;
      const PetscBool  wi = (PetscBool)(sph->bparams[B[i]].kind == SPH_BODY_WALL);
      const PetscInt   ci[3] = {cell[3 * i], cell[3 * i + 1], dim == 3 ? cell[3 * i + 2] : 0};
      /* nidx.data() + offset, not &nidx[offset]: the lists may be empty (nidx.data() may be null) */
      PetscInt         cnt = 0, *out = pass ? nidx.data() + noff[i] : NULL;
      for (PetscInt dz = -kz; dz <= kz; dz++) {
        const PetscInt cz = ci[2] + dz;
        if (dim == 3 && (cz < cmin[2] || cz > cmax[2])) continue;
        for (PetscInt dy = -1; dy <= 1; dy++) {
          const PetscInt cy = ci[1] + dy;
          if (cy < cmin[1] || cy > cmax[1]) continue;
          const PetscInt cx0 = PetscMax(ci[0] - 1, cmin[0]), cx1 = PetscMin(ci[0] + 1, cmax[0]);
          /* cells cx0..cx1 of one row are contiguous in the counting sort */
          const PetscInt jb = off[lcell(cx0, cy, cz)], je = off[lcell(cx1, cy, cz) + 1];
          for (PetscInt jj = jb; jj < je; jj++) {
            const PetscInt j = idx[jj];
            if (j == i || (wi && sph->bparams[B[j]].kind == SPH_BODY_WALL)) continue;
            const PetscReal *xj = X + (size_t)j * bs;
            PetscReal        r2 = 0;
            for (PetscInt d = 0; d < dim; d++) {
              const PetscReal dx = xi[d] - xj[d];
              r2 += dx * dx;
            }
            const PetscReal rs = 0.5 * kappa * (H[i] + H[j]) + skin;
            if (r2 < rs * rs) {
              if (pass) out[cnt] = j;
              cnt++;
            }
          }
        }
      }
      if (!pass) noff[i + 1] = cnt;
    }
    if (!pass) {
      for (PetscInt i = 0; i < n; i++) noff[i + 1] += noff[i];
      nidx.resize(noff[n]);
    }
  }
  PetscCall(PetscLogEventEnd(SPH_Neighbours, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
