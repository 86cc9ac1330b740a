/*
   Neighbour lists when the smoothing length varies (refinement: blocks of dp, dp/2 and dp/4 side by
   side, h = 1.2 dp), run at 1 and 2 ranks. On every rank, for every owned particle, the lists of
   the search with one cell grid per class of h (src/partition/neighbours.cpp) hold
     - the same set as a brute-force search over all local particles, owned and ghost, with the
       list criterion r_ij < kappa h_ij + skin (walls without wall neighbours), each once;
     - the same set as the single grid of the largest h (-sph_neighbour_classes false) on the same
       particles and ghosts, the search every result before it came from,
   with fewer candidates than the single grid by a stated factor. With one class of h (one h, or h
   within 1.5x) the lists are those of the single grid, in the same order. Checked after set-up
   (particles on their lattices) and after steps of random motion and a forced rebuild (migration,
   new halo, particles off their lattices).
*/
#include <gtest/gtest.h>
#include "../../src/sph/sphimpl.h"
#include "testutil.h"
#include <algorithm>
#include <ostream>
#include <string>
#include <vector>

namespace {
using namespace gsphtest;

#define PCHK(call) ASSERT_EQ((PetscErrorCode)(call), 0) << #call

struct NbrCase {
  const char *name;
  std::string options;
  PetscInt    classes;   /* classes of h the search finds on the rank that holds the most */
  PetscReal   reduction; /* the classes' candidates at most this fraction of the single grid's */
};

void PrintTo(const NbrCase &c, std::ostream *os) { *os << c.name; }

struct Lists {
  std::vector<PetscInt> off, idx;
  PetscInt64            candidates = 0, support = 0;
  PetscInt              classes    = 0;
};

PetscErrorCode Build(SPH sph, PetscBool classes, Lists &L)
{
  PetscFunctionBeginUser;
  sph->nbr_classes = classes;
  PetscCall(SPHNeighboursBuild_Private(sph));
  sph->nbr_classes = PETSC_TRUE;
  L.off            = sph->nbr_off;
  L.idx            = sph->nbr_idx;
  L.candidates     = sph->nbr_candidates;
  L.classes        = sph->nbr_nclass;
  L.support        = 0;
  for (PetscInt i = 0; i < sph->nown; i++)
    for (PetscInt k = L.off[i]; k < L.off[i + 1]; k++) {
      const PetscInt j  = L.idx[k];
      PetscReal      r2 = 0;
      for (PetscInt d = 0; d < sph->dim; d++) r2 += PetscSqr(sph->X[i * sph->bs + d] - sph->X[j * sph->bs + d]);
      const PetscReal hij = 0.5 * (sph->H[i] + sph->H[j]);
      L.support += r2 < PetscSqr(sph->kernel.kappa * hij);
    }
  PetscFunctionReturn(0);
}

std::vector<PetscInt> Sorted(const Lists &L, PetscInt i)
{
  std::vector<PetscInt> v(L.idx.begin() + L.off[i], L.idx.begin() + L.off[i + 1]);
  std::sort(v.begin(), v.end());
  return v;
}

/* The checks of the file header on this rank's particles as they are now. */
void Check(SPH sph, const NbrCase &c, const char *when)
{
  PetscMPIInt rank;
  MPI_Comm_rank(PetscObjectComm((PetscObject)sph), &rank);
  const PetscInt   dim = sph->dim, bs = sph->bs, n = sph->nown, nt = sph->nown + sph->nghost;
  const PetscReal *X = sph->X.data(), *H = sph->H.data(), kappa = sph->kernel.kappa, skin = sph->skin * kappa * sph->hmax;
  Lists            cls, one;

  ASSERT_EQ(Build(sph, PETSC_FALSE, one), 0);
  ASSERT_EQ(Build(sph, PETSC_TRUE, cls), 0); /* last: the solver goes on with these */
  EXPECT_EQ(one.classes, 1);
  PetscInt most;
  MPI_Allreduce(&cls.classes, &most, 1, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)sph));
  EXPECT_EQ(most, c.classes) << when << ": the most classes of h on a rank";
  PetscInt nbad_brute = 0, nbad_single = 0, ndup = 0, first = -1;
  for (PetscInt i = 0; i < n; i++) {
    const bool            wall_i = sph->bparams[sph->B[i]].kind == SPH_BODY_WALL;
    std::vector<PetscInt> brute;
    for (PetscInt j = 0; j < nt; j++) {
      if (j == i || (wall_i && sph->bparams[sph->B[j]].kind == SPH_BODY_WALL)) continue;
      PetscReal r2 = 0;
      for (PetscInt d = 0; d < dim; d++) r2 += (X[i * bs + d] - X[j * bs + d]) * (X[i * bs + d] - X[j * bs + d]);
      const PetscReal rs = 0.5 * kappa * (H[i] + H[j]) + skin;
      if (r2 < rs * rs) brute.push_back(j);
    }
    const std::vector<PetscInt> a = Sorted(cls, i), b = Sorted(one, i);
    if (std::adjacent_find(a.begin(), a.end()) != a.end()) ndup++;
    if (a != brute) {
      nbad_brute++;
      if (first < 0) first = i;
    }
    if (a != b) nbad_single++;
  }
  EXPECT_EQ(nbad_brute, 0) << when << ": rank " << rank << ": particles whose list differs from brute force (first: local " << first << ")";
  EXPECT_EQ(nbad_single, 0) << when << ": rank " << rank << ": particles whose list differs from the single grid's";
  EXPECT_EQ(ndup, 0) << when << ": rank " << rank << ": particles with a neighbour listed twice";
  EXPECT_EQ(cls.support, one.support) << when << ": rank " << rank;
  if (cls.classes == 1) {
    EXPECT_TRUE(cls.off == one.off && cls.idx == one.idx) << when << ": rank " << rank << ": one class of h, but the lists are not the single grid's in its order";
  }
  /* candidates over all ranks (a rank may hold one level only) */
  PetscInt64 loc[3] = {cls.candidates, one.candidates, cls.support}, glob[3];
  MPI_Allreduce(loc, glob, 3, MPIU_INT64, MPI_SUM, PetscObjectComm((PetscObject)sph));
  if (c.classes > 1) {
    EXPECT_LE((PetscReal)glob[0], c.reduction * (PetscReal)glob[1]) << when << ": " << glob[0] << " candidates for " << glob[2] << " pairs against " << glob[1] << " on the single grid";
  }
  if (!rank) printf("  %s, %s: %" PetscInt_FMT " classes: %.2f candidates per pair (single grid %.2f)\n", c.name, when, cls.classes, (double)glob[0] / (double)glob[2], (double)glob[1] / (double)glob[2]);
}

