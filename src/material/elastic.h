/*
   elastic: isotropic linear elasticity in rate form with the Jaumann (co-rotational) stress rate,
     dsigma/dt = 2G (D - tr(D)/3 I) + K tr(D) I + W sigma - sigma W
   (Bui et al. 2008, the elastic part of their stress-strain relation; include/gsphsolid.h,
   HookeStressRate). Any two of E, nu, K, G. No history variables.
*/
#ifndef GSPH_MATERIAL_ELASTIC_H
#define GSPH_MATERIAL_ELASTIC_H

#include "model.h"

namespace gsph {
namespace material {

struct Elastic {
  static constexpr const char *kName  = "elastic";
  static constexpr const char *kTitle = "Hooke elastic solid, Jaumann stress rate";
  struct Params {
    solid::ElasticParams el;
  };
  static constexpr std::array<StateVar, 0> kState{};

  static PetscErrorCode SetFromOptions(const Context &ctx, PetscReal *rho0, Params &p);
  static PetscReal      WaveSpeed(const Params &p, PetscReal rho0) { return ElasticWaveSpeed(p.el, rho0); }
  static PetscReal      ShearModulus(const Params &p) { return p.el.G; }
  /* laterally confined elastic column at rest: sigma_h/sigma_v = nu/(1 - nu) */
  static PetscReal DefaultK0(const Params &p) { return p.el.nu / (1.0 - p.el.nu); }
  static void      InitialState(const Params &, const double[6], double *) {}
  static inline void Rates(const Params &p, const double sig[6], const double *, const Mat3 &L, double dsig[6], double *)
  {
    double d[6];
    solid::HookeStressRateVoigt(sig, L, p.el, dsig, d);
  }
  static inline void Return(const Params &, double[6], double *) {}
  /* strength reduction (c/F, tan(phi)/F): an elastic solid has no strength to reduce */
  static bool Reduce(Params &, double) { return false; }
  static PetscErrorCode View(const Params &p, PetscViewer v);
};

} // namespace material
} // namespace gsph

#endif
