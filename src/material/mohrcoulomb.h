/*
   mohrcoulomb: elastic-perfectly plastic Mohr-Coulomb soil with its corners (the edges and the
   apex of the hexagonal pyramid), in plane strain and 3D alike (the state is always the full
   stress tensor; in plane strain sigma_zz is a principal stress and the return keeps e_z a
   principal direction). Elastic predictor: Hooke with the Jaumann rate (as the elastic model);
   plastic corrector after every stress update: the return mapping in principal stress space of
   de Souza Neto, Peric & Owen (2008) for the non-associated potential g = m s1 - s3 (Clausen,
   Damkilde & Andersen 2007), include/gsphmohrcoulomb.h. Tension positive; c, phi, psi as for
   Drucker-Prager.
   History: the equivalent plastic strain (checkpointed) and the region of the last return
   (0 elastic, 1 face, 2 edge s1 = s2, 3 edge s2 = s3, 4 apex; output "yield_mode", a diagnostic
   recomputed by every return, not checkpointed).
*/
#ifndef GSPH_MATERIAL_MOHRCOULOMB_H
#define GSPH_MATERIAL_MOHRCOULOMB_H

#include "model.h"
#include <gsphmohrcoulomb.h>

namespace gsph {
namespace material {

struct MohrCoulomb {
  static constexpr const char *kName  = "mohrcoulomb";
  static constexpr const char *kTitle = "Mohr-Coulomb elastic-perfectly plastic soil, corners by return mapping (de Souza Neto et al. 2008)";
  struct Params {
    solid::ElasticParams       el;
    solid::MohrCoulombParams   mc;
    solid::DruckerPragerParams inscribed; /* the cone inside the pyramid: a quick elastic test */
    double                     c, phi, psi;
  };
  static constexpr std::array<StateVar, 2> kState{{{"eps_p", 1, "plastic_strain", true}, {"yield_mode", 1, "yield_mode", false}}};

  static PetscErrorCode SetFromOptions(const Context &ctx, PetscReal *rho0, Params &p);
  static PetscReal      WaveSpeed(const Params &p, PetscReal rho0) { return ElasticWaveSpeed(p.el, rho0); }
  static PetscReal      ShearModulus(const Params &p) { return p.el.G; }
  static PetscReal      DefaultK0(const Params &p) { return 1.0 - PetscSinReal(p.phi); } /* Jaky */
  static void           InitialState(const Params &, const double[6], double *hist) { hist[0] = hist[1] = 0.0; }
  static inline void    Rates(const Params &p, const double sig[6], const double *, const Mat3 &L, double dsig[6], double *dhist)
  {
    double d[6];
    solid::HookeStressRateVoigt(sig, L, p.el, dsig, d);
    dhist[0] = dhist[1] = 0.0; /* both change in the return */
  }
  static inline void Return(const Params &p, double sig[6], double *hist)
  {
    hist[1] = (double)(int)solid::MohrCoulombReturnVoigt(sig, p.el, p.mc, p.inscribed, &hist[0]);
  }
  /* strength reduction by F: c/F, tan(phi)/F and tan(psi)/F (Dawson, Roth & Drescher 1999) */
  static bool Reduce(Params &p, double F)
  {
    p.c /= F;
    p.phi = std::atan(std::tan(p.phi) / F);
    p.psi = std::atan(std::tan(p.psi) / F);
    return solid::MohrCoulombFromAngles(p.c, p.phi, p.psi, p.mc) == solid::MohrCoulombStatus::Ok &&
           solid::DruckerPragerFromMohrCoulomb(solid::DPCone::Inscribed, p.phi, 0.0, p.c, p.inscribed) == solid::DruckerPragerStatus::Ok;
  }
  static PetscErrorCode View(const Params &p, PetscViewer v);
};

} // namespace material
} // namespace gsph

#endif