class NeighbourClasses : public ::testing::TestWithParam<NbrCase> {};

TEST_P(NeighbourClasses, SameListsAsBruteForceAndTheSingleGrid)
{
  const NbrCase &c = GetParam();
  OptionsScope   opts(c.options);
  ASSERT_TRUE(opts.ok());
  SPH sph = NULL;
  PCHK(SPHCreate(PETSC_COMM_WORLD, &sph));
  PCHK(SPHSetFromOptions(sph));
  PCHK(SPHSetUp(sph));
  PCHK(Perturb(sph, 0.5, 0.01));
  PCHK(SPHPrepareStep_Private(sph));
  Check(sph, c, "after set-up");
  for (int s = 0; s < 6; s++) PCHK(SPHStep(sph));
  sph->rebuild  = PETSC_TRUE;
  sph->prepared = PETSC_FALSE;
  PCHK(SPHPrepareStep_Private(sph));
  Check(sph, c, "after steps and a rebuild");
  PCHK(SPHDestroy(&sph));
}

/* no gravity; random velocities of 0.5 m/s and a CFL of 0.2 move the particles off their lattices */
const std::string kCommon = "-sph_end_time 1 -sph_cfl 0.2 -sph_h_factor 1.2 ";

/* a water block: -<name>_lower, _upper, _dp */
std::string Fluid(const std::string &name, const std::string &lower, const std::string &upper, const std::string &dp)
{
  return "-" + name + "_lower " + lower + " -" + name + "_upper " + upper + " -" + name + "_dp " + dp + " -" + name + "_density 1000 -" + name + "_sound_speed 20 ";
}

/* three blocks of dp 0.01, 0.005 and 0.0025 in a row along x, touching: 2D 0.08 m squares, 3D 0.04 m cubes */
const std::string kBlocks2d = Fluid("coarse", "0,0", "0.08,0.08", "0.01") + Fluid("medium", "0.08,0", "0.16,0.08", "0.005") + Fluid("fine", "0.16,0", "0.24,0.08", "0.0025");
const std::string kBlocks3d = Fluid("coarse", "0,0,0", "0.04,0.04,0.04", "0.01") + Fluid("medium", "0.04,0,0", "0.08,0.04,0.04", "0.005") + Fluid("fine", "0.08,0,0", "0.12,0.04,0.04", "0.0025");

INSTANTIATE_TEST_SUITE_P(
  Refined, NeighbourClasses,
  ::testing::Values(
    /* 2D, the blocks in a tank of wall particles of dp 0.01 (walls list no walls) */
    NbrCase{"refined2d", kCommon + "-sph_dim 2 -sph_domain_lower -0.05,-0.05 -sph_domain_upper 0.3,0.2 -sph_bodies coarse,medium,fine,tank " + kBlocks2d + "-tank_type wall -tank_shape tank -tank_lower 0,0 -tank_upper 0.24,0.12 -tank_dp 0.01 -tank_density 1000", 3, 0.3},
    NbrCase{"refined3d", kCommon + "-sph_dim 3 -sph_domain_lower -0.02,-0.02,-0.02 -sph_domain_upper 0.14,0.06,0.06 -sph_bodies coarse,medium,fine " + kBlocks3d, 3, 0.2},
    /* periodic along x: the images of the other side are ghosts outside the domain */
    NbrCase{"periodic2d", kCommon + "-sph_dim 2 -sph_domain_lower 0,-0.05 -sph_domain_upper 0.2,0.2 -sph_periodic x -sph_bodies coarse,fine " + Fluid("coarse", "0,0", "0.2,0.06", "0.01") + Fluid("fine", "0,0.06", "0.2,0.1", "0.0025"), 2, 0.3},
    /* two small fine patches in far corners of a large domain: their class's grid would hold 40x more
       cells than particles and gets larger cells */
    NbrCase{"sparse2d", kCommon + "-sph_dim 2 -sph_domain_lower 0,0 -sph_domain_upper 2,2 -sph_bodies coarse,fine1,fine2 " + Fluid("coarse", "0.5,0.5", "1.5,1.5", "0.04") + Fluid("fine1", "0,0", "0.05,0.05", "0.005") + Fluid("fine2", "1.95,1.95", "2,2", "0.005"), 2, 1.0},
    /* h within 1.5x (dp 0.01 and 0.008): one class, the single grid */
    NbrCase{"near_uniform2d", kCommon + "-sph_dim 2 -sph_domain_lower -0.05,-0.05 -sph_domain_upper 0.3,0.2 -sph_bodies a,b " + Fluid("a", "0,0", "0.1,0.1", "0.01") + Fluid("b", "0.1,0", "0.2,0.1", "0.008"), 1, 1.0}),
  [](const ::testing::TestParamInfo<NbrCase> &info) { return std::string(info.param.name); });

} // namespace
