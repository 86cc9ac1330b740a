/*
   Tests of a real solver object built from an options string (on PETSC_COMM_SELF, so the file runs
   the same at any MPI size), against independent brute-force O(N^2) sums over all particle pairs:

   (1) particles of different smoothing lengths (two lattices, dp 0.01 and 0.005 side by side)
       interact through h_ij = (h_i + h_j)/2:
       - every particle's drho/dt and dv/dt equal an independent evaluation of the equations in
         src/sph/rates.cpp (continuity, delta-SPH, Tait pressure, Monaghan viscosity) over all pairs;
       - the momentum rate sum_i m_i dv_i/dt vanishes: the pair force is antisymmetric;
       - continuity obeys the identity derived from the antisymmetry of grad W,
           sum_i m_i drho_i/dt = sum_ij m_i m_j (v_i - v_j).grad_i W_ij = 2 sum_i m_i v_i . G_i,
         G_i = sum_j m_j grad_i W_ij (swap i <-> j in the v_j half, grad_j W_ji = -grad_i W_ij);
       - the delta-SPH diffusion is antisymmetric once weighted by volume: sum_i (m_i/rho_i) drho_i/dt = 0;
       - at rest, the summation density sum_j m_j W(r_ij, h_ij) near the interface matches its
         continuum limit;
   (2) the Verlet lists hold exactly the particles inside the support r < 2 h_ij, also at steps
       where they are reused (the skin condition), and hold no particle twice;
   (3) particles removed and added between steps: count, mass and momentum bookkeeping, and the
       run goes on.
*/
#include <gtest/gtest.h>
#include "../../src/sph/sphimpl.h"
#include "testutil.h"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

