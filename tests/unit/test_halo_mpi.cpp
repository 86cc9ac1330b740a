/*
   Halo and neighbour lists across MPI ranks (run at 2 and 4 ranks), against a brute-force search
   over ALL particles gathered from all ranks (MPI_Allgatherv of state, h, mass, body, id):
     - every particle is owned by exactly one rank;
     - every ghost is a copy of a particle owned by another rank: its position matches that
       particle's exactly, and so do its velocity, density, mass, h and body; no particle is a ghost
       twice on one rank (it would be counted twice in every sum);
     - for every owned particle, the neighbours inside the support r < 2 h_ij in its Verlet list
       are exactly those of the brute-force search (as a count and as a set of particles).
   Checked after set-up, after steps that reuse the lists (ghost state refreshed without a
   rebuild), and after a forced rebuild (migration, new halo). Gravity is 0; velocities and
   densities are random functions of the particle id, so every rank count sees the same particles.
*/
#include <gtest/gtest.h>
#include "../../src/sph/sphimpl.h"
#include "testutil.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace {
using namespace gsphtest;

#define PCHK(call) ASSERT_EQ((PetscErrorCode)(call), 0) << #call

/* All owned particles of all ranks, in rank order. */
struct Gathered {
  PetscInt                N = 0;
  std::vector<PetscReal>  X, H, M, D; /* D: derived p, rho, c, v_eff seen by neighbours */
  std::vector<PetscInt>   B;
  std::vector<PetscInt64> id;
  std::vector<int>        owner;
  std::vector<int>        off; /* first gathered index of each rank */
};

PetscErrorCode Gather(SPH sph, Gathered &G)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt size, rank;
  const int   bs = (int)sph->bs, n = (int)sph->nown;
  PetscInt64 *id;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<int> cnt(size), cntbs(size), offbs(size);
  PetscCallMPI(MPI_Allgather(&n, 1, MPI_INT, cnt.data(), 1, MPI_INT, comm));
  G.off.assign(size + 1, 0);
  for (int r = 0; r < size; r++) {
    G.off[r + 1] = G.off[r] + cnt[r];
    cntbs[r]     = cnt[r] * bs;
    offbs[r]     = G.off[r] * bs;
  }
  G.N = G.off[size];
  G.X.resize((size_t)G.N * bs);
  G.H.resize(G.N);
  G.M.resize(G.N);
  G.B.resize(G.N);
  G.id.resize(G.N);
  G.owner.resize(G.N);
  for (int r = 0; r < size; r++)
    for (int k = G.off[r]; k < G.off[r + 1]; k++) G.owner[k] = r;
  PetscCallMPI(MPI_Allgatherv(sph->X.data(), n * bs, MPIU_REAL, G.X.data(), cntbs.data(), offbs.data(), MPIU_REAL, comm));
  {
    std::vector<int> cntd(size), offd(size);
    for (int r = 0; r < size; r++) {
      cntd[r] = cnt[r] * sph->nderived;
      offd[r] = G.off[r] * sph->nderived;
    }
    G.D.resize((size_t)G.N * sph->nderived);
    PetscCallMPI(MPI_Allgatherv(sph->D.data(), n * sph->nderived, MPIU_REAL, G.D.data(), cntd.data(), offd.data(), MPIU_REAL, comm));
  }
  PetscCallMPI(MPI_Allgatherv(sph->H.data(), n, MPIU_REAL, G.H.data(), cnt.data(), G.off.data(), MPIU_REAL, comm));
  PetscCallMPI(MPI_Allgatherv(sph->M.data(), n, MPIU_REAL, G.M.data(), cnt.data(), G.off.data(), MPIU_REAL, comm));
  PetscCallMPI(MPI_Allgatherv(sph->B.data(), n, MPIU_INT, G.B.data(), cnt.data(), G.off.data(), MPIU_INT, comm));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCallMPI(MPI_Allgatherv(id, n, MPIU_INT64, G.id.data(), cnt.data(), G.off.data(), MPIU_INT64, comm));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscFunctionReturn(0);
}

constexpr PetscInt kMaxReports = 3; /* individual ghost failures reported per check */

