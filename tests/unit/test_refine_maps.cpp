/*
   The error and stability maps of a split (src/refine/maps.cpp) against independent mathematics
   (STYLE.md point 11):
     (a) a trivial pattern (one daughter at the centre, lambda 1, alpha 1) has E = 0 exactly;
     (b) the reference int |grad W|^2 dx: the cubic spline's closed forms 15/(7 pi h^4) (2D) and
         12/(7 pi h^5) (3D), Wendland C2 against a radial quadrature written here;
     (c) two-centre overlaps and whole splits against a tensor-product Gauss-Legendre quadrature
         over Cartesian cells, and the overlap continuous where its two code paths meet (a -> 0);
     (d) convergence in nq (2D exponential, 3D exact);
     (e) E is unchanged when the pattern is rotated (90 degrees, and arbitrary angles);
     (f) E is small along the curve where the daughters' second moment matches the mother's, and
         (0.5, 0.5) has a smaller E than the far corner (0.2, 0.4);
     (g) the compression radius q* (2/3 and 1/2) and the three stability conditions on both sides
         of each boundary, the seed's four points;
     (h) the defaults table is the constrained minimum of the map (recomputed around each entry and
         on a coarse grid over the whole range), and the fallbacks;
     (i) bad arguments are errors that name the value.
*/
#include <gtest/gtest.h>
#include <gsphkernel.h>
#include <gsphrefine.h>
#include <petscmath.h>
#include "testutil.h"
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace {

/* Tolerances, each the largest deviation allowed. */
constexpr PetscReal kTolClosedForm = 1e-13; /* exact panels: round-off only */
constexpr PetscReal kTolConverged  = 1e-11; /* nq = 12 against 24 and 48 (relative); measured <= 4e-12 */
constexpr PetscReal kTolRotation   = 1e-11; /* relative; round-off of the cancelling pair sum */
constexpr PetscReal kTolCartesian2 = 1e-6;  /* relative to the reference: 2D cells, O(N^-3) at the kinks */
constexpr PetscReal kTolCartesian3 = 2e-5;  /* 3D cells */
constexpr PetscReal kTolCoincident = 1e-10; /* the elliptic overlap at a = 1e-7 h against the radial one */
constexpr PetscReal kTolInflection = 1e-12; /* q* against 2/3 and 1/2 */
constexpr PetscReal kTolMoment     = 0.05;  /* the minimiser in eps against the second-moment match */
constexpr PetscReal kTolGrid       = 1e-9;  /* grid coordinates against the table's decimals */

const char *const kKernels[] = {"cubic", "wendlandc2"};

PetscReal Error(const char *kernel, const char *pattern, PetscInt dim, PetscReal eps, PetscReal alpha, PetscReal ra, PetscBool hd, PetscInt nq = PETSC_DEFAULT)
{
  PetscReal E = -1;
  EXPECT_EQ(SPHRefineKernelGradientError(kernel, pattern, dim, eps, alpha, ra, hd, nq, &E), 0);
  return E;
}

/* Gauss-Legendre nodes and weights on [-1, 1] for n = 4 (tabulated). */
constexpr PetscReal kGx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
constexpr PetscReal kGw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};

/* int f(x) dx over the box [lo, hi]: N cells a direction, 4 x 4 (x 4) points a cell. */
PetscReal Cartesian(PetscInt dim, const PetscReal lo[3], const PetscReal hi[3], PetscInt N, const std::function<PetscReal(const PetscReal *)> &f)
{
  std::vector<PetscReal> x[3], w[3];
  for (PetscInt d = 0; d < dim; d++) {
    const PetscReal dx = (hi[d] - lo[d]) / N;
    for (PetscInt c = 0; c < N; c++)
      for (int g = 0; g < 4; g++) {
        x[d].push_back(lo[d] + (c + 0.5 + 0.5 * kGx[g]) * dx);
        w[d].push_back(0.5 * dx * kGw[g]);
      }
  }
  if (dim == 2) {
    x[2].assign(1, 0.0);
    w[2].assign(1, 1.0);
  }
  PetscReal sum = 0;
  for (size_t k = 0; k < x[2].size(); k++)
    for (size_t j = 0; j < x[1].size(); j++)
      for (size_t i = 0; i < x[0].size(); i++) {
        const PetscReal p[3] = {x[0][i], x[1][j], x[2][k]};
        sum += w[0][i] * w[1][j] * w[2][k] * f(p);
      }
  return sum;
}

