/*
   Dynamic refinement by particle splitting (Reyes Lopez, Roose & Recarey Morfa 2013, Comput. Mech.
   51:731; the seed's slides 13-19; REFERENCES.md section 8).

   Between steps (SPHPrepareStep, after the halo and the Verlet lists are valid for the current
   state, every -sph_refine_interval steps) each owned particle of a body with a criterion
   (-<body>_refine) is tested:
     strain             eps_xx^2 + eps_yy^2 + eps_zz^2 > -<body>_refine_threshold   (the seed's criterion)
     plastic_strain     equivalent plastic strain > threshold
     velocity_gradient  |grad v| (Frobenius, the SPH gradient sum_j V_j (v_j - v_i) (x) grad_i W_ij) > threshold [1/s]
     region             inside -<body>_refine_box or the cutting shape -<body>_refine_shape
   (a box or a shape given with another criterion restricts it to the region), while its level is
   below -<body>_refine_max_level and its daughters' spacing would not fall below
   -<body>_refine_min_spacing. A particle p that fires is replaced by the M daughters of the pattern
   (-sph_refine_pattern, include/gsphrefine.h):
     x_d = x_p + eps d_ref o_d,  h_d = alpha h_p,  m_d = lambda_d m_p,  v_d = v_p,  u_d = u_p,
   with d_ref the spacing of p's level (dp, then the pattern's daughter spacing per level: dp/2^L
   for the lattice pattern), and density, stress, strain and the material's history variables from
   the Shepard-normalised (corrected) SPH interpolation over the mother and its Verlet neighbours of
   the same body at x_d,
     f(x_d) = sum_j V_j f_j W(x_d - x_j, h_j) / sum_j V_j W(x_d - x_j, h_j),   V_j = m_j / rho_j.
   The weights are non-negative, so an interpolated stress is a convex combination of admissible
   stresses: inside every convex yield surface. Velocity and displacement are the mother's (the
   daughters move with it; linear momentum is exact).

   Conservation (lattice patterns, lambda = 1/2^dim): the daughters' masses are exact binary
   fractions, so mass and linear momentum sum to the mother's exactly; the centre of mass and the
   angular momentum about any point are kept to round-off (the offsets are symmetric and every
   daughter has the mother's velocity); kinetic and potential energy likewise. What changes is what
   the kernel sums see: the density, stress and strain fields, interpolated.

   Ids: the daughters of one check are numbered after the largest id so far in the order of their
   mothers' ids over all ranks (an all-gather of the mothers' ids), daughter d of the k-th mother
   getting next_id + M k + d: the same ids on any number of ranks. A split changes the local
   particle counts: SPHPrepareStep rebuilds (migration, TS reset, halo, lists) right after.
*/
#include "../sph/sphimpl.h"
#include "../sph/traverse.h"
#include "../material/models.h"
#include <algorithm>
#include <cstring>

const char *const SPHRefineCriteria[] = {"none", "strain", "plastic_strain", "velocity_gradient", "region", "SPHRefineCriterion", "SPH_REFINE_", NULL};

