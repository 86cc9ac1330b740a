/*
   Neighbour lists: a Verlet list per owned particle holding every owned or ghost particle within
   r_ij < kappa h_ij + skin (h_ij = (h_i + h_j)/2, skin = -sph_skin kappa h_max), found through
   counting-sort cell lists. Built once per step, it stays valid for all RK stages of the step
   because no particle moves more than half the skin in a step (the time step enforces it).
   Two passes (count, fill) so the OpenMP threads write disjoint parts with no atomics; both read
   the candidates packed in the counting sort's order (positions, h, a wall flag: contiguous runs
   a row of cells long, in the pair records' buffer), the count without a branch. A wall
   particle only needs its fluid neighbours (for the pressure extrapolation), so wall-wall pairs
   are left out: walls are most of the particles of a small tank in 3D.

   One smoothing length (every case without refinement): the cells are those of the global grid
   (size kappa h_max + skin, src/partition/partition.cpp) and each particle scans its 3^d cells.

   Mixed smoothing lengths (refinement, h_d = alpha h over several levels): on the grid of the
   largest h a particle of h_max/2 or h_max/4 scans 4x or 16x (2D), 8x or 64x (3D) too many
   candidates. So the local particles (owned + ghost) are put into classes of h, greedily from the
   top: class 0 holds h in (h_0/r, h_0] with h_0 the largest h, class k+1 starts at the largest h
   left, r = 1.5 (one level of alpha = 1/2 is then one class), at most 8 classes (the last takes
   every smaller h). Class k has a grid of its own over its particles' bounding box, with cells of
   s_k = kappa h_k + skin. Particle i scans, in every class k, the cells within
   R_ik = kappa (h_i + h_k)/2 + skin of x_i, the largest list radius of a pair with that class:
   at most 3^d cells of its own class, a wider block of smaller cells of a finer class, fewer
   larger cells of a coarser one. A row of cells (along x, contiguous in the counting sort) at
   distance d from x_i is cut to the part within sqrt(R_ik^2 - d^2) of x_i along x: the sphere
   rather than its bounding box. The lists hold the pairs the single grid finds (the same test on
   the same values), class after class. A class whose grid would have more than 8 cells per
   particle (a few particles far apart) gets larger cells: more candidates, bounded memory.
   One class takes the single grid's code, so cases with one h keep their lists in their order,
   and so their results, bit for bit; -sph_neighbour_classes false forces it for any case.

   The build counts its candidates (the particles of the scanned cells, sph->nbr_candidates). With
   -info it also counts the listed pairs inside the support r_ij < kappa h_ij (one more pass over
   the lists) and prints candidates per pair, the search's overhead (doc/performance.md).
*/
#include "../sph/sphimpl.h"
#include <algorithm>

#define SPH_NBR_CLASS_RATIO 1.5
#define SPH_NBR_MAX_CLASSES 8
#define SPH_NBR_CELLS_PER_PARTICLE 8

/* The candidates of both searches, packed in the counting sort's order (structure of arrays): the
   scans read them as contiguous runs, not through idx into the state's records. */
struct Packed {
  const PetscReal *x[3], *h, *w; /* positions, smoothing lengths, 1 for a wall particle */
  const PetscInt  *id;           /* the local index (idx) */
};

/* Pack the candidates into scratch, the pair records' buffer (Q is packed afresh by every rate
   evaluation and not read between them): (dim + 2) nt values, within its 16 nt, so the search
   takes no memory of its own. Threaded. */
static Packed PackCandidates(SPH sph, PetscInt nt, const std::vector<PetscInt> &idx)
{
  const PetscInt       dim = sph->dim, bs = sph->bs;
  const PetscReal     *X = sph->X.data(), *H = sph->H.data();
  const PetscInt      *B = sph->B.data();
  const SPHBodyParams *bp = sph->bparams;
  if (sph->Q.size() < (size_t)(dim + 2) * nt) sph->Q.resize((size_t)(dim + 2) * nt);
  PetscReal *q = sph->Q.data();
  Packed     pk;
  for (PetscInt d = 0; d < 3; d++) pk.x[d] = q + (size_t)PetscMin(d, dim - 1) * nt;
  pk.h  = q + (size_t)dim * nt;
  pk.w  = q + (size_t)(dim + 1) * nt;
  pk.id = idx.data();
#pragma omp parallel for schedule(static)
  for (PetscInt jj = 0; jj < nt; jj++) {
    const PetscInt j = idx[jj];
    for (PetscInt d = 0; d < dim; d++) q[(size_t)d * nt + jj] = X[(size_t)j * bs + d];
    q[(size_t)dim * nt + jj]       = H[j];
    q[(size_t)(dim + 1) * nt + jj] = bp[B[j]].kind == SPH_BODY_WALL ? 1.0 : 0.0;
  }
  return pk;
}

