/*
   GSPH: smoothed particle hydrodynamics for soil and other geomaterials, on PETSc.

   Public C API in PETSc style. The life of a solver:

     SPH sph;
     PetscCall(SPHCreate(PETSC_COMM_WORLD, &sph));
     PetscCall(SPHSetFromOptions(sph));   // case, bodies, physics, output: all PETSc options
     PetscCall(SPHSetUp(sph));            // particles created and distributed
     PetscCall(SPHSolve(sph));            // to -sph_end_time
     PetscCall(SPHDestroy(&sph));

   Everything a case needs is an option (see `gsph -help`), so an application embeds GSPH by
   filling the options database (or a YAML file) and calling these functions.
*/
#ifndef GSPH_H
#define GSPH_H

#include <petscsys.h>
#include <petscviewer.h>
#include <petscts.h>

#include "gsphkernel.h"
#include "gsphrefine.h"

#define GSPH_VERSION_MAJOR 0
#define GSPH_VERSION_MINOR 1
#define GSPH_VERSION_PATCH 0

PETSC_EXTERN_TYPEDEF typedef struct _p_SPH *SPH;

PETSC_EXTERN PetscClassId SPH_CLASSID;

/* Log events, one per stage of a step (see -log_view). */
PETSC_EXTERN PetscLogEvent SPH_Neighbours, SPH_Rates, SPH_Halo, SPH_Migrate, SPH_Sort, SPH_Output, SPH_Checkpoint, SPH_Setup;

PETSC_EXTERN PetscErrorCode SPHInitializePackage(void);
PETSC_EXTERN PetscErrorCode SPHFinalizePackage(void);

PETSC_EXTERN PetscErrorCode SPHCreate(MPI_Comm, SPH *);
PETSC_EXTERN PetscErrorCode SPHSetFromOptions(SPH);
PETSC_EXTERN PetscErrorCode SPHSetUp(SPH);
/* SPHStep: one time step (dt from the CFL, force and skin conditions, or -sph_dt), clipped so that
   it ends at -sph_end_time; then the monitors. Once the end time is reached it refuses to step
   (an error; raise -sph_end_time to go on). It writes no output: SPHWriteOutput and
   SPHWriteCheckpoint do, and SPHSolve, which steps to the end time, writes them at the intervals
   the options set. */
PETSC_EXTERN PetscErrorCode SPHStep(SPH);
PETSC_EXTERN PetscErrorCode SPHSolve(SPH);
PETSC_EXTERN PetscErrorCode SPHView(SPH, PetscViewer);
PETSC_EXTERN PetscErrorCode SPHDestroy(SPH *);

/* Queries */
PETSC_EXTERN PetscErrorCode SPHGetDimension(SPH, PetscInt *);
PETSC_EXTERN PetscErrorCode SPHGetTime(SPH, PetscReal *);
PETSC_EXTERN PetscErrorCode SPHGetStepNumber(SPH, PetscInt *);
PETSC_EXTERN PetscErrorCode SPHGetTimeStep(SPH, PetscReal *);
/* SPHGetNumberOfParticles(sph, &nlocal, &nglobal): nlocal the particles this rank owns (ghosts are
   never counted), nglobal their sum over the solver's communicator, walls included; either pointer
   may be NULL (nglobal != NULL makes the call collective). */
PETSC_EXTERN PetscErrorCode SPHGetNumberOfParticles(SPH, PetscInt *, PetscInt *);
PETSC_EXTERN PetscErrorCode SPHGetTS(SPH, TS *);

