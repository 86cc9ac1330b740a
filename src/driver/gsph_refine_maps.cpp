/*
   gsph-refine-maps: the error and stability maps of a split (SPHRefineMapCompute,
   include/gsphrefine.h) over a grid of (eps, alpha), written as CSV with the constrained minimum
   printed.

     gsph-refine-maps -kernel cubic -pattern lattice -dim 2 -ra 1.2 -hx parent -ij 1.0
                      -eps_range 0.2,0.8 -alpha_range 0.4,0.8 -n 61,41 -o map.csv

   Columns: eps, alpha, E (relative to the mother's int |grad W|^2 dx), log10E, unstable1..3
   (1 where the seed's stability condition holds at ij; SPHRefineStabilityKernel). -hx parent is
   h(x) = h_p, daughter h(x) = alpha h_p. tools/gsph-refine-maps draws the maps. Errors print one
   line naming the option and exit 1; an option that nothing reads is one.
*/
#include <gsph.h>
#include "launch.h"
#include <gsphkernel.h>
#include <gsphrefine.h>
#include <petsctime.h>

static const char help[] = "gsph-refine-maps: the kernel-gradient error and stability maps of a particle split, as CSV.\n"
                           "Usage: gsph-refine-maps [-kernel cubic] [-pattern lattice] [-dim 2] [-ra 1.2] [-hx parent|daughter] [-ij 1]\n"
                           "       [-eps_range 0.2,0.8] [-alpha_range 0.4,0.8] [-n 61,41] [-nq 12] [-o refine_map.csv]\n\n";

