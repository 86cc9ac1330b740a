/*
   Domain decomposition along a Morton (Z-order) space-filling curve of the global cell grid.

   The grid covers the domain with cells no smaller than the kernel support plus a skin, so a
   particle's neighbours all lie in its 3^d cell neighbourhood for a whole step. Each rank owns a
   contiguous range of Morton keys [split[r], split[r+1]); the splitters are chosen from a global
   histogram of keys so each rank holds the same number of particles, and recomputed when the
   imbalance exceeds -sph_partition_rebalance_threshold. Migration is the DMSwarm BASIC migrate,
   which has no distance limit (the PIC migrate only reaches neighbour ranks, see the PETSc notes).
*/
#include "../sph/sphimpl.h"
#include <algorithm>

PetscErrorCode SPHComputeKeys_Private(SPH sph, const PetscReal *x, PetscInt stride, PetscInt n, uint64_t *keys)
{
  const SPHPartition *P   = &sph->part;
  const PetscInt      dim = sph->dim;
  const PetscReal     ics[3] = {1.0 / P->csd[0], 1.0 / P->csd[1], 1.0 / P->csd[2]};

  PetscFunctionBegin;
#pragma omp parallel for schedule(static)
  for (PetscInt p = 0; p < n; p++) {
    PetscInt c[3] = {0, 0, 0};
    for (PetscInt d = 0; d < dim; d++) {
      PetscInt cd = (PetscInt)PetscFloorReal((x[p * stride + d] - P->lo[d]) * ics[d]);
      c[d]        = cd < 0 ? 0 : (cd >= P->nc[d] ? P->nc[d] - 1 : cd);
    }
    keys[p] = SPHCellKey(dim, c);
  }
  PetscFunctionReturn(0);
}

PetscMPIInt SPHKeyOwner_Private(const SPHPartition *P, uint64_t key)
{
  /* split is ascending with split[0] = 0 and split[size] = UINT64_MAX: the last r with split[r] <= key */
  auto it = std::upper_bound(P->split.begin(), P->split.end(), key);
  return (PetscMPIInt)((it - P->split.begin()) - 1);
}