/* r^2 from xi to candidate jj */
template <int DIM>
static inline PetscReal Distance2(const PetscReal xi[], const PetscReal *x0, const PetscReal *x1, const PetscReal *x2, PetscInt jj)
{
  PetscReal dx = xi[0] - x0[jj], r2 = dx * dx; /* the order of the sum of the search before packing */
  dx = xi[1] - x1[jj];
  r2 += dx * dx;
  if (DIM == 3) {
    dx = xi[2] - x2[jj];
    r2 += dx * dx;
  }
  return r2;
}

/* The pair test of both searches, r_ij < kappa h_ij + skin, over candidates jb..je (positions in
   the counting sort) for owned particle i at xi with smoothing length hi; a wall particle (wi)
   lists no wall. Count: the number listed, particle i itself included (it is always among its
   candidates, at r = 0; a wall excludes itself as a wall), branch-free so that the loop
   vectorises. Fill: appends the listed indices, i excluded, to out from cnt on, in candidate
   order; writes one slot past the last listed (out has room: the candidates' count). */
template <int DIM>
static inline PetscInt CountCandidates(const PetscReal xi[], PetscReal hi, PetscBool wi, PetscInt jb, PetscInt je, const Packed &pk, PetscReal hk, PetscReal skin)
{
  const PetscReal *x0 = pk.x[0], *x1 = pk.x[1], *x2 = pk.x[2], *h = pk.h, *w = pk.w;
  const PetscReal  wlim = wi ? 0.5 : 2.0; /* a wall lists w = 0 only */
  PetscInt         cnt  = 0;
#pragma omp simd reduction(+ : cnt)
  for (PetscInt jj = jb; jj < je; jj++) {
    const PetscReal r2 = Distance2<DIM>(xi, x0, x1, x2, jj), rs = hk * (hi + h[jj]) + skin;
    cnt += (PetscInt)((r2 < rs * rs) & (w[jj] < wlim));
  }
  return cnt;
}

template <int DIM>
static inline PetscInt FillCandidates(PetscInt i, const PetscReal xi[], PetscReal hi, PetscBool wi, PetscInt jb, PetscInt je, PetscInt cnt, PetscInt *out, const Packed &pk, PetscReal hk, PetscReal skin)
{
  const PetscReal *x0 = pk.x[0], *x1 = pk.x[1], *x2 = pk.x[2], *h = pk.h, *w = pk.w;
  const PetscInt  *id   = pk.id;
  const PetscReal  wlim = wi ? 0.5 : 2.0;
  for (PetscInt jj = jb; jj < je; jj++) {
    const PetscReal r2 = Distance2<DIM>(xi, x0, x1, x2, jj), rs = hk * (hi + h[jj]) + skin;
    const PetscInt  j  = id[jj];
    out[cnt]           = j;
    cnt += (PetscInt)((r2 < rs * rs) & (w[jj] < wlim) & (j != i));
  }
  return cnt;
}

/* One run of candidates jb..je for particle i: pass 0 adds their count to cnt, pass 1 appends the
   listed ones to scratch (grown as needed). */
static inline PetscInt ScanRun(PetscInt pass, PetscInt dim, PetscInt i, const PetscReal *xi, PetscReal hi, PetscBool wi, PetscInt jb, PetscInt je, PetscInt cnt, std::vector<PetscInt> &scratch, const Packed &pk, PetscReal hk, PetscReal skin)
{
  if (!pass) return cnt + (dim == 3 ? CountCandidates<3>(xi, hi, wi, jb, je, pk, hk, skin) : CountCandidates<2>(xi, hi, wi, jb, je, pk, hk, skin));
  if (scratch.size() < (size_t)(cnt + je - jb + 1)) scratch.resize((size_t)(cnt + je - jb + 1) * 2);
  return dim == 3 ? FillCandidates<3>(i, xi, hi, wi, jb, je, cnt, scratch.data(), pk, hk, skin) : FillCandidates<2>(i, xi, hi, wi, jb, je, cnt, scratch.data(), pk, hk, skin);
}

/* The end of particle i's scan: pass 0 stores its count (i itself counted, not listed), pass 1
   copies its list into place. Returns 1 where the fill found another length than the count. */
