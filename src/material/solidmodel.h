/*
   The solver's pointwise constitutive update for solid particles, on the state's Voigt arrays
   (stress and strain as xx yy zz xy yz xz, tension positive). The physics is that of
   include/gsphsolid.h (Bui et al. 2008); this adapter maps the plain body parameters onto it.
*/
#ifndef GSPH_SOLIDMODEL_H
#define GSPH_SOLIDMODEL_H
#include "../sph/sphimpl.h"
#include <gsphsolid.h>

static inline gsph::solid::ElasticParams SPHElastic(const SPHBodyParams *b) { return gsph::solid::ElasticParams{b->E, b->nu, b->K, b->G, b->K - 2.0 * b->G / 3.0}; }
static inline gsph::solid::DruckerPragerParams SPHDruckerPrager(const SPHBodyParams *b) { return gsph::solid::DruckerPragerParams{b->alpha_phi, b->kc, b->alpha_psi}; }

/* Rates of stress, strain and accumulated (equivalent) plastic strain from the velocity gradient L. */
static inline void SPHSolidRates(const SPHBodyParams *b, const PetscReal sig[6], const PetscReal L[3][3], PetscReal dsig[6], PetscReal deps[6], PetscReal *dep)
{
  using namespace gsph::solid;
  Mat3 Lm;
  for (int a = 0; a < 3; a++)
    for (int c = 0; c < 3; c++) Lm(a, c) = L[a][c];
  const Mat3 S = ToTensor(Eigen::Map<const Voigt6>(sig));
  double     lam = 0;
  const Mat3 dS  = b->model == SPH_MODEL_DRUCKERPRAGER ? DruckerPragerStressRate(S, Lm, SPHElastic(b), SPHDruckerPrager(b), lam) : HookeStressRate(S, Lm, SPHElastic(b));
  Eigen::Map<Voigt6> ms(dsig), me(deps);
  ms = FromTensor(dS);
  me = FromTensor(StrainRate(Lm));
  /* plastic strain rate lam (alpha_psi dI1/dsigma + s/(2 sqrt(J2))): its deviatoric part has
     norm lam/sqrt(2), so the equivalent rate sqrt(2/3 e_p:e_p) is lam/sqrt(3) */
  *dep = lam / PetscSqrtReal(3.0);
}

/* Tension cracking and stress scaling back onto the Drucker-Prager surface (after each step). */
static inline void SPHSolidReturn(const SPHBodyParams *b, PetscReal sig[6])
{
  using namespace gsph::solid;
  if (b->model != SPH_MODEL_DRUCKERPRAGER) return;
  ReturnToYieldSurfaceVoigt(sig, SPHDruckerPrager(b));
}

#endif
