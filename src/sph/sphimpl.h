/*
   Private implementation of the SPH solver object. Only GSPH's own sources include this.

   Data model (see doc/architecture.md):
   - One DMSwarm (DMSWARM_BASIC) holds the particles this rank owns, fields as structure of arrays:
       "state"  PETSC_REAL, bs = SPHStateSize: [x(dim) v(dim) rho]; the TS state, wrapped without copy
       "mass", "h"  PETSC_REAL, 1 each: every particle carries its own mass and smoothing length
       "id"     PETSC_INT64: global id, stable for the life of the particle
       "body"   PETSC_INT: index into sph->bodies (kind and material come from the body)
   - Each step the owned particles are extended by ghosts (a PetscSF halo) into flat local arrays
     [owned | ghost] used by the gather loops; the swarm itself never holds ghosts.
*/
#ifndef GSPH_SPHIMPL_H
#define GSPH_SPHIMPL_H

#include <gsph.h>
#include <gsphgeometry.h>
#include <petscdmswarm.h>
#include <petscsf.h>
#include <petsc/private/petscimpl.h>
#include "options.h"
#include <cstdint>
#include <omp.h>
#include <string>
#include <utility>
#include <vector>

#define SPH_MAX_BODIES 32
#define SPH_HISTORY_RECORD 7
#define SPH_FIELD_STATE "state"
#define SPH_FIELD_MASS  "mass"
#define SPH_FIELD_H     "h"
#define SPH_FIELD_ID    "id"
#define SPH_FIELD_BODY  "body"
#define SPH_FIELD_LEVEL  "level"  /* dynamic refinement only: PETSC_INT, 0 for a particle of the initial lattice */
#define SPH_FIELD_MOTHER "mother" /* dynamic refinement only: PETSC_INT64, the id of the particle split into this one (-1: none) */
#define SPH_FIELD_DRIFT  "drift"  /* -ts_type sphverlet only: PETSC_REAL, bs - 2 dim a particle, the drift rates kept from the end of the last step (src/sph/verlet.cpp) */

/* What a body's particles are. Walls are fixed (or prescribed-motion) boundary particles. */
typedef enum { SPH_BODY_FLUID = 0, SPH_BODY_WALL = 1, SPH_BODY_SOLID = 2 } SPHBodyKind;
typedef enum { SPH_SHAPE_BLOCK = 0, SPH_SHAPE_TANK, SPH_SHAPE_CYLINDER, SPH_SHAPE_SPHERE, SPH_SHAPE_POLYGON, SPH_SHAPE_EXTRUSION, SPH_SHAPE_PROFILE, SPH_SHAPE_HEIGHTMAP, SPH_SHAPE_STL, SPH_SHAPE_COUNT } SPHShape;
typedef enum { SPH_WALL_NOSLIP = 0, SPH_WALL_FREESLIP = 1 } SPHWallSlip;

PETSC_EXTERN const char *const SPHBodyKinds[];
PETSC_EXTERN const char *const SPHShapes[];
PETSC_EXTERN const char *const SPHWallSlips[];

/* Plain per-body parameters read by the pair loops (filled by SetUp, indexed by the "body" field). */
#define SPH_MATERIAL_PARAMS_SIZE 256
typedef struct {
  PetscInt  kind;     /* SPHBodyKind */
  PetscInt  slip;     /* SPHWallSlip, walls only */
  PetscReal tan_delta; /* walls: Coulomb interface friction tan(delta) against solids (< 0: none, the -wall_slip condition; src/sph/rates.cpp) */
  PetscReal adhesion;  /* walls with friction: the interface adhesion c_a [Pa] */
  PetscReal rho0;     /* reference density [kg/m^3] */
  PetscReal c0;       /* reference sound speed [m/s]; solids: the model's P-wave speed */
  PetscReal gamma;    /* Tait exponent (solids: 1, the linear EOS walls take from them) */
  PetscReal B;        /* Tait stiffness rho0 c0^2 / gamma [Pa] */
  PetscInt  rigid;    /* walls: moved by a rigid motion law (src/boundary/rigid.cpp), not drifted */
  PetscInt  wslot;    /* walls: index among the wall bodies (the reaction force's slot); -1 otherwise */
  PetscReal rv[3], rw[3], rc[3]; /* rigid walls: velocity of the reference point, angular velocity, reference point (src/boundary/rigid.cpp; the friction's wall velocity at a soil particle) */
  /* solids */
  PetscInt  model;    /* index of the body's model in the compiled list (src/material/models.h); -1: not a solid */
  PetscReal G;        /* the model's shear modulus scale [Pa] (hourglass stiffness) */
  PetscInt  fixed;    /* the particles stay in place (v = 0), their stress evolves (a clamp) */
  PetscReal dp;       /* particle spacing of the body [m] */
  PetscInt  ep;       /* offset in the state block of the model's equivalent plastic strain, -1: none */
  alignas(16) unsigned char mparams[SPH_MATERIAL_PARAMS_SIZE]; /* the model's Params (src/material/model.h) */
} SPHBodyParams;