static inline PetscInt ScanEnd(PetscInt pass, PetscInt i, PetscBool wi, PetscInt cnt, const std::vector<PetscInt> &scratch, std::vector<PetscInt> &noff, std::vector<PetscInt> &nidx)
{
  if (!pass) {
    noff[i + 1] = cnt - (wi ? 0 : 1);
    return 0;
  }
  if (cnt != noff[i + 1] - noff[i]) return 1;
  std::copy(scratch.data(), scratch.data() + cnt, nidx.data() + noff[i]);
  return 0;
}

namespace {
/* A smoothing-length class and its local cell grid. */
struct HClass {
  PetscReal  h, hlo;     /* the class holds h in (hlo, h], hlo = h/r; h is its largest */
  PetscReal  cs, ics;    /* cell size and its inverse */
  PetscReal  lo[3], hi[3]; /* bounding box of the class's particles; lo is the grid origin */
  PetscInt   ext[3];     /* cells per direction */
  PetscInt64 base;       /* first cell of the class in the combined cell numbering */
  PetscInt   n;          /* particles */
};
} // namespace

/* Counting sort of particles 0..nt-1 by cell[p] in [0, ncell): off (ncell+1 offsets) and idx. Within
   a cell the particles stay in index order. */
static void CellSort(PetscInt nt, PetscInt64 ncell, const PetscInt *cell, std::vector<PetscInt> &off, std::vector<PetscInt> &idx)
{
  off.assign(ncell + 1, 0);
  idx.resize(nt);
  for (PetscInt p = 0; p < nt; p++) off[cell[p] + 1]++;
  for (PetscInt64 c = 0; c < ncell; c++) off[c + 1] += off[c];
  std::vector<PetscInt> fill(off.begin(), off.end() - 1);
  for (PetscInt p = 0; p < nt; p++) idx[fill[cell[p]]++] = p;
}

/* The lists from the count of pass 0: prefix sum, room for pass 1. */
static void ListsAllocate(PetscInt n, std::vector<PetscInt> &noff, std::vector<PetscInt> &nidx)
{
  for (PetscInt i = 0; i < n; i++) noff[i + 1] += noff[i];
  nidx.resize(noff[n]);
}