/* grad W(x - c, h) by the kernel's own F. */
void Grad(const SPHKernel &k, const PetscReal *x, const PetscReal *c, PetscReal h, PetscReal *g)
{
  PetscReal r2 = 0;
  for (PetscInt d = 0; d < k.dim; d++) r2 += (x[d] - c[d]) * (x[d] - c[d]);
  const PetscReal F = SPHKernelF(&k, std::sqrt(r2), h);
  for (PetscInt d = 0; d < k.dim; d++) g[d] = F * (x[d] - c[d]);
}

/* S_d int_0^2h (dW/dr)^2 r^(d-1) dr by composite 4-point Gauss-Legendre, panel edges on q = 1. */
PetscReal RadialGradientEnergy(const SPHKernel &k, PetscReal h)
{
  const PetscInt npanel = 400;
  PetscReal      sum    = 0;
  for (PetscInt p = 0; p < npanel; p++)
    for (int g = 0; g < 4; g++) {
      const PetscReal r = (p + 0.5 + 0.5 * kGx[g]) * (2 * h / npanel), dW = r * SPHKernelF(&k, r, h);
      sum += 0.5 * (2 * h / npanel) * kGw[g] * dW * dW * std::pow(r, (double)(k.dim - 1));
    }
  return (k.dim == 2 ? 2 : 4) * PETSC_PI * sum;
}

/* A pattern registered for a test: the lattice of dim with its offsets turned by rot. */
std::string RegisterRotated(const char *name, PetscInt dim, const char *base, const PetscReal rot[3][3])
{
  const SPHRefinePattern *b;
  SPHRefinePattern        p;
  EXPECT_EQ(SPHRefinePatternGet(base, dim, &b), 0);
  p = *b;
  PetscStrncpy(p.name, name, sizeof(p.name));
  for (PetscInt d = 0; d < p.M; d++)
    for (int i = 0; i < 3; i++) {
      p.offset[d][i] = 0;
      for (int j = 0; j < 3; j++) p.offset[d][i] += rot[i][j] * b->offset[d][j];
    }
  EXPECT_EQ(SPHRefinePatternRegister(&p), 0);
  return name;
}

/* (a) */
TEST(RefineMaps, TrivialPatternHasZeroError)
{
  for (PetscInt dim : {2, 3}) {
    SPHRefinePattern p;
    PetscMemzero(&p, sizeof(p));
    PetscStrncpy(p.name, "test_trivial", sizeof(p.name));
    p.dim       = dim;
    p.M         = 1;
    p.lambda[0] = 1;
    ASSERT_EQ(SPHRefinePatternRegister(&p), 0);
    for (const char *k : kKernels)
      for (PetscBool hd : {PETSC_FALSE, PETSC_TRUE})
        for (PetscReal eps : {0.0, 0.5}) EXPECT_EQ(Error(k, "test_trivial", dim, eps, 1.0, 1.2, hd), 0.0) << k << " " << dim << "D, eps " << eps;
  }
}