/* The checks of the file header on this rank; returns the number of failures (reported by EXPECT). */
PetscInt CheckHalo(SPH sph, const Gathered &G, const char *when)
{
  PetscMPIInt rank;
  MPI_Comm_rank(PetscObjectComm((PetscObject)sph), &rank);
  const PetscInt   dim = sph->dim, bs = sph->bs, n = sph->nown, ng = sph->nghost, nt = n + ng;
  const PetscReal *X = sph->X.data(), *H = sph->H.data(), kappa = sph->kernel.kappa;
  PetscInt         bad = 0;

  /* every particle owned once */
  std::set<PetscInt64> ids(G.id.begin(), G.id.end());
  if (ids.size() != (size_t)G.N) {
    ADD_FAILURE() << when << ": " << G.N - (PetscInt)ids.size() << " particles are owned by more than one rank";
    bad++;
  }

  /* local index (owned or ghost) -> gathered index, ghosts by exact position */
  std::map<std::array<PetscReal, 3>, PetscInt> where;
  for (PetscInt k = 0; k < G.N; k++) where[{G.X[k * bs], G.X[k * bs + 1], dim == 3 ? G.X[k * bs + 2] : 0.0}] = k;
  if (where.size() != (size_t)G.N) {
    ADD_FAILURE() << when << ": two particles share a position; ghosts cannot be identified";
    return bad + 1;
  }
  std::vector<PetscInt> glob(nt, -1);
  for (PetscInt i = 0; i < n; i++) glob[i] = G.off[rank] + i;
  std::set<PetscInt> ghostof;
  for (PetscInt g = n; g < nt; g++) {
    auto it = where.find({X[g * bs], X[g * bs + 1], dim == 3 ? X[g * bs + 2] : 0.0});
    if (it == where.end()) {
      if (bad < kMaxReports) ADD_FAILURE() << when << ": rank " << rank << " ghost " << g - n << " at (" << X[g * bs] << ", " << X[g * bs + 1] << ") matches no particle";
      bad++;
      continue;
    }
    const PetscInt k = it->second;
    glob[g]          = k;
    bool same        = G.owner[k] != rank && G.H[k] == H[g] && G.M[k] == sph->M[g] && G.B[k] == sph->B[g];
    for (PetscInt c = 0; c < bs; c++) same = same && G.X[k * bs + c] == X[g * bs + c];
    for (PetscInt c = 0; c < sph->nderived; c++) same = same && G.D[k * sph->nderived + c] == sph->D[g * sph->nderived + c];
    if (!same) {
      if (bad < kMaxReports) ADD_FAILURE() << when << ": rank " << rank << " ghost " << g - n << " (particle id " << G.id[k] << ", owner " << G.owner[k] << ") differs from its owner's copy";
      bad++;
    }
    if (!ghostof.insert(k).second) {
      if (bad < kMaxReports) ADD_FAILURE() << when << ": rank " << rank << " holds particle id " << G.id[k] << " as a ghost twice";
      bad++;
    }
  }

  EXPECT_EQ(bad, 0) << when << ": rank " << rank << ": ghosts that are not exact copies of another rank's particle (first " << kMaxReports << " reported)";

  /* neighbours inside the support: Verlet list vs brute force over all particles */
  PetscInt nbad_count = 0, nbad_set = 0, first = -1;
  for (PetscInt i = 0; i < n; i++) {
    const PetscInt self = glob[i];
    std::vector<PetscInt> listed, brute;
    for (PetscInt k = sph->nbr_off[i]; k < sph->nbr_off[i + 1]; k++) {
      const PetscInt j = sph->nbr_idx[k];
      PetscReal      r2 = 0;
      for (PetscInt d = 0; d < dim; d++) r2 += (X[i * bs + d] - X[j * bs + d]) * (X[i * bs + d] - X[j * bs + d]);
      const PetscReal hij = 0.5 * (H[i] + H[j]);
      if (r2 < kappa * kappa * hij * hij) listed.push_back(glob[j]);
    }
    const bool wall_i = sph->bparams[sph->B[i]].kind == SPH_BODY_WALL;
    for (PetscInt k = 0; k < G.N; k++) {
      if (k == self || (wall_i && sph->bparams[G.B[k]].kind == SPH_BODY_WALL)) continue; /* walls list fluid neighbours only */
      PetscReal r2 = 0;
      for (PetscInt d = 0; d < dim; d++) r2 += (G.X[self * bs + d] - G.X[k * bs + d]) * (G.X[self * bs + d] - G.X[k * bs + d]);
      const PetscReal hij = 0.5 * (G.H[self] + G.H[k]);
      if (r2 < kappa * kappa * hij * hij) brute.push_back(k);
    }
    std::sort(listed.begin(), listed.end());
    if (listed.size() != brute.size()) nbad_count++;
    if (listed != brute) {
      nbad_set++;
      if (first < 0) first = i;
    }
  }
  EXPECT_EQ(nbad_count, 0) << when << ": rank " << rank << ": particles whose neighbour count inside the support differs from brute force (first: local " << first << ")";
  EXPECT_EQ(nbad_set, 0) << when << ": rank " << rank << ": particles whose neighbour set inside the support differs from brute force";
  return bad + nbad_count + nbad_set;
}