/* Dynamic refinement of a body (src/refine/refine.cpp): when a particle is split. */
typedef enum { SPH_REFINE_NONE = 0, SPH_REFINE_STRAIN, SPH_REFINE_PLASTIC, SPH_REFINE_VELOCITY_GRADIENT, SPH_REFINE_REGION } SPHRefineCriterion;
PETSC_EXTERN const char *const SPHRefineCriteria[];
typedef struct {
  PetscInt  criterion;       /* SPHRefineCriterion */
  PetscReal threshold;       /* strain: eps_xx^2 + eps_yy^2 + eps_zz^2 [-]; plastic: equivalent plastic strain [-]; velocity gradient: |grad v| [1/s] */
  PetscInt  max_level;       /* a particle of this level is not split again */
  PetscReal min_spacing;     /* no daughter spacing below this [m] (0: none) */
  PetscBool box_set;         /* region: the box */
  PetscReal box_lo[3], box_hi[3];
  PetscInt  shape;           /* region: a cutting shape of -sph_shapes (-1: none) */
  PetscReal coarsen_speed;   /* coarsening: a family of daughters slower than this merges back [m/s] (0: off) */
} SPHBodyRefine;

/* A body: a set of particles created from a shape, with its own option prefix "<name>_". The same
   record holds a cutting shape of -sph_shapes (a region without particles). */
typedef struct {
  char        name[64];
  char        prefix[66];    /* "<name>_" */
  SPHBodyKind kind;
  SPHShape    shape;
  PetscReal   lower[3], upper[3]; /* block and tank: the box; other shapes: the shape's bounds */
  gsph::geom::Shape *geom;   /* the region of every shape but block and tank (src/case/geometry.cpp), owned */
  char        subtract[512]; /* -<name>_subtract as given: names of bodies and cutting shapes */
  PetscInt    ncut;          /* ... resolved: the bodies (index >= 0) and cutting shapes (-1 - index) removed from this one */
  PetscInt    cut[2 * SPH_MAX_BODIES];
  PetscReal   origin[3];     /* the lattice: particles at origin + (i + 1/2) dp, i < nlat per direction */
  PetscInt    nlat[3];
  PetscReal   dp;            /* particle spacing [m] */
  PetscReal   hfac;          /* h = hfac * dp */
  PetscReal   velocity[3];   /* initial velocity [m/s] */
  PetscBool   hydrostatic;   /* initial density from the hydrostatic pressure below the block top */
  PetscReal   k0;            /* solids: lateral earth pressure coefficient of the geostatic start */
  PetscReal   mode_velocity; /* solids: tip velocity of an initial first bending mode of a cantilever along x [m/s] (0: none) */
  PetscReal   mode_root, mode_length; /* its clamped root (x) and free length [m] */
  PetscInt    mode_dir;      /* its transverse direction (axis) */
  PetscInt    layers;        /* tank: number of wall particle layers */
  PetscBool   open_top;      /* tank: no lid */
  char        material[64];  /* material type name (fluids: "fluid") */
  SPHBodyRefine refine;      /* dynamic refinement (criterion SPH_REFINE_NONE: off) */
  SPHBodyParams p;
} SPHBody;

/* Morton partition of the global cell grid. */
typedef struct {
  PetscReal             lo[3];     /* grid origin = domain lower corner */
  PetscReal             cs;        /* cell size >= support radius + skin */
  PetscReal             csd[3];    /* cell size per direction: cs, or along a periodic direction the period over a whole number of cells */
  PetscInt              nc[3];     /* cells per direction */
  PetscInt              bits;      /* bits per direction in the Morton key */
  std::vector<uint64_t> split;     /* size+1 splitters: rank r owns keys [split[r], split[r+1]) */
} SPHPartition;