/* (b) */
TEST(RefineMaps, ReferenceIntegral)
{
  for (PetscReal h : {1.0, 1.2, 0.37}) {
    PetscReal I2, I3;
    ASSERT_EQ(SPHRefineKernelGradientOverlap("cubic", 2, 0, h, h, PETSC_DEFAULT, &I2), 0);
    ASSERT_EQ(SPHRefineKernelGradientOverlap("cubic", 3, 0, h, h, PETSC_DEFAULT, &I3), 0);
    EXPECT_NEAR(I2 / (15 / (7 * PETSC_PI * std::pow(h, 4.0))), 1, kTolClosedForm) << "h = " << h;
    EXPECT_NEAR(I3 / (12 / (7 * PETSC_PI * std::pow(h, 5.0))), 1, kTolClosedForm) << "h = " << h;
    for (const char *kn : kKernels)
      for (PetscInt dim : {2, 3}) {
        SPHKernel k;
        PetscReal I;
        ASSERT_EQ(SPHKernelSetUp(kn, dim, &k), 0);
        ASSERT_EQ(SPHRefineKernelGradientOverlap(kn, dim, 0, h, h, PETSC_DEFAULT, &I), 0);
        EXPECT_NEAR(I / RadialGradientEnergy(k, h), 1, kTolClosedForm) << kn << " " << dim << "D, h = " << h;
      }
  }
}

/* (c) overlaps: nested, partly overlapping, nearly apart; both kernels, 2D and 3D */
TEST(RefineMaps, OverlapAgainstCartesianCells)
{
  struct Case {
    PetscReal a, h1, h2;
  };
  const Case cases[] = {{0.3, 1.2, 0.9}, {1.0, 1.2, 0.6}, {2.5, 1.0, 0.7}};
  for (const char *kn : kKernels)
    for (PetscInt dim : {2, 3})
      for (const Case &c : cases) {
        SPHKernel k;
        PetscReal I, ref;
        ASSERT_EQ(SPHKernelSetUp(kn, dim, &k), 0);
        ASSERT_EQ(SPHRefineKernelGradientOverlap(kn, dim, c.a, c.h1, c.h2, PETSC_DEFAULT, &I), 0);
        ASSERT_EQ(SPHRefineKernelGradientOverlap(kn, dim, 0, c.h1, c.h1, PETSC_DEFAULT, &ref), 0);
        const PetscReal o[3] = {0, 0, 0}, x2[3] = {c.a, 0, 0}, R = 2 * std::max(c.h1, c.h2);
        const PetscReal lo[3] = {-2 * c.h1, -R, -R}, hi[3] = {std::max(2 * c.h1, c.a + 2 * c.h2), R, R};
        const PetscReal Ic = Cartesian(dim, lo, hi, dim == 2 ? 240 : 32, [&](const PetscReal *x) {
          PetscReal g1[3], g2[3];
          Grad(k, x, o, c.h1, g1);
          Grad(k, x, x2, c.h2, g2);
          return g1[0] * g2[0] + g1[1] * g2[1] + (dim == 3 ? g1[2] * g2[2] : 0);
        });
        EXPECT_NEAR((I - Ic) / ref, 0, dim == 2 ? kTolCartesian2 : kTolCartesian3) << kn << " " << dim << "D a " << c.a << " h " << c.h1 << ", " << c.h2 << ": " << I << " cells " << Ic;
      }
  for (const char *kn : kKernels)
    for (PetscInt dim : {2, 3}) { /* supports that only touch */
      PetscReal I;
      ASSERT_EQ(SPHRefineKernelGradientOverlap(kn, dim, 3.4, 1.0, 0.7, PETSC_DEFAULT, &I), 0);
      EXPECT_EQ(I, 0.0);
    }
}