/* One grid, the global one (cells >= kappa h_max + skin): 3^d cells per particle. */
static PetscErrorCode BuildSingleGrid(SPH sph, PetscInt64 *ncand)
{
  const PetscInt      dim = sph->dim, bs = sph->bs, n = sph->nown, nt = sph->nown + sph->nghost;
  const SPHPartition *P   = &sph->part;
  const PetscReal     ics[3] = {1.0 / P->csd[0], 1.0 / P->csd[1], 1.0 / P->csd[2]};
  const PetscReal    *X = sph->X.data(), *H = sph->H.data(), kappa = sph->kernel.kappa, skin = sph->skin * kappa * sph->hmax;
  const PetscInt     *B = sph->B.data();
  PetscInt            cmin[3] = {0, 0, 0}, cmax[3] = {0, 0, 0}, ext[3] = {1, 1, 1};
  PetscInt64          cand = 0;

  PetscFunctionBegin;
  /* the bounding box of the cells in use, then each particle's cell in it (threaded: min and max
     are exact in any order) */
  const auto gcell = [&](PetscInt p, PetscInt d) {
    const PetscInt c = (PetscInt)PetscFloorReal((X[p * bs + d] - P->lo[d]) * ics[d]);
    return c < 0 ? 0 : (c >= P->nc[d] ? P->nc[d] - 1 : c);
  };
  for (PetscInt d = 0; d < dim; d++) {
    cmin[d] = PETSC_MAX_INT;
    cmax[d] = -1;
  }
#pragma omp parallel for schedule(static) reduction(min : cmin[:3]) reduction(max : cmax[:3])
  for (PetscInt p = 0; p < nt; p++)
    for (PetscInt d = 0; d < dim; d++) {
      const PetscInt c = gcell(p, d);
      cmin[d]          = PetscMin(cmin[d], c);
      cmax[d]          = PetscMax(cmax[d], c);
    }
  if (nt == 0)
    for (PetscInt d = 0; d < dim; d++) cmin[d] = cmax[d] = 0;
  for (PetscInt d = 0; d < dim; d++) ext[d] = cmax[d] - cmin[d] + 1;
  const PetscInt64 ncell = (PetscInt64)ext[0] * ext[1] * ext[2];
  PetscCheck(ncell < PETSC_MAX_INT, PETSC_COMM_SELF, PETSC_ERR_SUP, "Local cell box of %" PetscInt64_FMT " cells is too large", ncell);
  auto lcell = [&](PetscInt cx, PetscInt cy, PetscInt cz) { return (cx - cmin[0]) + ext[0] * ((cy - cmin[1]) + ext[1] * (cz - cmin[2])); };

  /* counting sort of particles by local cell */
  std::vector<PetscInt> &cell = sph->tmpi;
  cell.resize(nt);
#pragma omp parallel for schedule(static)
  for (PetscInt p = 0; p < nt; p++) cell[p] = lcell(gcell(p, 0), gcell(p, 1), dim == 3 ? gcell(p, 2) : 0);
  std::vector<PetscInt> &off = sph->cell_off, &idx = sph->cell_idx;
  CellSort(nt, ncell, cell.data(), off, idx);

  /* Verlet lists of owned particles: count, prefix sum, fill */
  std::vector<PetscInt> &noff = sph->nbr_off, &nidx = sph->nbr_idx;
  const Packed           pk = PackCandidates(sph, nt, idx);
  const PetscReal        hk = 0.5 * kappa;
  noff.resize(n + 1);
  noff[0]         = 0;
  const PetscInt kz = dim == 3 ? 1 : 0;
  PetscInt       bad = 0;
  for (PetscInt pass = 0; pass < 2; pass++) {
#pragma omp parallel reduction(+ : cand, bad)
    {
      std::vector<PetscInt> scratch; /* the fill's branch-free stores, then copied to the list */
#pragma omp for schedule(dynamic, 256)
      for (PetscInt i = 0; i < n; i++) {
        const PetscReal *xi = X + (size_t)i * bs, hi = H[i];
        const PetscBool  wi = (PetscBool)(sph->bparams[B[i]].kind == SPH_BODY_WALL);
        PetscInt         ci[3];
        for (PetscInt d = 0; d < 3; d++) ci[d] = d < dim ? (PetscInt)PetscFloorReal((xi[d] - P->lo[d]) * ics[d]) : 0;
        for (PetscInt d = 0; d < dim; d++) ci[d] = ci[d] < 0 ? 0 : (ci[d] >= P->nc[d] ? P->nc[d] - 1 : ci[d]);
        PetscInt cnt = 0;
        for (PetscInt dz = -kz; dz <= kz; dz++) {
          const PetscInt cz = ci[2] + dz;
          if (dim == 3 && (cz < cmin[2] || cz > cmax[2])) continue;
          for (PetscInt dy = -1; dy <= 1; dy++) {
            const PetscInt cy = ci[1] + dy;
            if (cy < cmin[1] || cy > cmax[1]) continue;
            const PetscInt cx0 = PetscMax(ci[0] - 1, cmin[0]), cx1 = PetscMin(ci[0] + 1, cmax[0]);
            /* cells cx0..cx1 of one row are contiguous in the counting sort */
            const PetscInt jb = off[lcell(cx0, cy, cz)], je = off[lcell(cx1, cy, cz) + 1];
            if (!pass) cand += je - jb;
            cnt = ScanRun(pass, dim, i, xi, hi, wi, jb, je, cnt, scratch, pk, hk, skin);
          }
        }
        bad += ScanEnd(pass, i, wi, cnt, scratch, noff, nidx);
      }
    }
    if (!pass) ListsAllocate(n, noff, nidx);
  }
  PetscCheck(!bad, PETSC_COMM_SELF, PETSC_ERR_PLIB, "neighbour lists: %" PetscInt_FMT " particles filled a list of another length than they counted", bad);
  *ncand = cand;
  PetscFunctionReturn(0);
}

/* The classes of h over owned + ghost particles (file header); *nc = 1: a single class. */
static void HClassesFind(SPH sph, HClass cls[], PetscInt *nc)
{
  const PetscInt   nt = sph->nown + sph->nghost;
  const PetscReal *H  = sph->H.data();
  PetscReal        hmax = 0, hmin = PETSC_MAX_REAL;

#pragma omp parallel for schedule(static) reduction(max : hmax) reduction(min : hmin)
  for (PetscInt p = 0; p < nt; p++) {
    hmax = PetscMax(hmax, H[p]);
    hmin = PetscMin(hmin, H[p]);
  }
  cls[0].h = hmax;
  *nc      = 1;
  if (!sph->nbr_classes || nt == 0 || hmin > hmax / SPH_NBR_CLASS_RATIO) return;
  while (*nc < SPH_NBR_MAX_CLASSES) {
    const PetscReal below = cls[*nc - 1].h / SPH_NBR_CLASS_RATIO;
    PetscReal       h     = 0;
#pragma omp parallel for schedule(static) reduction(max : h)
    for (PetscInt p = 0; p < nt; p++)
      if (H[p] <= below) h = PetscMax(h, H[p]);
    if (h == 0) break;
    cls[(*nc)++].h = h;
  }
  for (PetscInt k = 0; k < *nc; k++) cls[k].hlo = cls[k].h / SPH_NBR_CLASS_RATIO;
}