PetscErrorCode SPHRefineSetFromOptions_Private(SPH sph, PetscOptionItems *PetscOptionsObject)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscBool   set;
  PetscInt    nnames;
  const char *const *names;
  char        list[256] = "";

  PetscFunctionBegin;
  PetscCall(SPHRefinePatternGetNames(sph->dim, &nnames, &names));
  for (PetscInt k = 0; k < nnames; k++) {
    PetscCall(PetscStrlcat(list, k ? ", " : "", sizeof(list)));
    PetscCall(PetscStrlcat(list, names[k], sizeof(list)));
  }
  {
    char help[384];
    PetscCall(PetscSNPrintf(help, sizeof(help), "Dynamic refinement: how a particle splits (%" PetscInt_FMT "D: %s)", sph->dim, list));
    PetscCall(PetscOptionsString("-sph_refine_pattern", help, "SPHRefinePatternRegister", sph->refine_pattern_name, sph->refine_pattern_name, sizeof(sph->refine_pattern_name), NULL));
  }
  PetscCall(SPHRefinePatternGet(sph->refine_pattern_name, sph->dim, &sph->refine_pattern));
  PetscCheck(sph->refine_pattern, comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "-sph_refine_pattern %s: not a refinement pattern in %" PetscInt_FMT "D (%s)", sph->refine_pattern_name, sph->dim, list);
  /* unset (-1): the kernel's default from the error and stability maps, for the refined bodies' h
     factor, once the bodies are read (SPHRefineResolveDefaults_Private) */
  sph->refine_eps = sph->refine_alpha = -1;
  PetscCall(PetscOptionsReal("-sph_refine_epsilon", "Dynamic refinement: neighbouring daughters are epsilon d_ref apart (d_ref the mother's spacing) [-], in (0, 1) (default: the kernel's, the least kernel-gradient error of the stable splits, doc/validation.md 11)", "SPHRefineDefaultParameters", sph->refine_eps, &sph->refine_eps, &set));
  PetscCheck(!set || (sph->refine_eps > 0 && sph->refine_eps < 1), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_refine_epsilon %g is outside (0, 1)", (double)sph->refine_eps);
  PetscCall(PetscOptionsReal("-sph_refine_alpha", "Dynamic refinement: a daughter's smoothing length over its mother's h_d/h [-], in (0, 1) (default: the kernel's, as -sph_refine_epsilon)", "SPHRefineDefaultParameters", sph->refine_alpha, &sph->refine_alpha, &set));
  PetscCheck(!set || (sph->refine_alpha > 0 && sph->refine_alpha < 1), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_refine_alpha %g is outside (0, 1)", (double)sph->refine_alpha);
  PetscCall(PetscOptionsInt("-sph_refine_interval", "Dynamic refinement: steps between checks of the criteria", "None", sph->refine_interval, &sph->refine_interval, NULL));
  PetscCheck(sph->refine_interval >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_refine_interval %" PetscInt_FMT " must be >= 1", sph->refine_interval);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineBodySetFromOptions_Private(SPH sph, SPHBody *b)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  SPHBodyRefine *r    = &b->refine;
  PetscInt       crit = SPH_REFINE_NONE, n;
  PetscBool      set;
  char           shape[64] = "";

  PetscFunctionBegin;
  std::memset(r, 0, sizeof(*r));
  r->max_level = 1;
  r->shape     = -1;
  if (b->kind == SPH_BODY_WALL) PetscFunctionReturn(0);
  PetscOptionsBegin(comm, b->prefix, "Body: dynamic refinement", "SPH");
  PetscCall(PetscOptionsEList("-refine", "Split this body's particles where: none, strain (eps_xx^2 + eps_yy^2 + eps_zz^2 > threshold, solids), plastic_strain (equivalent plastic strain > threshold, soils), velocity_gradient (|grad v| > threshold [1/s]) or region (inside -refine_box or -refine_shape)", "None", SPHRefineCriteria, 5, SPHRefineCriteria[crit], &crit, NULL));
  if (crit != SPH_REFINE_NONE) {
    r->threshold = -1;
    if (crit != SPH_REFINE_REGION) {
      PetscCall(PetscOptionsReal("-refine_threshold", "Value of the criterion above which a particle splits: strain and plastic strain [-], velocity gradient [1/s] (required)", "None", r->threshold, &r->threshold, &set));
      PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: -%srefine %s needs -%srefine_threshold", b->name, b->prefix, SPHRefineCriteria[crit], b->prefix);
      PetscCheck(r->threshold >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%srefine_threshold %g must be >= 0", b->name, b->prefix, (double)r->threshold);
    }
    PetscCall(PetscOptionsInt("-refine_max_level", "Largest refinement level: a particle split this many times is not split again", "None", r->max_level, &r->max_level, NULL));
    PetscCheck(r->max_level >= 0 && r->max_level <= 16, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%srefine_max_level %" PetscInt_FMT " is outside [0, 16]", b->name, b->prefix, r->max_level);
    PetscCall(PetscOptionsReal("-refine_min_spacing", "Smallest particle spacing refinement may make [m] (0: only -refine_max_level limits it)", "None", r->min_spacing, &r->min_spacing, NULL));
    PetscCheck(r->min_spacing >= 0 && r->min_spacing <= b->dp, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%srefine_min_spacing %g m is outside [0, dp = %g m]", b->name, b->prefix, (double)r->min_spacing, (double)b->dp);
    PetscReal box[6] = {0, 0, 0, 0, 0, 0};
    n = 2 * sph->dim;
    PetscCall(PetscOptionsRealArray("-refine_box", "Region of refinement: the box lower,upper corners (2*dim values) [m]", "None", box, &n, &r->box_set));
    if (r->box_set) {
      PetscCheck(n == 2 * sph->dim, comm, PETSC_ERR_ARG_SIZ, "body %s: -%srefine_box has %" PetscInt_FMT " values, it takes %" PetscInt_FMT " (lower then upper corner)", b->name, b->prefix, n, 2 * sph->dim);
      for (PetscInt d = 0; d < sph->dim; d++) {
        r->box_lo[d] = box[d];
        r->box_hi[d] = box[sph->dim + d];
        PetscCheck(r->box_lo[d] < r->box_hi[d], comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%srefine_box: the lower corner's %c = %g is not below the upper's %g", b->name, b->prefix, "xyz"[d], (double)r->box_lo[d], (double)r->box_hi[d]);
      }
    }
    PetscCall(PetscOptionsString("-refine_shape", "Region of refinement: a cutting shape of -sph_shapes", "None", shape, shape, sizeof(shape), &set));
    if (set) {
      for (PetscInt k = 0; k < sph->nshapes; k++)
        if (!strcmp(sph->shapes[k].name, shape)) r->shape = k;
      PetscCheck(r->shape >= 0, comm, PETSC_ERR_ARG_WRONG, "body %s: -%srefine_shape %s is not a shape of -sph_shapes", b->name, b->prefix, shape);
    }
    PetscCall(PetscOptionsReal("-refine_coarsen_speed", "Coarsening: a family of level-1 daughters whose every member is slower than this (and within 0.75 dp of their centroid) merges back into its mother; particles slower than twice this do not split [m/s] (0: off)", "None", r->coarsen_speed, &r->coarsen_speed, NULL));
    PetscCheck(r->coarsen_speed >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%srefine_coarsen_speed %g m/s must be >= 0", b->name, b->prefix, (double)r->coarsen_speed);
    PetscCheck(crit != SPH_REFINE_REGION || r->box_set || r->shape >= 0, comm, PETSC_ERR_ARG_WRONG, "body %s: -%srefine region needs -%srefine_box or -%srefine_shape", b->name, b->prefix, b->prefix, b->prefix);
    PetscCheck(b->kind == SPH_BODY_SOLID || (crit != SPH_REFINE_STRAIN && crit != SPH_REFINE_PLASTIC), comm, PETSC_ERR_ARG_INCOMP, "body %s: -%srefine %s is for solids (a fluid has no strain)", b->name, b->prefix, SPHRefineCriteria[crit]);
  }
  PetscOptionsEnd();
  r->criterion = crit;
  PetscFunctionReturn(0);
}

/* Unset -sph_refine_epsilon and -sph_refine_alpha: GSPH's defaults for the kernel, the dimension
   and the h factor of the first refined body (SPHRefineDefaultParameters: a table for h factors
   1.0, 1.2 and 1.3, the map otherwise). A case without refinement keeps (0.5, 0.5), unused. */
PetscErrorCode SPHRefineResolveDefaults_Private(SPH sph)
{
  PetscReal e = 0.5, a = 0.5;

  PetscFunctionBegin;
  for (PetscInt b = 0; b < sph->nbodies; b++)
    if (sph->bodies[b].refine.criterion != SPH_REFINE_NONE) {
      PetscCall(SPHRefineDefaultParameters(sph->kernel_type, sph->dim, sph->bodies[b].hfac, &e, &a));
      break;
    }
  if (sph->refine_eps < 0) sph->refine_eps = e;
  if (sph->refine_alpha < 0) sph->refine_alpha = a;
  PetscFunctionReturn(0);
}

/* The lattice's particles: level 0, no mother (every local particle from first on). */
PetscErrorCode SPHRefineInitFields_Private(SPH sph, PetscInt first)
{
  PetscInt    n;
  PetscInt   *level;
  PetscInt64 *mother;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  for (PetscInt p = first; p < n; p++) {
    level[p]  = 0;
    mother[p] = -1;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscFunctionReturn(0);
}

/* The smoothing length of a body's particle of the given level: h_factor dp alpha^level, formed by
   the same products as the splits form it (so that a checkpoint can check it exactly). */
PetscReal SPHRefineLevelH_Private(SPH sph, const SPHBody *b, PetscInt level)
{
  PetscReal h = b->hfac * b->dp;
  for (PetscInt l = 0; l < level; l++) h *= sph->refine_alpha;
  return h;
}

/* The spacing d_ref of a body's particle of the given level. */
static PetscReal LevelSpacing(SPH sph, const SPHBody *b, PetscInt level)
{
  PetscReal d = b->dp;
  for (PetscInt l = 0; l < level; l++) d = SPHRefinePatternDaughterSpacing(sph->refine_pattern, d);
  return d;
}

/* The spacing of a body's particle of smoothing length h: its level from h = h_factor dp alpha^L,
   then d_L (for diagnostics that compare distances with the spacing; ghosts carry h, not the level). */
PetscReal SPHRefineParticleSpacing_Private(SPH sph, const SPHBody *b, PetscReal h)
{
  if (!sph->refine) return b->dp;
  const PetscReal L = PetscLogReal(b->hfac * b->dp / h) / PetscLogReal(1.0 / sph->refine_alpha);
  return LevelSpacing(sph, b, PetscMax(0, (PetscInt)PetscFloorReal(L + 0.5)));
}

namespace {
/* |grad v| of the owned moving particles: the plain SPH gradient sum_j V_j (v_j - v_i) (x) grad_i W_ij
   over the moving neighbours. */
template <int DIM>
struct VelocityGradientPass {
  static constexpr bool      kF = true, kStop = false;
  static constexpr PetscReal kMax0 = 0;
  const PetscReal     *X, *M;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscReal           *Gv;
  PetscInt             bs;

  struct Local {
    const PetscReal *vi;
    PetscReal        L[3][3];
  };
  bool wantsW() const { return false; }
  bool done(const Local &) const { return false; }
  bool accept(PetscInt, PetscInt j) const { return bp[B[j]].kind != SPH_BODY_WALL; }
  bool begin(PetscInt i, Local &L)
  {
    Gv[i] = 0;
    if (bp[B[i]].kind == SPH_BODY_WALL) return false;
    L.vi = X + (size_t)i * bs + DIM;
    for (PetscInt a = 0; a < 3; a++)
      for (PetscInt b = 0; b < 3; b++) L.L[a][b] = 0;
    return true;
  }
  void pair(PetscInt, const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal VF = M[p.j] / p.rec[2 * DIM] * p.F;
    for (PetscInt a = 0; a < DIM; a++)
      for (PetscInt b = 0; b < DIM; b++) L.L[a][b] += VF * (p.rec[DIM + a] - L.vi[a]) * p.r[b];
  }
  PetscReal finish(PetscInt i, Local &L) const
  {
    PetscReal s = 0;
    for (PetscInt a = 0; a < DIM; a++)
      for (PetscInt b = 0; b < DIM; b++) s += L.L[a][b] * L.L[a][b];
    Gv[i] = PetscSqrtReal(s);
    return 0;
  }
};
} // namespace

/* Does owned particle p (its state xp, level lev) fire its body's criterion? */
static PetscBool Fires(SPH sph, PetscInt p, const PetscReal *xp, PetscInt lev)
{
  const SPHBody       *b = &sph->bodies[sph->B[p]];
  const SPHBodyRefine *r = &b->refine;
  const PetscInt       dim = sph->dim;

  if (r->criterion == SPH_REFINE_NONE || lev >= r->max_level) return PETSC_FALSE;
  if (r->coarsen_speed > 0) { /* slower than twice the coarsening speed: no split (a margin, so that a merged particle does not split again at once) */
    PetscReal v2 = 0;
    for (PetscInt d = 0; d < dim; d++) v2 += xp[dim + d] * xp[dim + d];
    if (v2 < 4 * r->coarsen_speed * r->coarsen_speed) return PETSC_FALSE;
  }
  if (r->min_spacing > 0 && SPHRefinePatternDaughterSpacing(sph->refine_pattern, LevelSpacing(sph, b, lev)) < r->min_spacing * (1 - 1e-12)) return PETSC_FALSE;
  if (r->box_set)
    for (PetscInt d = 0; d < dim; d++)
      if (xp[d] < r->box_lo[d] || xp[d] > r->box_hi[d]) return PETSC_FALSE;
  if (r->shape >= 0) {
    const PetscReal x3[3] = {xp[0], xp[1], dim == 3 ? xp[2] : 0.0};
    if (!SPHBodyRegionContains_Private(sph, &sph->shapes[r->shape], x3)) return PETSC_FALSE;
  }
  switch (r->criterion) {
  case SPH_REFINE_STRAIN: {
    const PetscReal *e = xp + SPH_EOFF(dim);
    return (PetscBool)(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] > r->threshold);
  }
  case SPH_REFINE_PLASTIC: { /* the offset the material layout set (sph->bparams; the body's own copy predates it) */
    const PetscInt ep = sph->bparams[sph->B[p]].ep;
    return (PetscBool)(ep >= 0 && xp[ep] > r->threshold);
  }
  case SPH_REFINE_VELOCITY_GRADIENT: return (PetscBool)(sph->Gv[p] > r->threshold);
  default: return PETSC_TRUE; /* region */
  }
}

/* Replace particles: the owned particles remove[] out (SPHRemoveParticles' compaction), n new ones
   appended with the given state blocks, masses, h, ids, bodies, levels and mothers (owned here). */
static PetscErrorCode ReplaceParticles(SPH sph, const std::vector<PetscInt> &remove, size_t n, const PetscReal *st, const PetscReal *m, const PetscReal *hh, const PetscInt64 *ids, const PetscInt *bodies, const PetscInt *levels, const PetscInt64 *mothers)
{
  const PetscInt bs = sph->bs;
  PetscInt       nkeep;
  PetscMPIInt    rank;
  PetscReal     *state, *mass, *h;
  PetscInt      *body, *owner, *level;
  PetscInt64    *id, *mother;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sph), &rank));
  PetscCall(SPHRemoveParticles(sph, (PetscInt)remove.size(), remove.data()));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &nkeep));
  PetscCall(DMSwarmSetLocalSizes(sph->sw, nkeep + (PetscInt)n, -1));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  PetscCall(DMSwarmGetField(sph->sw, DMSwarmField_rank, NULL, NULL, (void **)&owner));
  for (size_t q = 0; q < n; q++) {
    const size_t p = (size_t)nkeep + q;
    std::copy(st + q * bs, st + (q + 1) * bs, state + p * bs);
    mass[p]   = m[q];
    h[p]      = hh[q];
    id[p]     = ids[q];
    body[p]   = bodies[q];
    level[p]  = levels[q];
    mother[p] = mothers[q];
    owner[p]  = rank;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, DMSwarmField_rank, NULL, NULL, (void **)&owner));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  sph->rebuild  = PETSC_TRUE;
  sph->prepared = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* Split the owned particles mothers[] (collective; the halo and the lists valid for the current
   state); *nsplit the number split over all ranks. */
static PetscErrorCode Split(SPH sph, const std::vector<PetscInt> &mothers, PetscInt64 *nsplit)
{
  MPI_Comm                comm = PetscObjectComm((PetscObject)sph);
  const PetscInt          dim = sph->dim, bs = sph->bs;
  const SPHRefinePattern *pat = sph->refine_pattern;
  const PetscInt          M   = pat->M;
  PetscInt               *level;
  PetscInt64             *id;
  PetscMPIInt             size, rank;

  PetscFunctionBegin;
  *nsplit = 0;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  /* the mothers' ids over all ranks, sorted: the numbering of the daughters */
  PetscMPIInt              nm = (PetscMPIInt)mothers.size();
  std::vector<PetscMPIInt> counts(size), displ(size + 1, 0);
  PetscCallMPI(MPI_Allgather(&nm, 1, MPI_INT, counts.data(), 1, MPI_INT, comm));
  for (PetscMPIInt r = 0; r < size; r++) displ[r + 1] = displ[r] + counts[r];
  const PetscInt64 total = displ[size];
  if (!total) PetscFunctionReturn(0);
  std::vector<PetscInt64> mine(nm), all(total);
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  for (PetscMPIInt k = 0; k < nm; k++) mine[k] = id[mothers[k]];
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCallMPI(MPI_Allgatherv(mine.data(), nm, MPIU_INT64, all.data(), counts.data(), displ.data(), MPIU_INT64, comm));
  std::sort(all.begin(), all.end());
  const auto order = [&](PetscInt64 i) { return (PetscInt64)(std::lower_bound(all.begin(), all.end(), i) - all.begin()); };

  /* the daughters: state, mass, h, id, body, level, mother */
  const size_t            nd = (size_t)nm * M;
  std::vector<PetscReal>  dst(nd * bs), dmass(nd), dh(nd);
  std::vector<PetscInt64> did(nd), dmother(nd);
  std::vector<PetscInt>   dbody(nd), dlevel(nd);
  {
    PetscReal *mass;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    const PetscReal *X = sph->X.data(), *H = sph->H.data(), *Mj = sph->M.data();
    const PetscInt  *B = sph->B.data(), *off = sph->nbr_off.data(), *nb = sph->nbr_idx.data();
    /* interpolated: the density and, for solids, stress, strain and the history variables */
    std::vector<std::pair<PetscInt, PetscInt>> ranges = {{2 * dim, 2 * dim + 1}};
    if (sph->has_solid) {
      ranges.push_back({SPH_SOFF(dim), SPH_UOFF(dim)});
      ranges.push_back({SPH_HOFF(dim), bs});
    }
#pragma omp parallel for schedule(dynamic, 16)
    for (PetscMPIInt k = 0; k < nm; k++) {
      const PetscInt   i  = mothers[k];
      const PetscReal *xi = X + (size_t)i * bs;
      const PetscReal  dref = LevelSpacing(sph, &sph->bodies[B[i]], level[i]);
      const PetscInt64 base = sph->next_id + M * order(id[i]);
      std::vector<PetscReal> acc(bs);
      for (PetscInt d = 0; d < M; d++) {
        const size_t q = (size_t)k * M + d;
        PetscReal   *u = dst.data() + q * bs;
        std::copy(xi, xi + bs, u);
        for (PetscInt c = 0; c < dim; c++) u[c] = xi[c] + sph->refine_eps * dref * pat->offset[d][c];
        /* Shepard interpolation at x_d over the mother and its neighbours of the same body */
        PetscReal wsum = 0;
        std::fill(acc.begin(), acc.end(), 0.0);
        for (PetscInt kk = off[i] - 1; kk < off[i + 1]; kk++) {
          const PetscInt j = kk < off[i] ? i : nb[kk];
          if (B[j] != B[i]) continue;
          const PetscReal *xj = X + (size_t)j * bs;
          PetscReal        r2 = 0;
          for (PetscInt c = 0; c < dim; c++) r2 += (u[c] - xj[c]) * (u[c] - xj[c]);
          const PetscReal w = Mj[j] / xj[2 * dim] * SPHKernelW(&sph->kernel, PetscSqrtReal(r2), H[j]);
          if (w <= 0) continue;
          wsum += w;
          for (const auto &rg : ranges)
            for (PetscInt c = rg.first; c < rg.second; c++) acc[c] += w * xj[c];
        }
        if (wsum > 0)
          for (const auto &rg : ranges)
            for (PetscInt c = rg.first; c < rg.second; c++) u[c] = acc[c] / wsum;
        SPHPeriodicWrap_Private(sph, u);
        dmass[q]   = mass[i] * pat->lambda[d];
        dh[q]      = H[i] * sph->refine_alpha;
        did[q]     = base + d;
        dbody[q]   = B[i];
        dlevel[q]  = level[i] + 1;
        dmother[q] = id[i];
      }
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  }
  /* a probe on a split particle follows its first daughter (the same displacement) */
  if (sph->probe_set && std::binary_search(all.begin(), all.end(), sph->probe_id)) sph->probe_id = sph->next_id + M * order(sph->probe_id);

  /* the mothers out, the daughters in at the end */
  PetscCall(ReplaceParticles(sph, mothers, nd, dst.data(), dmass.data(), dh.data(), did.data(), dbody.data(), dlevel.data(), dmother.data()));
  sph->next_id += M * total;
  sph->refine_splits += total;
  sph->refine_events++;
  *nsplit = total;
  PetscCall(PetscInfo(sph, "step %" PetscInt_FMT ": split %" PetscInt64_FMT " particles into %" PetscInt_FMT " each\n", sph->step, total, M));
  PetscFunctionReturn(0);
}

/* Coarsening (-<body>_refine_coarsen_speed v_c): a family of level-1 daughters (the M particles with
   one mother) merges back into the mother when every member is slower than v_c and within 0.75 dp
   of the family's centroid (a family the flow has pulled apart stays refined); particles slower than
   2 v_c do not split (the margin keeps a merged particle from splitting again at once). The
   candidates of every rank are all-gathered, so each rank sees the same complete families; a
   family is moved to the rank of its member with the smallest id (one DMSwarm migrate) and merged
   there, its members summed in the order of their ids (the same bits on any rank count):
     m = sum m_d (exact), x = sum m_d x_d / m (the centre of mass), v = sum m_d v_d / m (momentum),
     rho = m / sum (m_d / rho_d) (the volumes add), stress, strain, displacement and history by
     mass-weighted average, h = h_factor dp, id the mother's again, level 0, mother -1.
   Deeper levels (max level > 1) are not merged: the merged particle's own mother is not kept. */
static PetscErrorCode Coarsen(SPH sph, PetscInt64 *nmerged)
{
  MPI_Comm                comm = PetscObjectComm((PetscObject)sph);
  const PetscInt          dim = sph->dim, bs = sph->bs, M = sph->refine_pattern->M;
  PetscMPIInt             size, rank;
  PetscInt                n;
  PetscReal              *state;
  PetscInt               *level, *body, *owner;
  PetscInt64             *id, *mother;
  struct Cand {
    PetscInt64 mother, id, rank, body;
  };
  std::vector<Cand>      mine;
  std::vector<PetscReal> minex; /* the candidates' positions, 3 each */

  PetscFunctionBegin;
  *nmerged = 0;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal vr = sph->bodies[body[p]].refine.coarsen_speed;
    if (vr <= 0 || level[p] != 1) continue;
    PetscReal v2 = 0;
    for (PetscInt d = 0; d < dim; d++) v2 += state[(size_t)p * bs + dim + d] * state[(size_t)p * bs + dim + d];
    if (v2 < vr * vr) {
      mine.push_back({mother[p], id[p], rank, body[p]});
      for (PetscInt d = 0; d < 3; d++) minex.push_back(d < dim ? state[(size_t)p * bs + d] : 0.0);
    }
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));

  /* every rank: all candidates, families complete with M members at rest and still together (each
     within 0.75 dp of their centroid: a family the flow has pulled apart stays refined) */
  PetscMPIInt              nc = (PetscMPIInt)(4 * mine.size()), nx = (PetscMPIInt)minex.size();
  std::vector<PetscMPIInt> counts(size), displ(size + 1, 0), xcounts(size), xdispl(size + 1, 0);
  PetscCallMPI(MPI_Allgather(&nc, 1, MPI_INT, counts.data(), 1, MPI_INT, comm));
  PetscCallMPI(MPI_Allgather(&nx, 1, MPI_INT, xcounts.data(), 1, MPI_INT, comm));
  for (PetscMPIInt r = 0; r < size; r++) {
    displ[r + 1]  = displ[r] + counts[r];
    xdispl[r + 1] = xdispl[r] + xcounts[r];
  }
  if (!displ[size]) PetscFunctionReturn(0);
  std::vector<Cand>      all(displ[size] / 4);
  std::vector<PetscReal> allx(xdispl[size]);
  PetscCallMPI(MPI_Allgatherv(mine.data(), nc, MPIU_INT64, all.data(), counts.data(), displ.data(), MPIU_INT64, comm));
  PetscCallMPI(MPI_Allgatherv(minex.data(), nx, MPIU_REAL, allx.data(), xcounts.data(), xdispl.data(), MPIU_REAL, comm));
  std::vector<size_t> ord(all.size());
  for (size_t k = 0; k < ord.size(); k++) ord[k] = k;
  std::sort(ord.begin(), ord.end(), [&](size_t a, size_t b) { return all[a].mother != all[b].mother ? all[a].mother < all[b].mother : all[a].id < all[b].id; });
  {
    std::vector<Cand>      sa(all.size());
    std::vector<PetscReal> sx(allx.size());
    for (size_t k = 0; k < ord.size(); k++) {
      sa[k] = all[ord[k]];
      for (PetscInt d = 0; d < 3; d++) sx[3 * k + d] = allx[3 * ord[k] + d];
    }
    all.swap(sa);
    allx.swap(sx);
  }
  std::vector<std::pair<PetscInt64, PetscInt64>> target; /* (member id, rank it goes to), sorted by id */
  std::vector<PetscInt64>                        families; /* mothers of the complete families */
  for (size_t k = 0; k < all.size();) {
    size_t e = k;
    while (e < all.size() && all[e].mother == all[k].mother) e++;
    PetscBool together = PETSC_TRUE;
    if ((PetscInt)(e - k) == M) {
      PetscReal c[3] = {0, 0, 0};
      for (size_t q = k; q < e; q++)
        for (PetscInt d = 0; d < 3; d++) c[d] += allx[3 * q + d] / M;
      const PetscReal lim = 0.75 * sph->bodies[all[k].body].dp;
      for (size_t q = k; q < e; q++) {
        PetscReal r2 = 0;
        for (PetscInt d = 0; d < 3; d++) r2 += (allx[3 * q + d] - c[d]) * (allx[3 * q + d] - c[d]);
        if (r2 > lim * lim) together = PETSC_FALSE;
      }
    }
    if ((PetscInt)(e - k) == M && together) {
      families.push_back(all[k].mother);
      for (size_t q = k; q < e; q++) target.push_back({all[q].id, all[k].rank}); /* the rank of the smallest id */
    }
    k = e;
  }
  if (families.empty()) PetscFunctionReturn(0);
  std::sort(target.begin(), target.end());

  /* the members to their family's rank */
  if (size > 1) {
    PetscInt nmove = 0, gmove;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(DMSwarmGetField(sph->sw, DMSwarmField_rank, NULL, NULL, (void **)&owner));
    for (PetscInt p = 0; p < n; p++) {
      auto it = std::lower_bound(target.begin(), target.end(), std::make_pair(id[p], (PetscInt64)-1));
      owner[p] = rank;
      if (it != target.end() && it->first == id[p]) owner[p] = (PetscInt)it->second;
      if (owner[p] != rank) nmove++;
    }
    PetscCall(DMSwarmRestoreField(sph->sw, DMSwarmField_rank, NULL, NULL, (void **)&owner));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(MPIU_Allreduce(&nmove, &gmove, 1, MPIU_INT, MPI_SUM, comm));
    if (gmove) PetscCall(DMSwarmMigrate(sph->sw, PETSC_TRUE));
    PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  }

  /* merge the families now local, members in the order of their ids */
  std::vector<std::pair<PetscInt64, PetscInt>> local; /* (mother, local index) of members, sorted by (mother, id) */
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  for (PetscInt p = 0; p < n; p++)
    if (std::binary_search(target.begin(), target.end(), std::make_pair(id[p], (PetscInt64)rank))) local.push_back({mother[p], p});
  std::sort(local.begin(), local.end(), [&](const std::pair<PetscInt64, PetscInt> &a, const std::pair<PetscInt64, PetscInt> &b) { return a.first != b.first ? a.first < b.first : id[a.second] < id[b.second]; });
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCheck(local.size() % M == 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "coarsening: %zu members of families of %" PetscInt_FMT " on rank %d", local.size(), M, (int)rank);
  const size_t            nf = local.size() / M;
  std::vector<PetscReal>  fst(nf * bs, 0.0), fmass(nf, 0.0), fh(nf);
  std::vector<PetscInt64> fid(nf);
  std::vector<PetscInt>   fbody(nf), members;
  {
    PetscReal *mass;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    for (size_t f = 0; f < nf; f++) {
      PetscReal *u = fst.data() + f * bs, vol = 0;
      for (PetscInt d = 0; d < M; d++) {
        const PetscInt   p  = local[f * M + d].second;
        const PetscReal *up = state + (size_t)p * bs, m = mass[p];
        members.push_back(p);
        fmass[f] += m;
        vol += m / up[2 * dim];
        for (PetscInt k = 0; k < bs; k++)
          if (k != 2 * dim) u[k] += m * up[k];
      }
      for (PetscInt k = 0; k < bs; k++)
        if (k != 2 * dim) u[k] /= fmass[f];
      u[2 * dim] = fmass[f] / vol;
      const PetscInt p0 = local[f * M].second;
      fbody[f]          = body[p0];
      fid[f]            = local[f * M].first;
      fh[f]             = SPHRefineLevelH_Private(sph, &sph->bodies[body[p0]], 0);
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  }
  if (sph->has_solid) /* the averaged stress inside the yield surface (convex: it already is, up to round-off) */
    for (size_t f = 0; f < nf; f++)
      if (sph->bparams[fbody[f]].kind == SPH_BODY_SOLID) gsph::material::Return(&sph->bparams[fbody[f]], fst.data() + f * bs + SPH_SOFF(dim), fst.data() + f * bs + SPH_HOFF(dim));
  {
    const std::vector<PetscInt>   zero(nf, 0);
    const std::vector<PetscInt64> none(nf, -1);
    PetscCall(ReplaceParticles(sph, members, nf, fst.data(), fmass.data(), fh.data(), fid.data(), fbody.data(), zero.data(), none.data()));
  }
  /* a probe on a merged daughter follows the merged particle */
  if (sph->probe_set)
    for (const Cand &c : all)
      if (c.id == sph->probe_id && std::binary_search(families.begin(), families.end(), c.mother)) sph->probe_id = c.mother;
  *nmerged = (PetscInt64)families.size();
  sph->refine_merges += *nmerged;
  PetscCall(PetscInfo(sph, "step %" PetscInt_FMT ": merged %zu families of daughters back\n", sph->step, families.size()));
  PetscFunctionReturn(0);
}

/* The check of a step: coarsening first, then splitting; *nsplit the particles split or families
   merged over all ranks (nonzero: the caller rebuilds). */
PetscErrorCode SPHRefineApply_Private(SPH sph, PetscInt64 *nsplit)
{
  const PetscInt        bs = sph->bs, n = sph->nown;
  PetscInt             *level;
  std::vector<PetscInt> mothers;

  PetscFunctionBegin;
  *nsplit = 0;
  if (!sph->refine || sph->step % sph->refine_interval) PetscFunctionReturn(0);
  {
    PetscBool  coarsen = PETSC_FALSE;
    PetscInt64 nmerged = 0;
    for (PetscInt b = 0; b < sph->nbodies; b++) coarsen = (PetscBool)(coarsen || sph->bodies[b].refine.coarsen_speed > 0);
    if (coarsen) PetscCall(Coarsen(sph, &nmerged));
    if (nmerged) { /* the particles moved: the split check waits for the next step's rebuilt lists */
      *nsplit = nmerged;
      PetscFunctionReturn(0);
    }
  }
  {
    PetscBool vg = PETSC_FALSE;
    for (PetscInt b = 0; b < sph->nbodies; b++) vg = (PetscBool)(vg || sph->bodies[b].refine.criterion == SPH_REFINE_VELOCITY_GRADIENT);
    if (vg) {
      sph->Gv.resize(n);
      gsph::WithKernel(sph, [&](auto K, auto D) {
        constexpr int DIM = decltype(D)::value;
        VelocityGradientPass<DIM> pass{sph->X.data(), sph->M.data(), sph->B.data(), sph->bparams, sph->Gv.data(), bs};
        gsph::Traverse<DIM>(sph, gsph::StateSource(sph), K, pass);
      });
    }
  }
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  for (PetscInt p = 0; p < n; p++)
    if (Fires(sph, p, sph->X.data() + (size_t)p * bs, level[p])) mothers.push_back(p);
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
  PetscCall(Split(sph, mothers, nsplit));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineParticles(SPH sph, PetscInt nsplit, const PetscInt idx[], PetscInt64 *total)
{
  PetscInt64 t;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(sph->setupcalled, PetscObjectComm((PetscObject)sph), PETSC_ERR_ORDER, "SPHRefineParticles: call SPHSetUp() first");
  PetscCheck(sph->refine, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONGSTATE, "SPHRefineParticles: the case has no refinement (give a body -<body>_refine)");
  /* the particles by id: preparing the step may migrate and re-sort them */
  PetscInt    n;
  PetscInt64 *id;
  PetscInt   *body;
  std::vector<PetscInt64> ids;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt k = 0; k < nsplit; k++) {
    const PetscInt p = idx[k];
    if (p < 0 || p >= n || sph->bparams[body[p]].kind == SPH_BODY_WALL) {
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
      PetscCheck(p >= 0 && p < n, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineParticles: local index %" PetscInt_FMT " is outside [0, %" PetscInt_FMT ")", p, n);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHRefineParticles: particle %" PetscInt_FMT " is a wall particle (body %s); walls do not split", p, sph->bodies[body[p]].name);
    }
    ids.push_back(id[p]);
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  std::sort(ids.begin(), ids.end());
  /* this split stands for the step's check of the criteria */
  sph->refine_checked = sph->step;
  PetscCall(SPHPrepareStep_Private(sph));
  std::vector<PetscInt> mothers;
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  for (PetscInt p = 0; p < sph->nown; p++)
    if (std::binary_search(ids.begin(), ids.end(), id[p])) mothers.push_back(p);
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(Split(sph, mothers, &t));
  if (total) *total = t;
  PetscFunctionReturn(0);
}