/* (c) whole splits: E of the lattice against the cells */
TEST(RefineMaps, SplitAgainstCartesianCells)
{
  struct Case {
    const char *kernel;
    PetscInt    dim;
    PetscReal   eps, alpha;
    PetscBool   hd;
  };
  const Case cases[] = {{"cubic", 2, 0.7, 0.45, PETSC_FALSE}, {"wendlandc2", 2, 0.3, 0.7, PETSC_TRUE}, {"cubic", 3, 0.6, 0.5, PETSC_TRUE}};
  const PetscReal ra = 1.2;
  for (const Case &c : cases) {
    SPHKernel               k;
    const SPHRefinePattern *pat;
    ASSERT_EQ(SPHKernelSetUp(c.kernel, c.dim, &k), 0);
    ASSERT_EQ(SPHRefinePatternGet("lattice", c.dim, &pat), 0);
    const PetscReal hp = ra, hdd = c.alpha * ra, hm = 0.5 * (hp + hdd), hxp = c.hd ? hm : hp, hxd = c.hd ? hdd : hm;
    const PetscReal o[3] = {0, 0, 0}, lo[3] = {-2 * hp, -2 * hp, -2 * hp}, hi[3] = {2 * hp, 2 * hp, 2 * hp};
    const PetscInt  cells = c.dim == 2 ? 240 : 36;
    const PetscReal num   = Cartesian(c.dim, lo, hi, cells, [&](const PetscReal *x) {
      PetscReal g[3], gd[3], f[3];
      Grad(k, x, o, hxp, g);
      for (int d = 0; d < 3; d++) f[d] = d < c.dim ? g[d] : 0;
      for (PetscInt m = 0; m < pat->M; m++) {
        PetscReal xd[3];
        for (int d = 0; d < 3; d++) xd[d] = c.eps * pat->offset[m][d];
        Grad(k, x, xd, hxd, gd);
        for (PetscInt d = 0; d < c.dim; d++) f[d] -= pat->lambda[m] * gd[d];
      }
      return f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    });
    const PetscReal den = Cartesian(c.dim, lo, hi, cells, [&](const PetscReal *x) {
      PetscReal g[3] = {0, 0, 0};
      Grad(k, x, o, hxp, g);
      return g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    });
    EXPECT_NEAR(Error(c.kernel, "lattice", c.dim, c.eps, c.alpha, ra, c.hd) - num / den, 0, c.dim == 2 ? kTolCartesian2 : kTolCartesian3) << c.kernel << " " << c.dim << "D (" << c.eps << ", " << c.alpha << ")";
  }
}

/* (c) the overlap's two paths meet: a = 1e-7 h (elliptic) against a = 0 (radial) */
TEST(RefineMaps, OverlapContinuousAtCoincidence)
{
  for (const char *kn : kKernels)
    for (PetscInt dim : {2, 3}) {
      PetscReal I0, Ia;
      ASSERT_EQ(SPHRefineKernelGradientOverlap(kn, dim, 0, 1.2, 0.9, PETSC_DEFAULT, &I0), 0);
      ASSERT_EQ(SPHRefineKernelGradientOverlap(kn, dim, 1.2e-7, 1.2, 0.9, PETSC_DEFAULT, &Ia), 0);
      EXPECT_NEAR(Ia / I0, 1, kTolCoincident) << kn << " " << dim << "D";
    }
}

/* (d) nq = 12 (the default), 24 and 48 agree; in 2D nq = 6 is visibly worse (the convergence is
   real), in 3D nq = 6 is already exact */
TEST(RefineMaps, ConvergesInNq)
{
  const PetscReal pts[][2] = {{0.5, 0.5}, {0.64, 0.78}, {0.2, 0.4}, {0.8, 0.8}};
  for (const char *kn : kKernels)
    for (PetscInt dim : {2, 3})
      for (const auto &p : pts)
        for (PetscBool hd : {PETSC_FALSE, PETSC_TRUE}) {
          const PetscReal E12 = Error(kn, "lattice", dim, p[0], p[1], 1.2, hd, 12), E24 = Error(kn, "lattice", dim, p[0], p[1], 1.2, hd, 24);
          const PetscReal E48 = Error(kn, "lattice", dim, p[0], p[1], 1.2, hd, 48), E6 = Error(kn, "lattice", dim, p[0], p[1], 1.2, hd, 6);
          EXPECT_NEAR(E12 / E48, 1, kTolConverged) << kn << " " << dim << "D (" << p[0] << ", " << p[1] << ")";
          EXPECT_NEAR(E24 / E48, 1, kTolConverged) << kn << " " << dim << "D (" << p[0] << ", " << p[1] << ")";
          if (dim == 2) EXPECT_GT(std::fabs(E6 - E48), 10 * std::fabs(E12 - E48)) << kn << " (" << p[0] << ", " << p[1] << ")";
          else EXPECT_NEAR(E6 / E48, 1, kTolConverged) << kn << " (" << p[0] << ", " << p[1] << ")";
        }
}