/* Global integral diagnostics over the moving (non-wall) particles. */
typedef struct {
  PetscReal time;
  PetscInt  step;
  PetscInt  nglobal;      /* all particles, walls included */
  PetscInt  nmoving;      /* particles that are integrated (not walls) */
  PetscReal mass;         /* total mass of moving particles */
  PetscReal kinetic;      /* kinetic energy */
  PetscReal potential;    /* gravitational potential energy, relative to the domain's lower corner */
  PetscReal momentum[3];  /* linear momentum */
  PetscReal max_speed;
  PetscReal max_x[3];     /* largest coordinate per direction of moving particles */
} SPHDiagnostics;
PETSC_EXTERN PetscErrorCode SPHGetDiagnostics(SPH, SPHDiagnostics *);

/* Dam-break surge front: the largest x of fluid particles that still have at least one fluid
   neighbour inside the kernel support (an isolated droplet does not count). */
PETSC_EXTERN PetscErrorCode SPHComputeFront(SPH, PetscInt, PetscReal *);

/* Deposit of the moving particles after a collapse or run-out: the free-surface profile over
   columns of width dx along x (the top of the highest particle + dx/2, measured from the floor of
   the first tank), the run-out (far end of the last column at least hmin high) and the height of
   the column next to the lowest x reached (the core by the wall). profile_h has ncol entries. */
typedef struct {
  PetscReal  dx, floor, x0;
  PetscInt   ncol;
  PetscReal *profile_h;
  PetscReal  runout, core_height, max_height;
} SPHDeposit;
PETSC_EXTERN PetscErrorCode SPHComputeDeposit(SPH, PetscReal, PetscReal, SPHDeposit *);
PETSC_EXTERN PetscErrorCode SPHDepositDestroy(SPHDeposit *);

/* Failure line of a soil collapse: per row of height dx above the floor, the smallest x of soil
   particles with equivalent plastic strain > eps (x[r] = NaN: none), and the angle of the line
   fitted between 10% and 80% of the soil's height (NaN: too few rows). */
typedef struct {
  PetscReal  dx, eps, floor;
  PetscInt   nrow;
  PetscReal *x;
  PetscReal  angle_deg;
} SPHFailureLine;
PETSC_EXTERN PetscErrorCode SPHComputeFailureLine(SPH, PetscReal, PetscReal, SPHFailureLine *);
PETSC_EXTERN PetscErrorCode SPHFailureLineDestroy(SPHFailureLine *);

/* The integrity of the solids (the tensile instability clumps pairs and breaks bodies apart): the
   smallest distance of two solid particles over their mean spacing, and the number of solid
   particles without any solid neighbour inside their kernel support (fragments; 0 in an intact
   body). Collective; needs the neighbour lists of the current step. */
PETSC_EXTERN PetscErrorCode SPHComputeSolidStructure(SPH, PetscReal *, PetscInt *);

/* Probe (-sph_probe x,y[,z]): the moving particle nearest the point at set-up, followed by id. n
   samples (t, u_x, u_y, u_z) of its displacement from its set-up position: one after set-up and one
   per step. data is owned by the solver. */
PETSC_EXTERN PetscErrorCode SPHGetProbe(SPH, PetscInt64 *, PetscReal[3], PetscInt *, const PetscReal **);
/* SPHGetBodyForce(sph, name, force, moment): the force [N; 2D: per metre] and moment [N m] the
   material exerted on the wall body name in the last step (about its -<name>_rotation_centre). */
PETSC_EXTERN PetscErrorCode SPHGetBodyForce(SPH, const char[], PetscReal[3], PetscReal[3]);

/* History recorded at every output time (SPHWriteOutput, -sph_output_interval): n records of
   record values (t, kinetic energy, potential energy, surge front, failure-line angle in degrees
   of SPHComputeFailureLine (NaN without soil or before the line forms), the closest solid pair
   over its spacing and the isolated solid particles of SPHComputeSolidStructure (NaN without a
   solid)). data is owned by the solver, valid until the next output. */
PETSC_EXTERN PetscErrorCode SPHGetHistory(SPH, PetscInt *, PetscInt *, const PetscReal **);

