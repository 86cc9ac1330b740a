/*
   gsph-material: one material point of any registered model driven along a strain or stress path,
   the stress-strain curve written as CSV (SPHMaterialDrive, include/gsphmaterial.h).

     gsph-material -mat_material mohrcoulomb -mat_density 2000 -mat_youngs_modulus 2e7
                   -mat_poisson_ratio 0.3 -mat_cohesion 10e3 -mat_friction_angle 30
                   -path_type triaxial_compression -path_confining_pressure 100e3 -path_strain 0.05
                   -path_steps 2000 -output curve.csv

   The material options are those of a body (-<body>_...) with the prefix -mat_; -dim 2 picks the
   plane-strain defaults of the models (the Drucker-Prager cone). Errors print one line and exit 1;
   an option that nothing reads (a misspelling) is one, named with the closest known option.
*/
#include <gsph.h>
#include "launch.h"
#include <gsphmaterial.h>

static const char help[] = "gsph-material: a material point along a strain or stress path, written as CSV.\n"
                           "Usage: gsph-material -mat_material NAME [-mat_... parameters] -path_type TYPE [-path_...] -output FILE\n\n";

static PetscErrorCode Run(void)
{
  SPHMaterialPath  path  = {SPH_PATH_TRIAXIAL_COMPRESSION, 100e3, 0.05, 1000, 1.0, PETSC_FALSE};
  SPHMaterialCurve curve = {0, 0, NULL, NULL};
  char             out[PETSC_MAX_PATH_LEN] = "material_point.csv";
  PetscInt         dim = 3;
  PetscBool        help_given, strict = PETSC_TRUE;

  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "gsph-material", "SPH");
  PetscCall(PetscOptionsInt("-dim", "Dimension of the case the material is for (2: plane-strain defaults, 3)", "SPHMaterialDrive", dim, &dim, NULL));
  PetscCall(PetscOptionsString("-output", "CSV file of the stress-strain curve", "SPHMaterialDrive", out, out, sizeof(out), NULL));
  PetscCall(PetscOptionsBool("-sph_options_strict", "Refuse options that nothing reads (misspelled names)", "SPHOptionsCheckUnused", strict, &strict, NULL));
  PetscOptionsEnd();
  PetscCheck(dim == 2 || dim == 3, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-dim %" PetscInt_FMT " must be 2 or 3", dim);
  PetscCall(SPHMaterialPathSetFromOptions(PETSC_COMM_WORLD, "path_", &path));
  PetscCall(PetscOptionsHasHelp(NULL, &help_given));
  if (help_given) PetscFunctionReturn(0);
  PetscCall(SPHMaterialDrive(PETSC_COMM_WORLD, "mat_", dim, &path, &curve));
  if (strict) {
    /* every option is read by now: one that was not is a mistake, refused before the curve is written */
    PetscErrorCode ierr = SPHOptionsCheckUnused(PETSC_COMM_WORLD);
    if (ierr) PetscCall(SPHMaterialCurveDestroy(&curve));
    PetscCall(ierr);
  }
  PetscCall(SPHMaterialCurveWriteCSV(&curve, out));
  {
    const PetscReal *last = curve.data + (size_t)(curve.nrow - 1) * curve.ncol;
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "gsph-material: %s, %" PetscInt_FMT " increments: final p %g Pa, q %g Pa; curve in %s\n", SPHMaterialPathTypes[path.type], curve.nrow - 1, (double)last[13], (double)last[14], out));
  }
  PetscCall(SPHMaterialCurveDestroy(&curve));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  GSPHMPIDefaults();
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  ierr = PetscPushErrorHandler(SPHErrorHandlerOneLine, NULL);
  if (!ierr) ierr = Run();
  PetscPopErrorHandler();
  PetscErrorCode fierr = PetscFinalize();
  return (ierr || fierr) ? 1 : 0;
}