namespace {
using namespace gsphtest;

#define PCHK(call) ASSERT_EQ((PetscErrorCode)(call), 0) << #call

/* Tolerances */
constexpr PetscReal kTolMomentumRate = 1e-12; /* |sum m a| / sum m |a|: roundoff of antisymmetric pair sums */
constexpr PetscReal kTolMassRate     = 1e-12; /* continuity identity, relative to sum of |pair terms| */
constexpr PetscReal kTolPerParticle  = 1e-11; /* solver rate vs brute force, relative to sum |pair terms| of that particle */
/* Summation density, relative to rho0. Inside one lattice: the lattice-sum error of the kernel at
   h = 1.3 dp (<= 1.05e-2, Wendland C2; test_kernel.cpp). At the interface against the continuum
   limit: the lattices are cut there, and a cut lattice sum carries a midpoint-rule error of order
   (dp/h)^2/24 W'; the coarse lattice seen by a fine particle has h_ij = 0.975 dp, and each half
   errs by up to 3.3e-2 (measured total: 2.45e-2 cubic, 2.2e-2 Wendland C2). The raw deviation
   from rho0 at the interface, dominated by the continuum term (7.6 % for the cubic spline), only
   has a gross bound. */
constexpr PetscReal kTolSummationInner     = 0.02;
constexpr PetscReal kTolSummationContinuum = 0.03;
constexpr PetscReal kTolSummationRaw       = 0.10;
constexpr PetscReal kTolMassBook     = 1e-13; /* total mass after remove/add, relative */
constexpr PetscReal kTolMomentumBook = 1e-12; /* total momentum drift over steps without external force, relative to sum m|v| */

/* Two fluid lattices side by side, same density, spacing 0.01 (left) and 0.005 (right): the masses
   and smoothing lengths differ by 4x and 2x across x = 0.2. No walls, no gravity. */
const std::string kTwoBlocks = "-sph_dim 2 -sph_domain_lower -0.1,-0.1 -sph_domain_upper 0.5,0.3 -sph_end_time 1 "
                               "-sph_bodies coarse,fine "
                               "-coarse_lower 0,0 -coarse_upper 0.2,0.2 -coarse_dp 0.01 -coarse_density 1000 -coarse_sound_speed 20 "
                               "-fine_lower 0.2,0 -fine_upper 0.4,0.2 -fine_dp 0.005 -fine_density 1000 -fine_sound_speed 20 ";
constexpr PetscReal kInterfaceX = 0.2;


PetscErrorCode BuildSolver(SPH *sph)
{
  PetscFunctionBeginUser;
  PetscCall(SPHCreate(PETSC_COMM_SELF, sph));
  PetscCall(SPHSetFromOptions(*sph));
  PetscCall(SPHSetUp(*sph));
  PetscFunctionReturn(0);
}


PetscErrorCode GetField(SPH sph, const char name[], std::vector<PetscReal> &out)
{
  PetscInt         n, bs;
  const PetscReal *d;

  PetscFunctionBeginUser;
  PetscCall(SPHGetParticleField(sph, name, &n, &bs, &d));
  out.assign(d, d + (size_t)n * bs);
  PetscFunctionReturn(0);
}

/* The owned particles, read through the public field accessor. */
struct Particles {
  std::vector<PetscReal> x, v, rho, m, h, body, id;
  PetscInt               n = 0;
};
PetscErrorCode GetParticles(SPH sph, Particles &P)
{
  PetscFunctionBeginUser;
  PetscCall(GetField(sph, "position", P.x));
  PetscCall(GetField(sph, "velocity", P.v));
  PetscCall(GetField(sph, "density", P.rho));
  PetscCall(GetField(sph, "mass", P.m));
  PetscCall(GetField(sph, "h", P.h));
  PetscCall(GetField(sph, "body", P.body));
  PetscCall(GetField(sph, "id", P.id));
  P.n = (PetscInt)P.m.size();
  PetscFunctionReturn(0);
}

/* Independent evaluation of the equations of src/sph/rates.cpp over all pairs of fluid particles
   (no walls here): continuity, delta-SPH diffusion with the hydrostatic term, Tait pressure,
   Monaghan viscosity, gravity. For each particle also the sum of the magnitudes of its pair terms
   (the scale of its roundoff) and G_i = sum_j m_j grad_i W_ij. */
struct Reference {
  std::vector<PetscReal> drho, drho_abs, acc, acc_abs, G;
  PetscInt               ncross = 0; /* pairs of particles of different h inside the support */
};
void BruteForce(SPH sph, const Particles &P, PetscReal alpha, PetscReal beta, PetscReal delta, const PetscReal g[2], Reference &R)
{
  const PetscInt  dim = 2, n = P.n;
  const SPHKernel K   = sph->kernel;
  R.drho.assign(n, 0);
  R.drho_abs.assign(n, 0);
  R.acc.assign(2 * n, 0);
  R.acc_abs.assign(n, 0);
  R.G.assign(2 * n, 0);
  R.ncross = 0;
  for (PetscInt i = 0; i < n; i++) {
    const SPHBodyParams *bi = &sph->bparams[(PetscInt)P.body[i]];
    const PetscReal      pi = bi->B * (std::pow(P.rho[i] / bi->rho0, bi->gamma) - 1.0);
    for (PetscInt j = 0; j < n; j++) {
      if (j == i) continue;
      const SPHBodyParams *bj = &sph->bparams[(PetscInt)P.body[j]];
      PetscReal            r[2], v[2], r2 = 0, vr = 0, gx = 0;
      for (PetscInt d = 0; d < dim; d++) {
        r[d] = P.x[i * dim + d] - P.x[j * dim + d];
        v[d] = P.v[i * dim + d] - P.v[j * dim + d];
        r2 += r[d] * r[d];
        vr += v[d] * r[d];
        gx -= g[d] * r[d]; /* g.(x_j - x_i) */
      }
      const PetscReal hij = 0.5 * (P.h[i] + P.h[j]);
      if (r2 >= 4.0 * hij * hij) continue;
      if (P.h[i] != P.h[j]) R.ncross++;
      const PetscReal Fij = SPHKernelF(&K, std::sqrt(r2), hij), pj = bj->B * (std::pow(P.rho[j] / bj->rho0, bj->gamma) - 1.0);
      const PetscReal cij = 0.5 * (bi->c0 + bj->c0);
      const PetscReal cont = P.m[j] * vr * Fij;
      const PetscReal diff = delta * hij * cij * (P.m[j] / P.rho[j]) * (-2.0 * Fij) * ((P.rho[j] - P.rho[i]) - bi->rho0 * gx / (bi->c0 * bi->c0));
      R.drho[i] += cont + diff;
      R.drho_abs[i] += std::fabs(cont) + std::fabs(diff);
      PetscReal Pi = 0;
      if (vr < 0) {
        const PetscReal mu = hij * vr / (r2 + 0.01 * hij * hij);
        Pi                 = (-alpha * cij * mu + beta * mu * mu) / (0.5 * (P.rho[i] + P.rho[j]));
      }
      const PetscReal s = -P.m[j] * (pi / (P.rho[i] * P.rho[i]) + pj / (P.rho[j] * P.rho[j]) + Pi) * Fij;
      for (PetscInt d = 0; d < dim; d++) {
        R.acc[i * dim + d] += s * r[d];
        R.acc_abs[i] += std::fabs(s * r[d]);
        R.G[i * dim + d] += P.m[j] * Fij * r[d];
      }
    }
    for (PetscInt d = 0; d < dim; d++) R.acc[i * dim + d] += g[d];
  }
}

/* Largest |solver - reference| of drho/dt and dv/dt over the particles, each relative to the sum of
   the magnitudes of that particle's pair terms; dx/dt = v exactly. */
void CompareRates(const Particles &P, const std::vector<PetscReal> &rates, const Reference &R, PetscReal *worst_drho, PetscReal *worst_acc, PetscInt *bad_dxdt)
{
  const PetscInt dim = 2, bs = 5;
  *worst_drho = *worst_acc = 0;
  *bad_dxdt               = 0;
  for (PetscInt i = 0; i < P.n; i++) {
    const PetscReal *fi = &rates[(size_t)i * bs];
    *worst_drho         = std::max(*worst_drho, std::fabs(fi[2 * dim] - R.drho[i]) / R.drho_abs[i]);
    for (PetscInt d = 0; d < dim; d++) {
      *worst_acc = std::max(*worst_acc, std::fabs(fi[dim + d] - R.acc[i * dim + d]) / R.acc_abs[i]);
      if (fi[d] != P.v[i * dim + d]) (*bad_dxdt)++;
    }
  }
}

/* Build the two-block case with extra options, randomise it, evaluate the RHS once. */
PetscErrorCode EvaluateTwoBlocks(SPH *sph, PetscReal vmax, PetscReal drho, std::vector<PetscReal> &rates, Particles &P)
{
  PetscFunctionBeginUser;
  PetscCall(BuildSolver(sph));
  PetscCall(Perturb(*sph, vmax, drho));
  PetscCall(EvaluateRHS(*sph, rates));
  PetscCall(GetParticles(*sph, P));
  PetscCheck(P.n == 20 * 20 + 40 * 40, PETSC_COMM_SELF, PETSC_ERR_PLIB, "expected 2000 particles, got %" PetscInt_FMT, P.n);
  PetscCheck((PetscInt)rates.size() == P.n * 5, PETSC_COMM_SELF, PETSC_ERR_PLIB, "RHS has %zu entries", rates.size());
  PetscFunctionReturn(0);
}

class MixedSmoothingLength : public ::testing::TestWithParam<const char *> {}; /* kernel type */

/* (1) Random velocities (0.5 m/s) and densities (1 %), artificial viscosity with alpha and beta,
   delta-SPH on, no gravity: every rate equals the brute-force sum, and the total momentum rate
   vanishes (pressure and viscous pair forces are antisymmetric with h_ij). */
TEST_P(MixedSmoothingLength, RatesMatchBruteForceAndConserveMomentum)
{
  const PetscReal alpha = 0.1, beta = 0.2, delta = 0.1, g[2] = {0, 0};
  OptionsScope    opts(kTwoBlocks + "-sph_kernel_type " + GetParam() + " -sph_av_alpha 0.1 -sph_av_beta 0.2 -sph_delta 0.1");
  ASSERT_TRUE(opts.ok());
  SPH                    sph = NULL;
  std::vector<PetscReal> rates;
  Particles              P;
  Reference              R;
  PCHK(EvaluateTwoBlocks(&sph, 0.5, 0.01, rates, P));
  BruteForce(sph, P, alpha, beta, delta, g, R);
  EXPECT_GT(R.ncross, 0) << "no pair across the interface: the test does not test mixed h";
  PetscReal worst_drho, worst_acc, mom[2] = {0, 0}, momscale = 0;
  PetscInt  bad_dxdt;
  CompareRates(P, rates, R, &worst_drho, &worst_acc, &bad_dxdt);
  EXPECT_EQ(bad_dxdt, 0) << "dx/dt is not v";
  EXPECT_LE(worst_drho, kTolPerParticle) << "drho/dt differs from the brute-force sum";
  EXPECT_LE(worst_acc, kTolPerParticle) << "dv/dt differs from the brute-force sum";
  for (PetscInt i = 0; i < P.n; i++) {
    for (PetscInt d = 0; d < 2; d++) mom[d] += P.m[i] * rates[i * 5 + 2 + d];
    momscale += P.m[i] * std::hypot(rates[i * 5 + 2], rates[i * 5 + 3]);
  }
  EXPECT_LE(std::hypot(mom[0], mom[1]), kTolMomentumRate * momscale) << "total momentum rate (" << mom[0] << ", " << mom[1] << ")";
  PCHK(SPHDestroy(&sph));
}

/* (1) Continuity alone (-sph_delta 0), random velocities: the antisymmetry of grad W gives
     sum_i m_i drho_i/dt = 2 sum_i m_i v_i . G_i,   G_i = sum_j m_j grad_i W(x_ij, h_ij),
   an identity that fails if particles of different h used different kernels for one pair. */
TEST_P(MixedSmoothingLength, ContinuityAntisymmetryIdentity)
{
  const PetscReal g[2] = {0, 0};
  OptionsScope    opts(kTwoBlocks + "-sph_kernel_type " + GetParam() + " -sph_delta 0");
  ASSERT_TRUE(opts.ok());
  SPH                    sph = NULL;
  std::vector<PetscReal> rates;
  Particles              P;
  Reference              R;
  PCHK(EvaluateTwoBlocks(&sph, 0.5, 0.01, rates, P));
  BruteForce(sph, P, sph->av_alpha, sph->av_beta, 0.0, g, R);
  PetscReal lhs = 0, rhs = 0, scale = 0;
  for (PetscInt i = 0; i < P.n; i++) {
    lhs += P.m[i] * rates[i * 5 + 4];
    scale += P.m[i] * R.drho_abs[i];
    for (PetscInt d = 0; d < 2; d++) rhs += 2.0 * P.m[i] * P.v[i * 2 + d] * R.G[i * 2 + d];
  }
  EXPECT_LE(std::fabs(lhs - rhs), kTolMassRate * scale) << "sum m drho/dt " << lhs << ", 2 sum m v.G " << rhs;
  PCHK(SPHDestroy(&sph));
}

/* (1) Density diffusion alone: at rest (continuity and viscosity vanish) with random densities and
   gravity, the delta-SPH pair term V_j (rho_j - rho_i - rho0 g.x_ji/c0^2) F_ij is antisymmetric
   after weighting by V_i, so the total volume-weighted density rate vanishes:
     sum_i (m_i / rho_i) drho_i/dt = 0;
   the momentum rate is the weight, sum_i m_i dv_i/dt = M g. */
TEST_P(MixedSmoothingLength, DensityDiffusionIsConservative)
{
  const PetscReal g[2] = {0, -9.81};
  OptionsScope    opts(kTwoBlocks + "-sph_kernel_type " + GetParam() + " -sph_delta 0.1 -sph_gravity 0,-9.81");
  ASSERT_TRUE(opts.ok());
  SPH                    sph = NULL;
  std::vector<PetscReal> rates;
  Particles              P;
  Reference              R;
  PCHK(EvaluateTwoBlocks(&sph, 0.0, 0.01, rates, P));
  BruteForce(sph, P, sph->av_alpha, sph->av_beta, 0.1, g, R);
  PetscReal worst_drho, worst_acc, vsum = 0, vscale = 0, mom[2] = {0, 0}, momscale = 0, mass = 0;
  PetscInt  bad_dxdt;
  CompareRates(P, rates, R, &worst_drho, &worst_acc, &bad_dxdt);
  EXPECT_LE(worst_drho, kTolPerParticle) << "drho/dt differs from the brute-force sum";
  EXPECT_LE(worst_acc, kTolPerParticle) << "dv/dt differs from the brute-force sum";
  for (PetscInt i = 0; i < P.n; i++) {
    const PetscReal Vi = P.m[i] / P.rho[i];
    vsum += Vi * rates[i * 5 + 4];
    vscale += Vi * R.drho_abs[i];
    mass += P.m[i];
    for (PetscInt d = 0; d < 2; d++) mom[d] += P.m[i] * (rates[i * 5 + 2 + d] - g[d]);
    momscale += P.m[i] * std::hypot(rates[i * 5 + 2] - g[0], rates[i * 5 + 3] - g[1]);
  }
  EXPECT_GT(vscale, 0);
  EXPECT_LE(std::fabs(vsum), kTolMassRate * vscale) << "sum (m/rho) drho/dt = " << vsum;
  EXPECT_LE(std::hypot(mom[0], mom[1]), kTolMomentumRate * momscale) << "sum m (dv/dt - g) = (" << mom[0] << ", " << mom[1] << ")";
  PCHK(SPHDestroy(&sph));
}

/* The fraction of the 2D kernel's mass on the side s < a of a line: 1/2 + int_0^a P(s) ds with the
   marginal P(s) = 2 int_0^sqrt(4h^2 - s^2) W(sqrt(s^2 + t^2)) dt (composite Gauss-Legendre). */
PetscReal HalfPlaneFraction(const SPHKernel *K, PetscReal a, PetscReal h)
{
  static const PetscReal gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const PetscReal gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
  const PetscInt         np = 64;
  const PetscReal        R = K->kappa * h, A = std::min(std::fabs(a), R);
  PetscReal              sum = 0;
  for (PetscInt ps = 0; ps < np; ps++)
    for (int gs = 0; gs < 5; gs++) {
      const PetscReal s = (ps + 0.5 + 0.5 * gx[gs]) * A / np, T = std::sqrt(std::max(0.0, R * R - s * s));
      PetscReal       marg = 0;
      for (PetscInt pt = 0; pt < np; pt++)
        for (int gt = 0; gt < 5; gt++) {
          const PetscReal t = (pt + 0.5 + 0.5 * gx[gt]) * T / np;
          marg += 0.5 * T / np * gw[gt] * 2.0 * SPHKernelW(K, std::sqrt(s * s + t * t), h);
        }
      sum += 0.5 * A / np * gw[gs] * marg;
    }
  return a >= 0 ? 0.5 + sum : 0.5 - sum;
}

/* (1) At rest with uniform density rho0, the summation density sum_j m_j W(r_ij, h_ij) (self
   included) of particles near the interface x = 0.2, against the continuum prediction of the same
   interaction: rho0 [ (fraction of W(., h_i,coarse) over x < 0.2) + (fraction of W(., h_i,fine)
   over x > 0.2) ], with h_i,b = (h_i + h_b)/2. This checks the lattices' masses and the spacing
   across the interface. The mean-h kernel does not sum to one across a jump of h: with h 2:1 the
   continuum itself is up to 7.6 % above rho0 on the fine side and 6.6 % below on the coarse side
   (cubic spline), so a bound of 2 % on |rho_sum/rho0 - 1| there would be wrong; it is printed. */
TEST_P(MixedSmoothingLength, SummationDensityAcrossInterface)
{
  OptionsScope opts(kTwoBlocks + "-sph_kernel_type " + GetParam());
  ASSERT_TRUE(opts.ok());
  SPH       sph = NULL;
  Particles P;
  PCHK(BuildSolver(&sph));
  PCHK(SPHPrepareStep_Private(sph));
  PCHK(GetParticles(sph, P));
  const PetscInt  dim = 2, n = P.n;
  const SPHKernel K = sph->kernel;
  const PetscReal rho0 = 1000, hc = 0.013, hf = 0.0065;
  PetscReal       worst_iface = 0, worst_inner = 0, worst_raw = 0;
  PetscInt        niface = 0;
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal xi = P.x[i * dim], yi = P.x[i * dim + 1];
    if (yi < 2 * 2 * hc || yi > 0.2 - 2 * 2 * hc) continue; /* away from the top and bottom free surfaces */
    const bool iface = std::fabs(xi - kInterfaceX) < 2 * hc;
    const bool inner = (xi > 2 * hc && xi < kInterfaceX - 2 * hc) || (xi > kInterfaceX + 2 * hc && xi < 0.4 - 2 * hc);
    if (!iface && !inner) continue;
    PetscReal rho = 0;
    for (PetscInt j = 0; j < n; j++) {
      const PetscReal dx = xi - P.x[j * dim], dy = yi - P.x[j * dim + 1];
      rho += P.m[j] * SPHKernelW(&K, std::sqrt(dx * dx + dy * dy), 0.5 * (P.h[i] + P.h[j]));
    }
    const PetscReal a = kInterfaceX - xi;
    const PetscReal cont = iface ? HalfPlaneFraction(&K, a, 0.5 * (P.h[i] + hc)) + 1.0 - HalfPlaneFraction(&K, a, 0.5 * (P.h[i] + hf)) : 1.0;
    const PetscReal dev = std::fabs(rho / rho0 - cont);
    if (iface) {
      niface++;
      worst_iface = std::max(worst_iface, dev);
      worst_raw   = std::max(worst_raw, std::fabs(rho / rho0 - 1.0));
    } else worst_inner = std::max(worst_inner, dev);
  }
  EXPECT_GT(niface, 0);
  EXPECT_LE(worst_iface, kTolSummationContinuum) << "largest |rho_sum - rho_continuum| / rho0 near the interface";
  EXPECT_LE(worst_raw, kTolSummationRaw) << "largest |rho_sum / rho0 - 1| near the interface";
  EXPECT_LE(worst_inner, kTolSummationInner) << "largest |rho_sum / rho0 - 1| inside one lattice";
  std::printf("[          ] %s: near the interface |rho_sum - rho_continuum|/rho0 <= %.3e (|rho_sum/rho0 - 1| <= %.3e); inside a lattice |rho_sum/rho0 - 1| <= %.3e\n", GetParam(), (double)worst_iface, (double)worst_raw, (double)worst_inner);
  PCHK(SPHDestroy(&sph));
}

