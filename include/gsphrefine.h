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

#endif
