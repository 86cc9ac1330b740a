/*
   The right-hand side of the SPH equations, evaluated by PETSc TS at every stage.

   For a fluid particle i, with x_ij = x_i - x_j, h_ij = (h_i + h_j)/2 (so particles of different h
   interact symmetrically: grad_i W_ij = -grad_j W_ji), F_ij = W'(r_ij, h_ij)/r_ij:
     d rho_i/dt = sum_j m_j (v_i - v_j) . x_ij F_ij                           (continuity)
     d v_i/dt   = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) x_ij F_ij + g (momentum)
     d x_i/dt   = v_i
   Pi_ij is Monaghan's artificial viscosity (Monaghan 1992, ARAA 30:543, eq. 4.2):
     Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2)/rho_ij if v_ij . x_ij < 0, else 0,
     mu_ij = h_ij v_ij . x_ij / (r_ij^2 + 0.01 h_ij^2).
   Density diffusion (delta-SPH, Molteni & Colagrossi 2009, Comput. Phys. Commun. 180:861) with the
   hydrostatic correction of Fourtakas et al. (2019, Comput. Fluids 190:346), fluid pairs only:
     d rho_i/dt += delta h_ij c_ij sum_j (m_j/rho_j) (-2 F_ij) [(rho_j - rho_i) - rho0 g.(x_j - x_i)/c0^2]
   It removes the high-frequency pressure noise of WCSPH without diffusing the hydrostatic profile.
   Each is a pass of the pair traversal (src/sph/traverse.h): a gather loop in which each owned
   particle sums over its own Verlet list and writes only its own rates, so the OpenMP threads need
   no atomics and 1 or 2 threads give the same bits.
*/
#include "sphimpl.h"
#include "traverse.h"
#include "../material/models.h"
#include <omp.h>
#include <type_traits>
#include <algorithm>

/* What a particle's neighbours read of it, packed in one record so the pair loop streams one
   array: x(3) v(3) rho p/rho^2 c h m v_eff(3) kind, friction flag (128 bytes); solid cases add the stress over
   rho^2 (6) and the shear modulus (192 bytes), then, where the phase needs them (the
   accelerations), the artificial-stress tensor R (6) with the particle spacing, and the
   displacement gradient (9) with the displacement (3) of the hourglass stiffness. */
enum { Q_X = 0, Q_V = 3, Q_RHO = 6, Q_PR = 7, Q_C = 8, Q_H = 9, Q_M = 10, Q_VE = 11, Q_KIND = 14, Q_FRIC = 15, Q_BASE = 16 };
/* The drift reads no pressure: its record holds the volume m/rho in p/rho^2's place (a division
   per particle instead of one per pair, the same bits). */
enum { Q_VOL = Q_PR };
/* Neighbour j's volume m/rho from its record: the drift's carries it, the other phases divide. */
template <int PHASE>
static inline PetscReal RecordVolume(const PetscReal *qj)
{
  return PHASE == SPH_RATES_DRIFT ? qj[Q_VOL] : qj[Q_M] / qj[Q_RHO];
}

/* Offsets of a sweep's record: what it carries follows from the case and the phase. */
struct RecordLayout {
  size_t stride;    /* values per particle */
  size_t sig, gsh;  /* solids: stress/rho^2 (6) and the shear modulus */
  size_t art, dp;   /* artificial stress R (6) and the particle spacing, if carried */
  size_t grad, u;   /* hourglass: displacement gradient (9) and displacement (3), if carried */
  bool   solid, has_art, has_grad;
  bool   vol; /* Q_VOL instead of Q_PR (the drift) */
};

static RecordLayout MakeRecordLayout(bool solid, bool art, bool hg, bool vol)
{
  RecordLayout l = {Q_BASE, 0, 0, 0, 0, 0, 0, solid, solid && art, solid && hg, vol};
  if (!solid) return l;
  l.sig = Q_BASE;
  l.gsh = Q_BASE + 6;
  l.stride = Q_BASE + 8;
  if (l.has_art) {
    l.art = l.stride;
    l.dp  = l.stride + 6;
    l.stride += 8;
  }
  if (l.has_grad) {
    l.grad = l.stride;
    l.u    = l.stride + 9;
    l.stride += 12;
  }
  return l;
}

static void PackNeighbourData(SPH sph, const RecordLayout &lay)
{
  const PetscInt   dim = sph->dim, bs = sph->bs, nt = sph->nown + sph->nghost;
  const PetscReal *X = sph->X.data(), *D = sph->D.data(), *M = sph->M.data(), *H = sph->H.data(), *Ug = sph->Ug.data();
  const PetscInt  *B = sph->B.data();
  const size_t     stride = lay.stride;
  /* grown only: the kick's record is longer than the drift's where artificial stress or hourglass
     control is on, and a resize back up would zero the tail, serially, at every phase */
  if (sph->Q.size() < (size_t)nt * stride) sph->Q.resize((size_t)nt * stride);
  sph->qcap_peak = std::max(sph->qcap_peak, sph->Q.capacity());
  PetscReal *Q = sph->Q.data();

#pragma omp parallel
  {
    PetscInt a0, na, g0, ng;
    SPHThreadRangeWithGhosts(sph, nt, &a0, &na, &g0, &ng);
    for (PetscInt w = 0; w < na + ng; w++) {
      const PetscInt   p = w < na ? a0 + w : g0 + w - na;
      const PetscReal *x = X + (size_t)p * bs, *Dp = D + (size_t)p * sph->nderived;
      PetscReal       *q = Q + (size_t)p * stride;
      for (PetscInt d = 0; d < 3; d++) {
        q[Q_X + d]  = d < dim ? x[d] : 0.0;
        q[Q_V + d]  = d < dim ? x[dim + d] : 0.0;
        q[Q_VE + d] = d < dim ? Dp[3 + d] : 0.0;
      }
      q[Q_RHO]  = Dp[1];
      q[Q_PR]   = lay.vol ? M[p] / Dp[1] : Dp[0] / (Dp[1] * Dp[1]); /* Q_VOL or Q_PR */
      q[Q_C]    = Dp[2];
      q[Q_H]    = H[p];
      q[Q_M]    = M[p];
      q[Q_KIND] = (PetscReal)sph->bparams[B[p]].kind;
      q[Q_FRIC] = sph->bparams[B[p]].kind == SPH_BODY_WALL && sph->bparams[B[p]].tan_delta >= 0 ? 1.0 : 0.0; /* a wall with interface friction (SolidPass) */
      if (lay.solid) {
        for (PetscInt k = 0; k < 6; k++) q[lay.sig + k] = Dp[6 + k] / (Dp[1] * Dp[1]);
        q[lay.gsh]     = sph->bparams[B[p]].kind == SPH_BODY_SOLID ? sph->bparams[B[p]].G : 0.0;
        q[lay.gsh + 1] = 0.0;
      }
      if (lay.has_art) { /* solids only: walls and fluids carry no artificial stress */
        gsph::solid::Voigt6 R = gsph::solid::Voigt6::Zero();
        if (sph->bparams[B[p]].kind == SPH_BODY_SOLID) R = gsph::solid::ArtificialStress(Eigen::Map<const gsph::solid::Voigt6>(q + lay.sig), sph->art_eps);
        for (PetscInt k = 0; k < 6; k++) q[lay.art + k] = R(k);
        q[lay.dp]     = sph->bparams[B[p]].dp;
        q[lay.dp + 1] = 0.0;
      }
      if (lay.has_grad) {
        for (PetscInt k = 0; k < 9; k++) q[lay.grad + k] = Ug[(size_t)p * 9 + k];
        for (PetscInt d = 0; d < 3; d++) q[lay.u + d] = d < dim ? x[SPH_UOFF(dim) + d] : 0.0;
      }
    }
  }
}

/* The packed records as a traversal source: the fluid's stride is a constant, the solids' depends on the phase. */
using FluidSource = gsph::RecordSource<Q_BASE, Q_H>;
using SolidSource = gsph::RecordSource<0, Q_H>;