/* (e) */
TEST(RefineMaps, RotatedPatternSameError)
{
  const PetscReal c = std::cos(0.7), s = std::sin(0.7);
  const PetscReal r90[3][3]   = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
  const PetscReal r30[3][3]   = {{std::sqrt(3.0) / 2, -0.5, 0}, {0.5, std::sqrt(3.0) / 2, 0}, {0, 0, 1}};
  PetscReal       rgen[3][3]; /* 0.7 rad about (1, 2, 3)/sqrt(14) (Rodrigues) */
  const PetscReal n[3] = {1 / std::sqrt(14.0), 2 / std::sqrt(14.0), 3 / std::sqrt(14.0)};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) rgen[i][j] = (i == j ? c : 0) + (1 - c) * n[i] * n[j] + s * (i == j ? 0 : ((j - i + 3) % 3 == 1 ? -n[3 - i - j] : n[3 - i - j]));
  struct Case {
    PetscInt    dim;
    const char *base, *name;
    const PetscReal (*rot)[3];
  };
  const Case cases[] = {{2, "lattice", "test_lattice_r90", r90}, {2, "hexagonal", "test_hexagonal_r90", r90}, {2, "lattice", "test_lattice_r30", r30}, {3, "lattice", "test_lattice_r90", r90}, {3, "lattice", "test_lattice_rgen", rgen}, {3, "lattice_centre", "test_lattice_centre_rgen", rgen}};
  for (const Case &cs : cases) {
    RegisterRotated(cs.name, cs.dim, cs.base, cs.rot);
    for (const char *kn : kKernels)
      for (const auto &p : {std::pair<PetscReal, PetscReal>{0.5, 0.5}, {0.64, 0.78}, {0.3, 0.45}}) {
        const PetscReal E0 = Error(kn, cs.base, cs.dim, p.first, p.second, 1.2, PETSC_FALSE), E1 = Error(kn, cs.name, cs.dim, p.first, p.second, 1.2, PETSC_FALSE);
        EXPECT_NEAR(E1 / E0, 1, kTolRotation) << kn << " " << cs.name << " " << cs.dim << "D (" << p.first << ", " << p.second << ")";
      }
  }
}

/* (f) the daughters' sum sum_d lambda_d W(x - x_d, h_xd) has the second moment eps^2/4 + mu2 h_xd^2
   a direction (mu2 = int x_1^2 W dx at h = 1), the mother's mu2 h_xp^2: where they match,
   eps = 2 sqrt(mu2 (h_xp^2 - h_xd^2)), the error is of fourth order, and E's minimum over eps
   (alpha = 0.7, h(x) = h_p) lies there within what the fourth moments shift it */
TEST(RefineMaps, SmallWhereSecondMomentsMatch)
{
  const PetscReal ra = 1.2, alpha = 0.7, hxp = ra, hxd = 0.5 * (1 + alpha) * ra;
  for (const char *kn : kKernels)
    for (PetscInt dim : {2, 3}) {
      SPHKernel        k;
      SPHRefineMapSpec s;
      SPHRefineMap     m;
      ASSERT_EQ(SPHKernelSetUp(kn, dim, &k), 0);
      PetscReal mu2 = 0; /* (1/d) S_d int q^2 W(q) q^(d-1) dq */
      for (PetscInt p = 0; p < 400; p++)
        for (int g = 0; g < 4; g++) {
          const PetscReal q = (p + 0.5 + 0.5 * kGx[g]) * (2.0 / 400);
          mu2 += 0.5 * (2.0 / 400) * kGw[g] * q * q * SPHKernelW(&k, q, 1) * std::pow(q, (double)(dim - 1));
        }
      mu2 *= (dim == 2 ? 2 : 4) * PETSC_PI / dim;
      const PetscReal match = 2 * std::sqrt(mu2 * (hxp * hxp - hxd * hxd));
      ASSERT_EQ(SPHRefineMapSpecDefault(&s), 0);
      PetscStrncpy(s.kernel, kn, sizeof(s.kernel));
      s.dim      = dim;
      s.eps[0]   = 0.4;
      s.eps[1]   = 0.9;
      s.n[0]     = 51;
      s.alpha[0] = s.alpha[1] = alpha;
      s.n[1]                  = 1;
      ASSERT_EQ(SPHRefineMapCompute(&s, &m), 0);
      EXPECT_NEAR(SPHRefineMapEps(&m, m.iall), match, kTolMoment) << kn << " " << dim << "D";
      EXPECT_LT(m.E[m.iall], 0.05 * Error(kn, "lattice", dim, 0.5, 0.5, ra, PETSC_FALSE)) << kn << " " << dim << "D";
      ASSERT_EQ(SPHRefineMapDestroy(&m), 0);
      for (PetscBool hd : {PETSC_FALSE, PETSC_TRUE}) EXPECT_LT(Error(kn, "lattice", dim, 0.5, 0.5, ra, hd), 0.5 * Error(kn, "lattice", dim, 0.2, 0.4, ra, hd)) << kn << " " << dim << "D";
    }
}