/* The class of smoothing length h: the first whose range (h_k/r, h_k] holds it, else the last. */
static inline PetscInt HClassOf(const HClass cls[], PetscInt nc, PetscReal h)
{
  PetscInt k = 0;
  while (k < nc - 1 && !(h > cls[k].hlo)) k++;
  return k;
}

static inline PetscInt CellIndex(PetscReal x, PetscReal lo, PetscReal ics, PetscInt ext)
{
  const PetscInt c = (PetscInt)PetscFloorReal((x - lo) * ics);
  return c < 0 ? 0 : (c >= ext ? ext - 1 : c);
}

/* Distance along one direction from x to the cell layer [lo + c cs, lo + (c+1) cs], less tol. */
static inline PetscReal LayerDistance(PetscReal x, PetscReal lo, PetscReal cs, PetscInt c, PetscReal tol)
{
  const PetscReal a = lo + c * cs, b = a + cs, d = x < a ? a - x : (x > b ? x - b : 0);
  return PetscMax(d - tol, 0);
}

/* One local grid per class of h (file header). */
static PetscErrorCode BuildClasses(SPH sph, HClass cls[], PetscInt nc, PetscInt64 *ncand)
{
  const PetscInt   dim = sph->dim, bs = sph->bs, n = sph->nown, nt = sph->nown + sph->nghost;
  const PetscReal *X = sph->X.data(), *H = sph->H.data(), kappa = sph->kernel.kappa, skin = sph->skin * kappa * sph->hmax;
  const PetscInt  *B = sph->B.data();
  PetscReal        xabs = 0;
  PetscInt64       cand = 0, ncell = 0;

  PetscFunctionBegin;
  /* each particle's class, and each class's bounding box */
  std::vector<PetscInt> &cell = sph->tmpi;
  cell.resize(nt);
  for (PetscInt k = 0; k < nc; k++) {
    cls[k].n = 0;
    for (PetscInt d = 0; d < 3; d++) {
      cls[k].lo[d]  = d < dim ? PETSC_MAX_REAL : 0;
      cls[k].hi[d]  = d < dim ? -PETSC_MAX_REAL : 0;
      cls[k].ext[d] = 1;
    }
  }
  for (PetscInt p = 0; p < nt; p++) {
    const PetscInt k = HClassOf(cls, nc, H[p]);
    cell[p]          = k;
    cls[k].n++;
    for (PetscInt d = 0; d < dim; d++) {
      const PetscReal x = X[(size_t)p * bs + d];
      cls[k].lo[d]      = PetscMin(cls[k].lo[d], x);
      cls[k].hi[d]      = PetscMax(cls[k].hi[d], x);
      xabs              = PetscMax(xabs, PetscAbsReal(x));
    }
  }
  /* the grids: cells of kappa h_k + skin, larger where that would give a sparse class too many */
  for (PetscInt k = 0; k < nc; k++) {
    HClass          *c     = &cls[k];
    const PetscInt64 limit = SPH_NBR_CELLS_PER_PARTICLE * (PetscInt64)c->n + 64;
    c->cs                  = kappa * c->h + skin;
    for (;;) {
      PetscReal cells = 1;
      for (PetscInt d = 0; d < dim; d++) cells *= c->n ? PetscFloorReal((c->hi[d] - c->lo[d]) / c->cs) + 1 : 1;
      if (cells <= (PetscReal)limit) break;
      c->cs *= 1.05 * PetscPowReal(cells / (PetscReal)limit, 1.0 / dim);
    }
    for (PetscInt d = 0; d < dim; d++) c->ext[d] = c->n ? (PetscInt)PetscFloorReal((c->hi[d] - c->lo[d]) / c->cs) + 1 : 1;
    c->ics  = 1.0 / c->cs;
    c->base = ncell;
    ncell += (PetscInt64)c->ext[0] * c->ext[1] * c->ext[2];
  }
  PetscCheck(ncell < PETSC_MAX_INT, PETSC_COMM_SELF, PETSC_ERR_SUP, "Local cell grids of %" PetscInt64_FMT " cells are too large", ncell);
  for (PetscInt p = 0; p < nt; p++) {
    const HClass *c = &cls[cell[p]];
    PetscInt      ix[3] = {0, 0, 0};
    for (PetscInt d = 0; d < dim; d++) ix[d] = CellIndex(X[(size_t)p * bs + d], c->lo[d], c->ics, c->ext[d]);
    cell[p] = (PetscInt)(c->base + ix[0] + c->ext[0] * (ix[1] + (PetscInt64)c->ext[1] * ix[2]));
  }
  std::vector<PetscInt> &off = sph->cell_off, &idx = sph->cell_idx;
  CellSort(nt, ncell, cell.data(), off, idx);

  /* Round-off margin of the cell ranges: positions and cell bounds carry errors of a few ulps of
     the largest coordinate, far below any cell. */
  const PetscReal tol = 64 * PETSC_MACHINE_EPSILON * (xabs + cls[0].cs);
  std::vector<PetscInt> &noff = sph->nbr_off, &nidx = sph->nbr_idx;
  const Packed           pk = PackCandidates(sph, nt, idx);
  const PetscReal        hk = 0.5 * kappa;
  PetscInt               bad = 0;
  noff.resize(n + 1);
  noff[0] = 0;
  for (PetscInt pass = 0; pass < 2; pass++) {
#pragma omp parallel reduction(+ : cand, bad)
    {
      std::vector<PetscInt> scratch;
#pragma omp for schedule(dynamic, 256)
      for (PetscInt i = 0; i < n; i++) {
        const PetscReal *xi = X + (size_t)i * bs, hi = H[i];
        const PetscBool  wi = (PetscBool)(sph->bparams[B[i]].kind == SPH_BODY_WALL);
        PetscInt         cnt = 0;
        for (PetscInt k = 0; k < nc; k++) {
          const HClass   *c = &cls[k];
          const PetscReal R = 0.5 * kappa * (H[i] + c->h) + skin + tol;
          PetscInt        c0[3] = {0, 0, 0}, c1[3] = {0, 0, 0};
          PetscBool       reach = (PetscBool)(c->n > 0);
          for (PetscInt d = 0; d < dim && reach; d++) {
            reach = (PetscBool)(xi[d] + R >= c->lo[d] && xi[d] - R <= c->hi[d]); /* the class's box is within reach */
            c0[d] = CellIndex(xi[d] - R, c->lo[d], c->ics, c->ext[d]);
            c1[d] = CellIndex(xi[d] + R, c->lo[d], c->ics, c->ext[d]);
          }
          if (!reach) continue;
          for (PetscInt cz = c0[2]; cz <= c1[2]; cz++) {
            const PetscReal dz  = dim == 3 ? LayerDistance(xi[2], c->lo[2], c->cs, cz, tol) : 0;
            const PetscReal rz2 = R * R - dz * dz;
            if (rz2 <= 0) continue;
            for (PetscInt cy = c0[1]; cy <= c1[1]; cy++) {
              const PetscReal dy  = LayerDistance(xi[1], c->lo[1], c->cs, cy, tol);
              const PetscReal rx2 = rz2 - dy * dy;
              if (rx2 <= 0) continue;
              /* the part of the row the sphere reaches: contiguous in the counting sort */
              const PetscReal rx  = PetscSqrtReal(rx2) + tol;
              const PetscInt  cx0 = CellIndex(xi[0] - rx, c->lo[0], c->ics, c->ext[0]), cx1 = CellIndex(xi[0] + rx, c->lo[0], c->ics, c->ext[0]);
              const PetscInt64 row = c->base + c->ext[0] * (cy + (PetscInt64)c->ext[1] * cz);
              const PetscInt   jb = off[row + cx0], je = off[row + cx1 + 1];
              if (!pass) cand += je - jb;
              cnt = ScanRun(pass, dim, i, xi, hi, wi, jb, je, cnt, scratch, pk, hk, skin);
            }
          }
        }
        bad += ScanEnd(pass, i, wi, cnt, scratch, noff, nidx);
      }
    }
    if (!pass) ListsAllocate(n, noff, nidx);
  }
  PetscCheck(!bad, PETSC_COMM_SELF, PETSC_ERR_PLIB, "neighbour lists: %" PetscInt_FMT " particles filled a list of another length than they counted", bad);
  *ncand = cand;
  PetscFunctionReturn(0);
}