/* Monaghan's Pi_ij (see above) with c_ij = cij, rho_ij = rhoij and v_ij . x_ij = ver, its quadratic
   term where quad: with w = mu_ij/rho_ij = h_ij ver/((r_ij^2 + 0.01 h_ij^2) rho_ij), one division,
     Pi_ij = w (-alpha c_ij + beta mu_ij),  mu_ij = w rho_ij. */
static inline PetscReal ArtificialViscosity(PetscReal alpha, PetscReal beta, PetscReal cij, PetscReal rhoij, PetscReal hij, PetscReal ver, PetscReal r2, bool quad)
{
  const PetscReal w = hij * ver / ((r2 + 0.01 * hij * hij) * rhoij);
  return w * (quad ? -alpha * cij + beta * (w * rhoij) : -alpha * cij);
}

/* The pair sum acc plus gravity and the velocity damping, stored as dv/dt; returns |dv/dt|^2. */
template <int DIM>
static inline PetscReal StoreAcceleration(const PetscReal acc[], const PetscReal g[], PetscReal damp, const PetscReal v[], PetscReal dvdt[])
{
  PetscReal a2 = 0;
  for (PetscInt d = 0; d < DIM; d++) {
    dvdt[d] = acc[d] + (g[d] - damp * v[d]); /* the bracket keeps the rounding of acc += g - damp v */
    a2 += dvdt[d] * dvdt[d];
  }
  return a2;
}

/* Initial rates of particle i: dx/dt = v (not for a moving wall, which its motion law places,
   src/boundary/rigid.cpp), every other rate zero; the kick's and the drift's rows hold no dx/dt
   (RateLayout). */
template <int DIM, int PHASE>
static inline void ClearRates(const PetscReal *qi, const SPHBodyParams *bi, PetscInt bs, PetscReal *fi)
{
  if (PHASE == SPH_RATES_KICK) { /* the kick's rates are dv/dt alone (RateLayout) */
    for (PetscInt d = 0; d < DIM; d++) fi[d] = 0.0;
    return;
  }
  if (PHASE == SPH_RATES_DRIFT) { /* the drift's rates start at the density (RateLayout) */
    for (PetscInt k = 0; k < bs - 2 * DIM; k++) fi[k] = 0.0;
    return;
  }
  for (PetscInt d = 0; d < DIM; d++) fi[d] = bi->rigid ? 0.0 : qi[Q_V + d];
  for (PetscInt d = DIM; d < bs; d++) fi[d] = 0.0;
}

/* Where a phase writes particle i's rates: the whole state's layout (stride bs, dv/dt at DIM); for
   the Verlet kick, which needs only the accelerations, dim values a particle (dv/dt at 0): the
   kick's rates are dim/bs of the state (160 B a particle less in 3D soil); for the Verlet drift,
   whose position rate is the velocity itself (src/sph/verlet.cpp drifts x with the state's v), the
   entries from the density on, bs - 2 dim a particle (state entry k >= 2 dim of row i at
   F[i (bs - 2 dim) + k - kLead]): the swarm field SPH_FIELD_DRIFT, which travels with the particles. */
template <int DIM, int PHASE>
struct RateLayout {
  static constexpr PetscInt kVel  = PHASE == SPH_RATES_KICK ? 0 : DIM;
  static constexpr PetscInt kLead = PHASE == SPH_RATES_DRIFT ? 2 * DIM : 0; /* the state's entry of a drift row's first value */
  static PetscInt           Stride(PetscInt bs) { return PHASE == SPH_RATES_KICK ? DIM : (PHASE == SPH_RATES_DRIFT ? bs - 2 * DIM : bs); }
  static PetscReal         *Row(PetscReal *F, PetscInt i, PetscInt bs) { return F + (size_t)i * Stride(bs); }
};

/* The reaction on the walls (src/boundary/rigid.cpp): a wall pair's contribution a_ij to dv_i/dt
   puts -m_i a_ij on the wall body of particle j, with its moment (x_j - c) x (-m_i a_ij) about the
   body's reference point c. The pair loop sums a run of particle i's pairs with one wall body in
   registers (Local), unscaled, and appends it to its thread's list when the body changes and in
   finish(): no per-particle rows to zero and sum (48 bytes per particle and wall body). The pairs
   with walls are walked apart from the main sum (the traversal's walk of the wall sub-lists,
   src/sph/traverse.h). */
struct WallReaction {
  std::vector<SPHWallReaction_Private> *out; /* per thread; NULL: no wall body or not a kick */
  const PetscReal                      *cref;
  const PetscInt                       *woff; /* owned: the wall sub-lists (src/partition/neighbours.cpp) */
  bool Wants(PetscInt i) const { return out && woff[i + 1] > woff[i]; }
  struct Acc {
    PetscReal s[6]; /* sum a_ij and sum (x_j - c) x a_ij over the run's pairs */
    PetscInt  slot; /* the run's wall body; -1: none */
  };
  static void Start(Acc &A)
  {
    A.slot = -1;
    for (PetscInt k = 0; k < 6; k++) A.s[k] = 0;
  }
  void Flush(Acc &A, PetscInt i, PetscReal mi) const
  {
    SPHWallReaction_Private e;
    e.i    = i;
    e.slot = A.slot;
    for (PetscInt k = 0; k < 6; k++) e.f[k] = -mi * A.s[k];
    out[omp_get_thread_num()].push_back(e);
    A.slot = -1;
  }
  template <int DIM>
  void Add(Acc &A, PetscInt i, PetscInt slot, const PetscReal *xj, PetscReal mi, const PetscReal ai[3]) const
  {
    if (slot != A.slot) {
      if (A.slot >= 0) Flush(A, i, mi);
      A.slot = slot;
      for (PetscInt k = 0; k < 6; k++) A.s[k] = 0;
    }
    const PetscReal *c = cref + 3 * slot;
    PetscReal        a[3] = {0, 0, 0};
    for (PetscInt d = 0; d < DIM; d++) {
      a[d] = xj[d] - c[d];
      A.s[d] += ai[d];
    }
    A.s[3] += a[1] * ai[2] - a[2] * ai[1];
    A.s[4] += a[2] * ai[0] - a[0] * ai[2];
    A.s[5] += a[0] * ai[1] - a[1] * ai[0];
  }
  void Finish(Acc &A, PetscInt i, PetscReal mi) const
  {
    if (A.slot >= 0) Flush(A, i, mi);
  }
  /* a force f on the body of slot, applied at x (interface friction: per particle, not per pair) */
  void Push(PetscInt i, PetscInt slot, const PetscReal x[3], const PetscReal f[3]) const
  {
    const PetscReal        *c = cref + 3 * slot;
    const PetscReal         a[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    SPHWallReaction_Private e;
    e.i    = i;
    e.slot = slot;
    for (PetscInt d = 0; d < 3; d++) e.f[d] = f[d];
    e.f[3] = a[1] * f[2] - a[2] * f[1];
    e.f[4] = a[2] * f[0] - a[0] * f[2];
    e.f[5] = a[0] * f[1] - a[1] * f[0];
    out[omp_get_thread_num()].push_back(e);
  }
};

/* Fluid particles: continuity, momentum with pressure and artificial viscosity, delta-SPH. */
/* What a particle of a block gets from the pairs its block's earlier particles took once
   (traverse.h, kSym), the least each phase needs: the block's buffer of them is on the walk's stack
   and in its cache beside the records. */
template <int DIM>
struct SymAcc { /* the kicks: the acceleration */
  PetscReal a[DIM];
  void      zero()
  {
    for (PetscInt d = 0; d < DIM; d++) a[d] = 0;
  }
};
struct SymRho { /* the fluid drift: the density rate */
  PetscReal drho;
  void      zero() { drho = 0; }
};
template <int DIM>
struct SymGrad { /* the solid drift: the velocity gradient, the correction matrix, the density rate */
  PetscReal L[DIM][DIM], G[DIM][DIM], drho;
  void      zero()
  {
    for (PetscInt x = 0; x < DIM; x++)
      for (PetscInt y = 0; y < DIM; y++) L[x][y] = G[x][y] = 0;
    drho = 0;
  }
};

template <int DIM, int PHASE>
struct FluidPass {
  static constexpr bool      kF = true, kStop = false;
  static constexpr PetscReal kMax0 = 0;
  const PetscReal     *Q;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscReal           *F;
  PetscInt             bs;
  PetscReal            alpha, beta, damp, delta, g[3];
  WallReaction         react; /* kick phases with wall bodies (react.out != NULL) */