INSTANTIATE_TEST_SUITE_P(Kernels, MixedSmoothingLength, ::testing::Values("cubic", "wendlandc2"));

/* (2) For every owned particle, its Verlet list restricted to r < 2 h_ij equals the brute-force
   set over all owned + ghost particles; no entry twice, never itself. A wall particle lists only
   its fluid neighbours (all the wall extrapolation needs; src/partition/neighbours.cpp leaves
   wall-wall pairs out). Returns the number of mismatching particles. */
PetscInt CheckNeighbourLists(SPH sph, PetscInt *nlisted)
{
  const PetscInt   dim = sph->dim, bs = sph->bs, n = sph->nown, nt = sph->nown + sph->nghost;
  const PetscReal *X = sph->X.data(), *H = sph->H.data(), kappa = sph->kernel.kappa;
  PetscInt         bad = 0;
  *nlisted = 0;
  auto inside = [&](PetscInt i, PetscInt j) {
    PetscReal r2 = 0;
    for (PetscInt d = 0; d < dim; d++) r2 += (X[i * bs + d] - X[j * bs + d]) * (X[i * bs + d] - X[j * bs + d]);
    const PetscReal hij = 0.5 * (H[i] + H[j]);
    return r2 < kappa * kappa * hij * hij;
  };
  for (PetscInt i = 0; i < n; i++) {
    std::vector<PetscInt> listed, brute;
    std::set<PetscInt>    seen;
    for (PetscInt k = sph->nbr_off[i]; k < sph->nbr_off[i + 1]; k++) {
      const PetscInt j = sph->nbr_idx[k];
      if (j == i || j < 0 || j >= nt || !seen.insert(j).second) {
        bad++;
        continue;
      }
      if (inside(i, j)) listed.push_back(j);
    }
    const bool wall_i = sph->bparams[sph->B[i]].kind == SPH_BODY_WALL;
    for (PetscInt j = 0; j < nt; j++)
      if (j != i && inside(i, j) && !(wall_i && sph->bparams[sph->B[j]].kind == SPH_BODY_WALL)) brute.push_back(j);
    std::sort(listed.begin(), listed.end());
    if (listed != brute) {
      if (!bad) ADD_FAILURE() << "first mismatch: particle " << i << " (body " << sph->B[i] << ") at (" << X[i * bs] << ", " << X[i * bs + 1] << "): " << listed.size() << " listed inside the support, " << brute.size() << " by brute force";
      bad++;
    }
    *nlisted += (PetscInt)listed.size();
  }
  return bad;
}

