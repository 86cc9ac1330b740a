/*
   The material registry: a body's -<body>_material is "fluid" (weakly compressible, Tait) or the
   name of a solid model of the compiled list (src/material/models.h); the shared option readers
   of the solid models; the history layout of a case's state.

   fluid: weakly compressible fluid (WCSPH, Monaghan 1994 J. Comput. Phys. 110:399) with the Tait
          equation of state p = B((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma.
*/
#include "material.h"
#include "models.h"
#include <string>

using namespace gsph::material;

namespace gsph {
namespace material {

PetscErrorCode ReadElasticSolid(const Context &ctx, PetscReal *rho0_out, solid::ElasticParams &out)
{
  MPI_Comm    comm = ctx.comm;
  const char *pre  = ctx.prefix, *name = ctx.name;
  PetscReal   rho0 = -1, E = -1, nu = -2, K = -1, G = -1;
  PetscBool   sr, sE, snu, sK, sG;

  PetscFunctionBegin;
  PetscOptionsBegin(comm, pre, "Elastic solid", "SPH");
  PetscCall(PetscOptionsReal("-density", "Reference density rho0 [kg/m^3] (required)", "None", rho0, &rho0, &sr));
  PetscCall(PetscOptionsReal("-youngs_modulus", "Young's modulus E [Pa] (give two of E, nu, K, G)", "None", E, &E, &sE));
  PetscCall(PetscOptionsReal("-poisson_ratio", "Poisson's ratio nu [-], in (-1, 0.5)", "None", nu, &nu, &snu));
  PetscCall(PetscOptionsReal("-bulk_modulus", "Bulk modulus K [Pa]", "None", K, &K, &sK));
  PetscCall(PetscOptionsReal("-shear_modulus", "Shear modulus G [Pa]", "None", G, &G, &sG));
  PetscOptionsEnd();
  PetscCheck(sr, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%sdensity (kg/m^3)", name, pre);
  PetscCheck(rho0 > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sdensity %g must be > 0", name, pre, (double)rho0);
  PetscCheck(!sE || E > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%syoungs_modulus %g must be > 0", name, pre, (double)E);
  PetscCheck(!sK || K > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sbulk_modulus %g must be > 0", name, pre, (double)K);
  PetscCheck(!sG || G > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sshear_modulus %g must be > 0", name, pre, (double)G);
  PetscCheck(!snu || (nu > -1 && nu < 0.5), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%spoisson_ratio %g is outside (-1, 0.5)", name, pre, (double)nu);
  PetscCheck((int)sE + (int)snu + (int)sK + (int)sG == 2, comm, PETSC_ERR_ARG_WRONG, "body %s: give exactly two of -%syoungs_modulus, -%spoisson_ratio, -%sbulk_modulus, -%sshear_modulus (%d given)", name, pre, pre, pre, pre, (int)sE + (int)snu + (int)sK + (int)sG);
  using solid::ElasticConstant;
  const ElasticConstant which[4] = {ElasticConstant::YoungModulus, ElasticConstant::PoissonRatio, ElasticConstant::BulkModulus, ElasticConstant::ShearModulus};
  const PetscBool       given[4] = {sE, snu, sK, sG};
  const PetscReal       val[4]   = {E, nu, K, G};
  int                   k[2], m = 0;
  for (int i = 0; i < 4; i++)
    if (given[i]) k[m++] = i;
  const solid::ElasticStatus st = solid::ElasticFromAnyTwo(which[k[0]], val[k[0]], which[k[1]], val[k[1]], out);
  PetscCheck(st == solid::ElasticStatus::Ok, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: the elastic constants given (E %g, nu %g, K %g, G %g; unset ones negative) are not valid: %s", name, (double)E, (double)nu, (double)K, (double)G, solid::ElasticStatusString(st));
  *rho0_out = rho0;
  PetscFunctionReturn(0);
}

PetscErrorCode ReadFriction(const Context &ctx, const char title[], PetscReal *c_out, PetscReal *phi_out, PetscReal *psi_out)
{
  MPI_Comm    comm = ctx.comm;
  const char *pre  = ctx.prefix, *name = ctx.name;
  PetscReal   c = -1, phi = -1, psi = 0;
  PetscBool   sc, sphi;

  PetscFunctionBegin;
  PetscOptionsBegin(comm, pre, title, "SPH");
  PetscCall(PetscOptionsReal("-cohesion", "Cohesion c [Pa] (required, >= 0)", "None", c, &c, &sc));
  PetscCall(PetscOptionsReal("-friction_angle", "Friction angle phi [deg] (required), in [0, 90)", "None", phi, &phi, &sphi));
  PetscCall(PetscOptionsReal("-dilatancy_angle", "Dilatancy angle psi [deg], 0 <= psi <= phi (psi = phi: associated flow)", "None", psi, &psi, NULL));
  PetscOptionsEnd();
  PetscCheck(sc, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%scohesion (Pa)", name, pre);
  PetscCheck(sphi, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%sfriction_angle (deg)", name, pre);
  PetscCheck(c >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%scohesion %g must be >= 0", name, pre, (double)c);
  PetscCheck(phi >= 0 && phi < 90, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sfriction_angle %g deg is outside [0, 90)", name, pre, (double)phi);
  PetscCheck(psi >= 0 && psi <= phi, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sdilatancy_angle %g deg is outside [0, friction angle %g]", name, pre, (double)psi, (double)phi);
  *c_out   = c;
  *phi_out = phi * PETSC_PI / 180.0;
  *psi_out = psi * PETSC_PI / 180.0;
  PetscFunctionReturn(0);
}

} // namespace material
} // namespace gsph

static PetscErrorCode ReadFluid(SPH sph, SPHBody *b)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  char      opt[128];
  PetscReal rho0 = -1, c0 = -1, gamma = 7.0;
  PetscBool set;

  PetscFunctionBegin;
  PetscOptionsBegin(comm, b->prefix, "Fluid material (WCSPH, Tait EOS)", "SPH");
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%s_density", b->name));
  PetscCall(PetscOptionsReal("-density", "Reference density rho0 [kg/m^3] (required)", "None", rho0, &rho0, &set));
  PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option %s (reference density, kg/m^3)", b->name, opt);
  PetscCheck(rho0 > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be > 0", b->name, opt, (double)rho0);
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%s_sound_speed", b->name));
  PetscCall(PetscOptionsReal("-sound_speed", "Reference sound speed c0 [m/s] (required; >= 10 sqrt(g H) for < 1% compression)", "None", c0, &c0, &set));
  PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option %s (m/s)", b->name, opt);
  PetscCheck(c0 > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be > 0", b->name, opt, (double)c0);
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-%s_tait_gamma", b->name));
  PetscCall(PetscOptionsReal("-tait_gamma", "Tait exponent gamma [-]", "None", gamma, &gamma, NULL));
  PetscCheck(gamma >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s %g must be >= 1", b->name, opt, (double)gamma);
  PetscOptionsEnd();
  b->p.rho0  = rho0;
  b->p.c0    = c0;
  b->p.gamma = gamma;
  b->p.B     = rho0 * c0 * c0 / gamma;
  b->p.model = -1;
  PetscFunctionReturn(0);
}

const char *SPHMaterialSolidTypeList_Private(void)
{
  static std::string list;
  if (list.empty()) SolidModels::ForEach([&](auto t, PetscInt k) { list += std::string(k ? ", " : "") + decltype(t)::type::kName; });
  return list.c_str();
}

PetscErrorCode SPHMaterialGetTypes(PetscInt *n, const char *const **names)
{
  static const char *types[SolidModels::size];
  PetscFunctionBegin;
  SolidModels::ForEach([&](auto t, PetscInt k) { types[k] = decltype(t)::type::kName; });
  if (n) *n = SolidModels::size;
  if (names) *names = types;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMaterialSetFromOptions_Private(SPH sph, SPHBody *b)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  PetscBool      isfluid;
  PetscErrorCode ierr  = 0;
  PetscInt       found = -1;

  PetscFunctionBegin;
  PetscCall(PetscStrcmp(b->material, "fluid", &isfluid));
  if (isfluid) {
    PetscCall(ReadFluid(sph, b));
    PetscFunctionReturn(0);
  }
  const Context ctx = {comm, b->prefix, b->name, sph->dim};
  SolidModels::ForEach([&](auto t, PetscInt k) {
    using M = typename decltype(t)::type;
    PetscBool match;
    if (found >= 0 || ierr) return;
    ierr = PetscStrcmp(b->material, M::kName, &match);
    if (ierr || !match) return;
    found = k;
    typename M::Params p{};
    PetscReal          rho0 = 0;
    ierr = M::SetFromOptions(ctx, &rho0, p);
    if (ierr) return;
    StoreParams<M>(&b->p, p);
    b->p.model = k;
    b->p.rho0  = rho0;
    b->p.c0    = M::WaveSpeed(p, rho0);
    b->p.G     = M::ShearModulus(p);
    /* walls next to a solid take this linear EOS (gamma = 1) for their extrapolated density */
    b->p.gamma = 1;
    b->p.B     = rho0 * b->p.c0 * b->p.c0;
    b->k0      = M::DefaultK0(p);
  });
  PetscCall(ierr);
  PetscCheck(found >= 0, comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "body %s: -%smaterial %s is not a known material (fluid, %s)", b->name, b->prefix, b->material, SPHMaterialSolidTypeList_Private());
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMaterialSetUpLayout_Private(SPH sph)
{
  PetscFunctionBegin;
  sph->nhist = 0;
  sph->extra_outputs.clear();
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    SPHBodyParams *bp = &sph->bparams[b];
    bp->ep            = -1;
    if (bp->kind != SPH_BODY_SOLID) continue;
    SolidModels::With(bp->model, [&](auto t) {
      using M   = typename decltype(t)::type;
      int off   = 0;
      sph->nhist = PetscMax(sph->nhist, (PetscInt)HistorySize<M>());
      for (const StateVar &v : M::kState) {
        if (v.output && !strcmp(v.output, "plastic_strain")) bp->ep = SPH_HOFF(sph->dim) + off;
        else if (v.output) {
          bool have = false;
          for (const auto &o : sph->extra_outputs) have = have || (o.first == v.output);
          if (!have) sph->extra_outputs.emplace_back(v.output, v.size);
        }
        off += v.size;
      }
    });
  }
  PetscFunctionReturn(0);
}

void SPHMaterialInitialState_Private(const SPHBodyParams *b, const PetscReal sig[6], PetscReal *hist)
{
  if (b->kind != SPH_BODY_SOLID) return;
  SolidModels::With(b->model, [&](auto t) {
    using M = typename decltype(t)::type;
    M::InitialState(ParamsOf<M>(b), sig, hist);
  });
}

void SPHMaterialOutputOffset_Private(SPH sph, PetscInt b, const char output[], PetscInt *off, PetscInt *size)
{
  const SPHBodyParams *bp = &sph->bparams[b];
  *off                    = -1;
  *size                   = 0;
  if (bp->kind != SPH_BODY_SOLID) return;
  SolidModels::With(bp->model, [&](auto t) {
    using M = typename decltype(t)::type;
    int k   = 0;
    for (const StateVar &v : M::kState) {
      if (v.output && !strcmp(v.output, output)) {
        *off  = SPH_HOFF(sph->dim) + k;
        *size = v.size;
      }
      k += v.size;
    }
  });
}

void SPHMaterialClearTransient_Private(SPH sph, PetscInt n, const PetscInt body[], PetscReal *state)
{
  for (PetscInt p = 0; p < n; p++) {
    const SPHBodyParams *bp = &sph->bparams[body[p]];
    if (bp->kind != SPH_BODY_SOLID) continue;
    SolidModels::With(bp->model, [&](auto t) {
      using M = typename decltype(t)::type;
      int k   = 0;
      for (const StateVar &v : M::kState) {
        if (!v.checkpointed)
          for (int c = 0; c < v.size; c++) state[(size_t)p * sph->bs + SPH_HOFF(sph->dim) + k + c] = 0.0;
        k += v.size;
      }
    });
  }
}

PetscErrorCode SPHMaterialView_Private(SPH sph, const SPHBody *b, PetscViewer v)
{
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  (void)sph;
  if (b->p.kind != SPH_BODY_SOLID) {
    PetscCall(PetscViewerASCIIPrintf(v, "%s rho0 %g kg/m^3 c0 %g m/s gamma %g", b->material, (double)b->p.rho0, (double)b->p.c0, (double)b->p.gamma));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscViewerASCIIPrintf(v, "%s rho0 %g kg/m^3 ", b->material, (double)b->p.rho0));
  SolidModels::With(b->p.model, [&](auto t) {
    using M = typename decltype(t)::type;
    ierr    = M::View(ParamsOf<M>(&b->p), v);
  });
  PetscCall(ierr);
  PetscCall(PetscViewerASCIIPrintf(v, ", P-wave speed %g m/s", (double)b->p.c0));
  PetscFunctionReturn(0);
}

/* Strength reduction of every solid body with strength (the factor-of-safety analysis): the model's
   Reduce; a case without such a body is an error. */
PetscErrorCode SPHMaterialReduceStrength_Private(SPH sph, PetscReal F)
{
  PetscInt reduced = 0;
  PetscBool ok = PETSC_TRUE;

  PetscFunctionBegin;
  PetscCheck(F > 0 && PetscIsNormalReal(F), PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "strength reduction factor %g must be > 0", (double)F);
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    SPHBody *bd = &sph->bodies[b];
    if (bd->kind != SPH_BODY_SOLID) continue;
    SolidModels::With(bd->p.model, [&](auto t) {
      using M = typename decltype(t)::type;
      typename M::Params p = ParamsOf<M>(&bd->p);
      if (!M::Reduce(p, F)) return;
      StoreParams<M>(&bd->p, p);
      StoreParams<M>(&sph->bparams[b], p);
      reduced++;
    });
    (void)ok;
  }
  PetscCheck(reduced > 0, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONG, "strength reduction (-sph_fos, -sph_strength_reduction): no solid body has a strength to reduce (a Drucker-Prager or Mohr-Coulomb soil)");
  sph->strength_factor *= F;
  PetscFunctionReturn(0);
}