  struct Local {
    const PetscReal     *qi;
    const SPHBodyParams *bi;
    PetscReal            rhoi, pri, ci, dcoef, acc[3], drho;
    WallReaction::Acc    R;
  };
  static constexpr bool kWalls = PHASE != SPH_RATES_DRIFT; /* the reaction on the walls */
  bool wantsW() const { return false; }
  bool accept(PetscInt, PetscInt) const { return true; }
  bool done(const Local &) const { return false; }
  bool begin(PetscInt i, Local &L)
  {
    L.qi = Q + (size_t)i * Q_BASE;
    L.bi = &bp[B[i]];
    ClearRates<DIM, PHASE>(L.qi, L.bi, bs, RateLayout<DIM, PHASE>::Row(F, i, bs));
    if (L.bi->kind != SPH_BODY_FLUID) return false;
    L.rhoi   = L.qi[Q_RHO];
    L.pri    = L.qi[Q_PR];
    L.ci     = L.qi[Q_C];
    L.dcoef  = L.bi->rho0 / (L.bi->c0 * L.bi->c0);
    L.acc[0] = L.acc[1] = L.acc[2] = 0;
    L.drho   = 0;
    return true;
  }
  /* the pair's pressure and viscous acceleration of i: s x_ij */
  PetscReal Momentum(const gsph::Pair<DIM> &p, const Local &L) const { return p.rec[Q_M] * MomentumTerm(p, L); }
  /* the same over m_j, symmetric in i and j: -(P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) F_ij */
  PetscReal MomentumTerm(const gsph::Pair<DIM> &p, const Local &L) const
  {
    const PetscReal *qi = L.qi, *qj = p.rec;
    const PetscReal  rhoj = qj[Q_RHO], hij = p.hij;
    PetscReal        ver = 0;
    for (PetscInt d = 0; d < DIM; d++) ver += (qi[Q_V + d] - qj[Q_VE + d]) * p.r[d];
    /* computed for every pair and selected: approaching or not is a coin toss for the branch predictor */
    const PetscReal Pi = ArtificialViscosity(alpha, beta, 0.5 * (L.ci + qj[Q_C]), 0.5 * (L.rhoi + rhoj), hij, ver, p.r2, true);
    const PetscReal pt = L.pri + qj[Q_PR] + (ver < 0 ? Pi : 0.0);
    return -pt * p.F;
  }
  /* The kick and the drift take a pair once inside a block (traverse.h, kSym) between particles of
     fluid bodies. The momentum term is m_j t x_ij with t = -(P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) F_ij,
     symmetric in i and j, so m_i a_ij = -m_j a_ji. The continuity term, m_j (v_i - v_j).x_ij F_ij, is
     the same for j with m_i; the density diffusion's, delta h c V_j (-2 F) ((rho_j - rho_i) -
     rho0/c0^2 g.(x_j - x_i)), changes sign for j, with V_i and j's body's rho0/c0^2. */
  static constexpr bool kSym = PHASE == SPH_RATES_KICK || PHASE == SPH_RATES_DRIFT;
  using Sym = std::conditional_t<PHASE == SPH_RATES_KICK, SymAcc<DIM>, SymRho>;
  bool symmetric(const PetscReal *qj) const { return qj[Q_KIND] == (PetscReal)SPH_BODY_FLUID; }
  void addSym(Local &L, const Sym &si) const
  {
    if constexpr (PHASE == SPH_RATES_KICK) {
      for (PetscInt d = 0; d < DIM; d++) L.acc[d] += si.a[d];
    } else L.drho += si.drho;
  }
  void pairSym(PetscInt, const gsph::Pair<DIM> &p, Local &L, Sym &sj) const
  {
    const PetscReal *qi = L.qi, *qj = p.rec;
    const PetscReal  mi = qi[Q_M], mj = qj[Q_M], Fij = p.F;
    if constexpr (PHASE == SPH_RATES_DRIFT) {
      PetscReal vr = 0;
      for (PetscInt d = 0; d < DIM; d++) vr += (qi[Q_V + d] - qj[Q_V + d]) * p.r[d];
      L.drho += mj * vr * Fij;
      sj.drho += mi * vr * Fij;
      if (delta > 0) {
        PetscReal gx = 0;
        for (PetscInt d = 0; d < DIM; d++) gx -= g[d] * p.r[d]; /* g.(x_j - x_i) */
        const SPHBodyParams *bj = &bp[B[p.j]];
        const PetscReal      s  = delta * p.hij * 0.5 * (L.ci + qj[Q_C]) * (-2.0 * Fij), drj = qj[Q_RHO] - L.rhoi;
        L.drho += s * RecordVolume<PHASE>(qj) * (drj - L.dcoef * gx);
        sj.drho -= s * RecordVolume<PHASE>(qi) * (drj - bj->rho0 / (bj->c0 * bj->c0) * gx);
      }
    } else {
      const PetscReal t = MomentumTerm(p, L);
      for (PetscInt d = 0; d < DIM; d++) {
        L.acc[d] += mj * t * p.r[d];
        sj.a[d] -= mi * t * p.r[d];
      }
    }
  }
  void pair(PetscInt, const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal *qi = L.qi, *qj = p.rec;
    const PetscReal  mj = qj[Q_M], rhoj = qj[Q_RHO], hij = p.hij, Fij = p.F;
    if (PHASE != SPH_RATES_KICK) {
      PetscReal vr = 0;
      for (PetscInt d = 0; d < DIM; d++) vr += (qi[Q_V + d] - qj[Q_V + d]) * p.r[d];
      L.drho += mj * vr * Fij;
      if (delta > 0 && qj[Q_KIND] == (PetscReal)SPH_BODY_FLUID) {
        PetscReal gx = 0;
        for (PetscInt d = 0; d < DIM; d++) gx -= g[d] * p.r[d]; /* g.(x_j - x_i) */
        const PetscReal Vj = RecordVolume<PHASE>(qj);
        L.drho += delta * hij * 0.5 * (L.ci + qj[Q_C]) * Vj * (-2.0 * Fij) * ((rhoj - L.rhoi) - L.dcoef * gx);
      }
    }
    if (PHASE == SPH_RATES_ALL || PHASE == SPH_RATES_KICK) {
      const PetscReal s = Momentum(p, L);
      for (PetscInt d = 0; d < DIM; d++) L.acc[d] += s * p.r[d];
    }
  }
  bool walls(PetscInt, Local &L) const
  {
    if (!react.out) return false;
    WallReaction::Start(L.R);
    return true;
  }
  void pairWall(PetscInt i, const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal s     = Momentum(p, L);
    PetscReal       ai[3] = {0, 0, 0};
    for (PetscInt d = 0; d < DIM; d++) ai[d] = s * p.r[d];
    react.Add<DIM>(L.R, i, bp[B[p.j]].wslot, p.rec + Q_X, L.qi[Q_M], ai);
  }
  PetscReal finish(PetscInt i, Local &L) const
  {
    PetscReal *fi = RateLayout<DIM, PHASE>::Row(F, i, bs), a2 = 0;
    if (PHASE == SPH_RATES_ALL || PHASE == SPH_RATES_KICK) {
      a2 = StoreAcceleration<DIM>(L.acc, g, damp, L.qi + Q_V, fi + RateLayout<DIM, PHASE>::kVel);
      if (react.Wants(i)) react.Finish(L.R, i, L.qi[Q_M]);
    }
    if (PHASE != SPH_RATES_KICK) fi[2 * DIM - RateLayout<DIM, PHASE>::kLead] = L.drho;
    return a2;
  }
};

/* Kernel gradient correction of the velocity gradient (Randles & Libersky 1996, CMAME 139:375;
   Bonet & Lok 1999, CMAME 180:97): with G = sum_j V_j (x_j - x_i) (x) grad_i W_ij, which is I where
   the support is full, the corrected gradient G^-1 grad W reproduces linear velocity fields exactly,
   also at free surfaces, where the plain sum underestimates the strain rate (a cantilever is then too
   soft). L = L_raw G^-1. Left uncorrected where G is far from I (det G < 0.1^dim: a particle with
   few neighbours, e.g. a splash), where the inverse would amplify noise; the threshold admits the
   edges and corners of a body (in 3D G is about diag(1/4) at an edge, det 0.016, and 1/8 at a
   corner), where the correction matters most. */
template <int DIM>
static inline void CorrectGradient(const PetscReal G[3][3], PetscReal L[3][3])
{
  PetscReal Gi[3][3];
  if (DIM == 2) {
    const PetscReal det = G[0][0] * G[1][1] - G[0][1] * G[1][0];
    if (!(det > 1e-2)) return;
    Gi[0][0] = G[1][1] / det;
    Gi[0][1] = -G[0][1] / det;
    Gi[1][0] = -G[1][0] / det;
    Gi[1][1] = G[0][0] / det;
  } else {
    const PetscReal c00 = G[1][1] * G[2][2] - G[1][2] * G[2][1], c01 = G[1][2] * G[2][0] - G[1][0] * G[2][2], c02 = G[1][0] * G[2][1] - G[1][1] * G[2][0];
    const PetscReal det = G[0][0] * c00 + G[0][1] * c01 + G[0][2] * c02;
    if (!(det > 1e-3)) return;
    Gi[0][0] = c00 / det;
    Gi[1][0] = c01 / det;
    Gi[2][0] = c02 / det;
    Gi[0][1] = (G[0][2] * G[2][1] - G[0][1] * G[2][2]) / det;
    Gi[1][1] = (G[0][0] * G[2][2] - G[0][2] * G[2][0]) / det;
    Gi[2][1] = (G[0][1] * G[2][0] - G[0][0] * G[2][1]) / det;
    Gi[0][2] = (G[0][1] * G[1][2] - G[0][2] * G[1][1]) / det;
    Gi[1][2] = (G[0][2] * G[1][0] - G[0][0] * G[1][2]) / det;
    Gi[2][2] = (G[0][0] * G[1][1] - G[0][1] * G[1][0]) / det;
  }
  PetscReal Lc[3][3];
  for (PetscInt a = 0; a < DIM; a++)
    for (PetscInt b = 0; b < DIM; b++) {
      Lc[a][b] = 0;
      for (PetscInt c = 0; c < DIM; c++) Lc[a][b] += L[a][c] * Gi[c][b];
    }
  for (PetscInt a = 0; a < DIM; a++)
    for (PetscInt b = 0; b < DIM; b++) L[a][b] = Lc[a][b];
}

/* Solids (Bui et al. 2008): the same pair sums with the full stress tensor, and the velocity
   gradient for the constitutive update. With x_ij = x_i - x_j and grad_i W_ij = F_ij x_ij:
     d v_i/dt   = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I) . x_ij F_ij + g
     L_i        = sum_j (m_j/rho_j) (v_j - v_i) (x) x_ij F_ij      (L_ab = d v_a / d x_b)
     d sigma/dt, d history/dt = the body's model (src/material/models.h) at (sigma_i, L_i)
     d eps/dt   = (L + L^T)/2,  d u/dt = v.
   Neighbours are seen through their packed record: walls with their extrapolated stress and the
   no-slip velocity (the rough floor), fluids with -p I.
   Artificial viscosity in solids (-sph_av_expansion, default on): the linear term -alpha c mu acts
   on separating pairs as well as on approaching ones, so that it is a viscosity (a Kelvin-Voigt
   damping of the particle-scale elastic oscillations) rather than a shock switch; the quadratic
   term stays compression-only. Without it, with a non-dissipative integrator, those oscillations
   persist and fluidise a frictional soil: the aluminium-bar collapse then runs to 0.50 m instead
   of 0.39 m (doc/validation.md); RK3's own numerical damping had hidden this.
   Artificial stress (-sph_artificial_stress): m_j (R_i + R_j) f_ij^n grad W with f_ij = W(r)/W(dp).
   Hourglass stiffness (-sph_hourglass): the part of the pair's relative displacement that the mean
   displacement gradient does not predict, d_ij = u_ij - (H_i + H_j)/2 x_ij, resisted with
   m_j xi (G_i + G_j)/(rho_i rho_j) F_ij d_ij.
   Interface friction (FRIC: a wall with -<wall>_friction_angle delta, -<wall>_adhesion c_a, against
   solids): the pairs of a solid particle i with such walls are taken apart (the wall walk), with n_i
   the unit normal out of the wall at i, n_i = -g_i/|g_i|, g_i = sum_w V_w grad_i W_iw (the gradient
   of the wall's kernel sum at i: exact on a plane lattice, the bisector at a corner, and turning
   with a body):
   - kinematics: in the velocity gradient each such pair sees v_w' = v_w + v_rel - (v_rel.n_i) n_i,
     v_rel = v_i - v_w(x_i) with v_w(x_i) the wall's velocity at i (a rigid body's V + w x (x_i - c)):
     the wall's own motion (a turning body's spin, no strain), i's tangential slip, and the wall's
     normal velocity (as continuity, which keeps v_w): the wall resists the normal approach and
     adds no tangential shearing;
   - tractions: of the wall pairs' acceleration a_w (stress, artificial viscosity) only the normal
     part a_N = (a_w.n_i) n_i is kept (the wall particles' own normals, from their body's kernel sum,
     were tried for a corner's two faces and dropped: along the sharpened edge of the cutting blade
     their scatter made its forces erratic); the tangential one is Coulomb's law per particle, f,
     which sticks (stops
     i's tangential velocity relative to the wall, v_t, and cancels the tangential part a_t of every
     other acceleration of i) while that takes less than the interface's strength,
       f = -(a_t + v_t/tau),  tau = h_i/c_i (a few steps: the residual slip decays smoothly),
     and otherwise slips along the same direction (then about -v_t) with
       |f| = (c_a + tan(delta) s_i) A_i/m_i,
     A_i = 2 V_i |g_i| i's share of the interface's area (the sum over the particles next to a plane
     of V_i |g_i| is half its area: 0.198 m for a 0.2 m block), and s_i the friction law's normal
     stress: a state variable (the last history slot) that follows the interface's normal stress
     sigma_n = max(-n_i.(sigma_i + sigma_w~)/2.n_i, 0) (the mean of i's and of its wall neighbours'
     weighted extrapolated stress: the interface lies between them) over a slip length,
       d s_i/dt = (|v_t|/l + c_i/N)/h_i (sigma_n - s_i)
     (the Prakash-Clifton law, Prakash 1998, J. Tribol. 120:97; Ranjith & Rice 2001, J. Mech. Phys.
     Solids 49:341: over a slip of l = -sph_friction_slip_length smoothing lengths, and at rest over
     N = -sph_friction_rest_time acoustic times h/c, slow against a particle's vibration and fast
     against a quasi-static loading); s_i = sigma_n at the start, and relaxes to 0 off the walls.
     A friction that follows sigma_n at once makes steady sliding of an elastic body unstable at
     the particle scale (Adams 1995, J. Appl. Mech. 62:867): measured here, the bottom layer of a
     block sliding at delta = 10 deg zig-zagged with alternating normal forces 25 times its weight,
     and the friction those fed stopped the block within 0.12 s (analytical: still sliding).
   -m_i (a_N + f) goes on the wall bodies, at the mean position of i's wall neighbours, shared
   by their weights. delta = 0 without adhesion: a smooth wall. The stick is a demand, not a
   velocity condition, so there is no stick-slip chatter from step to step; its error is the wall's
   own acceleration (a body driven by the soil), which the v_t/tau term absorbs. */
template <class Kernel, int DIM, int PHASE, bool FRIC>
struct SolidPass {
  static constexpr bool      kF = true, kStop = false;
  static constexpr PetscReal kMax0 = 0;
  const PetscReal     *Q, *X;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscReal           *F;
  PetscInt             bs;
  RecordLayout         lay;
  PetscReal            alpha, beta, damp, g[3], aeps, an, xi;
  PetscBool            correct, symav;
  Kernel               kernel;
  WallReaction         react; /* kick phases with wall bodies (react.out != NULL) */
  PetscInt             fslot; /* FRIC: the state offset of the interface normal stress */
  PetscReal            flen, frest;
  PetscBool            finit;