/* (2) Water and a finer drop in a tank (walls), random velocities; lists checked at set-up and
   after every step, so both rebuilt and reused (skin) lists are covered. */
TEST(NeighbourLists, EqualBruteForceInsideSupport)
{
  OptionsScope opts("-sph_dim 2 -sph_domain_lower -0.05,-0.05 -sph_domain_upper 0.25,0.3 -sph_end_time 1 -sph_bodies water,drop,tank "
                    "-water_lower 0,0 -water_upper 0.1,0.1 -water_dp 0.005 -water_density 1000 -water_sound_speed 20 "
                    "-drop_lower 0.12,0.02 -drop_upper 0.18,0.08 -drop_dp 0.0025 -drop_density 1000 -drop_sound_speed 20 "
                    "-tank_type wall -tank_shape tank -tank_lower 0,0 -tank_upper 0.2,0.2 -tank_dp 0.005 -tank_density 1000");
  ASSERT_TRUE(opts.ok());
  SPH sph = NULL;
  PCHK(BuildSolver(&sph));
  PCHK(Perturb(sph, 0.5, 0.0));
  const PetscInt nsteps = 30;
  PetscInt       reused = 0;
  for (PetscInt s = 0; s <= nsteps; s++) {
    if (s) {
      PCHK(SPHStep(sph));
    }
    const PetscInt before = sph->nrebuild;
    PCHK(SPHPrepareStep_Private(sph));
    if (s && sph->nrebuild == before) reused++;
    PetscInt nlisted;
    EXPECT_EQ(CheckNeighbourLists(sph, &nlisted), 0) << "step " << s;
    EXPECT_GT(nlisted, 0);
    EXPECT_EQ(sph->nghost, 0) << "one rank has no ghosts";
  }
  EXPECT_GT(reused, 0) << "the lists were rebuilt at every step: the skin reuse is not tested";
  EXPECT_GT(sph->nrebuild, 1) << "no rebuild after set-up: the rebuild path is not tested after motion";
  PCHK(SPHDestroy(&sph));
}