/* The listed pairs inside the support r_ij < kappa h_ij (a pass over the lists, for the statistics). */
static PetscInt64 ListedInside(SPH sph)
{
  const PetscInt   dim = sph->dim, bs = sph->bs, n = sph->nown;
  const PetscReal *X = sph->X.data(), *H = sph->H.data(), kappa = sph->kernel.kappa;
  const PetscInt  *off = sph->nbr_off.data(), *nb = sph->nbr_idx.data();
  PetscInt64       inside = 0;

#pragma omp parallel for schedule(dynamic, 256) reduction(+ : inside)
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt k = off[i]; k < off[i + 1]; k++) {
      const PetscInt  j   = nb[k];
      const PetscReal rin = 0.5 * kappa * (H[i] + H[j]);
      PetscReal       r2  = 0;
      for (PetscInt d = 0; d < dim; d++) r2 += (X[(size_t)i * bs + d] - X[(size_t)j * bs + d]) * (X[(size_t)i * bs + d] - X[(size_t)j * bs + d]);
      inside += r2 < rin * rin;
    }
  return inside;
}

/* The wall sub-lists: for each owned particle, the wall particles of its list, in the list's order
   (CSR). The kick walks them apart from the main sum for the reaction on the walls (src/sph/rates.cpp),
   so that neither the main loop nor a second scan of the whole list pays for it. Empty without walls. */