  /* particle i's pairs with frictional walls (FRIC) */
  struct Fric {
    PetscReal ws, gw[3], aw[3], vw[3]; /* sum of the weights -V_w F_iw, g_i, sum a_w, weighted velocity of the walls that are not rigid */
    PetscReal sg[6];                   /* weighted wall stress (Voigt): the interface's normal stress */
    PetscReal Mv[DIM][DIM];            /* sum V_w F_iw v_w (x) x_iw (the wall's share of the velocity gradient, Friction) */
    PetscInt  ns, slot[4], body[4];    /* the wall bodies: reaction slot, body (the fourth takes any further ones) */
    PetscReal sw[4], sx[4][3];         /* their weights and weighted positions */
  };
  struct NoFric {};
  struct Local {
    const PetscReal     *qi, *ui;
    const SPHBodyParams *bi;
    PetscReal            vi[DIM], rhoi, ci, acc[3], drho, L[3][3], G[3][3];
    WallReaction::Acc    R;
    std::conditional_t<FRIC, Fric, NoFric> fr;
  };
  static constexpr bool kWalls = PHASE != SPH_RATES_DRIFT || FRIC; /* the reaction on the walls; the frictional walls' pairs */
  static bool           Frictional(const PetscReal *qj, const Local &L) { return FRIC && qj[Q_FRIC] != 0 && L.bi->kind == SPH_BODY_SOLID; } /* fluids keep the wall's -wall_slip */
  bool wantsW() const { return aeps > 0; }
  bool accept(PetscInt, PetscInt) const { return true; }
  bool done(const Local &) const { return false; }
  bool begin(PetscInt i, Local &L)
  {
    L.qi = Q + (size_t)i * lay.stride;
    L.ui = X + (size_t)i * bs;
    L.bi = &bp[B[i]];
    PetscReal *fi = RateLayout<DIM, PHASE>::Row(F, i, bs);
    ClearRates<DIM, PHASE>(L.qi, L.bi, bs, fi);
    if (PHASE != SPH_RATES_KICK)
      for (PetscInt d = 0; d < DIM; d++) fi[SPH_UOFF(DIM) - RateLayout<DIM, PHASE>::kLead + d] = L.qi[Q_V + d]; /* displacement */
    if (L.bi->kind == SPH_BODY_WALL) return false;
    for (PetscInt d = 0; d < DIM; d++) L.vi[d] = L.qi[Q_V + d];
    L.rhoi   = L.qi[Q_RHO];
    L.ci     = L.qi[Q_C];
    L.acc[0] = L.acc[1] = L.acc[2] = 0;
    L.drho = 0;
    for (PetscInt a = 0; a < 3; a++)
      for (PetscInt b = 0; b < 3; b++) L.L[a][b] = L.G[a][b] = 0;
    if constexpr (FRIC) L.fr.ws = 0;
    return true;
  }
  /* the pair's stress, artificial viscosity and artificial stress acceleration of i */
  void Momentum(const gsph::Pair<DIM> &p, const Local &L, PetscReal ai[3]) const
  {
    PetscReal t[3];
    MomentumTerm(p, L, t);
    for (PetscInt a = 0; a < DIM; a++) ai[a] = p.rec[Q_M] * t[a];
  }
  /* the same over m_j: (S_i + S_j + f^n (R_i + R_j) - Pi I) x_ij F_ij, S = sigma/rho^2, symmetric in
     i and j but for x_ij, so m_i a_ij = -m_j a_ji */
  void MomentumTerm(const gsph::Pair<DIM> &p, const Local &L, PetscReal t[3]) const
  {
    /* Voigt index of the tensor component (a, b): xx yy zz xy yz xz */
    static const int vi[3][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}};
    const PetscReal *qi = L.qi, *qj = p.rec;
    const PetscReal  hij = p.hij, Fij = p.F, rhoj = qj[Q_RHO];
    PetscReal        ver = 0;
    for (PetscInt a = 0; a < DIM; a++) ver += (L.vi[a] - qj[Q_VE + a]) * p.r[a];
    PetscReal Pi = 0;
    if (ver < 0 || symav) Pi = ArtificialViscosity(alpha, beta, 0.5 * (L.ci + qj[Q_C]), 0.5 * (L.rhoi + rhoj), hij, ver, p.r2, ver < 0); /* solids: the linear term also damps separating pairs (a viscosity, see above) */
    PetscReal fn = 0;
    if (aeps > 0) { /* artificial stress, f = W(r)/W(dp) */
      const PetscReal dpij = 0.5 * (qi[lay.dp] + qj[lay.dp]);
      fn = PetscPowReal(p.W / kernel.W(dpij, hij), an);
    }
    for (PetscInt a = 0; a < DIM; a++) {
      PetscReal sr = -Pi * p.r[a];
      for (PetscInt b = 0; b < DIM; b++) sr += (qi[lay.sig + vi[a][b]] + qj[lay.sig + vi[a][b]] + (aeps > 0 ? fn * (qi[lay.art + vi[a][b]] + qj[lay.art + vi[a][b]]) : 0.0)) * p.r[b];
      t[a] = sr * Fij;
    }
  }
  /* The hourglass stiffness between solids over m_j, added to t: xi (G_i + G_j)/(rho_i rho_j) F_ij
     d_ij, d_ij = u_ij - (H_i + H_j)/2 x_ij (antisymmetric: d_ji = -d_ij) */
  void HourglassTerm(const gsph::Pair<DIM> &p, const Local &L, PetscReal t[3]) const
  {
    const PetscReal *qi = L.qi, *qj = p.rec;
    if (!(xi > 0 && L.bi->kind == SPH_BODY_SOLID && qj[Q_KIND] == (PetscReal)SPH_BODY_SOLID)) return;
    const PetscReal *Hi = qi + lay.grad, *Hj = qj + lay.grad, *uj = qj + lay.u;
    const PetscReal  s = xi * (L.bi->G + qj[lay.gsh]) / (L.rhoi * qj[Q_RHO]) * p.F;
    for (PetscInt a = 0; a < DIM; a++) {
      PetscReal e = L.ui[SPH_UOFF(DIM) + a] - uj[a];
      for (PetscInt b = 0; b < DIM; b++) e -= 0.5 * (Hi[3 * a + b] + Hj[3 * a + b]) * p.r[b];
      t[a] += s * e;
    }
  }
  /* The kick and the drift take a pair once inside a block (traverse.h, kSym). The kick's momentum
     terms are antisymmetric (above), and so is the hourglass force, m_j xi (G_i + G_j)/(rho_i rho_j)
     F_ij d_ij with d_ji = -d_ij. The drift's terms share T = (v_j - v_i) (x) x_ij F_ij and
     R = x_ij (x) x_ij F_ij: L_i += V_j T, L_j += V_i T, G_i -= V_j R, G_j -= V_i R, and the density
     rates m_j and m_i times -tr T. Walls keep their pairs one-sided (their rates are not formed). */
  static constexpr bool kSym = PHASE == SPH_RATES_KICK || PHASE == SPH_RATES_DRIFT;
  using Sym = std::conditional_t<PHASE == SPH_RATES_KICK, SymAcc<DIM>, SymGrad<DIM>>;
  bool symmetric(const PetscReal *qj) const { return qj[Q_KIND] != (PetscReal)SPH_BODY_WALL; }
  void addSym(Local &L, const Sym &si) const
  {
    if constexpr (PHASE == SPH_RATES_KICK) {
      for (PetscInt a = 0; a < DIM; a++) L.acc[a] += si.a[a];
    } else {
      for (PetscInt a = 0; a < DIM; a++)
        for (PetscInt b = 0; b < DIM; b++) {
          L.L[a][b] += si.L[a][b];
          L.G[a][b] += si.G[a][b];
        }
      L.drho += si.drho;
    }
  }
  void pairSym(PetscInt, const gsph::Pair<DIM> &p, Local &L, Sym &sj) const
  {
    const PetscReal *qi = L.qi, *qj = p.rec;
    const PetscReal  mi = qi[Q_M], mj = qj[Q_M];
    if constexpr (PHASE == SPH_RATES_DRIFT) {
      const PetscReal Vi = RecordVolume<PHASE>(qi), Vj = RecordVolume<PHASE>(qj);
      PetscReal       vr = 0;
      for (PetscInt a = 0; a < DIM; a++) {
        const PetscReal dv = qj[Q_V + a] - L.vi[a];
        vr -= dv * p.r[a];
        for (PetscInt b = 0; b < DIM; b++) {
          const PetscReal T = dv * p.r[b] * p.F;
          L.L[a][b] += Vj * T;
          sj.L[a][b] += Vi * T;
          if (correct) {
            const PetscReal R = p.r[a] * p.r[b] * p.F;
            L.G[a][b] -= Vj * R;
            sj.G[a][b] -= Vi * R;
          }
        }
      }
      L.drho += mj * vr * p.F;
      sj.drho += mi * vr * p.F;
    } else {
      PetscReal t[3];
      MomentumTerm(p, L, t);
      HourglassTerm(p, L, t);
      for (PetscInt a = 0; a < DIM; a++) {
        L.acc[a] += mj * t[a];
        sj.a[a] -= mi * t[a];
      }
    }
  }
  void pair(PetscInt, const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal *qj = p.rec;
    const PetscReal  Fij = p.F, mj = qj[Q_M], Vj = RecordVolume<PHASE>(qj);
    if (Frictional(qj, L)) return; /* the wall walk's (FrictionPair) */
    if (PHASE != SPH_RATES_KICK) {
      PetscReal vr = 0;
      for (PetscInt a = 0; a < DIM; a++) {
        vr += (L.vi[a] - qj[Q_V + a]) * p.r[a];
        for (PetscInt b = 0; b < DIM; b++) {
          L.L[a][b] += Vj * (qj[Q_VE + a] - L.vi[a]) * p.r[b] * Fij;
          if (correct) L.G[a][b] -= Vj * p.r[a] * p.r[b] * Fij;
        }
      }
      L.drho += mj * vr * Fij;
    }
    if (PHASE == SPH_RATES_ALL || PHASE == SPH_RATES_KICK) {
      PetscReal t[3];
      MomentumTerm(p, L, t);
      HourglassTerm(p, L, t);
      for (PetscInt a = 0; a < DIM; a++) L.acc[a] += mj * t[a];
    }
  }
  bool walls(PetscInt, Local &L) const
  {
    if constexpr (FRIC) {
      Fric &f = L.fr; /* f.ws: zeroed in begin() */
      f.ns = 0;
      for (PetscInt d = 0; d < 3; d++) f.gw[d] = f.aw[d] = f.vw[d] = 0;
      for (PetscInt c = 0; c < 6; c++) f.sg[c] = 0;
      for (PetscInt a = 0; a < DIM; a++)
        for (PetscInt b = 0; b < DIM; b++) f.Mv[a][b] = 0;
    }
    if (react.out) WallReaction::Start(L.R);
    return FRIC || react.out;
  }
  /* a pair with a frictional wall: sums for the normal, the wall's share of the velocity gradient,
     the interface's normal stress (these two for the stress and density rates only), the contact */
  void FrictionPair(const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal *qj = p.rec;
    const PetscReal  VF = RecordVolume<PHASE>(qj) * p.F, w = -VF;
    Fric            &f  = L.fr;
    PetscInt         k, slot = bp[B[p.j]].wslot;
    for (k = 0; k < f.ns && f.slot[k] != slot; k++) {}
    if (k == f.ns) {
      if (f.ns < 4) {
        f.slot[f.ns]   = slot;
        f.body[f.ns++] = B[p.j];
        f.sw[k]        = 0;
        for (PetscInt d = 0; d < 3; d++) f.sx[k][d] = 0;
      } else k = 3;
    }
    f.ws += w;
    f.sw[k] += w;
    if (PHASE != SPH_RATES_KICK) {
      const PetscReal r2 = qj[Q_RHO] * qj[Q_RHO] * w; /* the record holds sigma/rho^2 */
      for (PetscInt c = 0; c < 6; c++) f.sg[c] += r2 * qj[lay.sig + c];
    }
    for (PetscInt d = 0; d < DIM; d++) {
      f.gw[d] += VF * p.r[d];
      if (!bp[B[p.j]].rigid) f.vw[d] += w * qj[Q_V + d];
      f.sx[k][d] += w * qj[Q_X + d];
    }
    if (PHASE != SPH_RATES_KICK) {
      PetscReal vr = 0;
      for (PetscInt a = 0; a < DIM; a++) {
        vr += (L.vi[a] - qj[Q_V + a]) * p.r[a];
        for (PetscInt b = 0; b < DIM; b++) {
          f.Mv[a][b] += VF * qj[Q_V + a] * p.r[b];
          if (correct) L.G[a][b] -= VF * p.r[a] * p.r[b];
        }
      }
      L.drho += qj[Q_M] * vr * p.F;
    }
    if (PHASE != SPH_RATES_DRIFT) {
      PetscReal ai[3] = {0, 0, 0};
      Momentum(p, L, ai);
      for (PetscInt d = 0; d < DIM; d++) f.aw[d] += ai[d];
    }
  }
  void pairWall(PetscInt i, const gsph::Pair<DIM> &p, Local &L) const
  {
    if constexpr (FRIC) {
      if (Frictional(p.rec, L)) {
        FrictionPair(p, L);
        return;
      }
    }
    if (PHASE == SPH_RATES_DRIFT || !react.out) return; /* FRIC: its drift walks the frictional walls only */
    PetscReal ai[3] = {0, 0, 0};
    Momentum(p, L, ai);
    react.Add<DIM>(L.R, i, bp[B[p.j]].wslot, p.rec + Q_X, L.qi[Q_M], ai);
  }
  /* the frictional walls' share of i's rates (see above), before they are stored */
  void Friction(PetscInt i, Local &L, PetscReal *fi) const
  {
    static const int vi[3][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}};
    const Fric      &f = L.fr;
    PetscReal        gn = 0, n[3] = {0, 0, 0};
    for (PetscInt d = 0; d < DIM; d++) gn += f.gw[d] * f.gw[d];
    gn = PetscSqrtReal(gn);
    if (gn > 0)
      for (PetscInt d = 0; d < DIM; d++) n[d] = -f.gw[d] / gn;
    PetscReal vr[3] = {0, 0, 0}, vrn = 0;
    /* the wall's velocity at i: a rigid body's field V + w x (x_i - c) (its particles' mean velocity
       belongs to their mean position, below i: a block held by a turning plane crept at w dp/2),
       otherwise its particles' weighted mean */
    PetscReal vwi[3] = {0, 0, 0};
    for (PetscInt k = 0; k < f.ns; k++) {
      const SPHBodyParams *b = &bp[f.body[k]];
      if (!b->rigid) continue;
      PetscReal r[3] = {0, 0, 0};
      for (PetscInt d = 0; d < DIM; d++) r[d] = L.qi[Q_X + d] - b->rc[d];
      const PetscReal wr[3] = {b->rw[1] * r[2] - b->rw[2] * r[1], b->rw[2] * r[0] - b->rw[0] * r[2], b->rw[0] * r[1] - b->rw[1] * r[0]};
      for (PetscInt d = 0; d < DIM; d++) vwi[d] += f.sw[k] * (b->rv[d] + wr[d]);
    }
    for (PetscInt d = 0; d < DIM; d++) {
      vwi[d] = (vwi[d] + f.vw[d]) / f.ws; /* f.vw: the particles of the bodies that are not rigid */
      vr[d]  = L.vi[d] - vwi[d];
      vrn += vr[d] * n[d];
    }
    if (PHASE != SPH_RATES_KICK) {
      /* the pairs see v_w' = v_w + (v_i - v_w(x_i)) - ((v_i - v_w(x_i)).n) n: the wall's own motion
         (a turning body's spin, no strain) plus i's tangential slip, without its normal approach:
         L += sum V F (v_w' - v_i) (x) x_iw = Mv - v_w(x_i) (x) g - (v_rel.n) n (x) g */
      for (PetscInt a = 0; a < DIM; a++)
        for (PetscInt b = 0; b < DIM; b++) L.L[a][b] += f.Mv[a][b] - (vwi[a] + vrn * n[a]) * f.gw[b];
    }
    const PetscReal st = L.ui[fslot]; /* the friction law's normal stress (state) */
    if (PHASE != SPH_RATES_KICK) {
      /* its rate: the interface's normal stress at i now, the mean of i's and its wall neighbours'
         (the interface lies between them: the wall's alone, extrapolated with the weight of the soil
         above it, is too high by rho g_n dp/2), followed over i's slip */
      PetscReal sn = 0, vt = 0;
      for (PetscInt a = 0; a < DIM; a++)
        for (PetscInt b = 0; b < DIM; b++) sn -= n[a] * (f.sg[vi[a][b]] / f.ws + L.rhoi * L.rhoi * L.qi[lay.sig + vi[a][b]]) * n[b];
      sn = PetscMax(0.5 * sn, 0.0);
      for (PetscInt d = 0; d < DIM; d++) vt += (vr[d] - vrn * n[d]) * (vr[d] - vrn * n[d]);
      vt = PetscSqrtReal(vt);
      fi[fslot - RateLayout<DIM, PHASE>::kLead] = finit ? sn : (vt / flen + L.ci / frest) / L.qi[Q_H] * (sn - st);
    }
    if (PHASE == SPH_RATES_DRIFT) return;
    PetscReal an = 0, aN[3] = {0, 0, 0}, ao[3] = {0, 0, 0}, aon = 0, fs[3] = {0, 0, 0}, fm = 0, tand = 0, ca = 0;
    for (PetscInt d = 0; d < DIM; d++) an += f.aw[d] * n[d];
    for (PetscInt d = 0; d < DIM; d++) aN[d] = an * n[d]; /* the walls' normal push */
    for (PetscInt d = 0; d < DIM; d++) {
      ao[d] = L.acc[d] + aN[d] + (g[d] - damp * L.vi[d]); /* everything but the friction */
      aon += ao[d] * n[d];
    }
    const PetscReal tau = L.qi[Q_H] / L.ci;
    for (PetscInt d = 0; d < DIM; d++) {
      fs[d] = -((ao[d] - aon * n[d]) + (vr[d] - vrn * n[d]) / tau);
      fm += fs[d] * fs[d];
    }
    fm = PetscSqrtReal(fm);
    for (PetscInt k = 0; k < f.ns; k++) { /* the interface's strength, weighted over its bodies */
      tand += f.sw[k] * bp[f.body[k]].tan_delta;
      ca += f.sw[k] * bp[f.body[k]].adhesion;
    }
    const PetscReal lim = (tand * PetscMax(st, 0.0) + ca) * 2.0 * gn / (L.rhoi * f.ws);
    const PetscReal s   = fm > lim ? lim / fm : 1.0; /* slips: Coulomb's limit */
    PetscReal fw[3] = {0, 0, 0};
    for (PetscInt d = 0; d < DIM; d++) {
      fw[d] = aN[d] + s * fs[d];
      L.acc[d] += fw[d];
    }
    if (!react.out) return;
    const PetscReal mi = L.qi[Q_M];
    for (PetscInt k = 0; k < f.ns; k++) {
      PetscReal x[3] = {0, 0, 0}, fb[3] = {0, 0, 0};
      for (PetscInt d = 0; d < DIM; d++) {
        x[d]  = f.sx[k][d] / f.sw[k];
        fb[d] = -mi * fw[d] * f.sw[k] / f.ws;
      }
      react.Push(i, f.slot[k], x, fb);
    }
  }
  PetscReal finish(PetscInt i, Local &L) const
  {
    PetscReal *fi = RateLayout<DIM, PHASE>::Row(F, i, bs), a2 = 0;
    if constexpr (FRIC) {
      if (L.fr.ws > 0) Friction(i, L, fi);
      else if (PHASE != SPH_RATES_KICK && L.bi->kind == SPH_BODY_SOLID) /* off the walls: relaxes to 0 */
        fi[fslot - RateLayout<DIM, PHASE>::kLead] = finit ? 0.0 : -L.ci / (frest * L.qi[Q_H]) * L.ui[fslot];
    }
    if (PHASE == SPH_RATES_ALL || PHASE == SPH_RATES_KICK) {
      if (!L.bi->fixed) a2 = StoreAcceleration<DIM>(L.acc, g, damp, L.qi + Q_V, fi + RateLayout<DIM, PHASE>::kVel);
      if (react.Wants(i)) react.Finish(L.R, i, L.qi[Q_M]);
    }
    if (PHASE == SPH_RATES_KICK) return a2;
    constexpr PetscInt lead = RateLayout<DIM, PHASE>::kLead;
    fi[2 * DIM - lead] = L.drho;
    if (L.bi->kind == SPH_BODY_SOLID) {
      const PetscReal *sig = L.ui + SPH_SOFF(DIM);
      PetscReal        Ld[3][3];
      if (correct) CorrectGradient<DIM>(L.G, L.L);
      for (PetscInt a = 0; a < 3; a++)
        for (PetscInt b = 0; b < 3; b++) Ld[a][b] = (a < DIM && b < DIM) ? L.L[a][b] : 0.0;
      gsph::material::Mat3 Lm;
      for (PetscInt a = 0; a < 3; a++)
        for (PetscInt b = 0; b < 3; b++) Lm(a, b) = Ld[a][b];
      /* the body's model: stress and history rates; the strain rate is the same for every model */
      gsph::material::Rates(L.bi, sig, L.ui + SPH_HOFF(DIM), Lm, fi + SPH_SOFF(DIM) - lead, fi + SPH_HOFF(DIM) - lead);
      Eigen::Map<gsph::solid::Voigt6>(fi + SPH_EOFF(DIM) - lead) = gsph::solid::FromTensor(gsph::solid::StrainRate(Lm));
    }
    return a2;
  }
};