/* Per-stage derived particle quantities, owned + ghost, stride sph->nderived: SPH_DERIVED where
   the case has solids, SPH_DERIVED_FLUID (no stress) where it has none. */
#define SPH_DERIVED       12 /* p, rho, c, veff(3), stress seen by neighbours (6) */
#define SPH_DERIVED_FLUID 6  /* p, rho, c, veff(3) */
/* Offsets in a state block of a solid case (include/gsphmaterial.h):
   [x(dim) v(dim) rho | stress(6) strain(6) displacement(dim) | history(nhist)] */
#define SPH_SOFF(dim) (2 * (dim) + 1)
#define SPH_EOFF(dim) (2 * (dim) + 7)
#define SPH_UOFF(dim) (2 * (dim) + 13) /* displacement since the start (dim), du/dt = v */
#define SPH_HOFF(dim) (3 * (dim) + 13) /* the material's history variables */

struct _p_SPH {
  PETSCHEADER(int);
  /* setup state */
  PetscBool setupcalled;
  PetscInt  dim;
  PetscInt  bs;               /* state block size */
  PetscInt  friction;         /* a wall with interface friction (-<wall>_friction_angle) in a case with solids (src/sph/rates.cpp) */
  PetscInt  friction_slot;    /* ... the state offset of the solids' interface normal stress (the last history slot) */
  PetscReal friction_length;  /* ... its relaxation slip length, in smoothing lengths [-] */
  PetscReal friction_rest;    /* ... and its relaxation time at rest, in acoustic times h/c [-] */
  PetscBool friction_init;    /* a drift pass that stores the normal stress itself, not its rate (SPHFrictionInitialise_Private) */
  PetscInt  nderived;         /* values a particle in D: SPH_DERIVED with solids, else SPH_DERIVED_FLUID */
  PetscInt  has_solid;        /* the state carries [stress(6) strain(6) displacement(dim) history(nhist)] after rho */
  PetscInt  nhist;            /* length of the history block: the longest of the case's solid models' */
  std::vector<std::pair<std::string, PetscInt>> extra_outputs; /* output fields the models add (name, components) */
  PetscReal domain_lo[3], domain_hi[3];
  PetscBool periodic[3];      /* -sph_periodic: the domain's length along these directions is a period */
  PetscReal gravity[3];
  char      kernel_type[64];
  SPHKernel kernel;
  PetscReal hmax;             /* largest smoothing length */
  PetscReal skin;             /* search radius margin as a fraction of the support radius */
  PetscReal cfl, cfl_force, dt_max, dt_fixed;
  PetscReal av_alpha, av_beta;
  PetscBool av_expansion;     /* solids: the linear AV term acts on separating pairs too */
  PetscBool gradient_correction; /* solids: corrected kernel gradient in the velocity gradient */
  PetscBool gradient_correction_set; /* given by -sph_gradient_correction (else on by itself next to a turning frictional wall) */
  PetscInt  gradient_correction_auto; /* -1, or the frictional wall that turns the correction on (the rates use it as well as the option) */
  PetscReal art_eps, art_n;   /* solids: artificial stress epsilon (0: off) and exponent n */
  PetscReal hourglass;        /* solids: hourglass (zero-energy mode) stiffness xi (0: off) */
  PetscReal delta;            /* delta-SPH density diffusion coefficient (0: off) */
  PetscReal damping_coeff, damping_end; /* artificial velocity damping -v*coeff for t < end */
  PetscBool kinetic_damping;  /* for t < damping_end: every velocity set to 0 when the kinetic energy passes a peak */
  PetscReal ke_prev;          /* the kinetic energy after the previous step (kinetic damping) */
  PetscInt  nresets;          /* kinetic damping: the velocity resets so far */
  PetscReal strength_factor;  /* the strength reduction applied to the soils (c/F, tan phi/F), 1: none */
  PetscReal strength_option;  /* -sph_strength_reduction: one run with the strengths divided by it (1: none) */
  /* factor of safety by strength reduction (src/sph/fos.cpp) */
  PetscBool fos, fos_point_set, fos_displacement_set, fos_creep_set, fos_final;
  PetscReal fos_bracket[2], fos_tolerance, fos_point[3], fos_displacement, fos_creep;
  PetscReal fos_lower, fos_upper, fos_result; /* the final bracket and its midpoint (0: not solved) */
  std::vector<PetscReal> fos_trial_F, fos_trial_disp, fos_trial_creep;
  std::vector<int>       fos_trial_failed;
  PetscReal end_time;
  PetscInt  max_steps;
  PetscInt  sort_interval;
  PetscReal rebalance_threshold;
  PetscReal blowup_speed;     /* a particle faster than this is a blow-up [m/s] */

