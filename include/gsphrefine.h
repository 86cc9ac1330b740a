/*
   Dynamic refinement by particle splitting (Reyes Lopez, Roose & Recarey Morfa 2013, Comput. Mech.
   51:731; REFERENCES.md section 8): a particle p of spacing d_ref and smoothing length h_p is
   replaced by M daughters d centred on it,
       x_d = x_p + eps d_ref o_d,   h_d = alpha h_p,   m_d = lambda_d m_p,   v_d = v_p,
   with the pattern's offsets o_d (neighbouring daughters of the lattice pattern are eps d_ref apart)
   and mass fractions lambda_d (sum 1); the daughters' density, stress, strain and history come from
   the Shepard-normalised SPH interpolation of the mother's neighbourhood at x_d.

   Patterns are a registry keyed by (name, dimension): "lattice" (2D: 4 daughters on a square, 3D: 8
   on a cube; the seed's pattern, (eps, alpha) = (0.5, 0.5) is plain grid refinement), "hexagonal"
   (2D: a centre daughter and 6 on a hexagon of radius eps d_ref) and "lattice_centre" (3D: the cube
   and a centre daughter). SPHRefinePatternRegister adds one.
*/
#ifndef GSPH_REFINE_H
#define GSPH_REFINE_H

#include <petscsys.h>

#define SPH_REFINE_MAX_DAUGHTERS 32

typedef struct {
  char      name[32];
  PetscInt  dim;                                /* 2 or 3 */
  PetscInt  M;                                  /* number of daughters */
  PetscReal offset[SPH_REFINE_MAX_DAUGHTERS][3]; /* o_d: x_d = x_p + eps d_ref o_d */
  PetscReal lambda[SPH_REFINE_MAX_DAUGHTERS];    /* mass fractions, sum 1 */
} SPHRefinePattern;

/* SPHRefinePatternRegister(&pattern): copies it (a name already registered for its dimension is
   replaced). SPHRefinePatternGet(name, dim, &pattern): NULL (and no error) if unknown.
   SPHRefinePatternGetNames(dim, &n, &names): the registered names of a dimension (static storage). */
PETSC_EXTERN PetscErrorCode SPHRefinePatternRegister(const SPHRefinePattern *);
PETSC_EXTERN PetscErrorCode SPHRefinePatternGet(const char[], PetscInt, const SPHRefinePattern **);
PETSC_EXTERN PetscErrorCode SPHRefinePatternGetNames(PetscInt, PetscInt *, const char *const **);

/* The spacing of a daughter: d_ref M^(-1/dim) (the volume a daughter stands for), d_ref/2 for the
   lattice pattern. */
PETSC_EXTERN PetscReal SPHRefinePatternDaughterSpacing(const SPHRefinePattern *, PetscReal);

/* ---- Error and stability maps of a split (src/refine/maps.cpp; the seed's slides 15-19) ----

   Kernel-gradient error. Lengths in d_ref (= 1): the mother at x_p = 0 with h_p = r_a, the
   daughters at x_d = eps o_d with h_d = alpha r_a. GSPH's pair loops take the pair's smoothing
   length (h_i + h_j)/2, so a field point x carries a length h(x) of its own:
     h(x) = h_p (hdaughter false, the field point an unrefined particle):
                h_xp = h_p,             h_xd = (h_p + h_d)/2;
     h(x) = alpha h_p (hdaughter true, a refined field point):
                h_xp = (h_p + h_d)/2,   h_xd = h_d.
   SPHRefineKernelGradientError(kernel, pattern, dim, eps, alpha, r_a, hdaughter, nq, &E):
       E = int |grad W(x - x_p, h_xp) - sum_d lambda_d grad W(x - x_d, h_xd)|^2 dx
           / int |grad W(x - x_p, h_xp)|^2 dx,
   dimensionless (the seed's E^grad W relative to the mother's own gradient energy), over the plane
   (dim 2) or space (dim 3). It is the sum of two-centre overlaps
   SPHRefineKernelGradientOverlap(kernel, dim, a, h1, h2, nq, &I) = int grad W(x, h1) . grad W(x - a e, h2) dx,
   each integrated in elliptic coordinates on panels cut at every piece edge of the two kernels,
   with nq Gauss-Legendre points per panel (PETSC_DEFAULT: SPH_REFINE_MAPS_NQ = 12). At the default
   E is converged to 11 digits: nq = 12, 24 and 48 agree to a relative 4e-12 over every map (2D;
   nq = 8: 4e-9), and in 3D, where the integrand is a polynomial on each panel, every nq >= 6 is
   exact to that round-off. Cost ~0.4 ms a point in 2D, ~0.03 ms in 3D (lattice patterns).
   eps >= 0, alpha > 0, r_a > 0.

   Stability (Swegle et al. 1995): W'' < 0 makes compression unstable, and W'' < 0 for r < q* h.
   SPHRefineKernelInflection(kernel, &q*): q* = 2/3 for the cubic spline, 1/2 for Wendland C2
   (W'' proportional to (1 - q/2)^2 (2q - 1)), found numerically for any registered kernel (to
   ~1e-13). SPHRefineStabilityKernel(kernel, eps, alpha, r_a, ij, unstable): unstable[k] is true
   where condition k + 1 holds, the separations taken along the lattice line (slide 18) and each
   pair's length the mean of the two (a separation within a relative 1e-10 of the limit is
   marginal, W'' = 0, and counts as stable):
     (1) two daughters of one mother, eps apart, closer than q* h_d:      eps < q* alpha r_a
     (2) the facing daughters of two refined mothers ij apart (ij - eps):  ij - eps < q* alpha r_a
     (3) a daughter and an unrefined neighbour (ij - eps/2), length (h_p + h_d)/2:
                                                                  ij - eps/2 < q* (1 + alpha) r_a/2
   SPHRefineStability is the cubic spline's (the seed's): 0 < (2/3) alpha r_a - eps,
   ij < (2/3) alpha r_a + eps, ij < (1 + alpha) r_a/3 + eps/2.

   Maps. SPHRefineMapCompute(spec, &map) evaluates E and the three conditions on the grid
   spec.n[0] x spec.n[1] over spec.eps x spec.alpha (ranges inside (0, 1); SPHRefineMapSpecDefault:
   cubic, lattice, 2D, r_a 1.2, h(x) = h_p, ij 1, [0.2, 0.8] x [0.4, 0.8] at steps of 0.01) and
   finds the constrained minimum (the least E where no condition holds; imin = jmin = -1 where every
   point is unstable) and the unconstrained one; with spec.stableonly E is computed at the stable
   points only (NaN elsewhere), for the minimum alone. SPHRefineMapEps/Alpha give the grid's
   values, SPHRefineMapDestroy frees the arrays. gsph-refine-maps writes a map as CSV.

   Defaults. SPHRefineDefaultParameters(kernel, dim, r_a, &eps, &alpha): GSPH's (eps, alpha), the
   constrained minimum of the lattice pattern's map with h(x) = h_p and ij = SPH_REFINE_DEFAULT_IJ
   (0.9: stable under a 10% compression of the spacing) at steps of 0.01,
   from a table (src/refine/maps.cpp) for the built-in kernels at r_a = 1.0, 1.2 and 1.3, computed
   from the map for another r_a (~0.3 s in 2D), and (0.5, 0.5) for a kernel the table lacks or a
   map with no stable point. */