/* A sampled oscillation y(t) (n samples, y[k * stride]) reduced to its period, mean and amplitude
   from its extrema (see src/sph/probe.cpp); e.g. a cantilever tip under gravity switched on. */
typedef struct {
  PetscInt  nmax, nmin;          /* extrema found */
  PetscReal period, mean, amplitude, first_extremum_time;
} SPHOscillation;
PETSC_EXTERN PetscErrorCode SPHAnalyzeOscillation(PetscInt, const PetscReal[], const PetscReal[], PetscInt, SPHOscillation *);

/* Particle access: SPHGetParticleField(sph, name, &n, &bs, &data) gives the values of one field of
   the particles this rank owns, in the rank's current (Morton) order:
     n     the number of owned particles (SPHGetNumberOfParticles's nlocal),
     bs    the values per particle: dim for "position", "velocity" and "displacement" (not padded),
           6 for "stress", a model's own size for its fields, 1 for the rest,
     data  n * bs reals, particle after particle (particle p's c-th value is data[p * bs + c]).
   Fields: "position", "velocity", "density", "pressure", "mass", "h", "id" (the global id, an
   integer < 2^53 stored as a real), "body" (the index into -sph_bodies), "kind" (0 fluid, 1 wall,
   2 solid), "rank", and for solids "stress" (xx yy zz xy yz xz, Pa, tension positive),
   "plastic_strain", "displacement" (0 on other particles), and each material model's own output
   fields (as in the output files, e.g. Mohr-Coulomb's "yield_mode").
   Buffer lifetime: data point into ONE buffer owned by the solver, which the next
   SPHGetParticleField call reuses (and SPHStep, SPHSolve, SPHWriteOutput and SPHWriteCheckpoint
   call it): copy what you keep before the next call. n and bs may be NULL, data may not. Not
   collective. An unknown name is an error. */
PETSC_EXTERN PetscErrorCode SPHGetParticleField(SPH, const char[], PetscInt *, PetscInt *, const PetscReal **);

/* For applications and bindings. The end time (-sph_end_time) that SPHSolve runs to and SPHStep
   stops at; it may be moved between calls (a run in stages). The particle fields by index: 0 is
   "position", then the output fields in the order of the output files (SPHGetParticleField's names
   and the material models' own). Where the owned particles' values of a field lie in the solver's
   own arrays: n particles of bs components of the given type (PETSC_REAL, PETSC_INT64 for id,
   PETSC_INT for body), particle p's component c at data[p * stride + c] (in elements of the type);
   valid until the particles change (a step, SPHRemoveParticles, SPHAddParticleCopies), read-only.
   A field computed on request (pressure, kind, rank, the stress and displacement of a case without
   solids, a history output not kept in place by every body) has *data = NULL and bs = 0: use
   SPHGetParticleField. */
PETSC_EXTERN PetscErrorCode SPHSetEndTime(SPH, PetscReal);
PETSC_EXTERN PetscErrorCode SPHGetEndTime(SPH, PetscReal *);
PETSC_EXTERN PetscErrorCode SPHGetNumberOfParticleFields(SPH, PetscInt *);
PETSC_EXTERN PetscErrorCode SPHGetParticleFieldName(SPH, PetscInt, const char *[]);
PETSC_EXTERN PetscErrorCode SPHGetParticleFieldArray(SPH, const char[], PetscInt *, PetscInt *, PetscInt *, PetscDataType *, const void **);

/* Topology changes between steps: remove owned particles by local index, or add particles that are
   copies of owned particle `src` displaced to new positions. Both are collective. */
PETSC_EXTERN PetscErrorCode SPHRemoveParticles(SPH, PetscInt, const PetscInt[]);
PETSC_EXTERN PetscErrorCode SPHAddParticleCopies(SPH, PetscInt, const PetscInt[], const PetscReal[]);
/* SPHRefineParticles(sph, n, idx, &total): split the owned particles idx[0..n-1] now, by the case's
   refinement pattern (-sph_refine_pattern, -sph_refine_epsilon, -sph_refine_alpha; include/gsphrefine.h),
   whatever the criteria say; total (may be NULL) the number split over all ranks. Collective; the
   case must have refinement on (some -<body>_refine); the split stands for the criteria's check of
   this step. Particle indices are invalid afterwards. */
