/*
   The error and stability maps of a split (include/gsphrefine.h; REFERENCES.md section 8; the
   seed's slides 15-19).

   Kernel-gradient error. With c_0 = 1 at the mother (x_0 = 0, h_0 = h_xp) and c_d = -lambda_d at
   the daughters (x_d = eps o_d, h_d = h_xd),
       E = int |sum_a c_a grad W(x - x_a, h_a)|^2 dx = sum_a sum_b c_a c_b I(|x_a - x_b|; h_a, h_b),
   a sum of two-centre overlaps I(a; h1, h2) = int grad W(x, h1) . grad W(x - a e, h2) dx, which
   depend on the distance a and the two lengths only (and are symmetric in h1, h2). With
   r1 = |x|, r2 = |x - a e| and W' = dW/dr,
       grad W1 . grad W2 = W1'(r1) W2'(r2) (r1^2 + r2^2 - a^2) / (2 r1 r2),
   and in u = r1 + r2 in [a, inf), v = r1 - r2 in [-a, a] (elliptic coordinates of the plane with
   foci at the two centres; prolate spheroidal ones in space, after the angle about the axis)
       2D: dx = 2 r1 r2 du dv / sqrt((u^2 - a^2)(a^2 - v^2)),   3D: dx = pi r1 r2 du dv / a,
   so that, with P(u, v) = W1'((u + v)/2) W2'((u - v)/2) ((u^2 + v^2)/2 - a^2),
       I_2D = int_0^pi int_0^inf P(a cosh psi, a cos theta) dpsi dtheta,
       I_3D = pi/(2a) int_-a^a int_a^inf P(u, v) du dv.
   W' is a polynomial in r on each piece of the kernel (cubic spline: [0, h] and [h, 2h]; Wendland
   C2: [0, 2h]), and a piece's edge r1 = b or r2 = b is the straight line u = 2b - v or u = 2b + v.
   The inner panels (in u, or psi) are cut at every edge at the current v, the outer ones (in v, or
   theta) at every v where the inner panels change: v = 2 b1 - a and a - 2 b2 (an edge reaches the
   segment between the foci, u = a) and v = b1 - b2 (two edges cross), b1 and b2 running over the
   edges of the two kernels, their support radii included. Each panel then holds one smooth piece:
     3D: P is a polynomial on each panel (degree <= 10 in u; its integral over u <= 11 in v), and
         nq >= 6 Gauss-Legendre points per panel integrate it exactly: E is exact to round-off.
     2D: in psi and theta the integrand is analytic on each panel, except that the inner integral
         behaves as sqrt(v - v_b) times an analytic function next to a breakpoint of the first kind
         (the weight 1/sqrt(u - a) under a panel that shrinks to nothing there); the outer panels
         take theta = theta_b + (theta_1 - theta_b) s^2 at such an end, which makes it analytic in
         s. Panels longer than 0.5 in psi or theta are split, so nq points converge exponentially.
   The overlap of two coincident centres (a < 1e-8 h) is the radial integral
   S_d int W1'(r) W2'(r) r^(d-1) dr (S_2 = 2 pi, S_3 = 4 pi), exact on panels cut at the edges.
   Why not Cartesian cells: a tensor-product Gauss-Legendre quadrature of E over a grid of cells
   (tests/unit/test_refine_maps.cpp's independent check) is cut by the kernels' piece edges
   everywhere and converges algebraically: with 4 x 4 points a cell it takes ~100 cells per support
   radius (640 000 points) for 8 digits at E = 8e-4 in 2D, and the cube of that in 3D, where these
   panels need ~25 000 evaluations a point for 11 digits.

   Convergence (measured with gsph-refine-maps -nq over the whole 61 x 41 maps of both kernels,
   r_a = 1.0 and 1.2, both h(x)): in 2D the largest relative difference from nq = 48 is 9.5 at
   nq = 4 (Wendland C2; the cubic spline 1.4e-3), 4.8e-6 at 6, 4.4e-9 at 8 and 3.1e-12 at the
   default nq = 12, where nq = 24 against 48 is the same 4e-12: the default is converged to
   round-off, 11 digits. In 3D every nq >= 6 (>= 4 for the cubic spline) gives E to the same
   4e-12. The floor is the cancellation in the sum over
   pairs (terms of order 1 for E of order 1e-3 at the maps' smallest). The square-root map of the
   outer panels is worth three digits (without it nq = 12 gives 1e-9).
   Cost at nq = 12: ~0.4 ms a point in 2D (a 61 x 41 map in ~1 s on one core), ~0.03 ms in 3D
   (0.1 s a map): the overlaps of equal distance and lengths are computed once (5 per point for
   the 2D lattice, 6 for the 3D one).

   Stability (Swegle et al. 1995, J. Comput. Phys. 116:123): SPH is unstable where W''(r) T > 0,
   T the stress, so pairs closer than r* = q* h, where W'' < 0, are unstable in compression. q* is
   found numerically (bisection on the sign of W'', a Richardson-extrapolated centred difference
   of W' = r F) and is 2/3 for the cubic spline (W'' = sigma/h^(d+2) (9q/2 - 3) on [0, 1]) and 1/2
   for Wendland C2 (W'' = 5 sigma/h^(d+2) (1 - q/2)^2 (2q - 1)). The seed's three conditions, with h_p = r_a d_ref,
   h_d = alpha h_p, the pair smoothing length (h_i + h_j)/2 and the separations taken along the
   lattice line through the mothers (slide 18's one-dimensional picture; d_ref = 1):
     (1) two daughters of one mother, eps apart:            eps < q* alpha r_a
     (2) facing daughters i1, j0 of two refined mothers ij apart:  ij - eps < q* alpha r_a
     (3) a daughter and an unrefined neighbour j:           ij - eps/2 < q* (1 + alpha) r_a / 2
   With q* = 2/3 these are the seed's 0 < (2/3) alpha r_a - eps, ij < (2/3) alpha r_a + eps and
   ij < (1 + alpha) r_a / 3 + eps / 2.
*/
#include <gsphrefine.h>
#include <gsphkernel.h>
#include <petscmath.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace {

constexpr PetscReal kMaxPanel   = 0.5;  /* 2D: the longest panel in psi and theta */
constexpr PetscReal kCoincident = 1e-8; /* a below this times the smaller h: the radial integral */
constexpr PetscInt  kMaxNq      = 64;

/* Gauss-Legendre rule of n points on [0, 1] (Newton's method on the three-term recurrence). */
struct GaussRule {
  PetscInt  n;
  PetscReal x[kMaxNq], w[kMaxNq];
  explicit GaussRule(PetscInt m) : n(m)
  {
    for (PetscInt i = 0; i < n; i++) {
      PetscReal z = std::cos(PETSC_PI * (i + 0.75) / (n + 0.5)), dp = 1;
      for (int it = 0; it < 100; it++) {
        PetscReal p1 = 1, p2 = 0;
        for (PetscInt j = 1; j <= n; j++) {
          const PetscReal p3 = p2;
          p2                 = p1;
          p1                 = ((2 * j - 1) * z * p2 - (j - 1) * p3) / j;
        }
        dp                 = n * (z * p1 - p2) / (z * z - 1);
        const PetscReal dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      x[i] = 0.5 * (1 - z);
      w[i] = 1 / ((1 - z * z) * dp * dp);
    }
  }
};

/* One kernel at one smoothing length: W'(r) = r F(r, h) and the edges of its polynomial pieces,
   the last the support radius. */
template <class K>
struct Profile {
  K         k;
  PetscReal h;
  PetscReal edge[2];
  int       nedge;
  Profile(const SPHKernel &kk, PetscReal hh) : k{kk.sigma, kk.dim}, h(hh)
  {
    nedge = 0;
    if (kk.type == SPH_KERNEL_CUBIC) edge[nedge++] = h;
    edge[nedge++] = kk.kappa * h;
  }
  PetscReal dW(PetscReal r) const { return r * k.F(r, h); }
  PetscReal R() const { return edge[nedge - 1]; }
};

/* Sorted distinct values of b[0..n) that lie in [lo, hi], with lo and hi themselves; the count. */
int Breakpoints(PetscReal *b, int n, PetscReal lo, PetscReal hi)
{
  int m = 0;
  for (int i = 0; i < n; i++)
    if (b[i] > lo && b[i] < hi) b[m++] = b[i];
  b[m++] = lo;
  b[m++] = hi;
  for (int i = 1; i < m; i++) /* insertion sort: at most 10 values */
    for (int j = i; j > 0 && b[j] < b[j - 1]; j--) std::swap(b[j], b[j - 1]);
  int k = 1;
  for (int i = 1; i < m; i++)
    if (b[i] > b[k - 1]) b[k++] = b[i];
  return k;
}

template <class K>
PetscReal Integrand(const Profile<K> &p1, const Profile<K> &p2, PetscReal a, PetscReal u, PetscReal v)
{
  return p1.dW(0.5 * (u + v)) * p2.dW(0.5 * (u - v)) * (0.5 * (u * u + v * v) - a * a);
}

/* The inner integral at fixed v over u in [a, U(v)], U = min(2 R1 - v, 2 R2 + v), on panels cut at
   the pieces' edges: in u (3D) or in psi = acosh(u/a) (2D, which takes up the weight). */
template <class K>
PetscReal Inner(PetscInt dim, const Profile<K> &p1, const Profile<K> &p2, PetscReal a, PetscReal v, const GaussRule &g)
{
  PetscReal b[6];
  int       n = 0;
  const PetscReal U = PetscMin(2 * p1.R() - v, 2 * p2.R() + v);
  if (U <= a) return 0;
  for (int i = 0; i < p1.nedge; i++) b[n++] = 2 * p1.edge[i] - v;
  for (int i = 0; i < p2.nedge; i++) b[n++] = 2 * p2.edge[i] + v;
  n             = Breakpoints(b, n, a, U);
  PetscReal sum = 0;
  for (int k = 0; k + 1 < n; k++) {
    if (dim == 3) {
      const PetscReal L = b[k + 1] - b[k];
      for (PetscInt q = 0; q < g.n; q++) sum += L * g.w[q] * Integrand(p1, p2, a, b[k] + L * g.x[q], v);
    } else {
      const PetscReal s0 = std::acosh(PetscMax(b[k] / a, 1.0)), s1 = std::acosh(b[k + 1] / a);
      const int       m  = PetscMax(1, (int)std::ceil((s1 - s0) / kMaxPanel));
      const PetscReal L  = (s1 - s0) / m;
      for (int j = 0; j < m; j++)
        for (PetscInt q = 0; q < g.n; q++) sum += L * g.w[q] * Integrand(p1, p2, a, a * std::cosh(s0 + L * (j + g.x[q])), v);
    }
  }
  return sum;
}

/* The overlap of two coincident centres: S_d int_0^min(R1,R2) W1'(r) W2'(r) r^(d-1) dr. */
template <class K>
PetscReal Radial(PetscInt dim, const Profile<K> &p1, const Profile<K> &p2, const GaussRule &g)
{
  PetscReal b[6];
  int       n = 0;
  const PetscReal R = PetscMin(p1.R(), p2.R());
  for (int i = 0; i < p1.nedge; i++) b[n++] = p1.edge[i];
  for (int i = 0; i < p2.nedge; i++) b[n++] = p2.edge[i];
  n             = Breakpoints(b, n, 0, R);
  PetscReal sum = 0;
  for (int k = 0; k + 1 < n; k++) {
    const PetscReal L = b[k + 1] - b[k];
    for (PetscInt q = 0; q < g.n; q++) {
      const PetscReal r = b[k] + L * g.x[q];
      sum += L * g.w[q] * p1.dW(r) * p2.dW(r) * (dim == 2 ? r : r * r);
    }
  }
  return (dim == 2 ? 2 : 4) * PETSC_PI * sum;
}

/* I(a; h1, h2) = int grad W(x, h1) . grad W(x - a e, h2) dx (the comment at the top). */
template <class K>
PetscReal Overlap(PetscInt dim, PetscReal a, const Profile<K> &p1, const Profile<K> &p2, const GaussRule &g)
{
  if (a >= p1.R() + p2.R()) return 0;
  if (a <= kCoincident * PetscMin(p1.h, p2.h)) return Radial(dim, p1, p2, g);
  /* the outer breakpoints in v, and whether the inner integral has a square root there */
  PetscReal vb[16];
  bool      root[16];
  int       n = 0;
  for (int i = 0; i < p1.nedge; i++) {
    vb[n]     = 2 * p1.edge[i] - a;
    root[n++] = true;
  }
  for (int j = 0; j < p2.nedge; j++) {
    vb[n]     = a - 2 * p2.edge[j];
    root[n++] = true;
  }
  for (int i = 0; i < p1.nedge; i++)
    for (int j = 0; j < p2.nedge; j++) {
      vb[n]     = p1.edge[i] - p2.edge[j];
      root[n++] = false;
    }
  PetscReal v[16];
  std::copy(vb, vb + n, v);
  const int nv  = Breakpoints(v, n, -a, a);
  PetscReal sum = 0;
  if (dim == 3) {
    for (int k = 0; k + 1 < nv; k++) {
      const PetscReal L = v[k + 1] - v[k];
      for (PetscInt q = 0; q < g.n; q++) sum += L * g.w[q] * Inner(dim, p1, p2, a, v[k] + L * g.x[q], g);
    }
    return 0.5 * PETSC_PI / a * sum;
  }
  /* 2D: v = a cos(theta); a panel [t0, t1] in theta with a square-root end at t0 takes
     theta = t0 + (t1 - t0) s^2, one with two such ends is halved first */
  auto isroot = [&](PetscReal x) {
    for (int i = 0; i < n; i++)
      if (root[i] && vb[i] == x) return true;
    return false;
  };
  auto panel = [&](PetscReal t0, PetscReal t1, bool r0) {
    const int       m = PetscMax(1, (int)std::ceil(std::fabs(t1 - t0) / kMaxPanel));
    const PetscReal L = (t1 - t0) / m;
    PetscReal       s = 0;
    for (int j = 0; j < m; j++)
      for (PetscInt q = 0; q < g.n; q++) {
        const PetscReal x = g.x[q];
        if (j == 0 && r0) s += 2 * x * L * g.w[q] * Inner(dim, p1, p2, a, a * std::cos(t0 + L * x * x), g);
        else s += L * g.w[q] * Inner(dim, p1, p2, a, a * std::cos(t0 + L * (j + x)), g);
      }
    return s;
  };
  for (int k = 0; k + 1 < nv; k++) {
    const PetscReal t0 = std::acos(PetscMin(PetscMax(v[k + 1] / a, -1.0), 1.0)), t1 = std::acos(PetscMin(PetscMax(v[k] / a, -1.0), 1.0));
    const bool      r0 = isroot(v[k + 1]), r1 = isroot(v[k]);
    if (r0 && r1) sum += panel(t0, 0.5 * (t0 + t1), true) - panel(t1, 0.5 * (t0 + t1), true);
    else if (r1) sum -= panel(t1, t0, true); /* from the square-root end t1 down to t0 */
    else sum += panel(t0, t1, r0);
  }
  return sum;
}

/* E_abs = sum_a sum_b c_a c_b I_ab over the mother (a = 0) and the daughters, each overlap of a
   distance and two lengths computed once; the reference int |grad W(x, h_xp)|^2 dx. */
template <class K>
PetscReal SplitError(const SPHKernel &k, const SPHRefinePattern &pat, PetscReal eps, PetscReal alpha, PetscReal ra, PetscBool hdaughter, const GaussRule &g)
{
  const PetscInt  dim = pat.dim, nc = pat.M + 1;
  const PetscReal hp = ra, hd = alpha * ra, hmix = 0.5 * (hp + hd);
  const PetscReal hx[2] = {hdaughter ? hmix : hp, hdaughter ? hd : hmix}; /* h_xp, h_xd */
  const Profile<K> prof[2] = {Profile<K>(k, hx[0]), Profile<K>(k, hx[1])};
  PetscReal        x[SPH_REFINE_MAX_DAUGHTERS + 1][3] = {{0, 0, 0}}, c[SPH_REFINE_MAX_DAUGHTERS + 1];
  struct Known {
    PetscReal a;
    int       which; /* 0: mother-mother, 1: mother-daughter, 2: daughter-daughter */
    PetscReal I;
  };
  Known     known[(SPH_REFINE_MAX_DAUGHTERS + 1) * (SPH_REFINE_MAX_DAUGHTERS + 2) / 2];
  int       nknown = 0;
  PetscReal sum    = 0;

  c[0] = 1;
  for (PetscInt d = 0; d < pat.M; d++) {
    for (PetscInt j = 0; j < dim; j++) x[d + 1][j] = eps * pat.offset[d][j];
    c[d + 1] = -pat.lambda[d];
  }
  for (PetscInt i = 0; i < nc; i++)
    for (PetscInt j = i; j < nc; j++) {
      PetscReal a2 = 0;
      for (PetscInt l = 0; l < dim; l++) a2 += (x[i][l] - x[j][l]) * (x[i][l] - x[j][l]);
      const PetscReal a     = std::sqrt(a2);
      const int       which = (i > 0) + (j > 0);
      PetscReal       I     = 0;
      int             m     = 0;
      for (; m < nknown; m++)
        if (known[m].which == which && std::fabs(known[m].a - a) <= 1e-14 * ra) break;
      if (m < nknown) I = known[m].I;
      else {
        I             = Overlap(dim, a, prof[i > 0], prof[j > 0], g);
        known[nknown++] = {a, which, I};
      }
      sum += (i == j ? 1 : 2) * c[i] * c[j] * I;
    }
  return sum / Radial(dim, prof[0], prof[0], g);
}

/* E relative to int |grad W(x, h_xp)|^2 dx, for either kernel. */
PetscReal SplitError(const SPHKernel &k, const SPHRefinePattern &pat, PetscReal eps, PetscReal alpha, PetscReal ra, PetscBool hdaughter, const GaussRule &g)
{
  if (k.type == SPH_KERNEL_CUBIC) return SplitError<gsph::CubicSpline>(k, pat, eps, alpha, ra, hdaughter, g);
  return SplitError<gsph::WendlandC2>(k, pat, eps, alpha, ra, hdaughter, g);
}

PetscErrorCode CheckKernelPattern(const char kernel[], const char pattern[], PetscInt dim, SPHKernel *k, const SPHRefinePattern **pat)
{
  PetscFunctionBegin;
  PetscCheck(dim == 2 || dim == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "refinement maps: dimension %" PetscInt_FMT " is not 2 or 3", dim);
  PetscCall(SPHKernelSetUp(kernel, dim, k));
  if (!pattern) PetscFunctionReturn(0);
  PetscCall(SPHRefinePatternGet(pattern, dim, pat));
  if (!*pat) {
    PetscInt           n;
    const char *const *names;
    char               list[256] = "";
    PetscCall(SPHRefinePatternGetNames(dim, &n, &names));
    for (PetscInt i = 0; i < n; i++) {
      PetscCall(PetscStrlcat(list, i ? ", " : "", sizeof(list)));
      PetscCall(PetscStrlcat(list, names[i], sizeof(list)));
    }
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "refinement pattern %s is not registered in %" PetscInt_FMT "D (%s)", pattern, dim, list);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode CheckNq(PetscInt *nq)
{
  PetscFunctionBegin;
  if (*nq == PETSC_DEFAULT || *nq == PETSC_DECIDE) *nq = SPH_REFINE_MAPS_NQ;
  PetscCheck(*nq >= 2 && *nq <= kMaxNq, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "refinement maps: %" PetscInt_FMT " quadrature points per panel is outside [2, %" PetscInt_FMT "]", *nq, kMaxNq);
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode SPHRefineKernelGradientOverlap(const char kernel[], PetscInt dim, PetscReal a, PetscReal h1, PetscReal h2, PetscInt nq, PetscReal *I)
{
  SPHKernel k;

  PetscFunctionBegin;
  PetscCall(CheckKernelPattern(kernel, NULL, dim, &k, NULL));
  PetscCall(CheckNq(&nq));
  PetscCheck(a >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineKernelGradientOverlap: distance %g is negative", (double)a);
  PetscCheck(h1 > 0 && h2 > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineKernelGradientOverlap: smoothing lengths %g and %g must be positive", (double)h1, (double)h2);
  const GaussRule g(nq);
  if (k.type == SPH_KERNEL_CUBIC) *I = Overlap(dim, a, Profile<gsph::CubicSpline>(k, h1), Profile<gsph::CubicSpline>(k, h2), g);
  else *I = Overlap(dim, a, Profile<gsph::WendlandC2>(k, h1), Profile<gsph::WendlandC2>(k, h2), g);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineKernelGradientError(const char kernel[], const char pattern[], PetscInt dim, PetscReal eps, PetscReal alpha, PetscReal ra, PetscBool hdaughter, PetscInt nq, PetscReal *E)
{
  SPHKernel               k;
  const SPHRefinePattern *pat = NULL;

  PetscFunctionBegin;
  PetscCall(CheckKernelPattern(kernel, pattern, dim, &k, &pat));
  PetscCall(CheckNq(&nq));
  PetscCheck(eps >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineKernelGradientError: eps %g is negative", (double)eps);
  PetscCheck(alpha > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineKernelGradientError: alpha %g is not positive", (double)alpha);
  PetscCheck(ra > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineKernelGradientError: r_a %g is not positive", (double)ra);
  *E = SplitError(k, *pat, eps, alpha, ra, hdaughter, GaussRule(nq));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineKernelInflection(const char kernel[], PetscReal *qstar)
{
  SPHKernel       k;
  const PetscReal delta = 1e-3;
  const PetscInt  nscan = 1000;

  PetscFunctionBegin;
  PetscCall(SPHKernelSetUp(kernel, 2, &k));
  /* W''(q) at h = 1: the centred difference of W' = q F at steps delta and 2 delta, Richardson-
     extrapolated (error delta^4 W^(6)): exact for the piecewise quadratic W' of the cubic spline
     and the quartic one of Wendland C2 but for round-off (~1e-13 in W'', so in q*) */
  auto dW  = [&](PetscReal q) { return q * SPHKernelF(&k, q, 1); };
  auto d2W = [&](PetscReal q) {
    const PetscReal d1 = (dW(q + delta) - dW(q - delta)) / (2 * delta), d2 = (dW(q + 2 * delta) - dW(q - 2 * delta)) / (4 * delta);
    return (4 * d1 - d2) / 3;
  };
  PetscReal lo = 0, hi = -1;
  for (PetscInt j = 1; j < nscan && hi < 0; j++) {
    const PetscReal q = j * k.kappa / nscan;
    if (d2W(q) < 0) lo = q;
    else if (lo > 0) hi = q;
  }
  PetscCheck(lo > 0 && hi > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "Kernel %s: W'' is not negative near r = 0 and positive beyond: no compression radius", kernel);
  for (int it = 0; it < 60; it++) {
    const PetscReal q = 0.5 * (lo + hi);
    if (d2W(q) < 0) lo = q;
    else hi = q;
  }
  *qstar = 0.5 * (lo + hi);
  PetscFunctionReturn(0);
}

namespace {
PetscErrorCode CheckStabilityArgs(PetscReal eps, PetscReal alpha, PetscReal ra, PetscReal ij)
{
  PetscFunctionBegin;
  PetscCheck(eps >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineStability: eps %g is negative", (double)eps);
  PetscCheck(alpha > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineStability: alpha %g is not positive", (double)alpha);
  PetscCheck(ra > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineStability: r_a %g is not positive", (double)ra);
  PetscCheck(ij > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineStability: neighbour distance ij %g is not positive", (double)ij);
  PetscFunctionReturn(0);
}

/* The three conditions of the comment at the top, with q* of the kernel. A pair within a relative
   1e-10 of r* = q* h (W'' = 0 to round-off and q*'s accuracy) is marginal and counts as stable, so
   that a point on a boundary, such as the apex (0.5, 0.75) of the cubic spline's stable region at
   r_a = 1, does not depend on the last bits of its coordinates. */
void Conditions(PetscReal qs, PetscReal eps, PetscReal alpha, PetscReal ra, PetscReal ij, PetscBool unstable[3])
{
  const PetscReal sep[3] = {eps, ij - eps, ij - 0.5 * eps};                      /* i0i1, i1j0, i1j */
  const PetscReal h[3]   = {alpha * ra, alpha * ra, 0.5 * (1 + alpha) * ra}; /* their pair lengths */
  for (int c = 0; c < 3; c++) unstable[c] = sep[c] < qs * h[c] * (1 - 1e-10) ? PETSC_TRUE : PETSC_FALSE;
}
} // namespace

PetscErrorCode SPHRefineStabilityKernel(const char kernel[], PetscReal eps, PetscReal alpha, PetscReal ra, PetscReal ij, PetscBool unstable[3])
{
  PetscReal qs;

  PetscFunctionBegin;
  PetscCall(CheckStabilityArgs(eps, alpha, ra, ij));
  PetscCall(SPHRefineKernelInflection(kernel, &qs));
  Conditions(qs, eps, alpha, ra, ij, unstable);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineStability(PetscReal eps, PetscReal alpha, PetscReal ra, PetscReal ij, PetscBool unstable[3])
{
  PetscFunctionBegin;
  PetscCall(CheckStabilityArgs(eps, alpha, ra, ij));
  Conditions(2.0 / 3.0, eps, alpha, ra, ij, unstable);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineMapSpecDefault(SPHRefineMapSpec *s)
{
  PetscFunctionBegin;
  PetscCall(PetscMemzero(s, sizeof(*s)));
  PetscCall(PetscStrncpy(s->kernel, "cubic", sizeof(s->kernel)));
  PetscCall(PetscStrncpy(s->pattern, "lattice", sizeof(s->pattern)));
  s->dim       = 2;
  s->ra        = 1.2;
  s->hdaughter = PETSC_FALSE;
  s->ij        = 1.0;
  s->eps[0]    = 0.2;
  s->eps[1]    = 0.8;
  s->alpha[0]  = 0.4;
  s->alpha[1]  = 0.8;
  s->n[0]      = 61;
  s->n[1]      = 41;
  s->nq        = SPH_REFINE_MAPS_NQ;
  PetscFunctionReturn(0);
}

PetscReal SPHRefineMapEps(const SPHRefineMap *m, PetscInt i)
{
  const PetscInt n = m->spec.n[0];
  return n > 1 ? ((n - 1 - i) * m->spec.eps[0] + i * m->spec.eps[1]) / (n - 1) : m->spec.eps[0];
}

PetscReal SPHRefineMapAlpha(const SPHRefineMap *m, PetscInt j)
{
  const PetscInt n = m->spec.n[1];
  return n > 1 ? ((n - 1 - j) * m->spec.alpha[0] + j * m->spec.alpha[1]) / (n - 1) : m->spec.alpha[0];
}

PetscErrorCode SPHRefineMapCompute(const SPHRefineMapSpec *s, SPHRefineMap *m)
{
  SPHKernel               k;
  const SPHRefinePattern *pat = NULL;
  PetscReal               qs;
  PetscInt                nq = s->nq;

  PetscFunctionBegin;
  PetscCall(CheckKernelPattern(s->kernel, s->pattern, s->dim, &k, &pat));
  PetscCall(CheckNq(&nq));
  for (int a = 0; a < 2; a++) {
    const PetscReal *r = a ? s->alpha : s->eps;
    PetscCheck(r[0] > 0 && r[0] < 1 && r[1] > 0 && r[1] < 1 && r[0] <= r[1], PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineMapCompute: the %s range [%g, %g] is not an interval inside (0, 1)", a ? "alpha" : "eps", (double)r[0], (double)r[1]);
    PetscCheck(s->n[a] >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineMapCompute: %" PetscInt_FMT " points along %s", s->n[a], a ? "alpha" : "eps");
  }
  PetscCheck(s->ra > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineMapCompute: r_a %g is not positive", (double)s->ra);
  PetscCheck(s->ij > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineMapCompute: neighbour distance ij %g is not positive", (double)s->ij);
  PetscCall(SPHRefineKernelInflection(s->kernel, &qs));
  PetscCall(PetscMemzero(m, sizeof(*m)));
  m->spec    = *s;
  m->spec.nq = nq;
  const PetscInt npt = s->n[0] * s->n[1];
  PetscCall(PetscMalloc2(npt, &m->E, 3 * npt, &m->unstable));
  m->imin = m->jmin = m->iall = m->jall = -1;
  const GaussRule g(nq);
  PetscReal       best = PETSC_MAX_REAL, bestall = PETSC_MAX_REAL;
  for (PetscInt j = 0; j < s->n[1]; j++)
    for (PetscInt i = 0; i < s->n[0]; i++) {
      const PetscReal eps = SPHRefineMapEps(m, i), alpha = SPHRefineMapAlpha(m, j);
      const PetscInt  p   = i + s->n[0] * j;
      PetscBool      *u   = m->unstable + 3 * p;
      Conditions(qs, eps, alpha, s->ra, s->ij, u);
      const PetscBool stable = (PetscBool)(!u[0] && !u[1] && !u[2]);
      m->E[p]                = (stable || !s->stableonly) ? SplitError(k, *pat, eps, alpha, s->ra, s->hdaughter, g) : std::numeric_limits<PetscReal>::quiet_NaN();
      if (m->E[p] < bestall) {
        bestall = m->E[p];
        m->iall = i;
        m->jall = j;
      }
      if (stable && m->E[p] < best) {
        best    = m->E[p];
        m->imin = i;
        m->jmin = j;
      }
    }
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefineMapDestroy(SPHRefineMap *m)
{
  PetscFunctionBegin;
  PetscCall(PetscFree2(m->E, m->unstable));
  PetscFunctionReturn(0);
}

/* GSPH's defaults: the constrained minimum of SPHRefineMapCompute for the lattice pattern,
   h(x) = h_p, the stability conditions at ij = SPH_REFINE_DEFAULT_IJ = 0.9 (stable under a 10%
   compression of the neighbours' spacing, not only at rest), the grid [0.2, 0.8] x [0.4, 0.8] at
   steps of 0.01, nq 12, computed with
     gsph-refine-maps -kernel K -dim D -ra R -hx parent -ij 0.9
   (tools/gsph-refine-maps writes every map; tests/unit/test_refine_maps.cpp recomputes each
   entry). The cubic spline's minimum is the apex of its stable region, eps = ij/2 and
   alpha = ij/(2 q* r_a) rounded down to the grid, where conditions 1 and 2 meet. At ij = 1 the
   apex (0.50, 0.62 at r_a = 1.2, E = 0.127) has the least error, but it clears conditions 1 and 2
   by 0.004 d_ref: in the bar collapse (doc/validation.md 12) 6.0% of its solid pairs ended inside
   2h/3 (uniform runs 1.4-2.1%), against 4.8% at (0.45, 0.56), which also matched the fine run's
   surface best. Wendland C2's smaller q* = 1/2 puts its apex higher; at r_a = 1.0 its minimum lies
   on the edge alpha = 0.8 of the searched range. */
static const struct {
  const char *kernel;
  PetscInt    dim;
  PetscReal   ra, eps, alpha, E;
} SPHRefineDefaults[] = {
  {"cubic",      2, 1.0, 0.45, 0.67, 5.652475e-02},
  {"cubic",      2, 1.2, 0.45, 0.56, 2.697190e-01},
  {"cubic",      2, 1.3, 0.45, 0.51, 4.382124e-01},
  {"cubic",      3, 1.0, 0.45, 0.67, 8.194409e-02},
  {"cubic",      3, 1.2, 0.45, 0.56, 4.203518e-01},
  {"cubic",      3, 1.3, 0.45, 0.51, 7.011208e-01},
  {"wendlandc2", 2, 1.0, 0.45, 0.80, 4.042485e-03},
  {"wendlandc2", 2, 1.2, 0.45, 0.75, 2.539941e-02},
  {"wendlandc2", 2, 1.3, 0.45, 0.69, 7.482588e-02},
  {"wendlandc2", 3, 1.0, 0.46, 0.80, 2.503181e-03},
  {"wendlandc2", 3, 1.2, 0.45, 0.75, 4.024118e-02},
  {"wendlandc2", 3, 1.3, 0.45, 0.69, 1.216163e-01},
};

PetscErrorCode SPHRefineDefaultParameters(const char kernel[], PetscInt dim, PetscReal ra, PetscReal *eps, PetscReal *alpha)
{
  PetscBool known = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCheck(dim == 2 || dim == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineDefaultParameters: dimension %" PetscInt_FMT " is not 2 or 3", dim);
  PetscCheck(ra > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefineDefaultParameters: r_a %g is not positive", (double)ra);
  *eps   = 0.5; /* plain grid refinement, for a kernel the table lacks */
  *alpha = 0.5;
  for (const auto &d : SPHRefineDefaults) {
    PetscBool same;
    PetscCall(PetscStrcmp(d.kernel, kernel, &same));
    if (!same || d.dim != dim) continue;
    known = PETSC_TRUE;
    if (PetscAbsReal(d.ra - ra) < 1e-12) {
      *eps   = d.eps;
      *alpha = d.alpha;
      PetscFunctionReturn(0);
    }
  }
  if (known) { /* another r_a: the map itself, at its stable points only */
    SPHRefineMapSpec s;
    SPHRefineMap     m;
    PetscCall(SPHRefineMapSpecDefault(&s));
    PetscCall(PetscStrncpy(s.kernel, kernel, sizeof(s.kernel)));
    s.dim        = dim;
    s.ra         = ra;
    s.stableonly = PETSC_TRUE;
    s.ij         = SPH_REFINE_DEFAULT_IJ;
    PetscCall(SPHRefineMapCompute(&s, &m));
    if (m.imin >= 0) {
      *eps   = SPHRefineMapEps(&m, m.imin);
      *alpha = SPHRefineMapAlpha(&m, m.jmin);
    } else PetscCall(PetscInfo(NULL, "No stable point in the refinement map of %s at r_a %g: (eps, alpha) = (0.5, 0.5)\n", kernel, (double)ra));
    PetscCall(SPHRefineMapDestroy(&m));
  } else PetscCall(PetscInfo(NULL, "No refinement defaults for kernel %s: (eps, alpha) = (0.5, 0.5)\n", kernel));
  PetscFunctionReturn(0);
}