static PetscErrorCode CheckRange(const char opt[], const PetscReal r[2], PetscInt nr, PetscBool set)
{
  PetscFunctionBegin;
  PetscCheck(!set || nr == 2, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s needs two values, lower,upper (%" PetscInt_FMT " given)", opt, nr);
  for (int k = 0; k < 2; k++) PetscCheck(r[k] > 0 && r[k] < 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "%s %g is outside (0, 1)", opt, (double)r[k]);
  PetscCheck(r[0] <= r[1], PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "%s %g,%g: the lower end is above the upper", opt, (double)r[0], (double)r[1]);
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(void)
{
  static const char *const hxs[] = {"parent", "daughter"};
  SPHRefineMapSpec         s;
  SPHRefineMap             m;
  char                     out[PETSC_MAX_PATH_LEN] = "refine_map.csv";
  PetscInt                 hx = -1, ne = 2, na = 2, nn = 2, nkernel;
  char                     hxname[32] = "parent";
  const char             **kernels;
  const SPHRefinePattern  *pat;
  PetscBool                help_given, strict = PETSC_TRUE, known = PETSC_FALSE, eset, aset, nset;
  PetscLogDouble           t0, t1;
  FILE                    *fp;

  PetscFunctionBeginUser;
  PetscCall(SPHRefineMapSpecDefault(&s));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "gsph-refine-maps", "SPH");
  PetscCall(PetscOptionsString("-kernel", "Smoothing kernel (cubic, wendlandc2)", "SPHRefineMapCompute", s.kernel, s.kernel, sizeof(s.kernel), NULL));
  PetscCall(PetscOptionsString("-pattern", "Refinement pattern (SPHRefinePatternGetNames)", "SPHRefineMapCompute", s.pattern, s.pattern, sizeof(s.pattern), NULL));
  PetscCall(PetscOptionsInt("-dim", "Dimension, 2 or 3", "SPHRefineMapCompute", s.dim, &s.dim, NULL));
  PetscCall(PetscOptionsReal("-ra", "Mother's smoothing length over spacing h_p/d_ref [-]", "SPHRefineMapCompute", s.ra, &s.ra, NULL));
  /* a string, not PetscOptionsEList: PETSc 3.18's PetscOptionsGetEList overflows its message buffer
     by a byte for lists whose longest name is not the first (src/sph/options.h) */
  PetscCall(PetscOptionsString("-hx", "Smoothing length of the field point: parent h(x) = h_p, daughter h(x) = alpha h_p", "SPHRefineMapCompute", hxname, hxname, sizeof(hxname), NULL));
  PetscCall(PetscOptionsReal("-ij", "Distance of the neighbour mothers over d_ref in the stability conditions [-]", "SPHRefineStabilityKernel", s.ij, &s.ij, NULL));
  PetscCall(PetscOptionsRealArray("-eps_range", "Range of the separation eps, lower,upper inside (0, 1) [-]", "SPHRefineMapCompute", s.eps, &ne, &eset));
  PetscCall(PetscOptionsRealArray("-alpha_range", "Range of the smoothing ratio alpha, lower,upper inside (0, 1) [-]", "SPHRefineMapCompute", s.alpha, &na, &aset));
  PetscCall(PetscOptionsIntArray("-n", "Grid points along eps and alpha", "SPHRefineMapCompute", s.n, &nn, &nset));
  PetscCall(PetscOptionsInt("-nq", "Gauss-Legendre points per quadrature panel", "SPHRefineKernelGradientError", s.nq, &s.nq, NULL));
  PetscCall(PetscOptionsString("-o", "CSV file of the map", "SPHRefineMapCompute", out, out, sizeof(out), NULL));
  PetscCall(PetscOptionsBool("-sph_options_strict", "Refuse options that nothing reads (misspelled names)", "SPHOptionsCheckUnused", strict, &strict, NULL));
  PetscOptionsEnd();
  PetscCall(PetscOptionsHasHelp(NULL, &help_given));
  if (help_given) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < 2; k++) {
    PetscBool same;
    PetscCall(PetscStrcmp(hxname, hxs[k], &same));
    if (same) hx = k;
  }
  PetscCheck(hx >= 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_UNKNOWN_TYPE, "-hx %s is not one of parent, daughter", hxname);
  s.hdaughter = hx ? PETSC_TRUE : PETSC_FALSE;

  PetscCall(SPHKernelGetTypes(&nkernel, &kernels));
  for (PetscInt k = 0; k < nkernel && !known; k++) PetscCall(PetscStrcmp(kernels[k], s.kernel, &known));
  PetscCheck(known, PETSC_COMM_WORLD, PETSC_ERR_ARG_UNKNOWN_TYPE, "-kernel %s is not a known kernel (cubic, wendlandc2)", s.kernel);
  PetscCheck(s.dim == 2 || s.dim == 3, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-dim %" PetscInt_FMT " must be 2 or 3", s.dim);
  PetscCall(SPHRefinePatternGet(s.pattern, s.dim, &pat));
  PetscCheck(pat, PETSC_COMM_WORLD, PETSC_ERR_ARG_UNKNOWN_TYPE, "-pattern %s is not a refinement pattern in %" PetscInt_FMT "D", s.pattern, s.dim);
  PetscCheck(s.ra > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-ra %g is not positive", (double)s.ra);
  PetscCheck(s.ij > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-ij %g is not positive", (double)s.ij);
  PetscCall(CheckRange("-eps_range", s.eps, ne, eset));
  PetscCall(CheckRange("-alpha_range", s.alpha, na, aset));
  PetscCheck(!nset || nn == 2, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "-n needs two counts, points along eps,alpha (%" PetscInt_FMT " given)", nn);
  PetscCheck(s.n[0] >= 1 && s.n[1] >= 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-n %" PetscInt_FMT ",%" PetscInt_FMT ": the counts must be positive", s.n[0], s.n[1]);
  PetscCheck(s.nq >= 2 && s.nq <= 64, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-nq %" PetscInt_FMT " is outside [2, 64]", s.nq);
  if (strict) { /* this tool's names are the known ones a misspelling is matched against */
    for (const char *o : {"-kernel", "-pattern", "-dim", "-ra", "-hx", "-ij", "-eps_range", "-alpha_range", "-n", "-nq", "-o"}) PetscCall(SPHOptionsRegister(o));
    PetscCall(SPHOptionsCheckUnused(PETSC_COMM_WORLD));
  }

  PetscCall(PetscTime(&t0));
  PetscCall(SPHRefineMapCompute(&s, &m));
  PetscCall(PetscTime(&t1));
  PetscCall(PetscFOpen(PETSC_COMM_WORLD, out, "w", &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "eps,alpha,E,log10E,unstable1,unstable2,unstable3\n"));
  for (PetscInt j = 0; j < s.n[1]; j++)
    for (PetscInt i = 0; i < s.n[0]; i++) {
      const PetscInt   p = i + s.n[0] * j;
      const PetscBool *u = m.unstable + 3 * p;
      PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "%.6g,%.6g,%.17g,%.6f,%d,%d,%d\n", (double)SPHRefineMapEps(&m, i), (double)SPHRefineMapAlpha(&m, j), (double)m.E[p], (double)PetscLog10Real(m.E[p]), (int)u[0], (int)u[1], (int)u[2]));
    }
  PetscCall(PetscFClose(PETSC_COMM_WORLD, fp));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "gsph-refine-maps: %s, %s %" PetscInt_FMT "D, r_a %g, h(x) = %s, ij %g: ", s.kernel, s.pattern, s.dim, (double)s.ra, hx ? "alpha h_p" : "h_p", (double)s.ij));
  if (m.imin >= 0) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "constrained minimum E = %.6e at (eps, alpha) = (%.4g, %.4g); ", (double)m.E[m.imin + s.n[0] * m.jmin], (double)SPHRefineMapEps(&m, m.imin), (double)SPHRefineMapAlpha(&m, m.jmin)));
  else PetscCall(PetscPrintf(PETSC_COMM_WORLD, "no stable point; "));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "unconstrained E = %.6e at (%.4g, %.4g); %" PetscInt_FMT " points in %.3g s; CSV in %s\n", (double)m.E[m.iall + s.n[0] * m.jall], (double)SPHRefineMapEps(&m, m.iall), (double)SPHRefineMapAlpha(&m, m.jall), s.n[0] * s.n[1], t1 - t0, out));
  PetscCall(SPHRefineMapDestroy(&m));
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
