/*
   Materials: a registry of set-up routines, each reading the options of one body (prefix
   "<body>_") into the plain SPHBodyParams struct the pair loops use.

   fluid: weakly compressible fluid (WCSPH, Monaghan 1994 J. Comput. Phys. 110:399) with the Tait
          equation of state p = B((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma.
*/
#include "../sph/sphimpl.h"
#include "material.h"

static PetscFunctionList SPHMaterialList       = NULL;
static PetscBool         SPHMaterialRegistered = PETSC_FALSE;

static PetscErrorCode SPHMaterialSetFromOptions_Fluid(SPH sph, SPHBody *b)
{
  char      opt[128];
  PetscReal rho0 = -1, c0 = -1, gamma = 7.0;
  PetscBool set;

  PetscFunctionBegin;
  PetscOptionsBegin(PetscObjectComm((PetscObject)sph), b->prefix, "Fluid material (WCSPH, Tait EOS)", "SPH");
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%s_density", b->name));
  PetscCall(PetscOptionsReal("-density", "Reference density rho0 [kg/m^3] (required)", "None", rho0, &rho0, &set));
  PetscCheck(set, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONG, "body %s: missing required option %s (reference density, kg/m^3)", b->name, opt);
  PetscCheck(rho0 > 0, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be > 0", b->name, opt, (double)rho0);
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%s_sound_speed", b->name));
  PetscCall(PetscOptionsReal("-sound_speed", "Reference sound speed c0 [m/s] (required; >= 10 sqrt(g H) for < 1% compression)", "None", c0, &c0, &set));
  PetscCheck(set, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONG, "body %s: missing required option %s (m/s)", b->name, opt);
  PetscCheck(c0 > 0, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be > 0", b->name, opt, (double)c0);
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%s_tait_gamma", b->name));
  PetscCall(PetscOptionsReal("-tait_gamma", "Tait exponent gamma [-]", "None", gamma, &gamma, NULL));
  PetscCheck(gamma >= 1, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be >= 1", b->name, opt, (double)gamma);
  PetscOptionsEnd();
  b->p.rho0  = rho0;
  b->p.c0    = c0;
  b->p.gamma = gamma;
  b->p.B     = rho0 * c0 * c0 / gamma;
  b->p.model = SPH_MODEL_FLUID;
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHMaterialFinalizePackage(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SPHMaterialList));
  SPHMaterialRegistered = PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHMaterialRegisterAll(void)
{
  PetscFunctionBegin;
  if (SPHMaterialRegistered) PetscFunctionReturn(0);
  SPHMaterialRegistered = PETSC_TRUE;
  PetscCall(PetscFunctionListAdd(&SPHMaterialList, "fluid", SPHMaterialSetFromOptions_Fluid));
  PetscCall(PetscFunctionListAdd(&SPHMaterialList, "elastic", SPHMaterialSetFromOptions_Elastic));
  PetscCall(PetscFunctionListAdd(&SPHMaterialList, "druckerprager", SPHMaterialSetFromOptions_DruckerPrager));
  PetscCall(PetscRegisterFinalize(SPHMaterialFinalizePackage));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMaterialRegister(const char name[], PetscErrorCode (*fn)(SPH, SPHBody *))
{
  PetscFunctionBegin;
  PetscCall(SPHMaterialRegisterAll());
  PetscCall(PetscFunctionListAdd(&SPHMaterialList, name, fn));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMaterialSetFromOptions_Private(SPH sph, SPHBody *b)
{
  PetscErrorCode (*fn)(SPH, SPHBody *) = NULL;

  PetscFunctionBegin;
  PetscCall(SPHMaterialRegisterAll());
  PetscCall(PetscFunctionListFind(SPHMaterialList, b->material, &fn));
  PetscCheck(fn, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_UNKNOWN_TYPE, "body %s: -%s_material %s is not a known material (fluid, elastic, druckerprager)", b->name, b->name, b->material);
  PetscCall((*fn)(sph, b));
  PetscFunctionReturn(0);
}