struct HaloCase {
  const char *name;
  std::string options;
};

void PrintTo(const HaloCase &c, std::ostream *os) { *os << c.name; }

class Halo : public ::testing::TestWithParam<HaloCase> {};

TEST_P(Halo, GhostsAndNeighboursMatchGatheredBruteForce)
{
  OptionsScope opts(GetParam().options);
  ASSERT_TRUE(opts.ok());
  PetscMPIInt size, rank;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  SPH      sph = NULL;
  Gathered G;
  PCHK(SPHCreate(PETSC_COMM_WORLD, &sph));
  PCHK(SPHSetFromOptions(sph));
  PCHK(SPHSetUp(sph));
  PCHK(Perturb(sph, 0.5, 0.01));
  PetscInt nglobal;
  PCHK(SPHGetNumberOfParticles(sph, NULL, &nglobal));

  /* after set-up; each check after the derived quantities of a stage (SPHComputeDerived_Private:
     the owned particles', then the ghosts' through the halo), which the preparation of a step no
     longer computes (the stages do, and the output where it reads them) */
  PCHK(SPHPrepareStep_Private(sph));
  PCHK(SPHComputeDerived_Private(sph));
  PCHK(Gather(sph, G));
  EXPECT_EQ(G.N, nglobal);
  EXPECT_GT(sph->nown, 0) << "rank " << rank << " owns no particle";
  if (size > 1) {
    EXPECT_GT(sph->nghost, 0) << "rank " << rank << " has no ghost";
  }
  CheckHalo(sph, G, "after set-up");

  /* steps that reuse the lists: only the ghosts' state is refreshed */
  const PetscInt nrebuild = sph->nrebuild;
  for (int s = 0; s < 4; s++) PCHK(SPHStep(sph));
  PCHK(SPHPrepareStep_Private(sph));
  PCHK(SPHComputeDerived_Private(sph));
  PCHK(Gather(sph, G));
  EXPECT_EQ(sph->nrebuild, nrebuild) << "the lists were rebuilt: the reuse path is not tested";
  CheckHalo(sph, G, "after 4 steps");

  /* a forced rebuild after motion: migration, a new halo and new lists */
  sph->rebuild  = PETSC_TRUE;
  sph->prepared = PETSC_FALSE;
  PCHK(SPHPrepareStep_Private(sph));
  PCHK(SPHComputeDerived_Private(sph));
  PCHK(Gather(sph, G));
  EXPECT_EQ(G.N, nglobal);
  CheckHalo(sph, G, "after a rebuild");
  PCHK(SPHDestroy(&sph));
}

/* gravity: 0 by default; a CFL of 0.2 keeps four steps of the perturbed particles inside the skin, so that the
   reuse path is exercised */
const std::string kCommon = "-sph_end_time 1 -sph_cfl 0.2 ";
INSTANTIATE_TEST_SUITE_P(Blocks, Halo,
                         ::testing::Values(
                           /* 2D: a coarse and a fine lattice side by side (h 0.013 and 0.0065) in a tank */
                           HaloCase{"mixed2d", kCommon + "-sph_dim 2 -sph_domain_lower -0.05,-0.05 -sph_domain_upper 0.5,0.45 -sph_bodies coarse,fine,tank "
                                                         "-coarse_lower 0,0 -coarse_upper 0.3,0.3 -coarse_dp 0.01 -coarse_density 1000 -coarse_sound_speed 20 "
                                                         "-fine_lower 0.3,0 -fine_upper 0.45,0.3 -fine_dp 0.005 -fine_density 1000 -fine_sound_speed 20 "
                                                         "-tank_type wall -tank_shape tank -tank_lower 0,0 -tank_upper 0.45,0.4 -tank_dp 0.01 -tank_density 1000"},
                           /* 3D: one block, 12^3 particles */
                           HaloCase{"block3d", kCommon + "-sph_dim 3 -sph_domain_lower -0.02,-0.02,-0.02 -sph_domain_upper 0.14,0.14,0.14 -sph_bodies water "
                                                         "-water_lower 0,0,0 -water_upper 0.12,0.12,0.12 -water_dp 0.01 -water_density 1000 -water_sound_speed 20"}),
                         [](const ::testing::TestParamInfo<HaloCase> &info) { return std::string(info.param.name); });

} // namespace
