/*
   Bodies: particles created on a lattice from each body's shape (src/case/geometry.cpp).

   A block fills [lower, upper] with particles at lower + (i + 1/2) dp. A tank is the layers of wall
   particles just outside [lower, upper] (open at the top, the last coordinate, unless
   -<name>_open_top false), on the same lattice, so fluid and wall particles sit dp apart across the
   wall line. Any other shape fills the lattice over its bounds with the points inside it (a wall:
   the points within -<name>_layers spacings of its boundary), less what its cuts remove. Every
   lattice point has a global id independent of the number of ranks (the body's offset plus its
   lattice index); each rank creates a contiguous slice of the lattice and the Morton partition then
   distributes them. Solid bodies start from the geostatic stress of their own overburden.
*/
#include "../sph/sphimpl.h"
#include "../material/material.h"
#include <vector>

static inline void LatticePoint(const SPH sph, const SPHBody *b, PetscInt64 l, PetscReal x[3])
{
  const PetscInt64 i = l % b->nlat[0], j = (l / b->nlat[0]) % b->nlat[1], k = sph->dim == 3 ? l / ((PetscInt64)b->nlat[0] * b->nlat[1]) : 0;
  x[0] = b->origin[0] + (i + 0.5) * b->dp;
  x[1] = b->origin[1] + (j + 0.5) * b->dp;
  x[2] = sph->dim == 3 ? b->origin[2] + (k + 0.5) * b->dp : 0.0;
}