/* (3) Remove and add particles between steps. */
TEST(TopologyChange, RemoveAndAddBetweenSteps)
{
  OptionsScope opts(kTwoBlocks);
  ASSERT_TRUE(opts.ok());
  SPH            sph = NULL;
  SPHDiagnostics d0, d1, d2, d3;
  Particles      P, Q;
  PCHK(BuildSolver(&sph));
  PCHK(Perturb(sph, 0.2, 0.0));
  for (int s = 0; s < 3; s++) PCHK(SPHStep(sph));
  PCHK(SPHGetDiagnostics(sph, &d0));
  PCHK(GetParticles(sph, P));
  const PetscInt   n0 = P.n;
  const PetscInt64 next_id = sph->next_id;
  ASSERT_EQ(d0.nglobal, n0);

  /* remove four particles */
  const PetscInt rem[4] = {0, 5, n0 / 2, n0 - 1};
  PetscReal      mrem   = 0;
  for (PetscInt r : rem) mrem += P.m[r];
  PCHK(SPHRemoveParticles(sph, 4, rem));
  PCHK(SPHGetDiagnostics(sph, &d1));
  EXPECT_EQ(d1.nglobal, n0 - 4);
  EXPECT_NEAR(d1.mass, d0.mass - mrem, kTolMassBook * d0.mass);

  /* add a copy of one coarse and one fine particle, above the blocks */
  PCHK(GetParticles(sph, Q));
  PetscInt src[2] = {-1, -1};
  for (PetscInt i = 0; i < Q.n; i++) {
    const int b = (int)Q.body[i];
    if (src[b] < 0) src[b] = i;
  }
  ASSERT_GE(src[0], 0);
  ASSERT_GE(src[1], 0);
  const PetscReal xnew[4] = {0.1, 0.24, 0.3, 0.24};
  const PetscReal madd    = Q.m[src[0]] + Q.m[src[1]];
  PCHK(SPHAddParticleCopies(sph, 2, src, xnew));
  PCHK(SPHGetDiagnostics(sph, &d2));
  EXPECT_EQ(d2.nglobal, n0 - 2);
  EXPECT_EQ(d2.nmoving, n0 - 2);
  EXPECT_NEAR(d2.mass, d0.mass - mrem + madd, kTolMassBook * d0.mass);

  /* the copies: new positions, everything else from the source, fresh ids */
  Particles R;
  PCHK(GetParticles(sph, R));
  ASSERT_EQ(R.n, Q.n + 2);
  for (int k = 0; k < 2; k++) {
    const PetscInt c = Q.n + k, s = src[k];
    EXPECT_EQ(R.x[2 * c], xnew[2 * k]);
    EXPECT_EQ(R.x[2 * c + 1], xnew[2 * k + 1]);
    EXPECT_EQ(R.v[2 * c], Q.v[2 * s]);
    EXPECT_EQ(R.v[2 * c + 1], Q.v[2 * s + 1]);
    EXPECT_EQ(R.rho[c], Q.rho[s]);
    EXPECT_EQ(R.m[c], Q.m[s]);
    EXPECT_EQ(R.h[c], Q.h[s]);
    EXPECT_EQ(R.body[c], Q.body[s]);
    EXPECT_GE(R.id[c], (PetscReal)next_id);
  }
  EXPECT_EQ(std::set<PetscReal>(R.id.begin(), R.id.end()).size(), (size_t)R.n) << "ids are not unique";

  /* the run goes on; no force from outside, so mass and momentum stay */
  PetscReal pscale = 0;
  for (PetscInt i = 0; i < R.n; i++) pscale += R.m[i] * std::hypot(R.v[2 * i], R.v[2 * i + 1]);
  PetscReal t0;
  PCHK(SPHGetTime(sph, &t0));
  for (int s = 0; s < 5; s++) PCHK(SPHStep(sph));
  PCHK(SPHGetDiagnostics(sph, &d3));
  EXPECT_EQ(d3.nglobal, n0 - 2);
  EXPECT_EQ(d3.step, 8);
  EXPECT_GT(d3.time, t0);
  EXPECT_NEAR(d3.mass, d2.mass, kTolMassBook * d2.mass);
  EXPECT_LE(std::hypot(d3.momentum[0] - d2.momentum[0], d3.momentum[1] - d2.momentum[1]), kTolMomentumBook * pscale);
  PCHK(SPHDestroy(&sph));
}

} // namespace

