/*
   Solid materials (Bui, Fukagawa, Sako & Ohno 2008, IJNAMG 32:1537):
     elastic        Hooke's law with the Jaumann stress rate; any two of E, nu, K, G.
     druckerprager  elastic-perfectly plastic Drucker-Prager, f = alpha_phi I1 + sqrt(J2) - k_c,
                    associated (psi = phi) or non-associated (psi < phi) flow, with tension
                    cracking and stress scaling back onto the yield surface. Plane strain matches
                    Mohr-Coulomb with alpha_phi = tan(phi)/sqrt(9 + 12 tan^2 phi),
                    k_c = 3c/sqrt(9 + 12 tan^2 phi); in 3D the cone is selectable
                    (-<body>_dp_cone compression | extension | inscribed | planestrain).
   Each reads the options of one body (prefix "<body>_") into SPHBodyParams.
*/
#include "material.h"
#include <gsphsolid.h>

static const char *const SPHDPCones[] = {"planestrain", "compression", "extension", "inscribed", "SPHDPCone", "SPH_DP_CONE_", NULL};

static PetscErrorCode ReadElastic(SPH sph, SPHBody *b)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscReal rho0 = -1, E = -1, nu = -2, K = -1, G = -1;
  PetscBool sr, sE, snu, sK, sG;

  PetscFunctionBegin;
  PetscOptionsBegin(comm, b->prefix, "Elastic solid", "SPH");
  PetscCall(PetscOptionsReal("-density", "Reference density rho0 [kg/m^3] (required)", "None", rho0, &rho0, &sr));
  PetscCall(PetscOptionsReal("-youngs_modulus", "Young's modulus E [Pa] (give two of E, nu, K, G)", "None", E, &E, &sE));
  PetscCall(PetscOptionsReal("-poisson_ratio", "Poisson's ratio nu [-], in (-1, 0.5)", "None", nu, &nu, &snu));
  PetscCall(PetscOptionsReal("-bulk_modulus", "Bulk modulus K [Pa]", "None", K, &K, &sK));
  PetscCall(PetscOptionsReal("-shear_modulus", "Shear modulus G [Pa]", "None", G, &G, &sG));
  PetscOptionsEnd();
  PetscCheck(sr, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%sdensity (kg/m^3)", b->name, b->prefix);
  PetscCheck(rho0 > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sdensity %g must be > 0", b->name, b->prefix, (double)rho0);
  PetscCheck(!sE || E > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%syoungs_modulus %g must be > 0", b->name, b->prefix, (double)E);
  PetscCheck(!sK || K > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sbulk_modulus %g must be > 0", b->name, b->prefix, (double)K);
  PetscCheck(!sG || G > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sshear_modulus %g must be > 0", b->name, b->prefix, (double)G);
  PetscCheck(!snu || (nu > -1 && nu < 0.5), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%spoisson_ratio %g is outside (-1, 0.5)", b->name, b->prefix, (double)nu);
  PetscCheck((int)sE + (int)snu + (int)sK + (int)sG == 2, comm, PETSC_ERR_ARG_WRONG, "body %s: give exactly two of -%syoungs_modulus, -%spoisson_ratio, -%sbulk_modulus, -%sshear_modulus (%d given)", b->name, b->prefix, b->prefix, b->prefix, b->prefix,
             (int)sE + (int)snu + (int)sK + (int)sG);
  using gsph::solid::ElasticConstant;
  ElasticConstant   which[4] = {ElasticConstant::YoungModulus, ElasticConstant::PoissonRatio, ElasticConstant::BulkModulus, ElasticConstant::ShearModulus};
  const PetscBool   given[4] = {sE, snu, sK, sG};
  const PetscReal   val[4]   = {E, nu, K, G};
  int               k[2], m = 0;
  for (int i = 0; i < 4; i++)
    if (given[i]) k[m++] = i;
  gsph::solid::ElasticParams ep;
  const gsph::solid::ElasticStatus st = gsph::solid::ElasticFromAnyTwo(which[k[0]], val[k[0]], which[k[1]], val[k[1]], ep);
  PetscCheck(st == gsph::solid::ElasticStatus::Ok, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: the elastic constants given (E %g, nu %g, K %g, G %g; unset ones negative) are not valid: %s", b->name, (double)E, (double)nu, (double)K, (double)G, gsph::solid::ElasticStatusString(st));
  b->p.rho0  = rho0;
  b->p.E     = ep.E;
  b->p.nu    = ep.nu;
  b->p.K     = ep.K;
  b->p.G     = ep.G;
  b->p.c0    = PetscSqrtReal((ep.K + 4.0 * ep.G / 3.0) / rho0);
  b->p.gamma = 1;
  b->p.B     = ep.K;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMaterialSetFromOptions_Elastic(SPH sph, SPHBody *b)
{
  PetscFunctionBegin;
  PetscCall(ReadElastic(sph, b));
  b->p.model = SPH_MODEL_ELASTIC;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMaterialSetFromOptions_DruckerPrager(SPH sph, SPHBody *b)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscReal c = -1, phi = -1, psi = 0;
  PetscBool sc, sphi;
  PetscInt  cone = sph->dim == 2 ? 0 : 1;

  PetscFunctionBegin;
  PetscCall(ReadElastic(sph, b));
  PetscOptionsBegin(comm, b->prefix, "Drucker-Prager soil", "SPH");
  PetscCall(PetscOptionsReal("-cohesion", "Cohesion c [Pa] (required, >= 0)", "None", c, &c, &sc));
  PetscCall(PetscOptionsReal("-friction_angle", "Friction angle phi [deg] (required), in [0, 90)", "None", phi, &phi, &sphi));
  PetscCall(PetscOptionsReal("-dilatancy_angle", "Dilatancy angle psi [deg], 0 <= psi <= phi (psi = phi: associated flow)", "None", psi, &psi, NULL));
  PetscCall(PetscOptionsEList("-dp_cone", "Drucker-Prager cone matched to Mohr-Coulomb: planestrain (default in 2D), compression (default in 3D), extension, inscribed", "None", SPHDPCones, 4, SPHDPCones[cone], &cone, NULL));
  PetscOptionsEnd();
  PetscCheck(sc, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%scohesion (Pa)", b->name, b->prefix);
  PetscCheck(sphi, comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%sfriction_angle (deg)", b->name, b->prefix);
  PetscCheck(c >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%scohesion %g must be >= 0", b->name, b->prefix, (double)c);
  PetscCheck(phi >= 0 && phi < 90, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sfriction_angle %g deg is outside [0, 90)", b->name, b->prefix, (double)phi);
  PetscCheck(psi >= 0 && psi <= phi, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sdilatancy_angle %g deg is outside [0, friction angle %g]", b->name, b->prefix, (double)psi, (double)phi);
  b->p.model    = SPH_MODEL_DRUCKERPRAGER;
  b->p.cohesion = c;
  b->p.phi      = phi * PETSC_PI / 180.0;
  b->p.psi      = psi * PETSC_PI / 180.0;
  b->p.cone     = cone;
  gsph::solid::DruckerPragerParams   dp;
  const gsph::solid::DruckerPragerStatus st = gsph::solid::DruckerPragerFromMohrCoulomb((gsph::solid::DPCone)cone, b->p.phi, b->p.psi, c, dp);
  PetscCheck(st == gsph::solid::DruckerPragerStatus::Ok, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: %s (friction angle %g deg, dilatancy %g deg, cohesion %g Pa)", b->name, gsph::solid::DruckerPragerStatusString(st), (double)phi, (double)psi, (double)c);
  b->p.alpha_phi = dp.alpha_phi;
  b->p.kc        = dp.k_c;
  b->p.alpha_psi = dp.alpha_psi;
  PetscFunctionReturn(0);
}