static void WallNeighbours(SPH sph)
{
  const PetscInt  n = sph->nown, *off = sph->nbr_off.data(), *nb = sph->nbr_idx.data(), *B = sph->B.data();
  PetscBool       walls = PETSC_FALSE;
  for (PetscInt b = 0; b < sph->nbodies; b++) walls = (PetscBool)(walls || sph->bparams[b].kind == SPH_BODY_WALL);
  sph->nbr_woff.assign(walls ? (size_t)n + 1 : 0, 0);
  sph->nbr_widx.clear();
  if (!walls) return;
  PetscInt *wo = sph->nbr_woff.data();
#pragma omp parallel for schedule(static)
  for (PetscInt i = 0; i < n; i++) {
    PetscInt c = 0;
    for (PetscInt k = off[i]; k < off[i + 1]; k++) c += sph->bparams[B[nb[k]]].kind == SPH_BODY_WALL;
    wo[i + 1] = c;
  }
  for (PetscInt i = 0; i < n; i++) wo[i + 1] += wo[i];
  sph->nbr_widx.resize((size_t)wo[n]);
  PetscInt *wi = sph->nbr_widx.data();
#pragma omp parallel for schedule(static)
  for (PetscInt i = 0; i < n; i++) {
    PetscInt c = wo[i];
    for (PetscInt k = off[i]; k < off[i + 1]; k++)
      if (sph->bparams[B[nb[k]]].kind == SPH_BODY_WALL) wi[c++] = nb[k];
  }
}

/* The threads' shares of the owned particles for SPHThreadRange: contiguous ranges of about equal
   cost, in blocks of 8 particles. A particle's modelled work is its list's length plus a fixed cost
   (its own rates, the constitutive update), a wall's that fixed cost alone (the solid and fluid pair
   loops skip walls); a block's cost is its particles' work times the block's factor thr_rate, which
   the measured times of the pair loops correct (SPHThreadBalance_Private; 1 until measured). The
   model alone left the bar collapse's kick 1.6 times as long on one thread as on the other: its
   solids next to the walls also walk their wall neighbours for the reaction, and they are not
   spread evenly along the Morton order. */
static inline PetscInt64 ModelledWork(SPH sph, PetscInt i)
{
  return 8 + (sph->bparams[sph->B[i]].kind == SPH_BODY_WALL ? 0 : sph->nbr_off[i + 1] - sph->nbr_off[i]);
}

/* the cost of each block of 8 owned particles; thr_rate sized to the blocks (after a rebuild the
   blocks hold other particles, mostly the same ones in Morton order) */
static void BlockCosts(SPH sph, std::vector<double> &cost)
{
  const PetscInt n = sph->nown, nb = (n + 7) / 8;
  sph->thr_rate.resize((size_t)nb, 1.0);
  cost.assign((size_t)nb, 0.0);
  for (PetscInt i = 0; i < n; i++) cost[(size_t)i / 8] += (double)ModelledWork(sph, i);
  for (PetscInt b = 0; b < nb; b++) cost[(size_t)b] *= sph->thr_rate[(size_t)b];
}