static inline PetscBool InTankWall(const SPH sph, const SPHBody *b, const PetscReal x[3])
{
  for (PetscInt d = 0; d < sph->dim; d++)
    if (x[d] < b->lower[d] || x[d] > b->upper[d]) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* Whether a cut removes point x of body b: inside a cutting shape, or inside (or within half of b's
   spacing of) a cutting body's region. */
static PetscBool CutAway(const SPH sph, const SPHBody *b, const PetscReal x[3])
{
  for (PetscInt c = 0; c < b->ncut; c++) {
    const PetscInt k = b->cut[c];
    if (k < 0) {
      if (SPHBodyRegionContains_Private(sph, &sph->shapes[-1 - k], x)) return PETSC_TRUE;
    } else if (SPHBodyRegionSignedDistance_Private(sph, &sph->bodies[k], x) < 0.5 * b->dp) return PETSC_TRUE;
  }
  return PETSC_FALSE;
}

/* The lattice indices l in [lo, hi) of this rank's slice of body b's lattice that hold particles, in
   increasing order: every point of a block, a tank's layers, the points inside any other shape
   (for a wall only those within layers*dp of its boundary), none that a cut removes. Along a row of
   a wall shape, a point at distance d > layers*dp from the boundary has no point of the shell within
   d - layers*dp of it (the distance is 1-Lipschitz), so the next points up to there are skipped
   without a query; a mesh's distance query is its most expensive one. */
static void BodyPoints(const SPH sph, const SPHBody *b, PetscInt64 lo, PetscInt64 hi, std::vector<PetscInt64> &out)
{
  const bool      shell = b->geom && b->kind == SPH_BODY_WALL;
  const PetscReal thick = b->layers * b->dp;
  std::vector<std::vector<PetscInt64>> part;
  const PetscInt64 n0 = b->nlat[0], rows0 = lo / n0, rows1 = (hi + n0 - 1) / n0;
  part.resize((size_t)PetscMax(0, rows1 - rows0));
#pragma omp parallel for schedule(dynamic, 4)
  for (PetscInt64 r = rows0; r < rows1; r++) {
    std::vector<PetscInt64> &o = part[(size_t)(r - rows0)];
    for (PetscInt64 l = PetscMax(lo, r * n0); l < PetscMin(hi, (r + 1) * n0); l++) {
      PetscReal x[3];
      LatticePoint(sph, b, l, x);
      if (b->shape == SPH_SHAPE_TANK && !b->geom) {
        if (!InTankWall(sph, b, x)) continue;
      } else if (b->geom) {
        const gsph::geom::Point p = {x[0], x[1], x[2]};
        if (shell) {
          const PetscReal d = b->geom->distance(p);
          if (d > thick) {
            l += (PetscInt64)PetscFloorReal((d - thick) * (1 - 1e-9) / b->dp);
            continue;
          }
        }
        if (!b->geom->contains(p)) continue;
      }
      if (b->ncut && CutAway(sph, b, x)) continue;
      o.push_back(l);
    }
  }
  for (const auto &o : part) out.insert(out.end(), o.begin(), o.end());
}

/* The first bending mode of an Euler-Bernoulli cantilever clamped at s = 0, free at s = L, scaled to 1
   at the tip (Gray, Monaghan & Swift 2001 start their plate with it; REFERENCES.md 5):
     f(s) = [M (cos ks - cosh ks) - N (sin ks - sinh ks)] / Q,  kL = 1.875104,
     M = sin kL + sinh kL,  N = cos kL + cosh kL,  Q = 2 (cos kL sinh kL - sin kL cosh kL),
   and 0 on the clamped side (s < 0). */
static PetscReal CantileverMode(PetscReal s, PetscReal L)
{
  if (s <= 0) return 0.0;
  const PetscReal kL = 1.875104, k = kL / L, ks = k * s;
  const PetscReal M = PetscSinReal(kL) + PetscSinhReal(kL), N = PetscCosReal(kL) + PetscCoshReal(kL), Q = 2.0 * (PetscCosReal(kL) * PetscSinhReal(kL) - PetscSinReal(kL) * PetscCoshReal(kL));
  return (M * (PetscCosReal(ks) - PetscCoshReal(ks)) - N * (PetscSinReal(ks) - PetscSinhReal(ks))) / Q;
}

/* The depth of point x of a solid body below its surface along gravity (up = -ghat): the distance
   to the first point above x outside the body's region (cuts included), found by stepping up by
   half a spacing and bisecting. */
static PetscReal Overburden(const SPH sph, const SPHBody *b, const PetscReal x[3], const PetscReal up[3])
{
  auto inside = [&](PetscReal t) {
    PetscReal y[3] = {x[0] + t * up[0], x[1] + t * up[1], x[2] + t * up[2]};
    if (!SPHBodyRegionContains_Private(sph, b, y)) return false;
    return !(b->ncut && CutAway(sph, b, y));
  };
  const PetscReal step = 0.5 * b->dp;
  PetscReal       t0 = 0, t1 = step;
  while (inside(t1) && t1 < 1e6 * b->dp) {
    t0 = t1;
    t1 += step;
  }
  for (int it = 0; it < 40; it++) {
    const PetscReal tm = 0.5 * (t0 + t1);
    if (inside(tm)) t0 = tm;
    else t1 = tm;
  }
  return 0.5 * (t0 + t1);
}

PetscErrorCode SPHCreateBodies_Private(SPH sph)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt rank, size;
  PetscInt    nlocal = 0;
  PetscInt64  idoff  = 0;
  std::vector<PetscInt64> pts[SPH_MAX_BODIES];

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  /* This rank's particles of each body: a contiguous slice of the body's lattice. */
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    SPHBody *bd = &sph->bodies[b];
    PetscCall(SPHBodyLattice_Private(sph, bd));
    const PetscInt64 T = (PetscInt64)bd->nlat[0] * bd->nlat[1] * bd->nlat[2];
    BodyPoints(sph, bd, T * rank / size, T * (rank + 1) / size, pts[b]);
    nlocal += (PetscInt)pts[b].size();
  }
  PetscCall(DMSwarmSetLocalSizes(sph->sw, nlocal, 16));
  {
    PetscReal *state, *mass, *h;
    PetscInt64 *id;
    PetscInt   *body, p = 0;
    const PetscInt dim = sph->dim, bs = sph->bs;
    PetscReal   gnorm = 0, ghat[3] = {0, 0, 0}, up[3] = {0, 0, 0};

    for (PetscInt d = 0; d < dim; d++) gnorm += sph->gravity[d] * sph->gravity[d];
    gnorm = PetscSqrtReal(gnorm);
    if (gnorm > 0)
      for (PetscInt d = 0; d < dim; d++) {
        ghat[d] = sph->gravity[d] / gnorm;
        up[d]   = -ghat[d];
      }
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    for (PetscInt b = 0; b < sph->nbodies; b++) {
      const SPHBody *bd  = &sph->bodies[b];
      PetscReal      vol = PetscPowRealInt(bd->dp, dim), top = PETSC_MIN_REAL;
      /* the free surface of a hydrostatic block: its highest corner against gravity */
      for (PetscInt c = 0; c < (1 << dim); c++) {
        PetscReal s = 0;
        for (PetscInt d = 0; d < dim; d++) s -= ghat[d] * ((c >> d) & 1 ? bd->upper[d] : bd->lower[d]);
        top = PetscMax(top, s);
      }
      /* a solid's overburden: above a plain block the distance to its top, else the depth below
         its own surface along gravity (a slope, an embankment, a cut block) */
      const PetscBool local = (PetscBool)(bd->shape != SPH_SHAPE_BLOCK || bd->ncut > 0);
      for (const PetscInt64 l : pts[b]) {
        PetscReal x[3], rho = bd->p.rho0;
        LatticePoint(sph, bd, l, x);
        if (bd->kind == SPH_BODY_FLUID && bd->hydrostatic && gnorm > 0) {
          PetscReal s = 0;
          for (PetscInt d = 0; d < dim; d++) s -= ghat[d] * x[d];
          rho = SPHTaitDensity(&bd->p, bd->p.rho0 * gnorm * (top - s));
        }
        PetscReal *u = state + p * bs;
        for (PetscInt k = 0; k < bs; k++) u[k] = 0.0;
        if (bd->kind == SPH_BODY_SOLID && bd->hydrostatic && gnorm > 0) {
          /* geostatic stress: sigma_v = -rho0 g depth along gravity, sigma_h = K0 sigma_v (-<body>_k0) */
          PetscReal s = 0;
          for (PetscInt d = 0; d < dim; d++) s -= ghat[d] * x[d];
          PetscReal *sig = u + SPH_SOFF(dim);
          if (!local && ghat[dim - 1] < 0) {
            /* a plain block under gravity with a downward last component (vertical, or tilted: an
               infinite slope drawn level, periodic along it): the exact equilibrium of a layer below
               the block's top, z = the depth along the last axis, sigma_(d,last) = rho0 g_d z and
               sigma_hh = K0 sigma_last,last (for vertical gravity the shear is 0) */
            const PetscReal z = bd->upper[dim - 1] - x[dim - 1], svv = bd->p.rho0 * sph->gravity[dim - 1] * z;
            for (PetscInt a = 0; a < 3; a++) sig[a] = bd->k0 * svv;
            sig[dim - 1] = svv;
            if (dim == 2) sig[3] = bd->p.rho0 * sph->gravity[0] * z; /* xy */
            else {
              sig[5] = bd->p.rho0 * sph->gravity[0] * z; /* xz */
              sig[4] = bd->p.rho0 * sph->gravity[1] * z; /* yz */
            }
          } else {
            /* a shaped or cut body (or gravity without a downward last component): sigma_v = -rho0 |g| times the overburden along gravity */
            const PetscReal depth = local ? Overburden(sph, bd, x, up) : top - s;
            const PetscReal sv    = -bd->p.rho0 * gnorm * depth;
            for (PetscInt a = 0; a < 3; a++) sig[a] = bd->k0 * sv;
            if (PetscAbsReal(ghat[dim - 1]) > 0.999) sig[dim - 1] = sv; /* vertical = last axis */
          }
        }
        if (bd->kind == SPH_BODY_SOLID) SPHMaterialInitialState_Private(&bd->p, u + SPH_SOFF(dim), u + SPH_HOFF(dim));
        for (PetscInt d = 0; d < dim; d++) {
          u[d]       = x[d];
          u[dim + d] = bd->velocity[d];
        }
        if (bd->kind == SPH_BODY_SOLID && bd->mode_velocity != 0) u[dim + bd->mode_dir] += bd->mode_velocity * CantileverMode(x[0] - bd->mode_root, bd->mode_length);
        u[2 * dim] = rho;
        mass[p]    = rho * vol;
        h[p]       = bd->hfac * bd->dp;
        id[p]      = idoff + l;
        body[p]    = (PetscInt)b;
        p++;
      }
      idoff += (PetscInt64)bd->nlat[0] * bd->nlat[1] * bd->nlat[2];
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  }
  sph->next_id = idoff;
  {
    PetscInt ng, nb[SPH_MAX_BODIES], gnb[SPH_MAX_BODIES];
    PetscCall(SPHGetNumberOfParticles(sph, NULL, &ng));
    PetscCheck(ng > 0, comm, PETSC_ERR_ARG_WRONG, "the bodies (-sph_bodies) create no particles");
    for (PetscInt b = 0; b < sph->nbodies; b++) nb[b] = (PetscInt)pts[b].size();
    PetscCall(MPIU_Allreduce(nb, gnb, (PetscMPIInt)sph->nbodies, MPIU_INT, MPI_SUM, comm));
    for (PetscInt b = 0; b < sph->nbodies; b++)
      PetscCheck(gnb[b] > 0, comm, PETSC_ERR_ARG_WRONG, "body %s has no particles: its shape holds no point of its lattice of spacing %g (or its cuts remove them all)", sph->bodies[b].name, (double)sph->bodies[b].dp);
  }
  PetscCall(SPHCheckOverlaps_Private(sph));
  PetscFunctionReturn(0);
}