  PetscInt nbodies;
  SPHBody  bodies[SPH_MAX_BODIES];
  PetscInt nshapes;                  /* -sph_shapes: regions that only cut bodies */
  SPHBody  shapes[SPH_MAX_BODIES];
  char     case_dir[PETSC_MAX_PATH_LEN]; /* -sph_case_directory: relative file names of the case */
  SPHBodyParams bparams[SPH_MAX_BODIES];

  /* output */
  char      output_dir[PETSC_MAX_PATH_LEN];
  PetscReal output_interval;
  PetscBool output_vtk, output_hdf5;
  PetscInt  output_count;
  PetscReal next_output;
  std::vector<PetscReal> output_times;
  PetscInt  checkpoint_interval;
  char      restart_file[PETSC_MAX_PATH_LEN];
  char      summary_file[PETSC_MAX_PATH_LEN];
  PetscInt  monitor_interval; /* 0: off */
  PetscLogDouble wall_start;
  PetscBool prepared;          /* halo and neighbour lists are valid for the current step */
  PetscBool derived_current;   /* D holds the derived quantities of the owned state between steps (not of a stage) */
  PetscBool rebuild;           /* force migrate + halo + neighbour rebuild at the next step */
  PetscInt  ndrift;            /* values a particle of the swarm field SPH_FIELD_DRIFT (bs - 2 dim; 0: not registered, another TS type) */
  PetscBool drift_kept;        /* that field holds the drift rates of the current particles and state (src/sph/verlet.cpp) */
  PetscInt  next_sort;         /* step at or after which the next rebuild re-sorts in Morton order */
  PetscInt  nrebuild;          /* number of rebuilds so far */
  std::vector<PetscReal> X0;   /* owned positions at the last rebuild (dim each) */
  PetscInt  wall_violations;   /* largest number of fluid particles found outside a tank at once */
  std::vector<PetscReal> history; /* SPH_HISTORY_RECORD values at every output time: t, kinetic, potential, front, failure-line angle,
                                     closest solid pair over its spacing, isolated solid particles (NaN: no solid) */
  PetscReal  failure_eps;      /* plastic strain bounding the failure line of the summary */
  PetscBool  probe_set;        /* -sph_probe given */
  PetscReal  probe_point[3], probe_x0[3];
  PetscInt64 probe_id;
  std::vector<PetscReal> probe_history; /* (t, u_x, u_y, u_z) after set-up and every step */

  /* particles and time */
  DM        sw;
  TS        ts;
  PetscReal time, dt, amax;
  PetscBool pair_once; /* -sph_pair_once: passes with kSym take in-block pairs once (src/sph/traverse.h) */
  PetscReal dt_next; /* the step the skin test of SPHPrepareStep_Private computed (SPHStep takes it right after that call; <= 0: none) */
  PetscInt  step;
  PetscInt  nlocal_ts;        /* local size the TS work vectors were made for (-1 none) */
  Vec       Ustate;           /* the Vec the state field is placed in for a step (src/sph/solve.cpp); NULL: none yet */
  PetscReal mass0;            /* initial total mass of moving particles */
  PetscInt64 next_id;         /* next global id for added particles */

