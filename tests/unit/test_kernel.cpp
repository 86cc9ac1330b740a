/*
   Smoothing kernels against independent mathematics (STYLE.md point 11), for every registered
   kernel in 2D and 3D, through SPHKernelSetUp and the inline structs the pair loops use:
     (a) normalisation: the integral of W over its support is 1 (Gauss-Legendre radial quadrature),
         and the lattice sum sum_j W(x_i - x_j) dp^d is 1 (h = 1.3 dp, the default, and 3 dp);
     (b) gradient reproduction on a lattice: sum_j V_j (f_j - f_i) grad_i W_ij = a for f = a.x + b,
         and sum_j V_j grad_i W_ij = 0 (the lattice is symmetric about every interior particle);
     (c) F(r, h) = (dW/dr)/r, against a centred finite difference of W;
     (d) compact support of radius 2h;
     (e) an unknown kernel name is an error that names it.
*/
#include <gtest/gtest.h>
#include <gsphkernel.h>
#include "testutil.h"
#include <petscmath.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

namespace {

/* Tolerances, each the largest deviation allowed from the exact value. */
constexpr PetscReal kTolIntegral   = 1e-8;  /* quadrature of a piecewise polynomial: roundoff only */
constexpr PetscReal kTolSymmetry   = 1e-13; /* |sum V grad W| / sum |V grad W|: roundoff only */
constexpr PetscReal kTolDerivative = 1e-6;  /* relative, F against the centred difference of W */
constexpr PetscReal kTolConsistent = 0.0;   /* SPHKernelW/F and the inline structs: same bits */
/* Lattice sums (the particle approximation of the integrals) carry the kernel's aliasing error,
   which depends on h/dp only. At the solver's default h = 1.3 dp it is up to 1.05e-2 for the
   normalisation (Wendland C2: the known density overestimate of Wendland kernels at few
   neighbours, Dehnen & Aly 2012 sec. 2.3) and up to 2.6e-2 for the gradient (Wendland C2, 2D);
   the cubic spline: 2.7e-3 and 1.05e-2. At h = 3 dp every case is below 2.2e-4. */
constexpr PetscReal kTolLatticeDefault = 3e-2; /* h = 1.3 dp */
constexpr PetscReal kTolLatticeFine    = 1e-3; /* h = 3 dp */

struct LatticeResolution {
  PetscReal hdp; /* h / dp */
  PetscReal tol;
};
constexpr LatticeResolution kResolutions[] = {{1.3, kTolLatticeDefault}, {3.0, kTolLatticeFine}};

struct KernelCase {
  const char *name;
  PetscInt    dim;
};

void PrintTo(const KernelCase &c, std::ostream *os) { *os << c.name << " " << c.dim << "D"; }

std::string CaseName(const ::testing::TestParamInfo<KernelCase> &info) { return std::string(info.param.name) + "_" + std::to_string((int)info.param.dim) + "d"; }

class KernelTest : public ::testing::TestWithParam<KernelCase> {
protected:
  SPHKernel k{};
  void      SetUp() override { ASSERT_EQ(SPHKernelSetUp(GetParam().name, GetParam().dim, &k), 0); }
  PetscReal W(PetscReal r, PetscReal h) const { return k.type == SPH_KERNEL_CUBIC ? gsph::CubicSpline{k.sigma, k.dim}.W(r, h) : gsph::WendlandC2{k.sigma, k.dim}.W(r, h); }
  PetscReal F(PetscReal r, PetscReal h) const { return k.type == SPH_KERNEL_CUBIC ? gsph::CubicSpline{k.sigma, k.dim}.F(r, h) : gsph::WendlandC2{k.sigma, k.dim}.F(r, h); }
  /* Offsets n (integer vectors, |n_d| <= m) of a cubic lattice in k.dim dimensions. */
  std::vector<std::array<PetscReal, 3>> Lattice(PetscInt m) const
  {
    std::vector<std::array<PetscReal, 3>> pts;
    const PetscInt                        mz = k.dim == 3 ? m : 0;
    for (PetscInt c = -mz; c <= mz; c++)
      for (PetscInt b = -m; b <= m; b++)
        for (PetscInt a = -m; a <= m; a++) pts.push_back({(PetscReal)a, (PetscReal)b, (PetscReal)c});
    return pts;
  }
};

/* (a) The integral of W over the ball of radius 2h: int_0^2h W(r) S_d r^(d-1) dr with S_2 = 2 pi,
   S_3 = 4 pi. Composite 5-point Gauss-Legendre, panel edges on q = 1 where the cubic spline
   changes piece, so every panel integrates a polynomial of degree <= 7 exactly. */
TEST_P(KernelTest, IntegralIsOne)
{
  static const PetscReal gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const PetscReal gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
  for (PetscReal h : {1.0, 0.37, 2.5e-3}) {
    const PetscInt  npanel = 200;
    const PetscReal R = k.kappa * h, dr = R / npanel, S = k.dim == 2 ? 2.0 * PETSC_PI : 4.0 * PETSC_PI;
    PetscReal       sum = 0;
    for (PetscInt p = 0; p < npanel; p++)
      for (int g = 0; g < 5; g++) {
        const PetscReal r = (p + 0.5 + 0.5 * gx[g]) * dr;
        sum += 0.5 * dr * gw[g] * S * std::pow(r, (double)(k.dim - 1)) * W(r, h);
      }
    EXPECT_NEAR(sum, 1.0, kTolIntegral) << "h = " << h;
  }
}

/* (a) sum_j W(x_i - x_j) dp^d over the lattice around particle i (i itself included). */
TEST_P(KernelTest, LatticeSumIsOne)
{
  for (const LatticeResolution &res : kResolutions) {
    const PetscReal dp = 0.02, h = res.hdp * dp;
    PetscReal       sum = 0;
    for (auto &n : Lattice((PetscInt)std::ceil(k.kappa * res.hdp) + 1)) {
      const PetscReal r = dp * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      sum += W(r, h) * std::pow(dp, (double)k.dim);
    }
    EXPECT_NEAR(sum, 1.0, res.tol) << "h = " << res.hdp << " dp";
  }
}

/* (b) A finite lattice; interior particles (at least 2h from its edge) reproduce the gradient of
   the linear field f = a.x + b with the first-order difference estimate, and sum_j V_j grad_i W_ij
   vanishes there by the lattice's point symmetry. grad_i W_ij = F(r_ij, h) (x_i - x_j). */
TEST_P(KernelTest, GradientReproduction)
{
  for (const LatticeResolution &res : kResolutions) {
    const PetscInt  dim = k.dim, m = 2 * (PetscInt)std::ceil(k.kappa * res.hdp) + 3; /* lattice points per direction */
    const PetscReal dp = 0.01, h = res.hdp * dp, V = std::pow(dp, (double)dim), b = 2.0;
    const PetscReal a[3] = {0.7, -1.3, 0.4};
    std::vector<std::array<PetscReal, 3>> x;
    for (PetscInt kk = 0; kk < (dim == 3 ? m : 1); kk++)
      for (PetscInt j = 0; j < m; j++)
        for (PetscInt i = 0; i < m; i++) x.push_back({(i + 0.5) * dp, (j + 0.5) * dp, dim == 3 ? (kk + 0.5) * dp : 0.0});
    auto f = [&](const std::array<PetscReal, 3> &p) { return a[0] * p[0] + a[1] * p[1] + (dim == 3 ? a[2] * p[2] : 0.0) + b; };
    const PetscReal L = m * dp, margin = k.kappa * h;
    PetscReal       anorm = 0, worst = 0, worst_sym = 0;
    for (PetscInt d = 0; d < dim; d++) anorm += a[d] * a[d];
    anorm = std::sqrt(anorm);
    PetscInt ninterior = 0;
    for (size_t i = 0; i < x.size(); i++) {
      bool interior = true;
      for (PetscInt d = 0; d < dim; d++)
        if (x[i][d] < margin || x[i][d] > L - margin) interior = false;
      if (!interior) continue;
      ninterior++;
      PetscReal grad[3] = {0, 0, 0}, s[3] = {0, 0, 0}, sabs = 0;
      for (size_t j = 0; j < x.size(); j++) {
        if (j == i) continue;
        PetscReal r[3] = {0, 0, 0}, r2 = 0;
        for (PetscInt d = 0; d < dim; d++) {
          r[d] = x[i][d] - x[j][d];
          r2 += r[d] * r[d];
        }
        const PetscReal Fij = F(std::sqrt(r2), h), df = f(x[j]) - f(x[i]);
        for (PetscInt d = 0; d < dim; d++) {
          grad[d] += V * df * Fij * r[d];
          s[d] += V * Fij * r[d];
          sabs += std::fabs(V * Fij * r[d]);
        }
      }
      PetscReal err = 0, snorm = 0;
      for (PetscInt d = 0; d < dim; d++) {
        err += (grad[d] - a[d]) * (grad[d] - a[d]);
        snorm += s[d] * s[d];
      }
      worst     = std::max(worst, std::sqrt(err) / anorm);
      worst_sym = std::max(worst_sym, std::sqrt(snorm) / sabs);
    }
    EXPECT_GT(ninterior, 0);
    EXPECT_LE(worst, res.tol) << "h = " << res.hdp << " dp: largest relative error of the reproduced gradient";
    EXPECT_LE(worst_sym, kTolSymmetry) << "h = " << res.hdp << " dp: sum_j V_j grad W_ij";
  }
}

/* (c) F = (dW/dr)/r: centred difference with step 1e-5 h (truncation and roundoff both ~1e-10). */
TEST_P(KernelTest, FIsDerivativeOverR)
{
  const PetscReal h = 0.013, delta = 1e-5 * h;
  for (PetscInt s = 0; s <= 40; s++) {
    const PetscReal q = 0.05 + s * (1.9 / 40), r = q * h;
    const PetscReal fd = (W(r + delta, h) - W(r - delta, h)) / (2 * delta) / r;
    EXPECT_LE(std::fabs(F(r, h) - fd), kTolDerivative * std::fabs(fd)) << "q = " << q << ": F " << F(r, h) << ", difference " << fd;
  }
}

/* (d) W = F = 0 at and beyond r = 2h; W > 0 and F < 0 just inside. */
TEST_P(KernelTest, CompactSupport)
{
  for (PetscReal h : {1.0, 0.013}) {
    for (PetscReal q : {2.0, 2.0 * (1 + 1e-12), 2.5, 7.0}) {
      EXPECT_EQ(W(q * h, h), 0.0) << "q = " << q;
      EXPECT_EQ(F(q * h, h), 0.0) << "q = " << q;
    }
    const PetscReal r = 2.0 * h * (1 - 1e-6);
    EXPECT_GT(W(r, h), 0.0);
    EXPECT_LT(F(r, h), 0.0);
    EXPECT_EQ(k.kappa, 2.0);
  }
}

/* The non-inlined SPHKernelW/F (used at set-up and by tests) are the inline structs. */
TEST_P(KernelTest, ReferenceEvaluationMatchesInline)
{
  const PetscReal h = 0.7;
  for (PetscInt s = 0; s <= 50; s++) {
    const PetscReal r = s * 0.05 * h;
    EXPECT_LE(std::fabs(SPHKernelW(&k, r, h) - W(r, h)), kTolConsistent);
    EXPECT_LE(std::fabs(SPHKernelF(&k, r, h) - F(r, h)), kTolConsistent);
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest, ::testing::Values(KernelCase{"cubic", 2}, KernelCase{"cubic", 3}, KernelCase{"wendlandc2", 2}, KernelCase{"wendlandc2", 3}), CaseName);

/* (e) Errors say what was wrong: the first message of the error (gsphtest::Try). */
TEST(KernelRegistry, UnknownNameIsAnErrorNamingIt)
{
  SPHKernel      k;
  std::string    msg;
  PetscErrorCode ierr = gsphtest::Try([&] { return SPHKernelSetUp("gaussian_x", 2, &k); }, &msg);
  EXPECT_EQ(ierr, PETSC_ERR_ARG_UNKNOWN_TYPE);
  EXPECT_NE(msg.find("gaussian_x"), std::string::npos) << "message: " << msg;
}

TEST(KernelRegistry, UnsupportedDimensionIsAnError)
{
  SPHKernel      k;
  std::string    msg;
  PetscErrorCode ierr = gsphtest::Try([&] { return SPHKernelSetUp("wendlandc2", 1, &k); }, &msg);
  EXPECT_NE(ierr, 0);
  EXPECT_NE(msg.find("dimension 1"), std::string::npos) << "message: " << msg;
}

TEST(KernelRegistry, ListsBothTypes)
{
  PetscInt     n;
  const char **names;
  ASSERT_EQ(SPHKernelGetTypes(&n, &names), 0);
  ASSERT_EQ(n, 2);
  EXPECT_STREQ(names[0], "cubic");
  EXPECT_STREQ(names[1], "wendlandc2");
}

} // namespace