/* The displacement gradient H = grad u of the owned solid particles, from their solid neighbours,
   with the corrected kernel gradient (exact for linear displacement fields, so a rigid motion or a
   homogeneous strain has d_ij = 0, also at free surfaces); the hourglass stiffness reads it. */
template <int DIM>
struct DisplacementGradientPass {
  static constexpr bool      kF = true, kStop = false;
  static constexpr PetscReal kMax0 = 0;
  const PetscReal     *X, *M;
  const PetscInt      *B;
  const SPHBodyParams *bp;
  PetscReal           *Ug;
  PetscInt             bs;

  struct Local {
    const PetscReal *xi;
    PetscReal        Hm[3][3], G[3][3];
  };
  bool wantsW() const { return false; }
  bool done(const Local &) const { return false; }
  bool accept(PetscInt, PetscInt j) const { return bp[B[j]].kind == SPH_BODY_SOLID; }
  bool begin(PetscInt i, Local &L)
  {
    for (PetscInt k = 0; k < 9; k++) Ug[(size_t)i * 9 + k] = 0.0;
    if (bp[B[i]].kind != SPH_BODY_SOLID) return false;
    L.xi = X + (size_t)i * bs;
    for (PetscInt a = 0; a < 3; a++)
      for (PetscInt b = 0; b < 3; b++) L.Hm[a][b] = L.G[a][b] = 0;
    return true;
  }
  void pair(PetscInt, const gsph::Pair<DIM> &p, Local &L) const
  {
    const PetscReal *xj = p.rec;
    const PetscReal  VF = M[p.j] / xj[2 * DIM] * p.F;
    for (PetscInt a = 0; a < DIM; a++)
      for (PetscInt b = 0; b < DIM; b++) {
        L.Hm[a][b] += VF * (xj[SPH_UOFF(DIM) + a] - L.xi[SPH_UOFF(DIM) + a]) * p.r[b];
        L.G[a][b] -= VF * p.r[a] * p.r[b];
      }
  }
  PetscReal finish(PetscInt i, Local &L) const
  {
    CorrectGradient<DIM>(L.G, L.Hm);
    for (PetscInt a = 0; a < DIM; a++)
      for (PetscInt b = 0; b < DIM; b++) Ug[(size_t)i * 9 + 3 * a + b] = L.Hm[a][b];
    return 0;
  }
};