  /* partition, halo, neighbours: rebuilt every step */
  SPHPartition part;
  PetscInt  nown, nghost;
  PetscSF   halo;             /* roots: owned particles, leaves: ghost slots 0..nghost-1 */
  std::vector<std::pair<PetscInt, PetscInt>> ghost_shift; /* periodic images: (ghost slot, shift code sum_d (s_d + 1) 3^d, s_d in -1, 0, 1) */
  MPI_Datatype unit_state, unit_derived, unit_grad;
  std::vector<PetscReal> Ug;  /* (nown+nghost)*9: solids' displacement gradient, for the hourglass control */
  std::vector<PetscReal> X;   /* (nown+nghost)*bs: state at the current stage */
  std::vector<PetscReal> D;   /* (nown+nghost)*nderived */
  std::vector<PetscReal> Q;   /* (nown+nghost)*16: packed neighbour data of the pair loop (released by an output) */
  size_t                 qcap_peak; /* the largest capacity Q had (the memory summary) */
  std::vector<PetscReal> M, H;/* mass, h, owned + ghost */
  std::vector<PetscInt>  B;   /* body, owned + ghost */
  std::vector<PetscInt>  nbr_off, nbr_idx; /* CSR neighbour lists of owned particles (indices into X) */
  std::vector<PetscInt>  nbr_woff, nbr_widx; /* CSR: the wall particles of each owned particle's list (empty: no wall body) */
  std::vector<PetscInt>  thr_split; /* the threads' shares of the owned particles, balanced by work (SPHThreadRange) */
  std::vector<double>    thr_time, thr_rate; /* the pair loops' time of each thread since the last balance; the cost factor of each block of 8 owned particles */
  PetscInt               thr_steps;          /* steps since the last balance */
  std::vector<uint64_t>  keys; /* Morton keys of owned particles */
  std::vector<PetscInt>  cell_off, cell_idx, tmpi; /* cell list scratch */
  PetscBool  nbr_classes;     /* -sph_neighbour_classes: one cell grid per class of h (partition/neighbours.cpp) */
  PetscInt   nbr_nclass;      /* the last build: classes of h (1: the global grid) */
  PetscInt64 nbr_candidates;  /* ... particles of the scanned cells */
  std::vector<PetscReal> fieldbuf; /* SPHGetParticleField buffer */
  PetscInt64 pairs;           /* pair interactions inside the support, accumulated over RHS calls */
  PetscInt64 pairs_once;      /* of them, those the kick took once for both particles (-sph_pair_once) */
  PetscInt64 rhs_calls;

  PetscBool options_strict;    /* -sph_options_strict: SPHSetUp refuses options nothing read */
  PetscBool outdir_cleaned;    /* the stale temporary files of the output directory are removed */
  PetscInt  monitored_step;    /* the last step the monitors were called for (-1: none) */

  /* dynamic refinement (src/refine/refine.cpp) */
  PetscBool refine;            /* some body has a criterion: the swarm carries "level" and "mother" */
  char      refine_pattern_name[32];
  const SPHRefinePattern *refine_pattern;
  PetscReal refine_eps, refine_alpha; /* daughters eps d_ref apart, h_d = alpha h */
  PetscInt  refine_interval;   /* steps between checks of the criteria */
  PetscInt  refine_checked;    /* the step whose check is done (-1: none; checkpointed) */
  PetscInt64 refine_splits;    /* particles split so far */
  PetscInt  refine_events;     /* steps at which some particle was split */
  PetscInt64 refine_merges;    /* families of daughters merged back (coarsening) */
  std::vector<PetscReal> Gv;   /* owned: |grad v| of the velocity-gradient criterion */

  struct SPHRigid_Private *rigid; /* moving walls and the reaction forces (src/boundary/rigid.cpp) */

  /* monitors */
  PetscInt      nmon;
  SPHMonitorFn  mon[8];
  void         *monctx[8];
  PetscErrorCode (*mondestroy[8])(void **);
};

