/*
   SPH smoothing kernels. A kernel is a replaceable type chosen by -sph_kernel_type; SPHKernelSetUp
   fills a plain parameter struct and the pair loops are templates over the kernel's inline
   functions (no virtual call per pair).

   Every kernel here has compact support of radius 2h. For each the struct gives
     W(r, h)            the kernel value,
     F(r, h)            (dW/dr)/r, so that grad_i W(x_i - x_j) = F * (x_i - x_j), finite at r = 0.

   Cubic spline: Monaghan & Lattanzio (1985), Monaghan (1992) ARAA 30:543, eq. (2.6).
   Wendland C2:  Wendland (1995) Adv. Comput. Math. 4:389; the 2h-support scaling of
                 Dehnen & Aly (2012) MNRAS 425:1068, table 1.
*/
#ifndef GSPH_KERNEL_H
#define GSPH_KERNEL_H

#include <petscsys.h>

typedef enum { SPH_KERNEL_CUBIC = 0, SPH_KERNEL_WENDLANDC2 = 1 } SPHKernelType;

typedef struct {
  SPHKernelType type;
  PetscInt      dim;
  PetscReal     sigma;  /* dimensional normalisation: W = sigma / h^dim * f(q) */
  PetscReal     kappa;  /* support radius / h */
} SPHKernel;

/* Registry: names "cubic" and "wendlandc2"; SPHKernelRegister adds a set-up routine for a new type. */
PETSC_EXTERN PetscErrorCode SPHKernelRegister(const char[], PetscErrorCode (*)(SPHKernel *));
PETSC_EXTERN PetscErrorCode SPHKernelSetUp(const char[], PetscInt, SPHKernel *);
PETSC_EXTERN PetscErrorCode SPHKernelGetTypes(PetscInt *, const char ***);
PETSC_EXTERN PetscErrorCode SPHKernelFinalizePackage(void);

/* Non-inlined reference evaluation, for tests and setup-time use. */
PETSC_EXTERN PetscReal SPHKernelW(const SPHKernel *, PetscReal, PetscReal);
PETSC_EXTERN PetscReal SPHKernelF(const SPHKernel *, PetscReal, PetscReal);

#if defined(__cplusplus)
namespace gsph {

static inline PetscReal ipow(PetscReal x, PetscInt d) { return d == 2 ? x * x : (d == 3 ? x * x * x : x); }

/* Cubic B-spline M4, support 2h. sigma = 2/3, 10/(7 pi), 1/pi for d = 1, 2, 3.
   Each kernel splits W and F into a scale that depends on h alone (WScale, FScale) and the shape, a
   function of q = r/h (WShape, FShape): a pair loop whose particles mostly share one h computes the
   scale and 1/h once per particle instead of once per pair (two divisions less per pair).
   D: the dimension where the caller knows it at compile time (0: dim). */
struct CubicSpline {
  PetscReal sigma;
  PetscInt  dim;
  static constexpr PetscReal kappa = 2.0;
  template <int D = 0>
  inline PetscReal WScale(PetscReal h) const { return sigma / ipow(h, D ? D : dim); }
  template <int D = 0>
  inline PetscReal FScale(PetscReal h) const { return sigma / (ipow(h, D ? D : dim) * h * h); }
  static inline PetscReal WShape(PetscReal q, PetscReal s) {
    if (q < 1.0) return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) { const PetscReal t = 2.0 - q; return s * 0.25 * t * t * t; }
    return 0.0;
  }
  static inline PetscReal FShape(PetscReal q, PetscReal s) {
    /* both branches computed and selected: in a pair loop q < 1 is a coin toss for the branch predictor */
    const PetscReal t = 2.0 - q, in = s * (-3.0 + 2.25 * q), out = -s * 0.75 * t * t / q;
    return q < 1.0 ? in : (q < 2.0 ? out : 0.0);
  }
  template <int D = 0>
  inline PetscReal W(PetscReal r, PetscReal h) const { return WShape(r / h, WScale<D>(h)); }
  template <int D = 0>
  inline PetscReal F(PetscReal r, PetscReal h) const { return FShape(r / h, FScale<D>(h)); }
};

/* Wendland C2, support 2h: W = sigma/h^d (1 - q/2)^4 (2q + 1); sigma = 7/(4 pi) (2D), 21/(16 pi) (3D). */
struct WendlandC2 {
  PetscReal sigma;
  PetscInt  dim;
  static constexpr PetscReal kappa = 2.0;
  template <int D = 0>
  inline PetscReal WScale(PetscReal h) const { return sigma / ipow(h, D ? D : dim); }
  template <int D = 0>
  inline PetscReal FScale(PetscReal h) const { return -5.0 * sigma / (ipow(h, D ? D : dim) * h * h); }
  static inline PetscReal WShape(PetscReal q, PetscReal s) {
    if (q >= 2.0) return 0.0;
    const PetscReal t = 1.0 - 0.5 * q, t2 = t * t;
    return s * t2 * t2 * (2.0 * q + 1.0);
  }
  static inline PetscReal FShape(PetscReal q, PetscReal s) {
    if (q >= 2.0) return 0.0;
    const PetscReal t = 1.0 - 0.5 * q;
    return s * t * t * t;
  }
  template <int D = 0>
  inline PetscReal W(PetscReal r, PetscReal h) const { return WShape(r / h, WScale<D>(h)); }
  template <int D = 0>
  inline PetscReal F(PetscReal r, PetscReal h) const { return FShape(r / h, FScale<D>(h)); }
};

} // namespace gsph
#endif

#endif