#define SPH_REFINE_MAPS_NQ 12
#define SPH_REFINE_DEFAULT_IJ 0.9

typedef struct {
  char      kernel[32], pattern[32];
  PetscInt  dim;
  PetscReal ra;                 /* h_p / d_ref */
  PetscBool hdaughter;          /* h(x) = alpha h_p; else h_p */
  PetscReal ij;                 /* the neighbours' distance / d_ref in the stability conditions */
  PetscReal eps[2], alpha[2];   /* the ranges of the grid */
  PetscInt  n[2];               /* grid points along eps and alpha */
  PetscInt  nq;                 /* Gauss-Legendre points per panel */
  PetscBool stableonly;         /* E only at the stable points (NaN elsewhere): the minimum only */
} SPHRefineMapSpec;

typedef struct {
  SPHRefineMapSpec spec;
  PetscReal       *E;           /* E[i + n[0] j] at (SPHRefineMapEps(i), SPHRefineMapAlpha(j)) */
  PetscBool       *unstable;    /* unstable[3 (i + n[0] j) + k]: condition k + 1 holds */
  PetscInt         imin, jmin;  /* the constrained minimum; -1 if no point is stable */
  PetscInt         iall, jall;  /* the unconstrained minimum */
} SPHRefineMap;

PETSC_EXTERN PetscErrorCode SPHRefineKernelGradientOverlap(const char[], PetscInt, PetscReal, PetscReal, PetscReal, PetscInt, PetscReal *);
PETSC_EXTERN PetscErrorCode SPHRefineKernelGradientError(const char[], const char[], PetscInt, PetscReal, PetscReal, PetscReal, PetscBool, PetscInt, PetscReal *);
PETSC_EXTERN PetscErrorCode SPHRefineKernelInflection(const char[], PetscReal *);
PETSC_EXTERN PetscErrorCode SPHRefineStabilityKernel(const char[], PetscReal, PetscReal, PetscReal, PetscReal, PetscBool[3]);
PETSC_EXTERN PetscErrorCode SPHRefineStability(PetscReal, PetscReal, PetscReal, PetscReal, PetscBool[3]);
PETSC_EXTERN PetscErrorCode SPHRefineMapSpecDefault(SPHRefineMapSpec *);
PETSC_EXTERN PetscErrorCode SPHRefineMapCompute(const SPHRefineMapSpec *, SPHRefineMap *);
PETSC_EXTERN PetscErrorCode SPHRefineMapDestroy(SPHRefineMap *);
PETSC_EXTERN PetscReal      SPHRefineMapEps(const SPHRefineMap *, PetscInt);
PETSC_EXTERN PetscReal      SPHRefineMapAlpha(const SPHRefineMap *, PetscInt);
PETSC_EXTERN PetscErrorCode SPHRefineDefaultParameters(const char[], PetscInt, PetscReal, PetscReal *, PetscReal *);

#endif