/* Internal entry points, one file each (see src/). */
PETSC_INTERN PetscErrorCode SPHCreateBodies_Private(SPH);            /* case/bodies.cpp */
PETSC_INTERN PetscErrorCode SPHBodyReadGeometry_Private(SPH, SPHBody *, PetscBool); /* case/geometry.cpp */
PETSC_INTERN PetscErrorCode SPHBodyResolveCuts_Private(SPH, SPHBody *, const char[]);
PETSC_INTERN PetscErrorCode SPHBodyCheckDomain_Private(SPH, const SPHBody *);
PETSC_INTERN PetscErrorCode SPHBodyLattice_Private(SPH, SPHBody *);
PETSC_INTERN PetscBool      SPHBodyRegionContains_Private(SPH, const SPHBody *, const PetscReal[3]);
PETSC_INTERN PetscReal      SPHBodyRegionSignedDistance_Private(SPH, const SPHBody *, const PetscReal[3]);
PETSC_INTERN void           SPHBodyRegionBounds_Private(SPH, const SPHBody *, PetscReal[3], PetscReal[3]);
PETSC_INTERN PetscErrorCode SPHCheckOverlaps_Private(SPH);
PETSC_INTERN void           SPHBodyDestroyGeometry_Private(SPHBody *);
PETSC_INTERN PetscErrorCode SPHPartitionSetUp_Private(SPH);          /* partition/partition.cpp */
PETSC_INTERN PetscErrorCode SPHPartitionRebalance_Private(SPH, PetscBool);
PETSC_INTERN PetscErrorCode SPHMigrate_Private(SPH);
PETSC_INTERN PetscErrorCode SPHRemoveOutside_Private(SPH);
PETSC_INTERN void           SPHPeriodicWrap_Private(SPH, PetscReal[]);
PETSC_INTERN PetscErrorCode SPHSortMorton_Private(SPH);
PETSC_INTERN PetscErrorCode SPHComputeKeys_Private(SPH, const PetscReal *, PetscInt, PetscInt, uint64_t *);
PETSC_INTERN PetscMPIInt    SPHKeyOwner_Private(const SPHPartition *, uint64_t);
PETSC_INTERN PetscErrorCode SPHHaloBuild_Private(SPH);               /* partition/halo.cpp */
PETSC_INTERN PetscErrorCode SPHHaloUpdateState_Private(SPH, const PetscReal *);
PETSC_INTERN PetscErrorCode SPHHaloUpdateDerived_Private(SPH);
PETSC_INTERN PetscErrorCode SPHHaloUpdateGradient_Private(SPH);
PETSC_INTERN PetscErrorCode SPHNeighboursBuild_Private(SPH);         /* partition/neighbours.cpp */
PETSC_INTERN PetscErrorCode SPHThreadBalance_Private(SPH);          /* partition/neighbours.cpp: the threads' shares, between steps */
PETSC_INTERN PetscErrorCode SPHComputeDerived_Private(SPH);          /* boundary/wall.cpp */
PETSC_INTERN PetscErrorCode SPHDerivedCurrent_Private(SPH);          /* boundary/wall.cpp */
PETSC_INTERN PetscErrorCode SPHRigidBodySetFromOptions_Private(SPH, SPHBody *, PetscInt); /* boundary/rigid.cpp */
PETSC_INTERN PetscErrorCode SPHRigidSetFromOptions_Private(SPH, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SPHRigidSetUp_Private(SPH);
PETSC_INTERN PetscBool      SPHRigidAny_Private(SPH);
PETSC_INTERN PetscBool      SPHRigidTurns_Private(SPH, PetscInt);
PETSC_INTERN PetscErrorCode SPHRigidPlace_Private(SPH, PetscReal *, PetscReal, PetscReal);
/* One owned particle's reaction on one wall body (a run of its wall pairs with that body): the force
   F(3) and the moment M(3) about the body's reference point; appended by the kick's pass, one list
   per thread, summed in particle order (src/boundary/rigid.cpp). */
struct SPHWallReaction_Private {
  PetscInt  i, slot;
  PetscReal f[6];
};
PETSC_INTERN PetscInt       SPHRigidForceBegin_Private(SPH, PetscReal, std::vector<SPHWallReaction_Private> **, const PetscReal **);
PETSC_INTERN PetscErrorCode SPHRigidForceEnd_Private(SPH, PetscReal);
PETSC_INTERN PetscErrorCode SPHRigidRecord_Private(SPH);
PETSC_INTERN PetscErrorCode SPHRigidKick_Private(SPH, PetscReal);
PETSC_INTERN PetscInt       SPHRigidStateSize_Private(SPH);
PETSC_INTERN void           SPHRigidGetState_Private(SPH, std::vector<PetscReal> &);
PETSC_INTERN void           SPHRigidSetState_Private(SPH, const std::vector<PetscReal> &);
PETSC_INTERN PetscErrorCode SPHRigidWriteSummary_Private(SPH, FILE *);
PETSC_INTERN void           SPHRigidDestroy_Private(SPH);
PETSC_INTERN PetscErrorCode SPHBodyResolveFile_Private(SPH, const SPHBody *, const char[], const char[], std::string &); /* case/geometry.cpp */
PETSC_INTERN PetscErrorCode SPHRHSFunction_Private(TS, PetscReal, Vec, Vec, void *); /* sph/rates.cpp */
enum { SPH_RATES_ALL = 0, SPH_RATES_KICK = 1, SPH_RATES_DRIFT = 2 };
PETSC_INTERN PetscErrorCode SPHComputeRates_Private(SPH, PetscReal, const PetscReal *, PetscReal *, PetscInt);
PETSC_INTERN PetscErrorCode SPHComputeRatesVec_Private(SPH, PetscReal, Vec, Vec, PetscInt);
PETSC_INTERN PetscErrorCode SPHSolidReturn_Private(SPH, PetscReal *);
PETSC_INTERN PetscErrorCode SPHMaterialReduceStrength_Private(SPH, PetscReal); /* material/material.cpp */
PETSC_INTERN PetscErrorCode SPHFactorOfSafetySetFromOptions_Private(SPH, PetscOptionItems *); /* sph/fos.cpp */
PETSC_INTERN PetscErrorCode SPHFactorOfSafetyCheck_Private(SPH);
PETSC_INTERN PetscErrorCode SPHRefineSetFromOptions_Private(SPH, PetscOptionItems *); /* refine/refine.cpp */
PETSC_INTERN PetscErrorCode SPHRefineBodySetFromOptions_Private(SPH, SPHBody *);
PETSC_INTERN PetscErrorCode SPHRefineResolveDefaults_Private(SPH);
PETSC_INTERN PetscErrorCode SPHRefineInitFields_Private(SPH, PetscInt);
PETSC_INTERN PetscErrorCode SPHRefineApply_Private(SPH, PetscInt64 *);
PETSC_INTERN PetscReal      SPHRefineLevelH_Private(SPH, const SPHBody *, PetscInt);
PETSC_INTERN PetscReal      SPHRefineParticleSpacing_Private(SPH, const SPHBody *, PetscReal);
PETSC_INTERN void           SPHSwarmFields_Private(SPH, std::vector<const char *> &, PetscBool); /* partition/partition.cpp: the swarm's fields (PETSC_TRUE: with DMSwarm's rank and pid) */
#define TSSPHVERLET "sphverlet"
PETSC_INTERN PetscErrorCode TSCreate_SPHVerlet(TS);                  /* sph/verlet.cpp */
PETSC_INTERN PetscErrorCode SPHCreateKickRates_Private(SPH, Vec *); /* sph/verlet.cpp: a Vec for the kick's rates (dv/dt alone) */
PETSC_INTERN PetscErrorCode SPHPrepareStep_Private(SPH);             /* sph/solve.cpp */
PETSC_INTERN PetscErrorCode SPHOptionsSetFromOptions_Private(SPH);   /* sph/options.cpp */
PETSC_INTERN PetscErrorCode SPHOptionsKeepError_Private(MPI_Comm, int, const char *, const char *, PetscErrorCode, PetscErrorType, const char *, void *);
PETSC_INTERN PetscErrorCode SPHOptionsMisspelled_Private(const char[], std::string &);
PETSC_INTERN PetscErrorCode SPHValidateTSType_Private(SPH);
PETSC_INTERN PetscErrorCode SPHValidateOptions_Private(SPH);         /* sph/validate.cpp */
PETSC_INTERN PetscErrorCode SPHValidateSetUp_Private(SPH);
PETSC_INTERN PetscErrorCode SPHProbeSetUp_Private(SPH);              /* diagnostics/probe.cpp */
PETSC_INTERN PetscErrorCode SPHProbeRecord_Private(SPH);
PETSC_INTERN PetscErrorCode SPHHistoryRecord_Private(SPH);           /* diagnostics/diagnostics.cpp */
PETSC_INTERN PetscErrorCode SPHMonitorDefault_Private(SPH);
PETSC_INTERN PetscReal      SPHSolidSpacing_Private(SPH);
PETSC_INTERN PetscErrorCode SPHOutputVTK_Private(SPH);               /* io/vtk.cpp */
PETSC_INTERN PetscErrorCode SPHOutputHDF5_Private(SPH);              /* io/hdf5.cpp */
PETSC_INTERN PetscErrorCode SPHCheckpointRead_Private(SPH, const char[]); /* io/checkpoint.cpp */
PETSC_INTERN PetscErrorCode SPHComputePressure_Private(SPH, PetscReal *); /* io/output.cpp: owned pressure */
PETSC_INTERN PetscErrorCode SPHFileCommit_Private(MPI_Comm, const char[], const char[]); /* io/files.cpp */

/* Helpers */
/* Spread the low 21 (3D) or 32 (2D) bits of v so that they occupy every 3rd / 2nd bit. */
static inline uint64_t Spread2(uint64_t v)
{
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}
static inline uint64_t Spread3(uint64_t v)
{
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

static inline uint64_t SPHCellKey(PetscInt dim, const PetscInt c[3])
{
  if (dim == 2) return Spread2((uint64_t)c[0]) | (Spread2((uint64_t)c[1]) << 1);
  return Spread3((uint64_t)c[0]) | (Spread3((uint64_t)c[1]) << 1) | (Spread3((uint64_t)c[2]) << 2);
}

/* The owned particles [*i0, *i1) of the calling thread of an OpenMP parallel region over n of them:
   the split of the list build or the last balance (sph->thr_split: contiguous ranges of equal
   pair-loop time, in multiples of SPHPairBlock particles; src/partition/neighbours.cpp) where it
   was made for this many threads and particles, otherwise equal counts.
   Every threaded loop over the owned particles takes its share from here, so that a thread
   touches the same particles' state, records and rates in every loop of every step and their cache
   lines stay in its core's cache: with the pair loops' dynamic schedule and the other loops' static
   one each loop moved most lines to the other core (at 2 threads the record pack took 3.9x its
   CPU time of 1 thread, the drift's pair loop 1.46x). Per particle the work is the same, so the
   results do not depend on the split. */
/* The blocks of n owned particles [k b, (k + 1) b), b = SPHPairBlock(n), inside which a pass with
   Pass::kSym takes each pair once (src/sph/traverse.h). The threads' shares start at multiples of
   b, so the blocks, and the summation order, do not depend on the number of threads or the split.
   b is the largest of 256, 512 and 1024 that leaves at least 32 blocks: larger blocks take more of
   the pairs once (2D dam break 81% at 256, 91% at 1024; 3D 37% and 54%), smaller ones let the
   threads' shares balance on small cases (the 6,218 particles of the bar collapse in blocks of 1024
   ran 2 threads at 78% of 1 thread's speed against 91% in blocks of 256). */
#define SPH_PAIR_BLOCK_MAX 1024
static inline PetscInt SPHPairBlock(PetscInt n)
{
  PetscInt b = SPH_PAIR_BLOCK_MAX;
  while (b > 256 && n < 32 * b) b /= 2;
  return b;
}

static inline void SPHThreadRange(SPH sph, PetscInt n, PetscInt *i0, PetscInt *i1)
{
  const PetscInt nt = omp_get_num_threads(), t = omp_get_thread_num();
  if (sph->thr_split.size() == (size_t)nt + 1 && sph->thr_split[nt] == n) {
    *i0 = sph->thr_split[t];
    *i1 = sph->thr_split[t + 1];
    return;
  }
  const PetscInt b = SPHPairBlock(n), c = ((n + nt - 1) / nt + b - 1) / b * b; /* equal shares, whole blocks */
  *i0 = PetscMin(n, t * c);
  *i1 = PetscMin(n, (t + 1) * c);
}

/* The calling thread's share of the owned and ghost particles [0, nt) in a parallel region: its owned
   ones [*a0, *a0 + *na) by SPHThreadRange and ghosts [*g0, *g0 + *ng) in equal shares; a loop over
   k < na + ng takes p = k < na ? a0 + k : g0 + k - na. */
static inline void SPHThreadRangeWithGhosts(SPH sph, PetscInt nt, PetscInt *a0, PetscInt *na, PetscInt *g0, PetscInt *ng)
{
  PetscInt       a1;
  const PetscInt nghost = nt - sph->nown, T = omp_get_num_threads(), t = omp_get_thread_num(), c = (nghost + T - 1) / T;
  SPHThreadRange(sph, sph->nown, a0, &a1);
  *na = a1 - *a0;
  *g0 = sph->nown + PetscMin(nghost, t * c);
  *ng = sph->nown + PetscMin(nghost, (t + 1) * c) - *g0;
}

static inline PetscReal SPHTaitPressure(const SPHBodyParams *b, PetscReal rho)
{
  /* Tait (Batchelor 1967; Monaghan 1994): p = B ((rho/rho0)^gamma - 1) */
  const PetscReal r = rho / b->rho0;
  if (b->gamma == 7.0) {
    const PetscReal r2 = r * r, r4 = r2 * r2;
    return b->B * (r4 * r2 * r - 1.0);
  }
  return b->B * (PetscPowReal(r, b->gamma) - 1.0);
}
static inline PetscReal SPHTaitDensity(const SPHBodyParams *b, PetscReal p)
{
  return b->rho0 * PetscPowReal(1.0 + p / b->B, 1.0 / b->gamma);
}

#endif
