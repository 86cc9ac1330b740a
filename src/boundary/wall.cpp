/*
   Derived per-stage quantities, and the wall boundary condition.

   For every particle D = [p, rho, c, v_eff(3)] is what its neighbours see of it in the pair terms.
   Fluid: p from the Tait EOS, v_eff = v. Wall (fixed dummy particles, Adami, Hu & Adams 2012,
   J. Comput. Phys. 231:7057, eqs. 22-28): the pressure is extrapolated from the fluid neighbours,
     p_w = ( sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf ) / sum_f W_wf,
   clamped at 0 so that walls never pull the fluid; the density follows from the inverse EOS, and
   the velocity seen by the viscous term is 2 v_w - v~ (no-slip) or v~ (free-slip), with
   v~ = sum_f v_f W_wf / sum_f W_wf the Shepard-interpolated fluid velocity and v_w the wall
   particle's own velocity (a moving wall's: its rigid motion, src/boundary/rigid.cpp). The continuity
   equation uses the wall's own (prescribed) velocity. Owned walls are computed here, then sent to
   the ghosts so that every rank sees the owner's value.

   With solids the wall also carries a stress, extrapolated the same way (the generalisation of
   the pressure condition, sigma = -p I for a fluid):
     sigma_w = ( sum_f sigma_f W_wf - I g . sum_f rho_f (x_w - x_f) W_wf ) / sum_f W_wf,
   with its tensile mean part removed so that a wall never pulls on soil.
   D[6..11] is the stress every particle shows its neighbours (Voigt xx yy zz xy yz xz).

   A free-slip wall next to solids mirrors the normal part of the velocity as well: a solid's
   stress evolves with its velocity gradient, to which the wall contributes through v_eff, so a
   wall that copied the soil's normal velocity would add no normal strain rate when the soil
   presses into it (the wall's extrapolated stress alone then holds the soil, lagging by a step:
   a soil column at rest in a free-slip tank starts bouncing). The wall's outward normal n is the
   normalised gradient of its solid and fluid neighbours' kernel sum, n ~ sum_j V_j grad_w W_wj
   (it points from the wall into the material), and
     v_eff = v~ - 2 ((v~ - v_w) . n) n     (free-slip: tangential copied, normal mirrored).
   Next to fluids only the free-slip wall keeps v_eff = v~ (Adami et al.'s condition: the pressure
   keeps the fluid out).

   A wall with interface friction (-<wall>_friction_angle) next to solids takes the free-slip v_eff,
   which only the artificial viscosity reads: in the soil's velocity gradient the wall shows its own
   motion, the soil particle's tangential slip and its own normal velocity, and the tangential
   traction is Coulomb's law (src/sph/rates.cpp). With the wall's own velocity instead, the viscosity of a block sliding
   over the wall's lattice rose and fell with the lattice's phase under each particle, and pumped a
   zig-zag of the bottom layer.
*/
#include "../sph/sphimpl.h"
#include "../sph/traverse.h"

/* The extrapolation to the owned wall particles from their fluid and solid neighbours: a pass of
   the pair traversal (src/sph/traverse.h) over the state, reading W. */
template <int DIM>
struct WallPass {
  static constexpr bool      kF = true, kStop = false;
  static constexpr PetscReal kMax0 = 0;
  const PetscReal     *X, *g, *M;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscReal           *D;
  PetscInt             bs, nd; /* nd: D's stride; the walls' stress (D[6..11]) where it is SPH_DERIVED (solids) */