/* The rates of one phase: the record the phase reads, packed, then its pass over the pairs. */
template <class Kernel, int DIM, int PHASE>
static gsph::SweepResult RatesPhase(SPH sph, const Kernel K, PetscReal t, PetscReal *F)
{
  const PetscReal damp = (t < sph->damping_end) ? sph->damping_coeff : 0.0;
  std::vector<SPHWallReaction_Private> *Rw   = NULL;
  const PetscReal                      *cref = NULL;
  if (PHASE != SPH_RATES_DRIFT) SPHRigidForceBegin_Private(sph, t, &Rw, &cref);
  if (sph->has_solid) {
    /* the drift has no momentum term: neither artificial stress nor hourglass force */
    const RecordLayout lay = MakeRecordLayout(true, PHASE != SPH_RATES_DRIFT && sph->art_eps > 0, PHASE != SPH_RATES_DRIFT && sph->hourglass > 0, PHASE == SPH_RATES_DRIFT);
    PackNeighbourData(sph, lay);
    auto sweep = [&](auto fric) { /* interface friction: a loop of its own, so that the cases without it keep theirs */
      SolidPass<Kernel, DIM, PHASE, decltype(fric)::value> pass{sph->Q.data(), sph->X.data(), sph->B.data(), sph->bparams, F, sph->bs, lay, sph->av_alpha, sph->av_beta, damp, {sph->gravity[0], sph->gravity[1], sph->gravity[2]},
                                                               lay.has_art ? sph->art_eps : 0.0, sph->art_n, lay.has_grad ? sph->hourglass : 0.0, (sph->gradient_correction || sph->gradient_correction_auto >= 0) ? PETSC_TRUE : PETSC_FALSE, sph->av_expansion, K, {Rw, cref, sph->nbr_woff.data()}, sph->friction_slot, sph->friction_length, sph->friction_rest, sph->friction_init};
      return gsph::Traverse<DIM>(sph, SolidSource{sph->Q.data(), lay.stride}, K, pass);
    };
    return sph->friction ? sweep(std::true_type{}) : sweep(std::false_type{});
  }
  const RecordLayout lay = MakeRecordLayout(false, false, false, PHASE == SPH_RATES_DRIFT);
  PackNeighbourData(sph, lay);
  FluidPass<DIM, PHASE> pass{sph->Q.data(), sph->B.data(), sph->bparams, F, sph->bs, sph->av_alpha, sph->av_beta, damp, sph->delta, {sph->gravity[0], sph->gravity[1], sph->gravity[2]}, {Rw, cref, sph->nbr_woff.data()}};
  return gsph::Traverse<DIM>(sph, FluidSource{sph->Q.data(), Q_BASE}, K, pass);
}