PetscErrorCode SPHPartitionSetUp_Private(SPH sph)
{
  MPI_Comm     comm = PetscObjectComm((PetscObject)sph);
  SPHPartition *P   = &sph->part;
  PetscReal    hloc = 0;
  PetscInt     n, nmax = 1;
  PetscReal   *h;
  PetscMPIInt  size;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  for (PetscInt p = 0; p < n; p++) hloc = PetscMax(hloc, h[p]);
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  {
    PetscReal hg;
    PetscCall(MPIU_Allreduce(&hloc, &hg, 1, MPIU_REAL, MPIU_MAX, comm));
    sph->hmax = PetscMax(sph->hmax, hg); /* never shrinks: a restart keeps the grid it was written with */
  }
  P->cs = sph->kernel.kappa * sph->hmax * (1.0 + sph->skin);
  for (PetscInt d = 0; d < 3; d++) {
    P->lo[d]  = sph->domain_lo[d];
    P->nc[d]  = 1;
    P->csd[d] = P->cs;
  }
  for (PetscInt d = 0; d < sph->dim; d++) {
    const PetscReal L = sph->domain_hi[d] - sph->domain_lo[d];
    if (sph->periodic[d]) {
      /* a whole number of cells per period, so that the first and last cells are neighbours */
      P->nc[d] = (PetscInt)PetscFloorReal(L / P->cs);
      PetscCheck(P->nc[d] >= 3, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_periodic %c: the period %g m (the domain's length) is shorter than 3 cells of the kernel support and skin (%g m each); lengthen the domain or refine the spacing", "xyz"[d], (double)L, (double)P->cs);
      P->csd[d] = L / P->nc[d];
    } else P->nc[d] = PetscMax(1, (PetscInt)PetscCeilReal(L / P->cs));
    nmax = PetscMax(nmax, P->nc[d]);
  }
  P->bits = 0;
  while (((PetscInt)1 << P->bits) < nmax) P->bits++;
  PetscCheck(P->bits <= (sph->dim == 2 ? 31 : 21), comm, PETSC_ERR_ARG_OUTOFRANGE, "The domain has %" PetscInt_FMT " cells along one direction, more than the Morton key holds; enlarge h or shrink the domain", nmax);
  if (P->split.size() != (size_t)size + 1) {
    P->split.assign(size + 1, UINT64_MAX);
    P->split[0] = 0;
  }
  PetscFunctionReturn(0);
}

/* Work of a particle for the partition: a wall particle only gathers its fluid neighbours for the
   pressure extrapolation, about a quarter of a moving particle's pair work (measured in 3D, where
   walls are most of the particles of a small tank). */
static inline PetscReal ParticleWork(const SPHBodyParams *b) { return b->kind == SPH_BODY_WALL ? 0.25 : 1.0; }

/* Recompute the splitters from a global histogram of work over keys, when forced or when the
   imbalance (max over mean work per rank) exceeds the threshold. */
PetscErrorCode SPHPartitionRebalance_Private(SPH sph, PetscBool force)
{
  MPI_Comm      comm = PetscObjectComm((PetscObject)sph);
  SPHPartition *P    = &sph->part;
  PetscMPIInt   size;
  PetscInt      n;
  PetscReal    *state;
  PetscInt     *body;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1) {
    P->split.assign(2, UINT64_MAX);
    P->split[0] = 0;
    PetscFunctionReturn(0);
  }
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  if (!force) {
    PetscReal work = 0, wsum, wmax;
    for (PetscInt p = 0; p < n; p++) work += ParticleWork(&sph->bparams[body[p]]);
    PetscCall(MPIU_Allreduce(&work, &wsum, 1, MPIU_REAL, MPIU_SUM, comm));
    PetscCall(MPIU_Allreduce(&work, &wmax, 1, MPIU_REAL, MPIU_MAX, comm));
    if (wsum == 0 || wmax * size <= sph->rebalance_threshold * wsum) {
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
      PetscFunctionReturn(0);
    }
  }
  PetscCall(PetscLogEventBegin(SPH_Migrate, 0, 0, 0, 0));
  {
    const PetscInt totbits = sph->dim * P->bits;
    const PetscInt hbits   = PetscMin(totbits, 20);
    const PetscInt shift   = totbits - hbits;
    const size_t   nbins   = (size_t)1 << hbits;
    std::vector<PetscReal> hist(nbins, 0), ghist(nbins, 0);
    PetscReal              wsum = 0;

    sph->keys.resize(n);
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(SPHComputeKeys_Private(sph, state, sph->bs, n, sph->keys.data()));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    for (PetscInt p = 0; p < n; p++) hist[sph->keys[p] >> shift] += ParticleWork(&sph->bparams[body[p]]);
    PetscCall(MPIU_Allreduce(hist.data(), ghist.data(), (PetscMPIInt)nbins, MPIU_REAL, MPIU_SUM, comm));
    for (size_t b = 0; b < nbins; b++) wsum += ghist[b];
    P->split.assign(size + 1, UINT64_MAX);
    P->split[0] = 0;
    PetscReal   cum = 0;
    PetscMPIInt r   = 1;
    for (size_t b = 0; b < nbins && r < size; b++) {
      while (r < size && cum * size >= r * wsum) P->split[r++] = (uint64_t)b << shift;
      cum += ghist[b];
    }
    /* ranks left without a cut own nothing: their range starts at the end of the key space */
    for (; r < size; r++) P->split[r] = UINT64_MAX - 1;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(PetscLogEventEnd(SPH_Migrate, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* GSPH's fields of the swarm: the five of every case, and the refinement level and mother of a
   refined case; with dmswarm also DMSwarm's own rank and pid. */
void SPHSwarmFields_Private(SPH sph, std::vector<const char *> &fields, PetscBool dmswarm)
{
  fields = {SPH_FIELD_STATE, SPH_FIELD_MASS, SPH_FIELD_H, SPH_FIELD_ID, SPH_FIELD_BODY};
  if (sph->refine) {
    fields.push_back(SPH_FIELD_LEVEL);
    fields.push_back(SPH_FIELD_MOTHER);
  }
  if (sph->ndrift) fields.push_back(SPH_FIELD_DRIFT);
  if (dmswarm) {
    fields.push_back(DMSwarmField_rank);
    fields.push_back(DMSwarmField_pid);
  }
}

/* Reorder (and optionally truncate) every swarm field: new point i takes old point perm[i]. */
static PetscErrorCode SPHPermuteFields(SPH sph, const std::vector<PetscInt> &perm)
{
  std::vector<const char *> fields;
  const PetscInt nnew  = (PetscInt)perm.size();
  std::vector<char> tmp;

  PetscFunctionBegin;
  SPHSwarmFields_Private(sph, fields, PETSC_TRUE);
  for (const char *f : fields) {
    PetscInt      bs;
    PetscDataType type;
    size_t        sz;
    char         *data;
    PetscCall(DMSwarmGetField(sph->sw, f, &bs, &type, (void **)&data));
    PetscCall(PetscDataTypeGetSize(type, &sz));
    const size_t unit = sz * bs;
    tmp.resize(unit * nnew);
    for (PetscInt i = 0; i < nnew; i++) memcpy(&tmp[unit * i], data + unit * perm[i], unit);
    memcpy(data, tmp.data(), unit * nnew);
    PetscCall(DMSwarmRestoreField(sph->sw, f, &bs, &type, (void **)&data));
  }
  PetscFunctionReturn(0);
}

/* A position x (dim values) brought into the domain's period along every periodic direction. */
void SPHPeriodicWrap_Private(SPH sph, PetscReal x[])
{
  for (PetscInt d = 0; d < sph->dim; d++)
    if (sph->periodic[d]) {
      const PetscReal lo = sph->domain_lo[d], L = sph->domain_hi[d] - lo;
      if (x[d] < lo || x[d] >= sph->domain_hi[d]) {
        x[d] -= PetscFloorReal((x[d] - lo) / L) * L;
        if (x[d] >= sph->domain_hi[d]) x[d] = lo; /* round-off of a point just below lo */
      }
    }
}

/* Particles that crossed a periodic side re-enter at the other (their displacement, a state of its
   own, is unchanged); the others that left the domain are removed. */
PetscErrorCode SPHRemoveOutside_Private(SPH sph)
{
  PetscInt   n, keep = 0, nremoved, nrem_g;
  PetscReal *state;
  const PetscInt dim = sph->dim, bs = sph->bs;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  sph->tmpi.resize(n);
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  for (PetscInt p = 0; p < n; p++) {
    PetscBool in = PETSC_TRUE;
    SPHPeriodicWrap_Private(sph, &state[p * bs]);
    for (PetscInt d = 0; d < dim; d++) {
      const PetscReal x = state[p * bs + d];
      if (!(x >= sph->domain_lo[d] && x <= sph->domain_hi[d])) in = PETSC_FALSE;
    }
    if (in) sph->tmpi[keep++] = p;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  nremoved = n - keep;
  PetscCall(MPIU_Allreduce(&nremoved, &nrem_g, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)sph)));
  if (nremoved) {
    std::vector<PetscInt> perm(sph->tmpi.begin(), sph->tmpi.begin() + keep);
    PetscCall(SPHPermuteFields(sph, perm));
    PetscCall(DMSwarmSetLocalSizes(sph->sw, keep, -1));
  }
  if (nrem_g) PetscCall(PetscInfo(sph, "removed %" PetscInt_FMT " particles that left the domain\n", nrem_g));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRemoveParticles(SPH sph, PetscInt nrem, const PetscInt idx[])
{
  PetscInt n;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  std::vector<char> drop(n, 0);
  for (PetscInt i = 0; i < nrem; i++) {
    PetscCheck(idx[i] >= 0 && idx[i] < n, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRemoveParticles: local index %" PetscInt_FMT " is outside [0, %" PetscInt_FMT ")", idx[i], n);
    drop[idx[i]] = 1;
  }
  std::vector<PetscInt> perm;
  perm.reserve(n);
  for (PetscInt p = 0; p < n; p++)
    if (!drop[p]) perm.push_back(p);
  PetscCall(SPHPermuteFields(sph, perm));
  PetscCall(DMSwarmSetLocalSizes(sph->sw, (PetscInt)perm.size(), -1));
  sph->rebuild    = PETSC_TRUE;
  sph->prepared   = PETSC_FALSE;
  sph->drift_kept = PETSC_FALSE; /* the neighbours of the removed particles lost pairs */
  PetscFunctionReturn(0);
}

PetscErrorCode SPHAddParticleCopies(SPH sph, PetscInt nadd, const PetscInt src[], const PetscReal x[])
{
  MPI_Comm   comm = PetscObjectComm((PetscObject)sph);
  PetscInt   n;
  PetscInt64 off = 0, nadd64 = nadd, total = 0;
  std::vector<const char *> fields;

  PetscFunctionBegin;
  SPHSwarmFields_Private(sph, fields, PETSC_FALSE);
  for (auto it = fields.begin(); it != fields.end(); ++it)
    if (!strcmp(*it, SPH_FIELD_ID)) { /* the copies get new ids */
      fields.erase(it);
      break;
    }
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  for (PetscInt i = 0; i < nadd; i++) PetscCheck(src[i] >= 0 && src[i] < n, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHAddParticleCopies: source index %" PetscInt_FMT " is outside [0, %" PetscInt_FMT ")", src[i], n);
  PetscCallMPI(MPI_Exscan(&nadd64, &off, 1, MPIU_INT64, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(&nadd64, &total, 1, MPIU_INT64, MPI_SUM, comm));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) off = 0;
  PetscCall(DMSwarmSetLocalSizes(sph->sw, n + nadd, -1));
  for (const char *f : fields) {
    PetscInt      bs;
    PetscDataType type;
    size_t        sz;
    char         *data;
    PetscCall(DMSwarmGetField(sph->sw, f, &bs, &type, (void **)&data));
    PetscCall(PetscDataTypeGetSize(type, &sz));
    for (PetscInt i = 0; i < nadd; i++) memcpy(data + sz * bs * (n + i), data + sz * bs * src[i], sz * bs);
    PetscCall(DMSwarmRestoreField(sph->sw, f, &bs, &type, (void **)&data));
  }
  {
    PetscReal  *state;
    PetscInt64 *id;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    for (PetscInt i = 0; i < nadd; i++) {
      for (PetscInt d = 0; d < sph->dim; d++) state[(n + i) * sph->bs + d] = x[i * sph->dim + d];
      id[n + i] = sph->next_id + off + i;
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  }
  sph->next_id += total;
  sph->rebuild    = PETSC_TRUE;
  sph->prepared   = PETSC_FALSE;
  sph->drift_kept = PETSC_FALSE; /* the copies' neighbours gained pairs */
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMigrate_Private(SPH sph)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt size, rank;
  PetscInt    n, nmove = 0, gmove;
  PetscReal  *state;
  PetscInt   *owner;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscLogEventBegin(SPH_Migrate, 0, 0, 0, 0));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  sph->keys.resize(n);
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(SPHComputeKeys_Private(sph, state, sph->bs, n, sph->keys.data()));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, DMSwarmField_rank, NULL, NULL, (void **)&owner));
  for (PetscInt p = 0; p < n; p++) {
    owner[p] = SPHKeyOwner_Private(&sph->part, sph->keys[p]);
    if (owner[p] != rank) nmove++;
  }
  PetscCall(DMSwarmRestoreField(sph->sw, DMSwarmField_rank, NULL, NULL, (void **)&owner));
  PetscCall(MPIU_Allreduce(&nmove, &gmove, 1, MPIU_INT, MPI_SUM, comm));
  if (gmove) PetscCall(DMSwarmMigrate(sph->sw, PETSC_TRUE));
  PetscCall(PetscLogEventEnd(SPH_Migrate, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Store the owned particles in Morton order of their cells (ties by current position: stable). */
PetscErrorCode SPHSortMorton_Private(SPH sph)
{
  PetscInt   n;
  PetscReal *state;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Sort, 0, 0, 0, 0));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  sph->keys.resize(n);
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(SPHComputeKeys_Private(sph, state, sph->bs, n, sph->keys.data()));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  std::vector<PetscInt> perm(n);
  for (PetscInt p = 0; p < n; p++) perm[p] = p;
  std::stable_sort(perm.begin(), perm.end(), [&](PetscInt a, PetscInt b) { return sph->keys[a] < sph->keys[b]; });
  PetscCall(SPHPermuteFields(sph, perm));
  PetscCall(PetscLogEventEnd(SPH_Sort, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
