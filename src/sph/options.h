/*
   GSPH's option readers. Every source of the library includes this (through sphimpl.h), and it
   replaces PETSc's option macros PetscOptionsReal, Int, Bool, String, EList, RealArray and
   StringArray (inside PetscOptionsBegin/End blocks) by checked versions with the same arguments:

   - a value that does not parse ("abc" for a number, "1.5" for an integer, "maybe" for a logical)
     is an error that names the option and the value (PETSc's own message names neither);
   - a real that is not finite (inf, nan, 1e400) is an error: no GSPH option takes one;
   - an array with more values than the option takes is an error (PETSc drops the extra values
     silently: a 3-component velocity in 2D);
   - an EList value outside its list is an error listing the choices, without PETSc 3.18's
     PetscOptionsGetEList, whose message buffer overflows the heap by a byte for lists whose
     longest name is not the first (-<wall>_wall_slip noslip,freeslip; -sph_kernel_type);
   - every option name read is recorded (prefix included), so that an unknown option can be
     answered with the closest known one (SPHOptionsCheckUnused, src/sph/options.cpp).

   Help output (-help) is PETSc's own: the checked versions call PETSc's readers for it.
*/
#ifndef GSPH_OPTIONS_H
#define GSPH_OPTIONS_H

#include <petscsys.h>

PETSC_INTERN PetscErrorCode SPHOptionsReal_Private(PetscOptionItems *, const char[], const char[], const char[], PetscReal, PetscReal *, PetscBool *);
PETSC_INTERN PetscErrorCode SPHOptionsInt_Private(PetscOptionItems *, const char[], const char[], const char[], PetscInt, PetscInt *, PetscBool *, PetscInt, PetscInt);
PETSC_INTERN PetscErrorCode SPHOptionsBool_Private(PetscOptionItems *, const char[], const char[], const char[], PetscBool, PetscBool *, PetscBool *);
PETSC_INTERN PetscErrorCode SPHOptionsString_Private(PetscOptionItems *, const char[], const char[], const char[], const char[], char *, size_t, PetscBool *);
PETSC_INTERN PetscErrorCode SPHOptionsEList_Private(PetscOptionItems *, const char[], const char[], const char[], const char *const *, PetscInt, const char[], PetscInt *, PetscBool *);
PETSC_INTERN PetscErrorCode SPHOptionsRealArray_Private(PetscOptionItems *, const char[], const char[], const char[], PetscReal[], PetscInt *, PetscBool *);
PETSC_INTERN PetscErrorCode SPHOptionsStringArray_Private(PetscOptionItems *, const char[], const char[], const char[], char *[], PetscInt *, PetscBool *);

/* Record an option name GSPH reads outside a PetscOptionsBegin block ("-sph_view"). */
PETSC_INTERN void SPHOptionsKnown_Private(const char[], const char[]);

#undef PetscOptionsReal
#undef PetscOptionsInt
#undef PetscOptionsBoundedInt
#undef PetscOptionsRangeInt
#undef PetscOptionsBool
#undef PetscOptionsString
#undef PetscOptionsEList
#undef PetscOptionsRealArray
#undef PetscOptionsStringArray
#define PetscOptionsReal(a, b, c, d, e, f)           SPHOptionsReal_Private(PetscOptionsObject, a, b, c, d, e, f)
#define PetscOptionsInt(a, b, c, d, e, f)            SPHOptionsInt_Private(PetscOptionsObject, a, b, c, d, e, f, PETSC_MIN_INT, PETSC_MAX_INT)
#define PetscOptionsBoundedInt(a, b, c, d, e, f, g)  SPHOptionsInt_Private(PetscOptionsObject, a, b, c, d, e, f, g, PETSC_MAX_INT)
#define PetscOptionsRangeInt(a, b, c, d, e, f, g, h) SPHOptionsInt_Private(PetscOptionsObject, a, b, c, d, e, f, g, h)
#define PetscOptionsBool(a, b, c, d, e, f)           SPHOptionsBool_Private(PetscOptionsObject, a, b, c, d, e, f)
#define PetscOptionsString(a, b, c, d, e, f, g)      SPHOptionsString_Private(PetscOptionsObject, a, b, c, d, e, f, g)
#define PetscOptionsEList(a, b, c, d, e, f, g, h)    SPHOptionsEList_Private(PetscOptionsObject, a, b, c, d, e, f, g, h)
#define PetscOptionsRealArray(a, b, c, d, e, f)      SPHOptionsRealArray_Private(PetscOptionsObject, a, b, c, d, e, f)
#define PetscOptionsStringArray(a, b, c, d, e, f)    SPHOptionsStringArray_Private(PetscOptionsObject, a, b, c, d, e, f)

#endif
