/*
   The factor of safety by strength reduction (-sph_fos, SPHSolveFactorOfSafety): the factor F by
   which the soils' strength must be divided (c/F, tan(phi)/F, tan(psi)/F, each model's Reduce,
   src/material/models.h) for the case to fail, after Zienkiewicz, Humpheson & Lewis (1975) and
   Griffiths & Lane (1999, Geotechnique 49:387), as Bui, Fukagawa, Sako & Wells (2011, Geotechnique
   61:565) do with SPH.

   Each trial F is a run of its own from the case's initial state to -sph_end_time, brought towards
   equilibrium by the damping of the case (-sph_kinetic_damping or -sph_damping_coefficient), with
   no output. The failure criterion is the non-converging displacement of a control point (the
   moving particle nearest -sph_fos_control_point): the trial fails when the point still moves at
   the end, its displacement over the last fifth of the run exceeding -sph_fos_creep (default a
   twentieth of the finest solid spacing), or when it has moved more than -sph_fos_displacement in
   all (default 5 spacings). Damped to equilibrium, a stable case's displacement converges to its
   elastic and contained-plastic value within a fraction of the run and then stays (the vertical cut
   at N = 3.5: 3.5 mm from t = 0.5 s to 2.5 s); a mechanism that has formed moves on through every
   kinetic-damping reset (at N = 4.0: 19, 25, 29, 32, 37 mm at t = 0.5, 1, 1.5, 2, 2.5 s). F is bracketed by
   -sph_fos_bracket lo,hi (lo must stand, hi fail; each end is moved out by a factor 2 up to three
   times if it does not), then bisected until the bracket is narrower than -sph_fos_tolerance times
   its lower end; the factor of safety is the bracket's midpoint, known to +- half its width.
   Finally the case runs at the upper end of the bracket with its own output and summary, so the
   output shows the failure mechanism of the strength just below the critical one.
*/
#include "sphimpl.h"
#include <cmath>

static const char *const SPHFosCriteria[] = {"displacement", "SPHFosCriterion", "SPH_FOS_", NULL};