/* (g) q*: W''(q) = sigma (9q/2 - 3) for the cubic spline on [0, 1], 5 sigma (1 - q/2)^2 (2q - 1)
   for Wendland C2 */
TEST(RefineMaps, CompressionRadius)
{
  PetscReal q;
  ASSERT_EQ(SPHRefineKernelInflection("cubic", &q), 0);
  EXPECT_NEAR(q, 2.0 / 3.0, kTolInflection);
  ASSERT_EQ(SPHRefineKernelInflection("wendlandc2", &q), 0);
  EXPECT_NEAR(q, 0.5, kTolInflection);
}

/* (g) each boundary crossed by 0.01 in eps, the other flags as computed by hand. r_a = 1.2,
   alpha = 0.5: (1) eps = (2/3)(0.5)(1.2) = 0.4; (2) eps = ij - 0.4 = 0.6; (3) eps = 2 (ij - 0.6)
   = 0.8 at ij = 1 and 0.5 at ij = 0.85. Wendland C2 (q* = 1/2): (1) eps = 0.3, (2) eps = 0.7. */
TEST(RefineMaps, StabilityConditions)
{
  struct Case {
    const char *kernel;
    PetscReal   eps, alpha, ra, ij;
    bool        u1, u2, u3;
  };
  const Case cases[] = {
    {"cubic", 0.39, 0.5, 1.2, 1.0, true, false, false},       {"cubic", 0.41, 0.5, 1.2, 1.0, false, false, false},
    {"cubic", 0.59, 0.5, 1.2, 1.0, false, false, false},      {"cubic", 0.61, 0.5, 1.2, 1.0, false, true, false},
    {"cubic", 0.79, 0.5, 1.2, 1.0, false, true, false},       {"cubic", 0.81, 0.5, 1.2, 1.0, false, true, true},
    {"cubic", 0.49, 0.5, 1.2, 0.85, false, true, false},      {"cubic", 0.51, 0.5, 1.2, 0.85, false, true, true},
    {"wendlandc2", 0.29, 0.5, 1.2, 1.0, true, false, false},  {"wendlandc2", 0.31, 0.5, 1.2, 1.0, false, false, false},
    {"wendlandc2", 0.69, 0.5, 1.2, 1.0, false, false, false}, {"wendlandc2", 0.71, 0.5, 1.2, 1.0, false, true, false},
    /* the seed's points at r_a = 1.2, ij = 1: (0.5, 0.5) and (0.55, 0.5) stable; (0.55, 0.6):
       0.45 < 0.48 breaks (2); (0.55, 0.7): 0.55 < 0.56 breaks (1), 0.45 < 0.56 (2) */
    {"cubic", 0.5, 0.5, 1.2, 1.0, false, false, false},       {"cubic", 0.55, 0.5, 1.2, 1.0, false, false, false},
    {"cubic", 0.55, 0.6, 1.2, 1.0, false, true, false},       {"cubic", 0.55, 0.7, 1.2, 1.0, true, true, false},
    /* r_a = 1.0, ij = 1: all four stable but (0.55, 0.7) (0.45 < 0.467 breaks (2)) */
    {"cubic", 0.5, 0.5, 1.0, 1.0, false, false, false},       {"cubic", 0.55, 0.7, 1.0, 1.0, false, true, false},
    /* the apex of the cubic's stable region at r_a = 1: on both boundaries, marginal, stable */
    {"cubic", 0.5, 0.75, 1.0, 1.0, false, false, false},
  };
  for (const Case &c : cases) {
    PetscBool u[3], v[3];
    ASSERT_EQ(SPHRefineStabilityKernel(c.kernel, c.eps, c.alpha, c.ra, c.ij, u), 0);
    EXPECT_EQ((bool)u[0], c.u1) << c.kernel << " (" << c.eps << ", " << c.alpha << ") r_a " << c.ra << " ij " << c.ij;
    EXPECT_EQ((bool)u[1], c.u2) << c.kernel << " (" << c.eps << ", " << c.alpha << ") r_a " << c.ra << " ij " << c.ij;
    EXPECT_EQ((bool)u[2], c.u3) << c.kernel << " (" << c.eps << ", " << c.alpha << ") r_a " << c.ra << " ij " << c.ij;
    if (!std::string(c.kernel).compare("cubic")) {
      ASSERT_EQ(SPHRefineStability(c.eps, c.alpha, c.ra, c.ij, v), 0);
      for (int i = 0; i < 3; i++) EXPECT_EQ(u[i], v[i]);
    }
  }
}