PETSC_EXTERN PetscErrorCode SPHRefineParticles(SPH, PetscInt, const PetscInt[], PetscInt64 *);

/* Monitors: fn(sph, step, time, ctx) is called after every step, by SPHStep itself (so also when
   an application steps with SPHStep rather than SPHSolve), and once with step 0 before the first
   step of a fresh run (not of a restart); at most 8, called in the order set; destroy(&ctx) at
   SPHDestroy. */
typedef PetscErrorCode (*SPHMonitorFn)(SPH, PetscInt, PetscReal, void *);
PETSC_EXTERN PetscErrorCode SPHMonitorSet(SPH, SPHMonitorFn, void *, PetscErrorCode (*)(void **));

/* Output and checkpoint on demand (the solver also writes them at the intervals set by options). */
PETSC_EXTERN PetscErrorCode SPHWriteOutput(SPH);
PETSC_EXTERN PetscErrorCode SPHWriteCheckpoint(SPH, const char[]);
PETSC_EXTERN PetscErrorCode SPHWriteSummary(SPH, const char[]);

/* Factor of safety by strength reduction (src/sph/fos.cpp): SPHSetStrengthReduction divides every
   soil's strength by F before SPHSetUp; SPHSolveFactorOfSafety (after SPHSetFromOptions, instead
   of SPHSetUp/SPHSolve) brackets and bisects F over runs to equilibrium (-sph_fos_* options), then
   runs the case at the upper end of the bracket with its output; SPHGetFactorOfSafety returns F,
   the bracket (lower stands, upper fails) and the number of trials. */
PETSC_EXTERN PetscErrorCode SPHSetStrengthReduction(SPH, PetscReal);
PETSC_EXTERN PetscErrorCode SPHSolveFactorOfSafety(SPH);
PETSC_EXTERN PetscErrorCode SPHGetFactorOfSafety(SPH, PetscReal *, PetscReal *, PetscReal *, PetscInt *);
/* Options checking. SPHSetUp refuses every option of the database that nothing has read by then
   (PetscOptionsLeftGet: a misspelled name, a YAML key that maps to no option, an option of a body
   that -sph_bodies does not list), naming each with the closest known option, unless
   -sph_options_strict 0. The options PETSc reads only in PetscFinalize (-log_view, -malloc_dump,
   -memory_view, -options_left, ...) are never refused. An application that reads options of its
   own after SPHSetUp registers them first: SPHOptionsRegister("-app_steps"), or a whole prefix
   with SPHOptionsRegister("-app_*"). SPHOptionsCheckUnused(comm) is the check itself (collective:
   every rank raises the same error). */
PETSC_EXTERN PetscErrorCode SPHOptionsRegister(const char[]);
/* SPHOptionsInsertCase(comm, file, argc, argv): insert a YAML case file (sph: {end_time: 1} is
   -sph_end_time 1) into the options database under the command line argc/argv (its options keep
   their values; argc 0: none). A file that cannot be read, does not parse or holds no option is an
   error naming it. gsph's -options_file_yaml. */
PETSC_EXTERN PetscErrorCode SPHOptionsInsertCase(MPI_Comm, const char[], int, char **);
PETSC_EXTERN PetscErrorCode SPHOptionsCheckUnused(MPI_Comm);

/* A one-line error handler for drivers: prints "gsph: error: <message>" once per error. */
PETSC_EXTERN PetscErrorCode SPHErrorHandlerOneLine(MPI_Comm, int, const char *, const char *, PetscErrorCode, PetscErrorType, const char *, void *);

#endif