static gsph::SweepResult Rates(SPH sph, PetscReal t, PetscInt phase, PetscReal *F)
{
  gsph::SweepResult res = {0, 0, 0};
  gsph::WithKernel(sph, [&](auto K, auto D) {
    constexpr int DIM = decltype(D)::value;
    if (phase == SPH_RATES_KICK) res = RatesPhase<decltype(K), DIM, SPH_RATES_KICK>(sph, K, t, F);
    else if (phase == SPH_RATES_DRIFT) res = RatesPhase<decltype(K), DIM, SPH_RATES_DRIFT>(sph, K, t, F);
    else res = RatesPhase<decltype(K), DIM, SPH_RATES_ALL>(sph, K, t, F);
  });
  return res;
}

static void DisplacementGradient(SPH sph)
{
  gsph::WithKernel(sph, [&](auto K, auto D) {
    constexpr int                 DIM = decltype(D)::value;
    DisplacementGradientPass<DIM> pass{sph->X.data(), sph->M.data(), sph->B.data(), sph->bparams, sph->Ug.data(), sph->bs};
    gsph::Traverse<DIM>(sph, gsph::StateSource(sph), K, pass);
  });
}

/* The rates of one phase at the owned state u: refreshes the ghosts and the derived quantities,
   then runs the pair loop. SPH_RATES_ALL fills every rate (the right-hand side of the TS types of
   PETSc) in the state's layout; SPH_RATES_DRIFT only the rates of density and the solid state,
   bs - 2 dim values a particle from the density on, f of nown (bs - 2 dim) values; SPH_RATES_KICK only
   the accelerations, dim values a particle (the two halves of TSSPHVERLET, src/sph/verlet.cpp;
   RateLayout). */
