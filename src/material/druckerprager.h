/*
   druckerprager: elastic-perfectly plastic Drucker-Prager soil after Bui, Fukagawa, Sako & Ohno
   (2008), IJNAMG 32:1537, tension positive:
     f = alpha_phi I1 + sqrt(J2) - k_c,  g = alpha_psi I1 + sqrt(J2)  (non-associated for psi < phi),
   the continuum stress rate with the plastic multiplier of the consistency condition
   (include/gsphsolid.h, DruckerPragerStressRateVoigt), and after every stress update the return of
   Bui 2008: tension cracking back to the apex and stress scaling back onto the cone
   (ReturnToYieldSurfaceVoigt). The cone is matched to Mohr-Coulomb (c, phi, psi): in plane strain
   (the default in 2D) alpha_phi = tan phi / sqrt(9 + 12 tan^2 phi), k_c = 3 c / sqrt(9 + 12 tan^2 phi);
   in 3D through the compression meridian (default), the extension meridian, or inscribed.
   History: the equivalent plastic strain, d eps_p/dt = lambda_dot / sqrt(3).
*/
#ifndef GSPH_MATERIAL_DRUCKERPRAGER_H
#define GSPH_MATERIAL_DRUCKERPRAGER_H

#include "model.h"

namespace gsph {
namespace material {

struct DruckerPrager {
  static constexpr const char *kName  = "druckerprager";
  static constexpr const char *kTitle = "Drucker-Prager elastic-perfectly plastic soil (Bui et al. 2008)";
  struct Params {
    solid::ElasticParams       el;
    solid::DruckerPragerParams dp;
    double                     c, phi, psi; /* [Pa], [rad], [rad] */
    int                        cone;        /* solid::DPCone */
  };
  static constexpr std::array<StateVar, 1> kState{{{"eps_p", 1, "plastic_strain", true}}};

  static PetscErrorCode SetFromOptions(const Context &ctx, PetscReal *rho0, Params &p);
  static PetscReal      WaveSpeed(const Params &p, PetscReal rho0) { return ElasticWaveSpeed(p.el, rho0); }
  static PetscReal      ShearModulus(const Params &p) { return p.el.G; }
  /* Jaky's K0 = 1 - sin(phi): inside the cone, where the elastic nu/(1 - nu) may not be (0.43 <
     K_a = 0.49 for nu = 0.3, phi = 19.8 deg) */
  static PetscReal DefaultK0(const Params &p) { return 1.0 - PetscSinReal(p.phi); }
  static void      InitialState(const Params &, const double[6], double *hist) { hist[0] = 0.0; }
  static inline void Rates(const Params &p, const double sig[6], const double *, const Mat3 &L, double dsig[6], double *dhist)
  {
    const double lam = solid::DruckerPragerStressRateVoigt(sig, L, p.el, p.dp, dsig);
    /* plastic strain rate lam (alpha_psi dI1/dsigma + s/(2 sqrt(J2))): its deviatoric part has
       norm lam/sqrt(2), so the equivalent rate sqrt(2/3 e_p:e_p) is lam/sqrt(3) */
    dhist[0] = lam / PetscSqrtReal(3.0);
  }
  static inline void Return(const Params &p, double sig[6], double *) { solid::ReturnToYieldSurfaceVoigt(sig, p.dp); }
  /* strength reduction by F: c/F, tan(phi)/F and tan(psi)/F (Dawson, Roth & Drescher 1999), the
     cone rematched to the reduced angles */
  static bool Reduce(Params &p, double F)
  {
    p.c /= F;
    p.phi = std::atan(std::tan(p.phi) / F);
    p.psi = std::atan(std::tan(p.psi) / F);
    return solid::DruckerPragerFromMohrCoulomb((solid::DPCone)p.cone, p.phi, p.psi, p.c, p.dp) == solid::DruckerPragerStatus::Ok;
  }
  static PetscErrorCode View(const Params &p, PetscViewer v);
};

} // namespace material
} // namespace gsph

#endif