static void ThreadSplitByCost(SPH sph, PetscInt nt)
{
  const PetscInt      n = sph->nown;
  std::vector<double> cost;
  BlockCosts(sph, cost);
  double total = 0;
  for (double c : cost) total += c;
  sph->thr_split.assign((size_t)nt + 1, n);
  sph->thr_split[0] = 0;
  double   acc = 0;
  PetscInt t   = 1;
  const size_t        pb = (size_t)SPHPairBlock(n);
  for (size_t b = 0; b < cost.size() && t < nt; b++) { /* boundaries at multiples of SPHPairBlock (of 8: no rate row shared by two threads' cache lines) */
    acc += cost[b];
    if (((b + 1) * 8) % pb && b + 1 < cost.size()) continue;
    while (t < nt && acc * nt >= total * t) sph->thr_split[t++] = PetscMin(n, (PetscInt)(b + 1) * 8);
  }
  sph->thr_time.assign((size_t)nt, 0.0);
  sph->thr_steps = 0;
}

/* Between steps, every 8 steps: each thread's measured time in the pair loops (src/sph/traverse.h)
   against its share's cost corrects the factors of the share's blocks (the time over the cost,
   relative to the mean), and where the slowest thread took over 3% longer than the mean the shares
   are split again. The results do not depend on it: per particle the work is the same whichever
   thread does it. */
PetscErrorCode SPHThreadBalance_Private(SPH sph)
{
  const PetscInt nt = omp_get_max_threads();

  PetscFunctionBegin;
  if (nt == 1 || sph->thr_split.size() != (size_t)nt + 1 || sph->thr_split[nt] != sph->nown || sph->thr_time.size() != (size_t)nt) PetscFunctionReturn(0);
  if (++sph->thr_steps < 8) PetscFunctionReturn(0);
  double tmax = 0, tsum = 0;
  for (PetscInt t = 0; t < nt; t++) {
    tmax = std::max(tmax, sph->thr_time[t]);
    tsum += sph->thr_time[t];
  }
  const double imbalance = tsum > 0 ? tmax * nt / tsum : 1.0;
  if (imbalance > 1.03) {
    std::vector<double> cost, f((size_t)nt, 1.0);
    BlockCosts(sph, cost);
    double fsum = 0;
    for (PetscInt t = 0; t < nt; t++) {
      double c = 0;
      for (PetscInt b = sph->thr_split[t] / 8; b < (sph->thr_split[t + 1] + 7) / 8; b++) c += cost[(size_t)b];
      f[t] = c > 0 && sph->thr_time[t] > 0 ? sph->thr_time[t] / c : 0.0;
      fsum += f[t];
    }
    for (PetscInt t = 0; t < nt; t++) {
      const double ft = f[t] > 0 ? f[t] * nt / fsum : 1.0;
      for (PetscInt b = sph->thr_split[t] / 8; b < (sph->thr_split[t + 1] + 7) / 8; b++) sph->thr_rate[(size_t)b] *= ft;
    }
    double rsum = 0; /* factors of mean 1: they stay bounded over a long run */
    for (double r : sph->thr_rate) rsum += r;
    if (rsum > 0)
      for (double &r : sph->thr_rate) r *= (double)sph->thr_rate.size() / rsum;
    ThreadSplitByCost(sph, nt);
    PetscCall(PetscInfo(sph, "thread balance: the slowest of %" PetscInt_FMT " threads took %.3f of the mean in the pair loops; shares re-split\n", nt, imbalance));
  } else {
    sph->thr_time.assign((size_t)nt, 0.0);
    sph->thr_steps = 0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SPHNeighboursBuild_Private(SPH sph)
{
  HClass     cls[SPH_NBR_MAX_CLASSES];
  PetscInt   nc;
  PetscInt64 cand = 0;
  PetscBool  info;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Neighbours, 0, 0, 0, 0));
  HClassesFind(sph, cls, &nc);
  if (nc == 1) PetscCall(BuildSingleGrid(sph, &cand));
  else PetscCall(BuildClasses(sph, cls, nc, &cand));
  sph->nbr_nclass     = nc;
  sph->nbr_candidates = cand;
  WallNeighbours(sph);
  ThreadSplitByCost(sph, omp_get_max_threads());
  PetscCall(PetscLogEventEnd(SPH_Neighbours, 0, 0, 0, 0));
  PetscCall(PetscInfoEnabled(SPH_CLASSID, &info));
  if (info) {
    const PetscInt64 inside = ListedInside(sph);
    PetscCall(PetscInfo(sph, "neighbour lists: %" PetscInt_FMT " class%s of h, %" PetscInt64_FMT " candidates, %" PetscInt64_FMT " listed, %" PetscInt64_FMT " inside the support: %.3f candidates per pair\n", nc, nc > 1 ? "es" : "", cand, (PetscInt64)sph->nbr_off[sph->nown], inside, inside ? (double)cand / (double)inside : 0.0));
  }
  PetscFunctionReturn(0);
}