PetscErrorCode SPHComputeRates_Private(SPH sph, PetscReal t, const PetscReal *u, PetscReal *f, PetscInt phase)
{
  PetscFunctionBegin;
  PetscCall(SPHHaloUpdateState_Private(sph, u));
  PetscCall(PetscLogEventBegin(SPH_Rates, 0, 0, 0, 0));
  PetscCall(SPHComputeDerived_Private(sph));
  sph->derived_current = PETSC_FALSE; /* D is now the stage's, not the state's between steps */
  if (sph->has_solid && sph->hourglass > 0 && phase != SPH_RATES_DRIFT) {
    /* the hourglass force reads the displacement gradient of both particles of a pair: owned
       particles compute it, the halo brings the ghosts' */
    sph->Ug.resize((size_t)(sph->nown + sph->nghost) * 9);
    DisplacementGradient(sph);
    PetscCall(SPHHaloUpdateGradient_Private(sph));
  }
  const gsph::SweepResult res = Rates(sph, t, phase, f);
  const PetscInt64        pairs = res.pairs;
  if (phase != SPH_RATES_DRIFT) PetscCall(SPHRigidForceEnd_Private(sph, t));
  if (phase == SPH_RATES_ALL || phase == SPH_RATES_KICK) sph->amax = PetscSqrtReal(res.max);
  if (phase == SPH_RATES_ALL || phase == SPH_RATES_KICK) { /* a Verlet step's kick and drift together make one interaction per pair */
    sph->pairs += pairs;
    sph->pairs_once += res.once;
    sph->rhs_calls++;
  }
  PetscCall(PetscLogFlops((phase == SPH_RATES_ALL ? 60.0 : 30.0) * (PetscLogDouble)pairs));
  PetscCall(PetscLogEventEnd(SPH_Rates, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The rates of one phase on Vecs: U the owned state, F the rates (checked against the particles). */
PetscErrorCode SPHComputeRatesVec_Private(SPH sph, PetscReal t, Vec U, Vec F, PetscInt phase)
{
  const PetscScalar *u;
  PetscScalar       *f;
  PetscInt           nloc;

  PetscFunctionBegin;
  PetscCall(VecGetLocalSize(U, &nloc));
  PetscCheck(nloc == sph->nown * sph->bs, PETSC_COMM_SELF, PETSC_ERR_PLIB, "TS state has %" PetscInt_FMT " entries, expected %" PetscInt_FMT, nloc, sph->nown * sph->bs);
  PetscCall(VecGetArrayRead(U, &u));
  PetscCall(VecGetArray(F, &f));
  PetscCall(SPHComputeRates_Private(sph, t, u, f, phase));
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(U, &u));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRHSFunction_Private(TS ts, PetscReal t, Vec U, Vec Fv, void *ctx)
{
  PetscFunctionBegin;
  PetscCall(SPHComputeRatesVec_Private((SPH)ctx, t, U, Fv, SPH_RATES_ALL));
  PetscFunctionReturn(0);
}