/* (h) each table entry is the constrained minimum: the least E of the stable points in the 5 x 5
   window of the 0.01 grid around it, and no stable point of the 0.05 grid over the whole range
   has a smaller E. The cubic spline's entries are also the apex (1/2, 1/(2 q* r_a)) of its stable
   region, rounded down to the grid. */
TEST(RefineMaps, DefaultsAreTheConstrainedMinimum)
{
  for (const char *kn : kKernels)
    for (PetscInt dim : {2, 3})
      for (PetscReal ra : {1.0, 1.2, 1.3}) {
        PetscReal        eps, alpha;
        SPHRefineMapSpec s;
        SPHRefineMap     m;
        ASSERT_EQ(SPHRefineDefaultParameters(kn, dim, ra, &eps, &alpha), 0);
        const std::string what = std::string(kn) + " " + std::to_string((int)dim) + "D r_a " + std::to_string(ra);
        PetscBool         u[3];
        ASSERT_EQ(SPHRefineStabilityKernel(kn, eps, alpha, ra, SPH_REFINE_DEFAULT_IJ, u), 0);
        EXPECT_FALSE(u[0] || u[1] || u[2]) << what << ": the default is unstable";
        const PetscReal E = Error(kn, "lattice", dim, eps, alpha, ra, PETSC_FALSE);
        ASSERT_EQ(SPHRefineMapSpecDefault(&s), 0);
        PetscStrncpy(s.kernel, kn, sizeof(s.kernel));
        s.dim        = dim;
        s.ra         = ra;
        s.stableonly = PETSC_TRUE;
        s.ij         = SPH_REFINE_DEFAULT_IJ;
        s.eps[0]     = eps - 0.02;
        s.eps[1]     = eps + 0.02;
        s.alpha[0]   = std::max(0.4, alpha - 0.02);
        s.alpha[1]   = std::min(0.8, alpha + 0.02);
        s.n[0]       = 5;
        s.n[1]       = 1 + (PetscInt)std::lround((s.alpha[1] - s.alpha[0]) / 0.01);
        ASSERT_EQ(SPHRefineMapCompute(&s, &m), 0);
        ASSERT_GE(m.imin, 0) << what;
        EXPECT_NEAR(SPHRefineMapEps(&m, m.imin), eps, kTolGrid) << what;
        EXPECT_NEAR(SPHRefineMapAlpha(&m, m.jmin), alpha, kTolGrid) << what;
        ASSERT_EQ(SPHRefineMapDestroy(&m), 0);
        ASSERT_EQ(SPHRefineMapSpecDefault(&s), 0);
        PetscStrncpy(s.kernel, kn, sizeof(s.kernel));
        s.dim        = dim;
        s.ra         = ra;
        s.stableonly = PETSC_TRUE;
        s.ij         = SPH_REFINE_DEFAULT_IJ;
        s.n[0]       = 13;
        s.n[1]       = 9;
        ASSERT_EQ(SPHRefineMapCompute(&s, &m), 0);
        if (m.imin >= 0) { EXPECT_GE(m.E[m.imin + s.n[0] * m.jmin], E * (1 - 1e-9)) << what; } /* a coarse point may be the entry */
        ASSERT_EQ(SPHRefineMapDestroy(&m), 0);
        if (!std::string(kn).compare("cubic")) {
          EXPECT_NEAR(eps, SPH_REFINE_DEFAULT_IJ / 2, kTolGrid) << what;
          EXPECT_NEAR(alpha, std::floor(100 * SPH_REFINE_DEFAULT_IJ / (2 * (2.0 / 3.0) * ra) + 1e-9) / 100, kTolGrid) << what;
        }
      }
}

