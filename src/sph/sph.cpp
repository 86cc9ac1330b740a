/* The SPH solver object: life cycle (Create / SetFromOptions / SetUp / View / Destroy) and queries. */
#include "sphimpl.h"
#include "../material/material.h"
#include <petscdmswarm.h>
#include <cctype>
#include <cstring>
#include <string>

PetscClassId  SPH_CLASSID;
PetscLogEvent SPH_Neighbours, SPH_Rates, SPH_Halo, SPH_Migrate, SPH_Sort, SPH_Output, SPH_Checkpoint, SPH_Setup;

const char *const SPHBodyKinds[] = {"fluid", "wall", "solid", "SPHBodyKind", "SPH_BODY_", NULL};
const char *const SPHShapes[]    = {"block", "tank", "cylinder", "sphere", "polygon", "extrusion", "profile", "heightmap", "stl", "SPHShape", "SPH_SHAPE_", NULL};
const char *const SPHWallSlips[] = {"noslip", "freeslip", "SPHWallSlip", "SPH_WALL_", NULL};

static PetscBool SPHPackageInitialized = PETSC_FALSE;

PetscErrorCode SPHFinalizePackage(void)
{
  PetscFunctionBegin;
  SPHPackageInitialized = PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHInitializePackage(void)
{
  PetscFunctionBegin;
  if (SPHPackageInitialized) PetscFunctionReturn(0);
  SPHPackageInitialized = PETSC_TRUE;
  PetscCall(PetscClassIdRegister("SPH solver", &SPH_CLASSID));
  PetscCall(PetscLogEventRegister("SPHSetUp", SPH_CLASSID, &SPH_Setup));
  PetscCall(PetscLogEventRegister("SPHNeighbours", SPH_CLASSID, &SPH_Neighbours));
  PetscCall(PetscLogEventRegister("SPHRates", SPH_CLASSID, &SPH_Rates));
  PetscCall(PetscLogEventRegister("SPHHalo", SPH_CLASSID, &SPH_Halo));
  PetscCall(PetscLogEventRegister("SPHMigrate", SPH_CLASSID, &SPH_Migrate));
  PetscCall(PetscLogEventRegister("SPHSort", SPH_CLASSID, &SPH_Sort));
  PetscCall(PetscLogEventRegister("SPHOutput", SPH_CLASSID, &SPH_Output));
  PetscCall(PetscLogEventRegister("SPHCheckpoint", SPH_CLASSID, &SPH_Checkpoint));
  PetscCall(TSRegister(TSSPHVERLET, TSCreate_SPHVerlet));
  PetscCall(PetscRegisterFinalize(SPHFinalizePackage));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHCreate(MPI_Comm comm, SPH *out)
{
  SPH sph;

  PetscFunctionBegin;
  PetscValidPointer(out, 2);
  PetscCall(SPHInitializePackage());
  PetscCall(PetscHeaderCreate(sph, SPH_CLASSID, "SPH", "SPH solver", "SPH", comm, SPHDestroy, SPHView));
  /* PetscHeaderCreate zeroes the C struct; placement-new the C++ members. */
  new (&sph->part.split) std::vector<uint64_t>();
  new (&sph->output_times) std::vector<PetscReal>();
  new (&sph->X) std::vector<PetscReal>();
  new (&sph->D) std::vector<PetscReal>();
  new (&sph->Q) std::vector<PetscReal>();
  new (&sph->M) std::vector<PetscReal>();
  new (&sph->H) std::vector<PetscReal>();
  new (&sph->B) std::vector<PetscInt>();
  new (&sph->nbr_off) std::vector<PetscInt>();
  new (&sph->nbr_idx) std::vector<PetscInt>();
  new (&sph->nbr_woff) std::vector<PetscInt>();
  new (&sph->thr_split) std::vector<PetscInt>();
  new (&sph->thr_time) std::vector<double>();
  new (&sph->thr_rate) std::vector<double>();
  new (&sph->nbr_widx) std::vector<PetscInt>();
  new (&sph->keys) std::vector<uint64_t>();
  new (&sph->cell_off) std::vector<PetscInt>();
  new (&sph->cell_idx) std::vector<PetscInt>();
  new (&sph->tmpi) std::vector<PetscInt>();
  new (&sph->fieldbuf) std::vector<PetscReal>();
  new (&sph->history) std::vector<PetscReal>();
  new (&sph->X0) std::vector<PetscReal>();
  new (&sph->ghost_shift) std::vector<std::pair<PetscInt, PetscInt>>();
  new (&sph->probe_history) std::vector<PetscReal>();
  new (&sph->Ug) std::vector<PetscReal>();
  new (&sph->fos_trial_F) std::vector<PetscReal>();
  new (&sph->fos_trial_disp) std::vector<PetscReal>();
  new (&sph->fos_trial_creep) std::vector<PetscReal>();
  new (&sph->fos_trial_failed) std::vector<int>();
  new (&sph->extra_outputs) std::vector<std::pair<std::string, PetscInt>>();
  new (&sph->Gv) std::vector<PetscReal>();
  sph->rebuild = PETSC_TRUE;
  sph->dim                 = 2;
  sph->cfl                 = 0.5;
  sph->failure_eps         = 0.1;
  sph->av_expansion        = PETSC_TRUE;
  sph->art_n               = 4;
  sph->cfl_force           = 0.25;
  sph->dt_max              = PETSC_MAX_REAL;
  sph->dt_fixed            = -1;
  sph->av_alpha            = 0.02;
  sph->av_beta             = 0.0;
  sph->delta               = 0.1;
  sph->skin                = 0.1;
  sph->nbr_classes         = PETSC_TRUE;
  sph->pair_once           = PETSC_TRUE;
  sph->end_time            = -1;
  sph->max_steps           = PETSC_MAX_INT;
  sph->sort_interval       = 25;
  sph->rebalance_threshold = 1.10;
  sph->output_interval     = -1;
  sph->output_vtk          = PETSC_TRUE;
  sph->output_hdf5         = PETSC_TRUE;
  sph->checkpoint_interval = 0;
  sph->nlocal_ts           = -1;
  sph->strength_factor     = 1.0;
  sph->strength_option     = 1.0;
  sph->fos_bracket[0]      = 0.5;
  sph->fos_bracket[1]      = 3.0;
  sph->fos_tolerance       = 0.01;
  sph->fos_final           = PETSC_TRUE;
  sph->unit_state          = MPI_DATATYPE_NULL;
  sph->unit_derived        = MPI_DATATYPE_NULL;
  sph->unit_grad           = MPI_DATATYPE_NULL;
  sph->options_strict      = PETSC_TRUE;
  sph->monitored_step      = -1;
  sph->refine_eps          = -1; /* the kernel's default, from the error and stability maps */
  sph->refine_alpha        = -1;
  sph->refine_interval     = 1;
  sph->refine_checked      = -1;
  PetscCall(PetscStrcpy(sph->refine_pattern_name, "lattice"));
  PetscCall(PetscStrcpy(sph->kernel_type, "cubic"));
  PetscCall(PetscStrcpy(sph->output_dir, "output"));
  sph->friction_length = 2.0;
  sph->friction_rest   = 100.0;
  sph->gradient_correction_auto = -1;
  *out = sph;
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHBodySetFromOptions(SPH sph, SPHBody *b, PetscReal dp_default, PetscReal hfac_default)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscInt  n;
  PetscBool set;
  char      opt[128];
  PetscInt  kind = SPH_BODY_FLUID, slip = SPH_WALL_NOSLIP;

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(b->prefix, sizeof(b->prefix), "%s_", b->name));
  b->dp       = dp_default;
  b->hfac     = hfac_default;
  b->layers   = -1;
  b->open_top = PETSC_TRUE;
  b->p.tan_delta = -1.0; /* walls only: -friction_angle */
  b->p.adhesion  = 0.0;
  for (PetscInt d = 0; d < 3; d++) b->p.rv[d] = b->p.rw[d] = b->p.rc[d] = 0.0;
  PetscCall(PetscStrcpy(b->material, "fluid"));
  PetscCall(SPHBodyReadGeometry_Private(sph, b, PETSC_TRUE));
  PetscOptionsBegin(comm, b->prefix, "Body", "SPH");
  PetscCall(PetscOptionsEList("-type", "What the body's particles are: fluid, wall or solid (soil, elastic)", "None", SPHBodyKinds, 3, SPHBodyKinds[kind], &kind, NULL));
  PetscCall(PetscOptionsReal("-dp", "Particle spacing [m]", "None", b->dp, &b->dp, &set));
  /* the message names the option the value came from: the body's own, or the case's default */
  PetscCall(PetscSNPrintf(opt, sizeof(opt), set ? "-%sdp" : "-sph_dp", b->prefix));
  if (!set) {
    PetscBool dflt;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-sph_dp", &dflt));
    PetscCheck(dflt, comm, PETSC_ERR_ARG_WRONG, "body %s: no particle spacing: give -sph_dp or -%sdp (m)", b->name, b->prefix);
  }
  PetscCheck(b->dp > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g m must be > 0 (the particle spacing)", b->name, opt, (double)b->dp);
  {
    PetscReal ext = PETSC_MAX_REAL;
    for (PetscInt d = 0; d < sph->dim; d++) ext = PetscMin(ext, sph->domain_hi[d] - sph->domain_lo[d]);
    PetscCheck(b->dp <= ext, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g m is larger than the domain (its smallest extent is %g m)", b->name, opt, (double)b->dp, (double)ext);
  }
  PetscCall(PetscOptionsReal("-h_factor", "Smoothing length over particle spacing h/dp [-]", "None", b->hfac, &b->hfac, &set));
  PetscCall(PetscSNPrintf(opt, sizeof(opt), set ? "-%sh_factor" : "-sph_h_factor", b->prefix));
  PetscCheck(b->hfac > 0 && b->hfac <= 10, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g is outside (0, 10] (the smoothing length over the spacing)", b->name, opt, (double)b->hfac);
  n = sph->dim;
  PetscCall(PetscOptionsRealArray("-velocity", "Initial (fluid) or prescribed (wall) velocity [m/s]", "None", b->velocity, &n, NULL));
  if (kind == SPH_BODY_SOLID) {
    PetscBool mset;
    char help[256];
    b->material[0] = 0;
    PetscCall(PetscSNPrintf(help, sizeof(help), "Material model of a solid (required): %s", SPHMaterialSolidTypeList_Private()));
    PetscCall(PetscOptionsString("-material", help, "None", b->material, b->material, sizeof(b->material), &mset));
    PetscCheck(mset && b->material[0], comm, PETSC_ERR_ARG_WRONG, "body %s is a solid without a material: set -%smaterial to one of %s", b->name, b->prefix, SPHMaterialSolidTypeList_Private());
  }
  if (kind == SPH_BODY_FLUID) {
    PetscCall(PetscOptionsString("-material", "Material type (fluid)", "None", b->material, b->material, sizeof(b->material), NULL));
    PetscCall(PetscOptionsBool("-hydrostatic", "Start from the hydrostatic density below the block top", "None", b->hydrostatic, &b->hydrostatic, NULL));
  } else if (kind == SPH_BODY_SOLID) {
    b->hydrostatic = PETSC_TRUE;
    PetscCall(PetscOptionsBool("-geostatic", "Start from the geostatic stress (sigma_v = -rho0 g depth, sigma_h = K0 sigma_v, see -k0; a plain block under gravity tilted off the last axis: the equilibrium of a layer below its top, with the shear sigma_(i,last) = rho0 g_i depth)", "None", b->hydrostatic, &b->hydrostatic, NULL));
    PetscBool fixed = PETSC_FALSE;
    PetscCall(PetscOptionsBool("-fixed", "Hold the particles in place (v = 0) while their stress follows the neighbours' motion: a clamp of the same material (e.g. a cantilever's built-in end)", "None", fixed, &fixed, NULL));
    b->p.fixed = fixed;
    {
      static const char *const axes[] = {"x", "y", "z", "SPHAxis", "SPH_AXIS_", NULL};
      PetscBool                mset;
      b->mode_dir = sph->dim - 1;
      PetscCall(PetscOptionsReal("-mode_velocity", "Initial velocity of a cantilever along x in its first bending mode (Euler-Bernoulli, k L = 1.875104): the tip velocity [m/s] (0: none)", "None", b->mode_velocity, &b->mode_velocity, &mset));
      if (mset && b->mode_velocity != 0) {
        PetscReal L = -1;
        b->mode_root = b->lower[0];
        PetscCall(PetscOptionsReal("-mode_root", "Clamped root of the cantilever of -mode_velocity (x) [m] (default: the body's lower x)", "None", b->mode_root, &b->mode_root, NULL));
        PetscCall(PetscOptionsReal("-mode_length", "Free length of the cantilever of -mode_velocity from -mode_root [m] (required with -mode_velocity)", "None", L, &L, &set));
        PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%smode_length", b->prefix));
        PetscCheck(set && L > 0 && PetscIsNormalReal(L), comm, PETSC_ERR_ARG_WRONG, "body %s: -%smode_velocity needs %s > 0 (the free length), got %g", b->name, b->prefix, opt, (double)L);
        PetscCheck(PetscIsNormalReal(b->mode_velocity), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%smode_velocity %g is not finite", b->name, b->prefix, (double)b->mode_velocity);
        b->mode_length = L;
        PetscCall(PetscOptionsEList("-mode_direction", "Transverse direction of the mode of -mode_velocity: y or z (default: the last axis)", "None", axes, sph->dim, axes[b->mode_dir], &b->mode_dir, NULL));
        PetscCheck(b->mode_dir > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%smode_direction x is the cantilever's axis, not a transverse direction", b->name, b->prefix);
      }
    }
    for (PetscInt d = 0; d < sph->dim; d++)
      PetscCheck(!fixed || b->velocity[d] == 0, comm, PETSC_ERR_ARG_INCOMP, "body %s: -%sfixed holds the particles at rest, but -%svelocity[%" PetscInt_FMT "] is %g", b->name, b->prefix, b->prefix, d, (double)b->velocity[d]);
  } else if (kind == SPH_BODY_WALL) {
    PetscReal rho = -1;
    PetscCall(PetscOptionsEList("-wall_slip", "Wall condition for the fluid: noslip or freeslip", "None", SPHWallSlips, 2, SPHWallSlips[slip], &slip, NULL));
    {
      PetscReal delta = -1, ca = 0;
      PetscBool dset, cset;
      PetscCall(PetscOptionsReal("-friction_angle", "Interface friction angle delta of the wall against solids: Coulomb's law, the wall's tangential traction at most c_a + tan(delta) sigma_n, sticking below it; 0: smooth; unset: the -wall_slip condition [deg]", "None", delta, &delta, &dset));
      PetscCall(PetscOptionsReal("-adhesion", "Interface adhesion c_a of the wall against solids, with -friction_angle (undrained clay: c_a = c_u for a rough wall) [Pa]", "None", ca, &ca, &cset));
      PetscCheck(!dset || (delta >= 0 && delta < 90), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sfriction_angle %g is outside [0, 90) (degrees)", b->name, b->prefix, (double)delta);
      PetscCheck(!cset || (ca >= 0 && PetscIsNormalReal(ca + 1.0)), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sadhesion %g must be finite and >= 0 (Pa)", b->name, b->prefix, (double)ca);
      PetscCheck(!cset || dset, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sadhesion needs -%sfriction_angle (the interface's Coulomb law)", b->name, b->prefix, b->prefix);
      b->p.tan_delta = dset ? PetscTanReal(delta * PETSC_PI / 180.0) : -1.0;
      b->p.adhesion  = ca;
    }
    PetscCall(PetscOptionsInt("-layers", "Number of wall particle layers of a tank, and of a wall from a shape other than block (default: enough to fill the kernel support)", "None", b->layers, &b->layers, &set));
    PetscCheck(!set || (b->layers >= 1 && b->layers <= 100), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%slayers %" PetscInt_FMT " is outside [1, 100]", b->name, b->prefix, b->layers);
    PetscCall(PetscOptionsBool("-open_top", "Tank without a lid", "None", b->open_top, &b->open_top, NULL));
    PetscCall(PetscOptionsReal("-density", "Reference density of the wall particles' mass, normally the fluid's [kg/m^3] (required)", "None", rho, &rho, &set));
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%sdensity", b->prefix));
    PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option %s (kg/m^3)", b->name, opt);
    PetscCheck(rho > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be > 0", b->name, opt, (double)rho);
    b->p.rho0 = rho;
  }
  PetscOptionsEnd();
  b->p.rigid = 0;
  if (kind == SPH_BODY_WALL) PetscCall(SPHRigidBodySetFromOptions_Private(sph, b, (PetscInt)(b - sph->bodies)));
  b->kind   = (SPHBodyKind)kind;
  b->p.dp   = b->dp;
  b->p.kind = kind;
  b->p.slip = slip;
  if (kind == SPH_BODY_WALL) {
    if (b->layers < 0) b->layers = (PetscInt)PetscCeilReal(2.0 * b->hfac - 1e-9);
    PetscCheck(b->layers >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%slayers %" PetscInt_FMT " must be >= 1", b->name, b->prefix, b->layers);
  } else {
    PetscCheck(b->shape != SPH_SHAPE_TANK, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape tank is only for walls (-%stype wall)", b->name, b->prefix, b->prefix);
    if (kind == SPH_BODY_SOLID) {
      PetscBool isfluid;
      PetscCall(PetscStrcmp(b->material, "fluid", &isfluid));
      PetscCheck(!isfluid, comm, PETSC_ERR_ARG_WRONG, "body %s: -%smaterial fluid is not a solid material (%s)", b->name, b->prefix, SPHMaterialSolidTypeList_Private());
    } else {
      PetscBool isfluid;
      PetscCall(PetscStrcmp(b->material, "fluid", &isfluid));
      PetscCheck(isfluid, comm, PETSC_ERR_ARG_WRONG, "body %s: -%smaterial %s: a fluid body (-%stype fluid) takes the material fluid", b->name, b->prefix, b->material, b->prefix);
    }
    PetscCall(SPHMaterialSetFromOptions_Private(sph, b));
    if (kind == SPH_BODY_SOLID) {
      /* b->k0 holds the model's default (DefaultK0: Jaky's 1 - sin(phi) for the frictional soils,
         the laterally confined elastic nu/(1 - nu) for the elastic solid) */
      PetscOptionsBegin(comm, b->prefix, "Solid body: geostatic start", "SPH"); /* a new title: -help prints a (prefix, title) once */
      PetscCall(PetscOptionsReal("-k0", "Lateral earth pressure coefficient of the geostatic start sigma_h/sigma_v [-] (default: 1 - sin(phi) for Drucker-Prager and Mohr-Coulomb, nu/(1 - nu) for elastic)", "None", b->k0, &b->k0, NULL));
      PetscOptionsEnd();
      PetscCheck(b->k0 > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sk0 %g must be > 0", b->name, b->prefix, (double)b->k0);
    }
  }
  PetscCall(SPHRefineBodySetFromOptions_Private(sph, b));
  PetscCall(SPHBodyCheckDomain_Private(sph, b));
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHSetFromOptions_Read(SPH);

/* An error while reading the options (a required option missing, say) may come from a misspelled
   one: the message then also names the unknown options that look like a known name. */
PetscErrorCode SPHSetFromOptions(SPH sph)
{
  PetscErrorCode ierr;
  char           msg[1024] = "";

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCall(PetscPushErrorHandler(SPHOptionsKeepError_Private, msg));
  ierr = SPHSetFromOptions_Read(sph);
  PetscCall(PetscPopErrorHandler());
  if (ierr) {
    std::string hint;
    PetscCall(SPHOptionsMisspelled_Private(msg, hint));
    SETERRQ(PetscObjectComm((PetscObject)sph), ierr, "%s%s", msg, hint.c_str());
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode SPHSetFromOptions_Read(SPH sph)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscInt  n, ntypes;
  PetscBool set, flg;
  PetscReal dp = -1, hfac = 1.3;
  char     *names[SPH_MAX_BODIES];
  const char **ktypes;
  char      formats[128] = "vtk,hdf5";

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCall(SPHKernelGetTypes(&ntypes, &ktypes));
  PetscCall(SPHOptionsSetFromOptions_Private(sph));
  PetscObjectOptionsBegin((PetscObject)sph);
  PetscOptionsHeadBegin(PetscOptionsObject, "Domain and physics");
  PetscCall(PetscOptionsInt("-sph_dim", "Spatial dimension (2: plane, 3)", "None", sph->dim, &sph->dim, NULL));
  PetscCheck(sph->dim == 2 || sph->dim == 3, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_dim %" PetscInt_FMT " must be 2 or 3", sph->dim);
  n = sph->dim;
  PetscCall(PetscOptionsRealArray("-sph_domain_lower", "Lower corner of the domain [m] (required); particles leaving the domain are removed", "None", sph->domain_lo, &n, &set));
  PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "missing required option -sph_domain_lower (m, %" PetscInt_FMT " values)", sph->dim);
  PetscCheck(n == sph->dim, comm, PETSC_ERR_ARG_SIZ, "-sph_domain_lower has %" PetscInt_FMT " values, -sph_dim is %" PetscInt_FMT, n, sph->dim);
  n = sph->dim;
  PetscCall(PetscOptionsRealArray("-sph_domain_upper", "Upper corner of the domain [m] (required)", "None", sph->domain_hi, &n, &set));
  PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "missing required option -sph_domain_upper (m, %" PetscInt_FMT " values)", sph->dim);
  PetscCheck(n == sph->dim, comm, PETSC_ERR_ARG_SIZ, "-sph_domain_upper has %" PetscInt_FMT " values, -sph_dim is %" PetscInt_FMT, n, sph->dim);
  for (PetscInt d = 0; d < sph->dim; d++) PetscCheck(sph->domain_hi[d] > sph->domain_lo[d], comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_domain_upper[%" PetscInt_FMT "] %g is not above -sph_domain_lower %g", d, (double)sph->domain_hi[d], (double)sph->domain_lo[d]);
  {
    char per[64] = "";
    PetscCall(PetscOptionsString("-sph_periodic", "Periodic directions, comma separated (x, y, z): the domain's length along each is the period; particles leaving one side re-enter at the other", "None", per, per, sizeof(per), &set));
    for (PetscInt d = 0; d < 3; d++) sph->periodic[d] = PETSC_FALSE;
    if (set) {
      const char *c = per;
      while (*c) {
        const char a = *c;
        PetscCheck((a == 'x' || a == 'y' || (a == 'z' && sph->dim == 3)) && (c[1] == ',' || !c[1]), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_periodic %s: give directions among %s, comma separated", per, sph->dim == 3 ? "x, y, z" : "x, y");
        PetscCheck(!sph->periodic[a - 'x'], comm, PETSC_ERR_ARG_WRONG, "-sph_periodic %s: direction %c given twice", per, a);
        sph->periodic[a - 'x'] = PETSC_TRUE;
        c += c[1] ? 2 : 1;
      }
      PetscCheck(sph->periodic[0] || sph->periodic[1] || sph->periodic[2], comm, PETSC_ERR_ARG_WRONG, "-sph_periodic needs a direction (x, y%s)", sph->dim == 3 ? ", z" : "");
    }
  }
  n = sph->dim;
  PetscCall(PetscOptionsRealArray("-sph_gravity", "Gravity vector [m/s^2]", "None", sph->gravity, &n, NULL));
  PetscCall(PetscOptionsEList("-sph_kernel_type", "Smoothing kernel", "None", ktypes, ntypes, sph->kernel_type, &n, &flg));
  if (flg) PetscCall(PetscStrcpy(sph->kernel_type, ktypes[n]));
  PetscCall(PetscOptionsReal("-sph_dp", "Default particle spacing of the bodies [m]", "None", dp, &dp, NULL));
  PetscCall(PetscOptionsReal("-sph_h_factor", "Default smoothing length over spacing h/dp [-]", "None", hfac, &hfac, NULL));
  PetscCall(PetscOptionsReal("-sph_av_alpha", "Monaghan artificial viscosity alpha [-]", "None", sph->av_alpha, &sph->av_alpha, NULL));
  PetscCall(PetscOptionsReal("-sph_av_beta", "Monaghan artificial viscosity beta [-]", "None", sph->av_beta, &sph->av_beta, NULL));
  PetscCheck(sph->av_alpha >= 0 && sph->av_beta >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_av_alpha %g and -sph_av_beta %g must be >= 0", (double)sph->av_alpha, (double)sph->av_beta);
  PetscCall(PetscOptionsReal("-sph_delta", "delta-SPH density diffusion coefficient (Molteni & Colagrossi 2009, Fourtakas 2019 hydrostatic correction; 0: off) [-]", "None", sph->delta, &sph->delta, NULL));
  PetscCheck(sph->delta >= 0 && sph->delta <= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_delta %g is outside [0, 1]", (double)sph->delta);
  PetscCall(PetscOptionsReal("-sph_damping_coefficient", "Velocity damping rate during relaxation, a -= coeff v [1/s]", "None", sph->damping_coeff, &sph->damping_coeff, NULL));
  PetscCall(PetscOptionsReal("-sph_damping_end_time", "Time at which the velocity damping stops [s]", "None", sph->damping_end, &sph->damping_end, NULL));
  PetscCall(PetscOptionsBool("-sph_kinetic_damping", "Kinetic damping until -sph_damping_end_time: every velocity is set to 0 whenever the kinetic energy passes a peak (dynamic relaxation to a static equilibrium; slopes, cuts)", "None", sph->kinetic_damping, &sph->kinetic_damping, NULL));
  PetscCheck(sph->damping_coeff >= 0 && PetscIsNormalReal(sph->damping_coeff + 1), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_damping_coefficient %g must be a finite number >= 0", (double)sph->damping_coeff);
  PetscCheck((sph->damping_coeff == 0 && !sph->kinetic_damping) || sph->damping_end > 0, comm, PETSC_ERR_ARG_WRONG, "%s needs -sph_damping_end_time > 0 (the time the damping stops), got %g", sph->kinetic_damping ? "-sph_kinetic_damping" : "-sph_damping_coefficient", (double)sph->damping_end);
  PetscOptionsHeadEnd();

  PetscOptionsHeadBegin(PetscOptionsObject, "Time stepping");
  PetscCall(PetscOptionsReal("-sph_end_time", "Final time [s] (required)", "None", sph->end_time, &sph->end_time, &set));
  PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "missing required option -sph_end_time (s)");
  PetscCheck(sph->end_time > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_end_time %g must be > 0", (double)sph->end_time);
  PetscCall(PetscOptionsInt("-sph_max_steps", "Largest number of steps", "None", sph->max_steps, &sph->max_steps, NULL));
  PetscCall(PetscOptionsBool("-sph_av_expansion", "Solids: the linear artificial-viscosity term damps separating pairs as well (a viscosity, not only a shock switch)", "None", sph->av_expansion, &sph->av_expansion, NULL));
  PetscCall(PetscOptionsReal("-sph_artificial_stress", "Solids: artificial stress epsilon against the tensile instability (Monaghan 2000, Gray et al. 2001; 0.3 typical, 0: off) [-]", "None", sph->art_eps, &sph->art_eps, NULL));
  PetscCheck(sph->art_eps >= 0 && sph->art_eps <= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_artificial_stress %g is outside [0, 1]", (double)sph->art_eps);
  PetscCall(PetscOptionsReal("-sph_artificial_stress_n", "Solids: exponent n of f = W(r)/W(dp) in the artificial stress [-]", "None", sph->art_n, &sph->art_n, NULL));
  PetscCheck(sph->art_n > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_artificial_stress_n %g must be > 0", (double)sph->art_n);
  PetscCall(PetscOptionsReal("-sph_friction_slip_length", "Interface friction: the slip over which the friction law's normal stress follows the soil's, in smoothing lengths (the Prakash-Clifton law; its rate is (|v_t|/l + c/N)/h) [-]", "None", sph->friction_length, &sph->friction_length, NULL));
  PetscCheck(sph->friction_length > 0 && sph->friction_length <= 1e3, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_friction_slip_length %g is outside (0, 1000] (smoothing lengths)", (double)sph->friction_length);
  PetscCall(PetscOptionsReal("-sph_friction_rest_time", "Interface friction: the time over which the friction law's normal stress follows the soil's without slip, in acoustic times h/c (its rate is (|v_t|/l + c/N)/h) [-]", "None", sph->friction_rest, &sph->friction_rest, NULL));
  PetscCheck(sph->friction_rest > 0 && sph->friction_rest <= 1e6, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_friction_rest_time %g is outside (0, 1e6] (acoustic times h/c)", (double)sph->friction_rest);
  PetscCall(PetscOptionsReal("-sph_hourglass", "Solids: hourglass stiffness xi, each solid pair resists the part of its relative displacement that the displacement gradient does not predict with xi (G_i + G_j) (0: off; elastic beams: 0.01 in plane strain, 0.005 in 3D, the values that converge in doc/validation.md section 6) [-]", "None", sph->hourglass, &sph->hourglass, NULL));
  PetscCheck(sph->hourglass >= 0 && sph->hourglass <= 10, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_hourglass %g is outside [0, 10]", (double)sph->hourglass);
  PetscCall(PetscOptionsBool("-sph_gradient_correction", "Solids: velocity gradient with the corrected kernel gradient G^-1 grad W (exact for linear fields, also at free surfaces; on by itself when a wall with a friction angle turns, unless given)", "None", sph->gradient_correction, &sph->gradient_correction, &sph->gradient_correction_set));
  PetscCall(PetscOptionsReal("-sph_cfl", "Courant number: dt <= cfl h/(c + |v|) [-], in (0, 1]", "None", sph->cfl, &sph->cfl, NULL));
  PetscCheck(sph->cfl > 0 && sph->cfl <= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_cfl %g is outside (0, 1]", (double)sph->cfl);
  PetscCall(PetscOptionsReal("-sph_cfl_force", "Force condition: dt <= cfl_force sqrt(h/|a|) [-], in (0, 1]", "None", sph->cfl_force, &sph->cfl_force, NULL));
  PetscCheck(sph->cfl_force > 0 && sph->cfl_force <= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_cfl_force %g is outside (0, 1]", (double)sph->cfl_force);
  PetscCall(PetscOptionsReal("-sph_dt_max", "Largest time step [s]", "None", sph->dt_max, &sph->dt_max, NULL));
  PetscCheck(sph->dt_max > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_dt_max %g must be > 0", (double)sph->dt_max);
  PetscCall(PetscOptionsReal("-sph_dt", "Fixed time step [s] (default: from the CFL, viscous, force and neighbour-skin conditions, every step)", "None", sph->dt_fixed, &sph->dt_fixed, &set));
  PetscCheck(!set || sph->dt_fixed > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_dt %g must be > 0", (double)sph->dt_fixed);
  PetscOptionsHeadEnd();

  PetscOptionsHeadBegin(PetscOptionsObject, "Parallel and neighbour search");
  PetscCall(PetscOptionsReal("-sph_skin", "Neighbour search margin as a fraction of the support radius [-]", "None", sph->skin, &sph->skin, NULL));
  PetscCheck(sph->skin > 0 && sph->skin <= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_skin %g is outside (0, 1]", (double)sph->skin);
  PetscCall(PetscOptionsBool("-sph_pair_once", "Pair loops take a pair once where both particles lie in the same block of 256-1024 consecutive owned particles (antisymmetric terms, added to both); false: every pair from each side (the same results to round-off, slower)", "None", sph->pair_once, &sph->pair_once, NULL));
  PetscCall(PetscOptionsBool("-sph_neighbour_classes", "Neighbour search with one cell grid per class of smoothing length when h varies by 1.5x or more (refinement); false: one grid of the largest h for every particle", "None", sph->nbr_classes, &sph->nbr_classes, NULL));
  PetscCall(PetscOptionsInt("-sph_sort_interval", "Steps between re-sorts of the particles in Morton order", "None", sph->sort_interval, &sph->sort_interval, NULL));
  PetscCheck(sph->sort_interval >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_sort_interval %" PetscInt_FMT " must be >= 1", sph->sort_interval);
  PetscCall(PetscOptionsReal("-sph_partition_rebalance_threshold", "Rebalance when max/mean particles per rank exceeds this [-]", "None", sph->rebalance_threshold, &sph->rebalance_threshold, NULL));
  PetscCheck(sph->rebalance_threshold >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_partition_rebalance_threshold %g must be >= 1", (double)sph->rebalance_threshold);
  PetscOptionsHeadEnd();

  PetscOptionsHeadBegin(PetscOptionsObject, "Output");
  PetscCall(PetscOptionsString("-sph_output_dir", "Directory for output and checkpoints", "None", sph->output_dir, sph->output_dir, sizeof(sph->output_dir), NULL));
  PetscCall(PetscOptionsReal("-sph_output_interval", "Simulated time between output steps [s] (<= 0: none)", "None", sph->output_interval, &sph->output_interval, NULL));
  PetscCall(PetscOptionsString("-sph_output_format", "Output formats, comma separated: vtk, hdf5", "None", formats, formats, sizeof(formats), NULL));
  {
    char *tok, *save = NULL, buf[128];
    PetscCall(PetscStrcpy(buf, formats));
    sph->output_vtk = sph->output_hdf5 = PETSC_FALSE;
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
      PetscBool isvtk, ish5;
      PetscCall(PetscStrcmp(tok, "vtk", &isvtk));
      PetscCall(PetscStrcmp(tok, "hdf5", &ish5));
      PetscCheck(isvtk || ish5, comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "-sph_output_format %s: %s is not an output format (vtk, hdf5)", formats, tok);
      if (isvtk) sph->output_vtk = PETSC_TRUE;
      if (ish5) sph->output_hdf5 = PETSC_TRUE;
    }
  }
  PetscCall(PetscOptionsInt("-sph_checkpoint_interval", "Steps between checkpoints (0: none)", "None", sph->checkpoint_interval, &sph->checkpoint_interval, NULL));
  PetscCheck(sph->checkpoint_interval >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_checkpoint_interval %" PetscInt_FMT " must be >= 0", sph->checkpoint_interval);
  PetscCall(PetscOptionsString("-sph_restart", "Checkpoint file to continue from", "None", sph->restart_file, sph->restart_file, sizeof(sph->restart_file), NULL));
  PetscCall(PetscOptionsString("-sph_summary", "Write a JSON summary to this file at the end", "None", sph->summary_file, sph->summary_file, sizeof(sph->summary_file), NULL));
  PetscCall(PetscOptionsReal("-sph_failure_plastic_strain", "Equivalent plastic strain bounding the failure line of the summary [-]", "SPHComputeFailureLine", sph->failure_eps, &sph->failure_eps, NULL));
  PetscCheck(sph->failure_eps >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_failure_plastic_strain %g must be >= 0", (double)sph->failure_eps);
  n = 3;
  PetscCall(PetscOptionsRealArray("-sph_probe", "Follow the moving particle nearest this point [m] and record its displacement every step (summary: probe)", "SPHGetProbe", sph->probe_point, &n, &sph->probe_set));
  PetscCheck(!sph->probe_set || n == sph->dim, comm, PETSC_ERR_ARG_SIZ, "-sph_probe has %" PetscInt_FMT " values, -sph_dim is %" PetscInt_FMT, n, sph->dim);
  PetscCall(PetscOptionsInt("-sph_monitor", "Print a progress line (step, t, dt, N, mass, kinetic energy, elapsed, ETA) every this many steps (0: off)", "SPHMonitorSet", sph->monitor_interval, &sph->monitor_interval, NULL));
  PetscCall(SPHRigidSetFromOptions_Private(sph, PetscOptionsObject));
  PetscOptionsHeadEnd();

  PetscOptionsHeadBegin(PetscOptionsObject, "Dynamic refinement (the criteria: -<body>_refine)");
  PetscCall(SPHRefineSetFromOptions_Private(sph, PetscOptionsObject));
  PetscOptionsHeadEnd();

  PetscOptionsHeadBegin(PetscOptionsObject, "Factor of safety by strength reduction");
  PetscCall(SPHFactorOfSafetySetFromOptions_Private(sph, PetscOptionsObject));
  PetscOptionsHeadEnd();

  PetscOptionsHeadBegin(PetscOptionsObject, "Bodies");
  n = SPH_MAX_BODIES;
  PetscCall(PetscOptionsStringArray("-sph_bodies", "Names of the bodies; each body reads its options with prefix -<name>_ (required)", "None", names, &n, &set));
  PetscCheck(set && n > 0, comm, PETSC_ERR_ARG_WRONG, "missing required option -sph_bodies (comma-separated body names)");
  {
    char    *snames[SPH_MAX_BODIES];
    PetscInt ns = SPH_MAX_BODIES;
    PetscCall(PetscOptionsStringArray("-sph_shapes", "Names of cutting shapes: regions without particles that bodies remove from themselves (-<body>_subtract); each reads -<name>_shape and its options", "None", snames, &ns, &flg));
    sph->nshapes = flg ? ns : 0;
    for (PetscInt k = 0; k < sph->nshapes; k++) {
      PetscCall(PetscStrncpy(sph->shapes[k].name, snames[k], sizeof(sph->shapes[k].name)));
      PetscCall(PetscFree(snames[k]));
    }
  }
  PetscCall(PetscOptionsString("-sph_case_directory", "Directory in which relative file names of the case (-<body>_file) are also looked for (gsph: the case file's directory)", "None", sph->case_dir, sph->case_dir, sizeof(sph->case_dir), NULL));
  PetscOptionsHeadEnd();
  PetscOptionsEnd();

  for (PetscInt b = 0; b < sph->nbodies; b++) SPHBodyDestroyGeometry_Private(&sph->bodies[b]); /* a second SPHSetFromOptions */
  sph->nbodies = n;
  for (PetscInt b = 0; b < n; b++) {
    PetscCall(PetscStrncpy(sph->bodies[b].name, names[b], sizeof(sph->bodies[b].name)));
    PetscCall(PetscFree(names[b]));
  }
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    PetscCheck(sph->bodies[b].name[0], comm, PETSC_ERR_ARG_WRONG, "-sph_bodies: body %" PetscInt_FMT " has an empty name", b);
    for (const char *c = sph->bodies[b].name; *c; c++) /* the name is the prefix of the body's options */
      PetscCheck(isalnum((unsigned char)*c) || *c == '_', comm, PETSC_ERR_ARG_WRONG, "-sph_bodies: the body name %s has a character other than a letter, a digit or _", sph->bodies[b].name);
    for (PetscInt c = 0; c < b; c++) PetscCheck(strcmp(sph->bodies[b].name, sph->bodies[c].name), comm, PETSC_ERR_ARG_WRONG, "-sph_bodies lists the body %s twice", sph->bodies[b].name);
  }
  for (PetscInt k = 0; k < sph->nshapes; k++) {
    SPHBody *sh = &sph->shapes[k];
    for (PetscInt b = 0; b < sph->nbodies; b++) PetscCheck(strcmp(sh->name, sph->bodies[b].name), comm, PETSC_ERR_ARG_WRONG, "-sph_shapes %s: a body (-sph_bodies) has the same name", sh->name);
    for (PetscInt c = 0; c < k; c++) PetscCheck(strcmp(sh->name, sph->shapes[c].name), comm, PETSC_ERR_ARG_WRONG, "-sph_shapes lists the shape %s twice", sh->name);
    PetscCall(PetscSNPrintf(sh->prefix, sizeof(sh->prefix), "%s_", sh->name));
    PetscCall(SPHBodyReadGeometry_Private(sph, sh, PETSC_FALSE));
  }
  sph->refine = PETSC_FALSE;
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    PetscCall(SPHBodySetFromOptions(sph, &sph->bodies[b], dp, hfac));
    sph->bparams[b] = sph->bodies[b].p;
    if (sph->bodies[b].refine.criterion != SPH_REFINE_NONE) sph->refine = PETSC_TRUE;
  }
  PetscCall(SPHRefineResolveDefaults_Private(sph));
  {
    PetscBool moving = PETSC_FALSE;
    for (PetscInt b = 0; b < sph->nbodies; b++) {
      PetscCall(SPHBodyResolveCuts_Private(sph, &sph->bodies[b], sph->bodies[b].subtract));
      if (sph->bodies[b].kind != SPH_BODY_WALL) moving = PETSC_TRUE;
    }
    PetscCheck(moving, comm, PETSC_ERR_ARG_WRONG, "-sph_bodies: every body is a wall (-<body>_type wall); a case needs a fluid or solid body");
  }
  PetscCall(SPHFactorOfSafetyCheck_Private(sph));
  /* Walls take the EOS of the first fluid (their pressure is extrapolated from it, Adami et al. 2012). */
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    if (sph->bodies[b].kind != SPH_BODY_WALL) continue;
    for (PetscInt f = 0; f < sph->nbodies; f++)
      if (sph->bodies[f].kind != SPH_BODY_WALL) {
        SPHBodyParams *w = &sph->bparams[b];
        w->c0    = sph->bparams[f].c0;
        w->gamma = sph->bparams[f].gamma;
        w->B     = w->rho0 * w->c0 * w->c0 / w->gamma;
        break;
      }
  }
  PetscCall(SPHKernelSetUp(sph->kernel_type, sph->dim, &sph->kernel));

  /* The explicit integrator: fixed dt set each step; GSPH's velocity Verlet (-ts_type sphverlet,
     src/sph/verlet.cpp) by default; any explicit PETSc -ts_type works (e.g. rk, with -ts_rk_type). */
  if (!sph->ts) PetscCall(TSCreate(comm, &sph->ts));
  PetscCall(TSSetProblemType(sph->ts, TS_NONLINEAR));
  PetscCall(TSSetType(sph->ts, TSSPHVERLET));
  {
    TSAdapt adapt;
    PetscCall(TSGetAdapt(sph->ts, &adapt));
    PetscCall(TSAdaptSetType(adapt, TSADAPTNONE));
  }
  PetscCall(TSSetRHSFunction(sph->ts, NULL, SPHRHSFunction_Private, sph));
  PetscCall(TSSetExactFinalTime(sph->ts, TS_EXACTFINALTIME_MATCHSTEP));
  PetscCall(TSSetMaxTime(sph->ts, PETSC_MAX_REAL));
  PetscCall(SPHValidateTSType_Private(sph));
  PetscCall(TSSetFromOptions(sph->ts));
  PetscCall(SPHValidateOptions_Private(sph));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHSetUp(SPH sph)
{
  MPI_Comm comm = PetscObjectComm((PetscObject)sph);

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  if (sph->setupcalled) PetscFunctionReturn(0);
  PetscCheck(sph->nbodies > 0, comm, PETSC_ERR_ORDER, "Call SPHSetFromOptions() before SPHSetUp()");
  if (sph->options_strict) PetscCall(SPHOptionsCheckUnused(comm));
  PetscCall(PetscLogEventBegin(SPH_Setup, 0, 0, 0, 0));
  sph->has_solid = 0;
  for (PetscInt b = 0; b < sph->nbodies; b++)
    if (sph->bodies[b].kind == SPH_BODY_SOLID) sph->has_solid = 1;
  sph->friction = 0;
  for (PetscInt b = 0; b < sph->nbodies; b++)
    if (sph->has_solid && sph->bodies[b].kind == SPH_BODY_WALL && sph->bodies[b].p.tan_delta >= 0) sph->friction = 1;
  /* A frictional wall that turns needs the corrected kernel gradient: the plain SPH velocity
     gradient of a rigid rotation is not free of strain next to a wall (its kernel sums are not
     isotropic there), and the spurious stress raises the friction limit (a block on a plane
     turning at 0.5 rad/s with delta = 20 deg was held up to 28 deg; doc/validation.md section 13). */
  sph->gradient_correction_auto = -1; /* the option itself is left as given */
  for (PetscInt b = 0; b < sph->nbodies && sph->friction && !sph->gradient_correction_set && sph->gradient_correction_auto < 0; b++)
    if (sph->bodies[b].kind == SPH_BODY_WALL && sph->bodies[b].p.tan_delta >= 0 && SPHRigidTurns_Private(sph, b)) {
      sph->gradient_correction_auto = b;
      PetscCall(PetscInfo(sph, "-sph_gradient_correction on: the frictional wall %s turns\n", sph->bodies[b].name));
    }
  PetscCall(SPHMaterialSetUpLayout_Private(sph));
  if (sph->friction) { /* the interface normal stress of the friction law: one more history slot, after every model's */
    sph->friction_slot = SPH_HOFF(sph->dim) + sph->nhist;
    sph->nhist += 1;
  }
  for (PetscInt b = 0; b < sph->nbodies; b++)
    PetscCheck(sph->bodies[b].refine.criterion != SPH_REFINE_PLASTIC || sph->bparams[b].ep >= 0, comm, PETSC_ERR_ARG_INCOMP, "body %s: -%srefine plastic_strain, but its material %s has no plastic strain", sph->bodies[b].name, sph->bodies[b].prefix, sph->bodies[b].material);
  sph->bs = 2 * sph->dim + 1 + (sph->has_solid ? 12 + sph->dim + sph->nhist : 0);
  PetscCallMPI(MPI_Type_contiguous((PetscMPIInt)sph->bs, MPIU_REAL, &sph->unit_state));
  PetscCallMPI(MPI_Type_commit(&sph->unit_state));
  sph->nderived = sph->has_solid ? SPH_DERIVED : SPH_DERIVED_FLUID;
  PetscCallMPI(MPI_Type_contiguous((PetscMPIInt)sph->nderived, MPIU_REAL, &sph->unit_derived));
  PetscCallMPI(MPI_Type_commit(&sph->unit_derived));
  PetscCallMPI(MPI_Type_contiguous(9, MPIU_REAL, &sph->unit_grad));
  PetscCallMPI(MPI_Type_commit(&sph->unit_grad));

  /* The swarm: owned particles only, our own coordinates inside "state". */
  PetscCall(DMCreate(comm, &sph->sw));
  PetscCall(DMSetType(sph->sw, DMSWARM));
  PetscCall(DMSetDimension(sph->sw, sph->dim));
  PetscCall(DMSwarmSetType(sph->sw, DMSWARM_BASIC));
  PetscCall(DMSwarmInitializeFieldRegister(sph->sw));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_STATE, sph->bs, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_MASS, 1, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_H, 1, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_ID, 1, PETSC_INT64));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_BODY, 1, PETSC_INT));
  if (sph->refine) {
    PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_LEVEL, 1, PETSC_INT));
    PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_MOTHER, 1, PETSC_INT64));
  }
  {
    /* the Verlet step's kept drift rates travel with their particles (sort, migration, removal):
       a rebuild of the lists then leaves the trajectory alone (src/sph/verlet.cpp) */
    PetscBool verlet;
    PetscCall(PetscObjectTypeCompare((PetscObject)sph->ts, TSSPHVERLET, &verlet));
    sph->ndrift     = verlet ? sph->bs - 2 * sph->dim : 0;
    sph->drift_kept = PETSC_FALSE;
    if (sph->ndrift) PetscCall(DMSwarmRegisterPetscDatatypeField(sph->sw, SPH_FIELD_DRIFT, sph->ndrift, PETSC_REAL));
  }
  PetscCall(DMSwarmFinalizeFieldRegister(sph->sw));
  PetscCall(DMSwarmSetLocalSizes(sph->sw, 0, 16));

  if (sph->restart_file[0]) {
    PetscCall(SPHCheckpointRead_Private(sph, sph->restart_file));
  } else {
    PetscCall(SPHCreateBodies_Private(sph));
    if (sph->refine) PetscCall(SPHRefineInitFields_Private(sph, 0)); /* the lattice's particles: level 0, no mother */
    PetscCall(SPHPartitionSetUp_Private(sph));
    PetscCall(SPHPartitionRebalance_Private(sph, PETSC_TRUE));
    PetscCall(SPHMigrate_Private(sph));
    sph->time        = 0;
    sph->step        = 0;
    sph->next_output = 0;
    sph->amax        = -1; /* computed from a first rate evaluation in SPHPrepareStep */
  }
  {
    SPHDiagnostics dg;
    PetscCall(SPHGetDiagnostics(sph, &dg));
    if (!sph->restart_file[0]) sph->mass0 = dg.mass;
  }
  PetscCall(SPHRigidSetUp_Private(sph));
  PetscCall(SPHValidateSetUp_Private(sph));
  PetscCall(SPHProbeSetUp_Private(sph));
  PetscCall(PetscTime(&sph->wall_start));
  sph->setupcalled = PETSC_TRUE;
  PetscCall(PetscLogEventEnd(SPH_Setup, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHView(SPH sph, PetscViewer viewer)
{
  PetscBool   isascii;
  PetscInt    nl, ng;
  PetscMPIInt size;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PetscObjectComm((PetscObject)sph), &viewer));
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &isascii));
  if (!isascii) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)sph), &size));
  PetscCall(PetscViewerASCIIPrintf(viewer, "GSPH %d.%d.%d: %" PetscInt_FMT "D, kernel %s, %d MPI rank(s)\n", GSPH_VERSION_MAJOR, GSPH_VERSION_MINOR, GSPH_VERSION_PATCH, sph->dim, sph->kernel_type, size));
  PetscCall(PetscViewerASCIIPushTab(viewer));
  PetscCall(PetscViewerASCIIPrintf(viewer, "domain [%g, %g] x [%g, %g]%s", (double)sph->domain_lo[0], (double)sph->domain_hi[0], (double)sph->domain_lo[1], (double)sph->domain_hi[1], sph->dim == 3 ? "" : "\n"));
  if (sph->dim == 3) PetscCall(PetscViewerASCIIPrintf(viewer, " x [%g, %g]\n", (double)sph->domain_lo[2], (double)sph->domain_hi[2]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "gravity (%g, %g, %g) m/s^2, end time %g s, CFL %g, artificial viscosity alpha %g beta %g\n", (double)sph->gravity[0], (double)sph->gravity[1], (double)sph->gravity[2], (double)sph->end_time, (double)sph->cfl, (double)sph->av_alpha, (double)sph->av_beta));
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    SPHBody *bd = &sph->bodies[b];
    PetscCall(PetscViewerASCIIPrintf(viewer, "body %s: %s %s, dp %g m, h %g m", bd->name, SPHBodyKinds[bd->kind], bd->geom ? bd->geom->describe().c_str() : SPHShapes[bd->shape], (double)bd->dp, (double)(bd->hfac * bd->dp)));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_FALSE));
    if (bd->ncut) {
      PetscCall(PetscViewerASCIIPrintf(viewer, ", less"));
      for (PetscInt c = 0; c < bd->ncut; c++) PetscCall(PetscViewerASCIIPrintf(viewer, " %s", bd->cut[c] >= 0 ? sph->bodies[bd->cut[c]].name : sph->shapes[-1 - bd->cut[c]].name));
    }
    if (bd->kind != SPH_BODY_WALL) {
      PetscCall(PetscViewerASCIIPrintf(viewer, ", "));
      PetscCall(SPHMaterialView_Private(sph, bd, viewer));
      if (bd->refine.criterion != SPH_REFINE_NONE) PetscCall(PetscViewerASCIIPrintf(viewer, ", refined by %s > %g up to level %" PetscInt_FMT, SPHRefineCriteria[bd->refine.criterion], (double)bd->refine.threshold, bd->refine.max_level));
      PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
    }
    else if (bd->p.tan_delta >= 0) PetscCall(PetscViewerASCIIPrintf(viewer, ", interface friction delta %g deg, adhesion %g Pa, %" PetscInt_FMT " layers%s\n", (double)(PetscAtanReal(bd->p.tan_delta) * 180.0 / PETSC_PI), (double)bd->p.adhesion, bd->layers,
                                                                  sph->gradient_correction_auto == b ? "; it turns: corrected kernel gradient on (-sph_gradient_correction)" : ""));
    else PetscCall(PetscViewerASCIIPrintf(viewer, ", %s, %" PetscInt_FMT " layers\n", SPHWallSlips[bd->p.slip], bd->layers));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_TRUE));
  }
  if (sph->setupcalled) {
    PetscCall(SPHGetNumberOfParticles(sph, &nl, &ng));
    PetscCall(PetscViewerASCIIPrintf(viewer, "particles: %" PetscInt_FMT ", cell grid %" PetscInt_FMT " x %" PetscInt_FMT " x %" PetscInt_FMT " of %g m\n", ng, sph->part.nc[0], sph->part.nc[1], sph->part.nc[2], (double)sph->part.cs));
    if (sph->refine) PetscCall(PetscViewerASCIIPrintf(viewer, "dynamic refinement: pattern %s (%" PetscInt_FMT " daughters), epsilon %g, alpha %g, every %" PetscInt_FMT " step(s); %" PetscInt64_FMT " particles split and %" PetscInt64_FMT " families merged so far\n", sph->refine_pattern->name, sph->refine_pattern->M, (double)sph->refine_eps, (double)sph->refine_alpha, sph->refine_interval, sph->refine_splits, sph->refine_merges));
    if (sph->periodic[0] || sph->periodic[1] || sph->periodic[2]) {
      PetscCall(PetscViewerASCIIPrintf(viewer, "periodic:"));
      for (PetscInt d = 0; d < sph->dim; d++)
        if (sph->periodic[d]) PetscCall(PetscViewerASCIIPrintf(viewer, " %c (period %g m, cells of %g m)", "xyz"[d], (double)(sph->domain_hi[d] - sph->domain_lo[d]), (double)sph->part.csd[d]));
      PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
    }
  }
  PetscCall(PetscViewerASCIIPopTab(viewer));
  if (sph->ts) PetscCall(TSView(sph->ts, viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHDestroy(SPH *sph)
{
  PetscFunctionBegin;
  if (!*sph) PetscFunctionReturn(0);
  PetscValidHeaderSpecific(*sph, SPH_CLASSID, 1);
  if (--((PetscObject)(*sph))->refct > 0) {
    *sph = NULL;
    PetscFunctionReturn(0);
  }
  for (PetscInt i = 0; i < (*sph)->nmon; i++)
    if ((*sph)->mondestroy[i]) PetscCall((*(*sph)->mondestroy[i])(&(*sph)->monctx[i]));
  for (PetscInt b = 0; b < SPH_MAX_BODIES; b++) {
    SPHBodyDestroyGeometry_Private(&(*sph)->bodies[b]);
    SPHBodyDestroyGeometry_Private(&(*sph)->shapes[b]);
  }
  SPHRigidDestroy_Private(*sph);
  PetscCall(VecDestroy(&(*sph)->Ustate));
  PetscCall(PetscSFDestroy(&(*sph)->halo));
  PetscCall(TSDestroy(&(*sph)->ts));
  PetscCall(DMDestroy(&(*sph)->sw));
  if ((*sph)->unit_state != MPI_DATATYPE_NULL) PetscCallMPI(MPI_Type_free(&(*sph)->unit_state));
  if ((*sph)->unit_derived != MPI_DATATYPE_NULL) PetscCallMPI(MPI_Type_free(&(*sph)->unit_derived));
  if ((*sph)->unit_grad != MPI_DATATYPE_NULL) PetscCallMPI(MPI_Type_free(&(*sph)->unit_grad));
  {
    using namespace std;
    (*sph)->part.split.~vector<uint64_t>();
    (*sph)->output_times.~vector<PetscReal>();
    (*sph)->X.~vector<PetscReal>();
    (*sph)->D.~vector<PetscReal>();
    (*sph)->Ug.~vector<PetscReal>();
    (*sph)->fos_trial_F.~vector<PetscReal>();
    (*sph)->fos_trial_disp.~vector<PetscReal>();
    (*sph)->fos_trial_creep.~vector<PetscReal>();
    (*sph)->fos_trial_failed.~vector<int>();
    (*sph)->Q.~vector<PetscReal>();
    (*sph)->M.~vector<PetscReal>();
    (*sph)->H.~vector<PetscReal>();
    (*sph)->B.~vector<PetscInt>();
    (*sph)->nbr_off.~vector<PetscInt>();
    (*sph)->nbr_idx.~vector<PetscInt>();
    (*sph)->nbr_woff.~vector<PetscInt>();
    (*sph)->thr_split.~vector<PetscInt>();
    (*sph)->thr_time.~vector<double>();
    (*sph)->thr_rate.~vector<double>();
    (*sph)->nbr_widx.~vector<PetscInt>();
    (*sph)->keys.~vector<uint64_t>();
    (*sph)->cell_off.~vector<PetscInt>();
    (*sph)->cell_idx.~vector<PetscInt>();
    (*sph)->tmpi.~vector<PetscInt>();
    (*sph)->fieldbuf.~vector<PetscReal>();
    (*sph)->history.~vector<PetscReal>();
    (*sph)->X0.~vector<PetscReal>();
    (*sph)->ghost_shift.~vector<std::pair<PetscInt, PetscInt>>();
    (*sph)->probe_history.~vector<PetscReal>();
    (*sph)->extra_outputs.~vector<std::pair<std::string, PetscInt>>();
    (*sph)->Gv.~vector<PetscReal>();
  }
  PetscCall(PetscHeaderDestroy(sph));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHGetDimension(SPH sph, PetscInt *dim)
{
  PetscFunctionBegin;
  *dim = sph->dim;
  PetscFunctionReturn(0);
}
PetscErrorCode SPHGetTime(SPH sph, PetscReal *t)
{
  PetscFunctionBegin;
  *t = sph->time;
  PetscFunctionReturn(0);
}
PetscErrorCode SPHGetStepNumber(SPH sph, PetscInt *s)
{
  PetscFunctionBegin;
  *s = sph->step;
  PetscFunctionReturn(0);
}
PetscErrorCode SPHGetTimeStep(SPH sph, PetscReal *dt)
{
  PetscFunctionBegin;
  *dt = sph->dt;
  PetscFunctionReturn(0);
}
PetscErrorCode SPHGetTS(SPH sph, TS *ts)
{
  PetscFunctionBegin;
  *ts = sph->ts;
  PetscFunctionReturn(0);
}
PetscErrorCode SPHGetNumberOfParticles(SPH sph, PetscInt *nlocal, PetscInt *nglobal)
{
  PetscInt n = 0;

  PetscFunctionBegin;
  if (sph->sw) PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  if (nlocal) *nlocal = n;
  if (nglobal) PetscCall(MPIU_Allreduce(&n, nglobal, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)sph)));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMonitorSet(SPH sph, SPHMonitorFn fn, void *ctx, PetscErrorCode (*destroy)(void **))
{
  PetscFunctionBegin;
  PetscCheck(sph->nmon < 8, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "At most 8 monitors");
  sph->mon[sph->nmon]        = fn;
  sph->monctx[sph->nmon]     = ctx;
  sph->mondestroy[sph->nmon] = destroy;
  sph->nmon++;
  PetscFunctionReturn(0);
}