/* The history at output times (SPHGetHistory): one record per output, ending at the final state:
   its energies are SPHGetDiagnostics', its failure-line angle SPHComputeFailureLine's. A small
   plane-strain collapse of the aluminium bars (REFERENCES.md 3) at dp = 1 cm to t = 0.2 s. */
TEST(History, RecordsEveryOutputAndEndsAtTheFinalState)
{
  char dir[] = "/tmp/gsph_history_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  OptionsScope opts(std::string("-sph_dim 2 -sph_domain_lower -0.04,-0.04 -sph_domain_upper 0.54,0.2 -sph_gravity 0,-9.81 "
                                "-sph_dp 0.01 -sph_h_factor 1.2 -sph_av_alpha 0.1 -sph_av_beta 0.1 -sph_delta 0 -sph_end_time 0.2 "
                                "-sph_output_interval 0.05 -sph_output_format hdf5 -sph_output_dir ") + dir +
                    " -sph_bodies bars,box -bars_type solid -bars_material druckerprager -bars_lower 0,0 -bars_upper 0.2,0.1 "
                    "-bars_density 2650 -bars_bulk_modulus 0.7e6 -bars_poisson_ratio 0.3 -bars_cohesion 0 -bars_friction_angle 19.8 "
                    "-box_type wall -box_shape tank -box_lower 0,0 -box_upper 0.5,0.15 -box_density 2650 -box_wall_slip noslip");
  ASSERT_TRUE(opts.ok());
  SPH              sph = NULL;
  PetscInt         n = -1, rec = -1;
  const PetscReal *h = NULL;
  SPHDiagnostics   dg;
  SPHFailureLine   fl = {0, 0, 0, 0, NULL, 0};
  PCHK(BuildSolver(&sph));
  PCHK(SPHSolve(sph));
  PCHK(SPHGetHistory(sph, &n, &rec, &h));
  ASSERT_EQ(rec, 7);
  ASSERT_EQ(n, 5); /* t = 0, 0.05, 0.1, 0.15, 0.2 */
  for (PetscInt k = 0; k < n; k++) { /* written after the first step that reaches each output time */
    EXPECT_GE(h[k * rec], 0.05 * k * (1 - 1e-12));
    EXPECT_LT(h[k * rec], 0.05 * k + 1e-3);
  }
  EXPECT_EQ(h[(n - 1) * rec], 0.2);
  EXPECT_TRUE(std::isnan(h[4])); /* no failure line at rest */
  EXPECT_GT(h[5], 0.9); /* the lattice at rest: closest pairs one spacing apart */
  EXPECT_EQ(h[6], 0.0); /* no isolated particle */
  PCHK(SPHGetDiagnostics(sph, &dg));
  PCHK(SPHComputeFailureLine(sph, 0.01, sph->failure_eps, &fl));
  const PetscReal *last = h + (n - 1) * rec;
  EXPECT_EQ(last[1], dg.kinetic);
  EXPECT_EQ(last[2], dg.potential);
  EXPECT_LT(last[2], h[2]); /* the block has slumped */
  ASSERT_TRUE(std::isfinite(fl.angle_deg));
  EXPECT_EQ(last[4], fl.angle_deg);
  PCHK(SPHFailureLineDestroy(&fl));
  PCHK(SPHDestroy(&sph));
  std::string rm = std::string("rm -rf ") + dir;
  EXPECT_EQ(std::system(rm.c_str()), 0);
}