/* One trial: the case's options, its strength reduced by F, run to the end time without output. */
static PetscErrorCode Trial(SPH sph, PetscReal F, PetscBool *failed, PetscReal *disp)
{
  SPH              t;
  PetscInt         n;
  const PetscReal *h;
  PetscInt64       id;
  PetscReal        x0[3];

  PetscFunctionBegin;
  PetscCall(SPHCreate(PetscObjectComm((PetscObject)sph), &t));
  PetscCall(PetscObjectSetOptionsPrefix((PetscObject)t, ((PetscObject)sph)->prefix));
  PetscCall(SPHSetFromOptions(t));
  t->output_interval     = 0;
  t->checkpoint_interval = 0;
  t->monitor_interval    = 0;
  t->summary_file[0]     = 0;
  t->restart_file[0]     = 0;
  t->probe_set           = PETSC_TRUE;
  for (PetscInt d = 0; d < 3; d++) t->probe_point[d] = sph->fos_point[d];
  PetscCall(SPHSetStrengthReduction(t, F));
  PetscCall(SPHSetUp(t));
  PetscCall(SPHSolve(t));
  PetscCall(SPHGetProbe(t, &id, x0, &n, &h));
  *disp = 0;
  PetscReal creep = 0;
  if (n > 0) {
    auto u = [&](PetscInt k) { return PetscSqrtReal(PetscSqr(h[4 * k + 1]) + PetscSqr(h[4 * k + 2]) + PetscSqr(h[4 * k + 3])); };
    PetscInt k0 = n - 1; /* the sample at four fifths of the run */
    while (k0 > 0 && h[4 * k0] > 0.8 * t->time) k0--;
    *disp = u(n - 1);
    creep = PetscAbsReal(u(n - 1) - u(k0));
  }
  *failed = (PetscBool)(*disp > sph->fos_displacement || creep > sph->fos_creep);
  PetscCall(PetscInfo(sph, "factor of safety: trial F = %g: control displacement %g m, %g m over the last fifth (%s), %" PetscInt_FMT " steps, %" PetscInt_FMT " kinetic-damping resets\n", (double)F, (double)*disp, (double)creep, *failed ? "fails" : "stands", t->step, t->nresets));
  if (sph->monitor_interval > 0)
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sph), "factor of safety: F = %.6g %s (control displacement %.4g m, limit %.4g m; over the last fifth %.4g m, limit %.4g m)\n", (double)F, *failed ? "fails" : "stands", (double)*disp, (double)sph->fos_displacement, (double)creep,
                          (double)sph->fos_creep));
  sph->fos_trial_creep.push_back(creep);
  PetscCall(SPHDestroy(&t));
  sph->fos_trial_F.push_back(F);
  sph->fos_trial_disp.push_back(*disp);
  sph->fos_trial_failed.push_back(*failed ? 1 : 0);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHFactorOfSafetySetFromOptions_Private(SPH sph, PetscOptionItems *PetscOptionsObject)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscInt  n    = 2, crit = 0;
  PetscBool set;

  PetscFunctionBegin;
  PetscCall(PetscOptionsBool("-sph_fos", "Find the factor of safety by strength reduction (c/F, tan phi/F) instead of one run (gsph; SPHSolveFactorOfSafety)", "SPHSolveFactorOfSafety", sph->fos, &sph->fos, NULL));
  PetscCall(PetscOptionsRealArray("-sph_fos_bracket", "Factors lo,hi that bracket the factor of safety: lo stands, hi fails [-]", "SPHSolveFactorOfSafety", sph->fos_bracket, &n, &set));
  PetscCheck(!set || n == 2, comm, PETSC_ERR_ARG_SIZ, "-sph_fos_bracket has %" PetscInt_FMT " values, it takes lo,hi", n);
  PetscCheck(sph->fos_bracket[0] > 0 && PetscIsNormalReal(sph->fos_bracket[0]) && PetscIsNormalReal(sph->fos_bracket[1]), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_fos_bracket %g,%g: both factors must be finite and > 0", (double)sph->fos_bracket[0], (double)sph->fos_bracket[1]);
  PetscCheck(sph->fos_bracket[1] > sph->fos_bracket[0], comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_fos_bracket %g,%g is inverted: lo (stands) must be below hi (fails)", (double)sph->fos_bracket[0], (double)sph->fos_bracket[1]);
  PetscCall(PetscOptionsReal("-sph_fos_tolerance", "Relative width of the final bracket of the factor of safety [-]", "SPHSolveFactorOfSafety", sph->fos_tolerance, &sph->fos_tolerance, NULL));
  PetscCheck(sph->fos_tolerance > 0 && sph->fos_tolerance < 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_fos_tolerance %g is outside (0, 1)", (double)sph->fos_tolerance);
  n = 3;
  PetscCall(PetscOptionsRealArray("-sph_fos_control_point", "Point whose nearest moving particle's displacement decides failure [m] (required with -sph_fos)", "SPHSolveFactorOfSafety", sph->fos_point, &n, &set));
  PetscCheck(!set || n == sph->dim, comm, PETSC_ERR_ARG_SIZ, "-sph_fos_control_point has %" PetscInt_FMT " values, -sph_dim is %" PetscInt_FMT, n, sph->dim);
  sph->fos_point_set = set;
  PetscCall(PetscOptionsReal("-sph_fos_displacement", "Displacement of the control point beyond which a trial has failed [m] (default: 5 spacings of the finest solid)", "SPHSolveFactorOfSafety", sph->fos_displacement, &sph->fos_displacement, &set));
  PetscCheck(!set || (sph->fos_displacement > 0 && PetscIsNormalReal(sph->fos_displacement)), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_fos_displacement %g must be > 0", (double)sph->fos_displacement);
  sph->fos_displacement_set = set;
  PetscCall(PetscOptionsReal("-sph_fos_creep", "Displacement of the control point over the last fifth of a run beyond which the trial has failed (still moving) [m] (default: 1/20 of the finest solid spacing)", "SPHSolveFactorOfSafety", sph->fos_creep, &sph->fos_creep, &set));
  PetscCheck(!set || (sph->fos_creep > 0 && PetscIsNormalReal(sph->fos_creep)), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_fos_creep %g must be > 0", (double)sph->fos_creep);
  sph->fos_creep_set = set;
  PetscCall(PetscOptionsBool("-sph_fos_final_run", "After the bisection, run the case at the upper end of the bracket with its output and summary", "SPHSolveFactorOfSafety", sph->fos_final, &sph->fos_final, NULL));
  PetscCall(PetscOptionsReal("-sph_strength_reduction", "One run with every soil's strength divided by F (c/F, tan phi/F, tan psi/F): does the slope stand at F? (1: none; -sph_fos finds F)", "SPHSetStrengthReduction", sph->strength_option, &sph->strength_option, &set));
  PetscCheck(!set || (sph->strength_option > 0 && PetscIsNormalReal(sph->strength_option)), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_strength_reduction %g must be > 0", (double)sph->strength_option);
  PetscCheck(!set || !sph->fos, comm, PETSC_ERR_ARG_INCOMP, "-sph_strength_reduction %g and -sph_fos exclude each other (the analysis chooses the factors of its trials)", (double)sph->strength_option);
  PetscCall(PetscOptionsEList("-sph_fos_criterion", "Failure criterion of a trial: displacement (of the control point, non-converging)", "SPHSolveFactorOfSafety", SPHFosCriteria, 1, SPHFosCriteria[crit], &crit, NULL));
  PetscFunctionReturn(0);
}

/* After the bodies are read: the control point lies inside a solid body (cuts included). */
PetscErrorCode SPHFactorOfSafetyCheck_Private(SPH sph)
{
  MPI_Comm  comm   = PetscObjectComm((PetscObject)sph);
  PetscBool inside = PETSC_FALSE, hassoil = PETSC_FALSE;

  PetscFunctionBegin;
  if (sph->strength_option != 1 && sph->strength_factor == 1) PetscCall(SPHMaterialReduceStrength_Private(sph, sph->strength_option));
  if (!sph->fos) PetscFunctionReturn(0);
  PetscCheck(sph->fos_point_set, comm, PETSC_ERR_ARG_WRONG, "-sph_fos needs -sph_fos_control_point (a point inside a soil body whose displacement decides failure)");
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    const SPHBody *bd = &sph->bodies[b];
    if (bd->kind != SPH_BODY_SOLID) continue;
    hassoil = PETSC_TRUE;
    if (SPHBodyRegionContains_Private(sph, bd, sph->fos_point)) inside = PETSC_TRUE;
  }
  PetscCheck(hassoil, comm, PETSC_ERR_ARG_WRONG, "-sph_fos: the case has no solid body to reduce the strength of");
  PetscCheck(inside, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_fos_control_point (%g, %g, %g) lies outside every solid body", (double)sph->fos_point[0], (double)sph->fos_point[1], (double)(sph->dim == 3 ? sph->fos_point[2] : 0.0));
  PetscCheck(sph->kinetic_damping || sph->damping_coeff > 0, comm, PETSC_ERR_ARG_WRONG, "-sph_fos: each trial must be brought to equilibrium: set -sph_kinetic_damping (or -sph_damping_coefficient) with -sph_damping_end_time");
  {
    PetscReal dp = PETSC_MAX_REAL;
    for (PetscInt b = 0; b < sph->nbodies; b++)
      if (sph->bodies[b].kind == SPH_BODY_SOLID) dp = PetscMin(dp, sph->bodies[b].dp);
    if (!sph->fos_displacement_set) sph->fos_displacement = 5 * dp;
    if (!sph->fos_creep_set) sph->fos_creep = 0.05 * dp;
  }
  PetscFunctionReturn(0);
}

/*@C
  SPHSetStrengthReduction - divide the strength of every soil body by F (c/F, tan(phi)/F, tan(psi)/F)

  Collective; after SPHSetFromOptions() and before SPHSetUp() (the geostatic start keeps the K0 of
  the unreduced soil).
@*/
PetscErrorCode SPHSetStrengthReduction(SPH sph, PetscReal F)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(!sph->setupcalled, PetscObjectComm((PetscObject)sph), PETSC_ERR_ORDER, "SPHSetStrengthReduction() must come before SPHSetUp()");
  PetscCall(SPHMaterialReduceStrength_Private(sph, F));
  PetscFunctionReturn(0);
}

/*@C
  SPHSolveFactorOfSafety - the factor of safety by strength reduction (see src/sph/fos.cpp), then
  the run at the upper end of the final bracket with the solver's output and summary

  Collective; after SPHSetFromOptions(), instead of SPHSetUp() and SPHSolve().
@*/
PetscErrorCode SPHSolveFactorOfSafety(SPH sph)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscReal lo = sph->fos_bracket[0], hi = sph->fos_bracket[1], d;
  PetscBool failed;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(!sph->setupcalled, comm, PETSC_ERR_ORDER, "SPHSolveFactorOfSafety() replaces SPHSetUp() and SPHSolve(): call it after SPHSetFromOptions()");
  sph->fos = PETSC_TRUE;
  PetscCall(SPHFactorOfSafetyCheck_Private(sph));
  sph->fos_trial_F.clear();
  sph->fos_trial_disp.clear();
  sph->fos_trial_failed.clear();
  sph->fos_trial_creep.clear();
  for (int k = 0;; k++) { /* the lower end must stand */
    PetscCall(Trial(sph, lo, &failed, &d));
    if (!failed) break;
    PetscCheck(k < 3, comm, PETSC_ERR_NOT_CONVERGED, "factor of safety: the case fails even with its strength divided by %g (control displacement %g m > %g m); the factor of safety is below that, or the case does not reach equilibrium by -sph_end_time %g s", (double)lo,
               (double)d, (double)sph->fos_displacement, (double)sph->end_time);
    hi = lo;
    lo *= 0.5;
  }
  for (int k = 0;; k++) { /* the upper end must fail */
    if (hi == sph->fos_trial_F.back() && sph->fos_trial_failed.back()) break;
    PetscCall(Trial(sph, hi, &failed, &d));
    if (failed) break;
    PetscCheck(k < 3, comm, PETSC_ERR_NOT_CONVERGED, "factor of safety: the case stands even with its strength divided by %g (control displacement %g m <= %g m); the factor of safety is above that, or -sph_end_time %g s is too short for a mechanism to develop",
               (double)hi, (double)d, (double)sph->fos_displacement, (double)sph->end_time);
    lo = hi;
    hi *= 2;
  }
  while (hi - lo > sph->fos_tolerance * lo) {
    const PetscReal mid = 0.5 * (lo + hi);
    PetscCall(Trial(sph, mid, &failed, &d));
    if (failed) hi = mid;
    else lo = mid;
  }
  sph->fos_lower  = lo;
  sph->fos_upper  = hi;
  sph->fos_result = 0.5 * (lo + hi);
  PetscCall(PetscPrintf(comm, "gsph: factor of safety %.4g (between %.4g, stands, and %.4g, fails; %d trials)\n", (double)sph->fos_result, (double)lo, (double)hi, (int)sph->fos_trial_F.size()));
  /* the failure mechanism just past the critical strength, with the case's own output */
  PetscCall(SPHSetStrengthReduction(sph, hi));
  PetscCall(SPHSetUp(sph));
  if (sph->fos_final) PetscCall(SPHSolve(sph));
  else if (sph->summary_file[0]) PetscCall(SPHWriteSummary(sph, sph->summary_file)); /* the initial state and the factor of safety */
  PetscFunctionReturn(0);
}

/*@C
  SPHGetFactorOfSafety - the result of SPHSolveFactorOfSafety: F (the final bracket's midpoint),
  the bracket [lower, upper] (lower stands, upper fails) and the number of trials
@*/
PetscErrorCode SPHGetFactorOfSafety(SPH sph, PetscReal *F, PetscReal *lower, PetscReal *upper, PetscInt *ntrials)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(sph->fos_result > 0, PetscObjectComm((PetscObject)sph), PETSC_ERR_ORDER, "SPHGetFactorOfSafety: call SPHSolveFactorOfSafety() first");
  if (F) *F = sph->fos_result;
  if (lower) *lower = sph->fos_lower;
  if (upper) *upper = sph->fos_upper;
  if (ntrials) *ntrials = (PetscInt)sph->fos_trial_F.size();
  PetscFunctionReturn(0);
}