/* (h) an r_a off the table is computed from its map (the apex again); a kernel the table lacks
   gets plain grid refinement */
TEST(RefineMaps, DefaultsFallbacks)
{
  PetscReal eps, alpha;
  ASSERT_EQ(SPHRefineDefaultParameters("cubic", 2, 1.1, &eps, &alpha), 0);
  EXPECT_NEAR(eps, 0.45, kTolGrid);
  EXPECT_NEAR(alpha, 0.61, kTolGrid); /* 0.9/(2 (2/3) 1.1) = 0.6136 */
  ASSERT_EQ(SPHKernelRegister("test_cubic_copy", [](SPHKernel *k) -> PetscErrorCode { return SPHKernelSetUp("cubic", k->dim, k); }), 0);
  ASSERT_EQ(SPHRefineDefaultParameters("test_cubic_copy", 2, 1.2, &eps, &alpha), 0);
  EXPECT_EQ(eps, 0.5);
  EXPECT_EQ(alpha, 0.5);
  ASSERT_EQ(SPHRefineDefaultParameters("no_such_kernel", 3, 1.2, &eps, &alpha), 0);
  EXPECT_EQ(eps, 0.5);
  EXPECT_EQ(alpha, 0.5);
}

/* (i) */
TEST(RefineMaps, BadArgumentsNameTheValue)
{
  PetscReal E;
  PetscBool u[3];
  struct Case {
    std::function<PetscErrorCode()> call;
    const char                     *expect;
  };
  const Case cases[] = {
    {[&] { return SPHRefineKernelGradientError("cubic", "no_such_pattern", 2, 0.5, 0.5, 1.2, PETSC_FALSE, PETSC_DEFAULT, &E); }, "no_such_pattern"},
    {[&] { return SPHRefineKernelGradientError("gaussian_x", "lattice", 2, 0.5, 0.5, 1.2, PETSC_FALSE, PETSC_DEFAULT, &E); }, "gaussian_x"},
    {[&] { return SPHRefineKernelGradientError("cubic", "lattice", 2, 0.5, 0.5, -1.5, PETSC_FALSE, PETSC_DEFAULT, &E); }, "-1.5"},
    {[&] { return SPHRefineKernelGradientError("cubic", "lattice", 4, 0.5, 0.5, 1.2, PETSC_FALSE, PETSC_DEFAULT, &E); }, "dimension 4"},
    {[&] { return SPHRefineKernelGradientError("cubic", "lattice", 2, 0.5, 0.5, 1.2, PETSC_FALSE, 1000, &E); }, "1000"},
    {[&] { return SPHRefineStability(0.5, -0.25, 1.2, 1.0, u); }, "-0.25"},
  };
  for (const Case &c : cases) {
    std::string msg;
    EXPECT_NE(gsphtest::Try(c.call, &msg), 0) << c.expect;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "message: " << msg;
  }
}

} // namespace