  struct Local {
    const SPHBodyParams *bi;
    PetscReal            sw, sp, sg, sv[3], ss[6], sn[3];
    PetscBool            solid; /* a solid neighbour */
  };
  bool wantsW() const { return true; }
  bool done(const Local &) const { return false; }
  bool accept(PetscInt, PetscInt j) const { return bp[B[j]].kind != SPH_BODY_WALL; }
  bool begin(PetscInt i, Local &L) const
  {
    L.bi = &bp[B[i]];
    if (L.bi->kind != SPH_BODY_WALL) return false;
    L.sw = L.sp = L.sg = 0;
    L.solid = PETSC_FALSE;
    for (PetscInt d = 0; d < 3; d++) L.sv[d] = L.sn[d] = 0;
    for (PetscInt c = 0; c < 6; c++) L.ss[c] = 0;
    return true;
  }
  void pair(PetscInt, const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal  w = p.W, rhoj = p.rec[2 * DIM];
    const PetscReal *Dj = D + (size_t)p.j * nd;
    PetscReal        gr = 0;
    for (PetscInt d = 0; d < DIM; d++) gr += g[d] * p.r[d];
    L.sw += w;
    L.sp += Dj[0] * w;
    L.sg += rhoj * gr * w;
    for (PetscInt d = 0; d < DIM; d++) L.sv[d] += p.rec[DIM + d] * w;
    if (nd == SPH_DERIVED)
      for (PetscInt c = 0; c < 6; c++) L.ss[c] += Dj[6 + c] * w;
    if (bp[B[p.j]].kind == SPH_BODY_SOLID) L.solid = PETSC_TRUE;
    const PetscReal VF = M[p.j] / rhoj * p.F; /* V_j grad_w W_wj = V_j F x_wj */
    for (PetscInt d = 0; d < DIM; d++) L.sn[d] += VF * p.r[d];
  }
  PetscReal finish(PetscInt i, Local &L) const
  {
    const SPHBodyParams *bi = L.bi;
    PetscReal           *Di = D + (size_t)i * nd;
    const PetscReal     *vw = X + (size_t)i * bs + DIM; /* the wall particle's own velocity (a moving wall's, src/boundary/rigid.cpp) */
    if (L.sw > 0) {
      const PetscReal p = PetscMax(0.0, (L.sp + L.sg) / L.sw);
      if (nd == SPH_DERIVED) {
        for (PetscInt c = 0; c < 6; c++) Di[6 + c] = (L.ss[c] - (c < 3 ? L.sg : 0.0)) / L.sw;
        const PetscReal mean = (Di[6] + Di[7] + Di[8]) / 3.0;
        if (mean > 0)
          for (PetscInt c = 0; c < 3; c++) Di[6 + c] -= mean;
      }
      Di[0] = p;
      Di[1] = SPHTaitDensity(bi, p);
      /* interface friction: free-slip, seen by the artificial viscosity only (src/sph/rates.cpp) */
      const PetscInt slip = bi->tan_delta >= 0 && L.solid ? (PetscInt)SPH_WALL_FREESLIP : bi->slip;
      for (PetscInt d = 0; d < DIM; d++) {
        const PetscReal vt = L.sv[d] / L.sw;
        Di[3 + d]          = slip == SPH_WALL_NOSLIP ? 2.0 * vw[d] - vt : vt;
      }
      if (slip == SPH_WALL_FREESLIP && L.solid) { /* mirror the normal part (see above) */
        PetscReal nn = 0, vn = 0;
        for (PetscInt d = 0; d < DIM; d++) nn += L.sn[d] * L.sn[d];
        if (nn > 0) {
          nn = PetscSqrtReal(nn);
          for (PetscInt d = 0; d < DIM; d++) vn += (Di[3 + d] - vw[d]) * L.sn[d] / nn;
          for (PetscInt d = 0; d < DIM; d++) Di[3 + d] -= 2.0 * vn * L.sn[d] / nn;
        }
      }
    } else {
      for (PetscInt c = 6; c < nd; c++) Di[c] = 0;
      Di[0] = 0;
      Di[1] = bi->rho0;
      for (PetscInt d = 0; d < DIM; d++) Di[3 + d] = vw[d];
    }
    Di[2] = bi->c0;
    return 0;
  }
};

/* D of the owned and ghost particles from X; the owned walls' from their neighbours */
static void DerivedLocal(SPH sph)
{
  const PetscInt   dim = sph->dim, bs = sph->bs, nt = sph->nown + sph->nghost;
  const PetscReal *X   = sph->X.data();
  const PetscInt  *B   = sph->B.data();
  PetscReal       *D   = sph->D.data();

#pragma omp parallel
  {
    PetscInt a0, na, g0, ng;
    SPHThreadRangeWithGhosts(sph, nt, &a0, &na, &g0, &ng);
    for (PetscInt k = 0; k < na + ng; k++) {
      const PetscInt       p  = k < na ? a0 + k : g0 + k - na;
      const SPHBodyParams *b  = &sph->bparams[B[p]];
      const PetscReal     *xp = X + (size_t)p * bs;
      PetscReal           *Dp = D + (size_t)p * sph->nderived;
      if (b->kind == SPH_BODY_WALL) continue;
      Dp[1] = xp[2 * dim];
      Dp[2] = b->c0;
      for (PetscInt d = 0; d < 3; d++) Dp[3 + d] = d < dim ? xp[dim + d] : 0.0;
      if (b->kind == SPH_BODY_SOLID) {
        const PetscReal *sig = xp + SPH_SOFF(dim);
        for (PetscInt c = 0; c < 6; c++) Dp[6 + c] = sig[c];
        Dp[0] = -(sig[0] + sig[1] + sig[2]) / 3.0;
      } else {
        Dp[0] = SPHTaitPressure(b, xp[2 * dim]);
        for (PetscInt c = 6; c < sph->nderived; c++) Dp[c] = c < 9 ? -Dp[0] : 0.0;
      }
    }
  }
  gsph::WithKernel(sph, [&](auto K, auto Dm) {
    constexpr int  DIM = decltype(Dm)::value;
    WallPass<DIM> pass{X, sph->gravity, sph->M.data(), B, sph->bparams, D, bs, sph->nderived};
    gsph::Traverse<DIM>(sph, gsph::StateSource(sph), K, pass);
  });
}

/* The derived quantities of a stage of the step (X, owned and ghosts, is its state): the owned
   particles', then the ghosts' from their owners. */
PetscErrorCode SPHComputeDerived_Private(SPH sph)
{
  PetscFunctionBegin;
  DerivedLocal(sph);
  PetscCall(SPHHaloUpdateDerived_Private(sph));
  PetscFunctionReturn(0);
}

/* The derived quantities of the state between steps, where they are read (the output's wall
   pressure): once per prepared step, not at every step, which computes its own at each stage.
   Not collective: the owned particles' only (the ghosts' are refreshed by the next stage). */
PetscErrorCode SPHDerivedCurrent_Private(SPH sph)
{
  PetscFunctionBegin;
  if (!sph->prepared || sph->derived_current) PetscFunctionReturn(0);
  DerivedLocal(sph);
  sph->derived_current = PETSC_TRUE;
  PetscFunctionReturn(0);
}
