/*
   Pointwise constitutive physics for solids and soil: the functions the particle loops inline.
   Header-only, fixed-size Eigen types, no allocation, no PETSc; every function is const& in and
   returns (or writes) its result explicitly, so each can be unit-tested on its own.

   Sign convention (throughout): TENSION POSITIVE, as in Bui et al. (2008). A soil at rest under
   gravity has a negative trace; I1 = tr(sigma) < 0 in compression.

   Contents
     Voigt storage       ToTensor / FromTensor, the one place a symmetric tensor is packed.
     Elastic constants   ElasticFromAnyTwo: E, nu, K, G and Lame lambda from any two of E, nu, K, G.
     Kinematics          StrainRate D and spin W of the SPH velocity gradient L.
     Hooke + Jaumann     HookeStressRate: the objective (Jaumann) rate of linear elasticity.
     Drucker-Prager      DruckerPragerFromMohrCoulomb (cone matched to Mohr-Coulomb),
                         DruckerPragerYield, DruckerPragerStressRate (elastic-perfectly plastic,
                         non-associated), ReturnToYieldSurface (tension cracking + stress scaling).
     Eigen-decomposition SymmetricEigen: Kopp's (2008) hybrid analytic 3x3 symmetric solver.

   References
     H.H. Bui, R. Fukagawa, K. Sako, S. Ohno (2008), Lagrangian meshfree particles method (SPH) for
       large deformation and failure flows of geomaterial using elastic-plastic soil constitutive
       model, Int. J. Numer. Anal. Meth. Geomech. 32:1537-1570.
     J. Kopp (2008), Efficient numerical diagonalization of hermitian 3x3 matrices,
       Int. J. Mod. Phys. C 19:523-548.
     W.F. Chen, Plasticity in Reinforced Concrete (1982) and Chen & Mizuno, Nonlinear Analysis in
       Soil Mechanics (1990), for the Drucker-Prager cones matched to Mohr-Coulomb.
*/
#ifndef GSPH_SOLID_H
#define GSPH_SOLID_H

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace gsph {
namespace solid {

using Vec3   = Eigen::Vector3d;
using Mat3   = Eigen::Matrix3d;
using Voigt6 = Eigen::Matrix<double, 6, 1>;

constexpr double kPi = 3.14159265358979323846;

/* ---------------------------------------------------------------------------------------------
   Voigt storage of a symmetric tensor: 6 TENSOR components in the order [xx, yy, zz, xy, yz, xz].
   No factor 2 on the shear entries (this is storage, not the engineering-strain convention), so a
   strain and a stress are packed alike and a:b = sum_{i<3} a_i b_i + 2 sum_{i>=3} a_i b_i.
   Plane strain keeps all six (sigma_zz is a state variable; xz and yz stay zero).
   --------------------------------------------------------------------------------------------- */
namespace voigt {
constexpr int XX = 0, YY = 1, ZZ = 2, XY = 3, YZ = 4, XZ = 5;
}

inline Mat3 ToTensor(const Voigt6 &v)
{
  Mat3 t;
  t << v[voigt::XX], v[voigt::XY], v[voigt::XZ],
       v[voigt::XY], v[voigt::YY], v[voigt::YZ],
       v[voigt::XZ], v[voigt::YZ], v[voigt::ZZ];
  return t;
}

/* Packs the symmetric part: off-diagonal entries are (t_ab + t_ba)/2, exact for a symmetric t. */
inline Voigt6 FromTensor(const Mat3 &t)
{
  Voigt6 v;
  v[voigt::XX] = t(0, 0);
  v[voigt::YY] = t(1, 1);
  v[voigt::ZZ] = t(2, 2);
  v[voigt::XY] = 0.5 * (t(0, 1) + t(1, 0));
  v[voigt::YZ] = 0.5 * (t(1, 2) + t(2, 1));
  v[voigt::XZ] = 0.5 * (t(0, 2) + t(2, 0));
  return v;
}

/* Deviatoric part s = a - tr(a)/3 I. */
inline Mat3 Deviator(const Mat3 &a)
{
  Mat3 s = a;
  s.diagonal().array() -= a.trace() / 3.0;
  return s;
}

/* ---------------------------------------------------------------------------------------------
   Isotropic linear elasticity. ElasticFromAnyTwo fills all constants from any two of E, nu, K, G:
     (E, nu):  K = E/(3(1-2nu)),        G = E/(2(1+nu))
     (E, K):   nu = (3K-E)/(6K),        G = 3KE/(9K-E)
     (E, G):   nu = E/(2G) - 1,         K = EG/(3(3G-E))
     (nu, K):  E = 3K(1-2nu),           G = 3K(1-2nu)/(2(1+nu))
     (nu, G):  E = 2G(1+nu),            K = 2G(1+nu)/(3(1-2nu))
     (K, G):   E = 9KG/(3K+G),          nu = (3K-2G)/(2(3K+G))
   and lambda = K - 2G/3. Valid: E, K, G > 0 and -1 < nu < 1/2, checked on the inputs and again on
   the derived constants (e.g. E >= 9K or E >= 3G give nu outside the range). On error the output
   is left untouched; the caller reports the code with the offending values.
   --------------------------------------------------------------------------------------------- */
struct ElasticParams {
  double E;      /* Young's modulus [Pa] */
  double nu;     /* Poisson's ratio [-] */
  double K;      /* bulk modulus [Pa] */
  double G;      /* shear modulus [Pa] */
  double lambda; /* Lame's first parameter [Pa], K - 2G/3 (may be negative for nu < 0) */
};

enum class ElasticConstant { YoungModulus, PoissonRatio, BulkModulus, ShearModulus };

enum class ElasticStatus {
  Ok,
  SameConstantTwice,  /* both inputs name the same constant */
  NotFinite,          /* an input or a derived constant is inf/nan */
  NonPositiveModulus, /* E, K or G <= 0 (given or derived) */
  PoissonOutOfRange   /* nu outside (-1, 1/2) (given or derived) */
};

inline const char *ElasticStatusString(ElasticStatus s)
{
  switch (s) {
  case ElasticStatus::Ok: return "ok";
  case ElasticStatus::SameConstantTwice: return "the same elastic constant was given twice";
  case ElasticStatus::NotFinite: return "an elastic constant is not finite";
  case ElasticStatus::NonPositiveModulus: return "E, K and G must be > 0";
  case ElasticStatus::PoissonOutOfRange: return "Poisson's ratio must lie in (-1, 0.5)";
  }
  return "unknown";
}

namespace detail {
inline ElasticStatus CheckElastic(double E, double nu, double K, double G)
{
  /* nu first: nu = 1/2 exactly makes K infinite, and the range is the better message */
  if (std::isfinite(nu) && !(nu > -1.0 && nu < 0.5)) return ElasticStatus::PoissonOutOfRange;
  if (!std::isfinite(E) || !std::isfinite(nu) || !std::isfinite(K) || !std::isfinite(G)) return ElasticStatus::NotFinite;
  if (!(E > 0.0 && K > 0.0 && G > 0.0)) return ElasticStatus::NonPositiveModulus;
  return ElasticStatus::Ok;
}
} // namespace detail

inline ElasticStatus ElasticFromAnyTwo(ElasticConstant a, double va, ElasticConstant b, double vb, ElasticParams &out)
{
  using C = ElasticConstant;
  if (a == b) return ElasticStatus::SameConstantTwice;
  if (!std::isfinite(va) || !std::isfinite(vb)) return ElasticStatus::NotFinite;
  /* Order the pair as (E, nu, K, G) so each case below appears once. */
  if (static_cast<int>(a) > static_cast<int>(b)) {
    std::swap(a, b);
    std::swap(va, vb);
  }
  for (int i = 0; i < 2; i++) {
    const C      c = i ? b : a;
    const double v = i ? vb : va;
    if (c == C::PoissonRatio) {
      if (!(v > -1.0 && v < 0.5)) return ElasticStatus::PoissonOutOfRange;
    } else if (!(v > 0.0)) return ElasticStatus::NonPositiveModulus;
  }
  double E = 0, nu = 0, K = 0, G = 0;
  if (a == C::YoungModulus && b == C::PoissonRatio) {
    E = va; nu = vb;
    K = E / (3.0 * (1.0 - 2.0 * nu));
    G = E / (2.0 * (1.0 + nu));
  } else if (a == C::YoungModulus && b == C::BulkModulus) {
    E = va; K = vb;
    nu = (3.0 * K - E) / (6.0 * K);
    G  = 3.0 * K * E / (9.0 * K - E);
  } else if (a == C::YoungModulus && b == C::ShearModulus) {
    E = va; G = vb;
    nu = E / (2.0 * G) - 1.0;
    K  = E * G / (3.0 * (3.0 * G - E));
  } else if (a == C::PoissonRatio && b == C::BulkModulus) {
    nu = va; K = vb;
    E = 3.0 * K * (1.0 - 2.0 * nu);
    G = E / (2.0 * (1.0 + nu));
  } else if (a == C::PoissonRatio && b == C::ShearModulus) {
    nu = va; G = vb;
    E = 2.0 * G * (1.0 + nu);
    K = E / (3.0 * (1.0 - 2.0 * nu));
  } else { /* (K, G) */
    K = va; G = vb;
    E  = 9.0 * K * G / (3.0 * K + G);
    nu = (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G));
  }
  const ElasticStatus st = detail::CheckElastic(E, nu, K, G);
  if (st != ElasticStatus::Ok) return st;
  out = ElasticParams{E, nu, K, G, K - 2.0 * G / 3.0};
  return ElasticStatus::Ok;
}

/* ---------------------------------------------------------------------------------------------
   Kinematics of the SPH velocity gradient L, L_ab = dv_a/dx_b:
     strain rate D = (L + L^T)/2,   spin W = (L - L^T)/2   (Bui 2008: eps_dot and omega_dot).
   --------------------------------------------------------------------------------------------- */
inline Mat3 StrainRate(const Mat3 &L) { return 0.5 * (L + L.transpose()); }
inline Mat3 Spin(const Mat3 &L) { return 0.5 * (L - L.transpose()); }

/* Co-rotational terms of the Jaumann rate: dsigma/dt = sigma_jaumann + W sigma - sigma W.
   Bui 2008 writes them as sigma^{ag} omega^{bg} + sigma^{gb} omega^{ag} = (sigma W^T + W sigma)_{ab}
   with omega^{ab} = (dv^a/dx^b - dv^b/dx^a)/2 = W_ab; since W^T = -W this is W sigma - sigma W.
   Check: under a rigid rotation v = W x (W constant), sigma(t) = R sigma0 R^T with dR/dt = W R, so
   dsigma/dt = W sigma - sigma W exactly: a stress carried by a rigidly spinning body only rotates. */
inline Mat3 JaumannSpinTerms(const Mat3 &sigma, const Mat3 &W) { return W * sigma - sigma * W; }

/* Hooke's law in Jaumann-rate form (Bui 2008, the elastic part of their stress-strain relation):
     dsigma/dt = 2G (D - tr(D)/3 I) + K tr(D) I + W sigma - sigma W. */
inline Mat3 HookeStressRate(const Mat3 &sigma, const Mat3 &L, const ElasticParams &el)
{
  const Mat3   D  = StrainRate(L);
  const double tr = D.trace();
  Mat3         r  = 2.0 * el.G * D;
  r.diagonal().array() += (el.K - 2.0 * el.G / 3.0) * tr;
  return r + JaumannSpinTerms(sigma, Spin(L));
}

/* The same rate on Voigt arrays (sig, r: [xx, yy, zz, xy, yz, xz]), written out: the solver forms it
   for every solid particle twice a step, where the tensor form's 3x3 products and packing cost
   three times the arithmetic. With W antisymmetric (w_xy = W_01, w_yz = W_12, w_xz = W_02) and
   sigma symmetric, W sigma - sigma W = M + M^T with M = W sigma, so
     J_xx = 2 (w_xy s_xy + w_xz s_xz),  J_yy = 2 (w_yz s_yz - w_xy s_xy),  J_zz = -2 (w_xz s_xz + w_yz s_yz),
     J_xy = w_xy (s_yy - s_xx) + w_xz s_yz + w_yz s_xz,
     J_yz = w_yz (s_zz - s_yy) - w_xy s_xz - w_xz s_xy,
     J_xz = w_xz (s_zz - s_xx) + w_xy s_yz - w_yz s_xy.
   Equal to HookeStressRate to rounding (tests/unit/test_solid.cpp). D is returned in d (Voigt)
   for the plastic part. */
inline void HookeStressRateVoigt(const double sig[6], const Mat3 &L, const ElasticParams &el, double r[6], double d[6])
{
  d[0] = L(0, 0);
  d[1] = L(1, 1);
  d[2] = L(2, 2);
  d[3] = 0.5 * (L(0, 1) + L(1, 0));
  d[4] = 0.5 * (L(1, 2) + L(2, 1));
  d[5] = 0.5 * (L(0, 2) + L(2, 0));
  const double wxy = 0.5 * (L(0, 1) - L(1, 0)), wyz = 0.5 * (L(1, 2) - L(2, 1)), wxz = 0.5 * (L(0, 2) - L(2, 0));
  const double sxx = sig[0], syy = sig[1], szz = sig[2], sxy = sig[3], syz = sig[4], sxz = sig[5];
  const double g2 = 2.0 * el.G, lt = el.lambda * (d[0] + d[1] + d[2]);
  r[0] = g2 * d[0] + lt + 2.0 * (wxy * sxy + wxz * sxz);
  r[1] = g2 * d[1] + lt + 2.0 * (wyz * syz - wxy * sxy);
  r[2] = g2 * d[2] + lt - 2.0 * (wxz * sxz + wyz * syz);
  r[3] = g2 * d[3] + wxy * (syy - sxx) + wxz * syz + wyz * sxz;
  r[4] = g2 * d[4] + wyz * (szz - syy) - wxy * sxz - wxz * sxy;
  r[5] = g2 * d[5] + wxz * (szz - sxx) + wxy * syz - wyz * sxy;
}

/* ---------------------------------------------------------------------------------------------
   Drucker-Prager, elastic-perfectly plastic, after Bui et al. (2008), tension positive:
     f(sigma) = alpha_phi I1 + sqrt(J2) - k_c,   I1 = tr(sigma),  J2 = s:s/2,  s = dev(sigma),
   f < 0 elastic, f = 0 on the cone, f > 0 not admissible. The cone axis is the hydrostatic line,
   opening towards compression (I1 -> -inf); its apex is at I1 = k_c/alpha_phi (tension side).
   Plastic potential (non-associated) g = alpha_psi I1 + sqrt(J2), so the plastic strain rate is
   lambda_dot (alpha_psi I + s/(2 sqrt(J2))); psi = phi is associated flow.

   Cones matched to Mohr-Coulomb (c cohesion, phi friction angle, psi dilatancy angle; radians):
     PlaneStrain   alpha = tan(phi)/sqrt(9 + 12 tan^2 phi),   k = 3c/sqrt(9 + 12 tan^2 phi)
                   (Bui 2008: identical Mohr-Coulomb and Drucker-Prager failure in plane strain
                   under associated flow; also the cone inscribed in the Mohr-Coulomb pyramid).
     Compression   alpha = 2 sin(phi)/(sqrt(3)(3 - sin phi)),  k = 6c cos(phi)/(sqrt(3)(3 - sin phi))
                   (outer cone, through the compression meridian / triaxial compression).
     Extension     the same with 3 + sin phi (through the extension meridian).
     Inscribed     = PlaneStrain constants, tangent to the six faces of the pyramid
                   (tan phi/sqrt(9+12 tan^2 phi) = sin phi/(sqrt(3) sqrt(3 + sin^2 phi))).
   alpha_psi is the cone's alpha formula evaluated at psi.
   --------------------------------------------------------------------------------------------- */
/* Explicit values: options tables index the cones in this order. */
enum class DPCone { PlaneStrain = 0, Compression = 1, Extension = 2, Inscribed = 3 };

struct DruckerPragerParams {
  double alpha_phi; /* friction coefficient of the yield cone [-] */
  double k_c;       /* cohesion term [Pa] */
  double alpha_psi; /* dilatancy coefficient of the plastic potential [-] */
};

enum class DruckerPragerStatus {
  Ok,
  NotFinite,
  FrictionAngleOutOfRange,  /* phi outside [0, pi/2) */
  DilatancyAngleOutOfRange, /* psi outside [0, phi] */
  NegativeCohesion          /* c < 0 */
};

inline const char *DruckerPragerStatusString(DruckerPragerStatus s)
{
  switch (s) {
  case DruckerPragerStatus::Ok: return "ok";
  case DruckerPragerStatus::NotFinite: return "a Drucker-Prager parameter is not finite";
  case DruckerPragerStatus::FrictionAngleOutOfRange: return "friction angle must lie in [0, 90) deg";
  case DruckerPragerStatus::DilatancyAngleOutOfRange: return "dilatancy angle must lie in [0, friction angle]";
  case DruckerPragerStatus::NegativeCohesion: return "cohesion must be >= 0";
  }
  return "unknown";
}

namespace detail {
/* (alpha, k/c) of a cone for angle a. */
inline void DPConeCoefficients(DPCone cone, double a, double &alpha, double &kc_per_c)
{
  if (cone == DPCone::Compression || cone == DPCone::Extension) {
    const double sn = std::sin(a), d = std::sqrt(3.0) * (cone == DPCone::Compression ? 3.0 - sn : 3.0 + sn);
    alpha    = 2.0 * sn / d;
    kc_per_c = 6.0 * std::cos(a) / d;
  } else { /* PlaneStrain and Inscribed */
    const double t = std::tan(a), d = std::sqrt(9.0 + 12.0 * t * t);
    alpha    = t / d;
    kc_per_c = 3.0 / d;
  }
}
} // namespace detail

inline DruckerPragerStatus DruckerPragerFromMohrCoulomb(DPCone cone, double phi, double psi, double c, DruckerPragerParams &out)
{
  if (!std::isfinite(phi) || !std::isfinite(psi) || !std::isfinite(c)) return DruckerPragerStatus::NotFinite;
  if (!(phi >= 0.0 && phi < 0.5 * kPi)) return DruckerPragerStatus::FrictionAngleOutOfRange;
  if (!(psi >= 0.0 && psi <= phi)) return DruckerPragerStatus::DilatancyAngleOutOfRange;
  if (!(c >= 0.0)) return DruckerPragerStatus::NegativeCohesion;
  double a_phi = 0, k_per_c = 0, a_psi = 0, unused = 0;
  detail::DPConeCoefficients(cone, phi, a_phi, k_per_c);
  detail::DPConeCoefficients(cone, psi, a_psi, unused);
  out = DruckerPragerParams{a_phi, k_per_c * c, a_psi};
  return DruckerPragerStatus::Ok;
}

/* sqrt(J2) of a deviator s: J2 = s:s/2. */
inline double SqrtJ2(const Mat3 &s) { return std::sqrt(0.5 * s.squaredNorm()); }

inline double DruckerPragerYield(const Mat3 &sigma, const DruckerPragerParams &dp)
{
  return dp.alpha_phi * sigma.trace() + SqrtJ2(Deviator(sigma)) - dp.k_c;
}

/* The size of the terms of f, for relative tolerances on f: alpha|I1| + sqrt(J2) + k_c. */
inline double DruckerPragerScale(const Mat3 &sigma, const DruckerPragerParams &dp)
{
  return dp.alpha_phi * std::fabs(sigma.trace()) + SqrtJ2(Deviator(sigma)) + dp.k_c;
}

/* A state counts as on the yield surface when f >= -kYieldSurfaceTol * DruckerPragerScale. After
   ReturnToYieldSurface a plastic state has |f| at rounding level (~1e-16 relative), so the band
   only has to absorb rounding. */
constexpr double kYieldSurfaceTol = 1e-10;

/* Elastic-perfectly plastic Drucker-Prager stress rate (Bui 2008, section 3: the stress-strain
   relation of the elastic-perfectly plastic model and its plastic multiplier):
     dsigma/dt = W sigma - sigma W + 2G e_dot + K eps_dot_kk I
                 - lambda_dot (3 alpha_psi K I + (G/sqrt(J2)) s),
     lambda_dot = (3 alpha_phi K eps_dot_kk + (G/sqrt(J2)) s:eps_dot) / (9 alpha_phi alpha_psi K + G),
   with e_dot = dev(D), eps_dot = D. lambda_dot follows from the consistency condition
   (df/dsigma) : dsigma/dt = 0 with df/dsigma = alpha_phi I + s/(2 sqrt(J2)) and elastic stiffness
   2G (deviatoric) + 3K (volumetric); the spin terms drop out because a rotation leaves I1 and J2
   unchanged. The plastic part is applied only on the surface (f >= -yield_tol * scale) and under
   plastic loading (lambda_dot > 0), otherwise the rate is Hooke's and lambda_dot = 0. At the apex
   (sqrt(J2) = 0) df/dsigma is undefined; the elastic rate is used there and ReturnToYieldSurface
   brings the updated state back.
   lambda_dot [1/s] is returned for the caller's plastic-strain history. */
inline Mat3 DruckerPragerStressRate(const Mat3 &sigma, const Mat3 &L, const ElasticParams &el, const DruckerPragerParams &dp, double &lambda_dot,
                                    double yield_tol = kYieldSurfaceTol)
{
  Mat3 rate  = HookeStressRate(sigma, L, el);
  lambda_dot = 0.0;
  const double I1 = sigma.trace();
  const Mat3   s  = Deviator(sigma);
  const double q  = SqrtJ2(s);
  if (!(q > 0.0)) return rate;
  const double f = dp.alpha_phi * I1 + q - dp.k_c;
  if (f < -yield_tol * (dp.alpha_phi * std::fabs(I1) + q + dp.k_c)) return rate;
  const Mat3   D   = StrainRate(L);
  const double num = 3.0 * dp.alpha_phi * el.K * D.trace() + (el.G / q) * s.cwiseProduct(D).sum();
  const double ld  = num / (9.0 * dp.alpha_phi * dp.alpha_psi * el.K + el.G);
  if (!(ld > 0.0)) return rate;
  lambda_dot = ld;
  rate -= ld * (el.G / q) * s;
  rate.diagonal().array() -= ld * 3.0 * dp.alpha_psi * el.K;
  return rate;
}

/* The same rate on Voigt arrays (sig, r as HookeStressRateVoigt), without tensors; returns
   lambda_dot. Equal to DruckerPragerStressRate to rounding (tests/unit/test_solid.cpp). */
inline double DruckerPragerStressRateVoigt(const double sig[6], const Mat3 &L, const ElasticParams &el, const DruckerPragerParams &dp, double r[6], double yield_tol = kYieldSurfaceTol)
{
  double d[6];
  HookeStressRateVoigt(sig, L, el, r, d);
  const double I1 = sig[0] + sig[1] + sig[2], m = I1 / 3.0;
  const double s[6] = {sig[0] - m, sig[1] - m, sig[2] - m, sig[3], sig[4], sig[5]};
  const double q    = std::sqrt(0.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  if (!(q > 0.0)) return 0.0;
  const double f = dp.alpha_phi * I1 + q - dp.k_c;
  if (f < -yield_tol * (dp.alpha_phi * std::fabs(I1) + q + dp.k_c)) return 0.0;
  const double sd  = s[0] * d[0] + s[1] * d[1] + s[2] * d[2] + 2.0 * (s[3] * d[3] + s[4] * d[4] + s[5] * d[5]); /* s:D */
  const double num = 3.0 * dp.alpha_phi * el.K * (d[0] + d[1] + d[2]) + (el.G / q) * sd;
  const double ld  = num / (9.0 * dp.alpha_phi * dp.alpha_psi * el.K + el.G);
  if (!(ld > 0.0)) return 0.0;
  const double gs = ld * (el.G / q), vol = ld * 3.0 * dp.alpha_psi * el.K;
  for (int c = 0; c < 6; c++) r[c] -= gs * s[c] + (c < 3 ? vol : 0.0);
  return ld;
}

/* ---------------------------------------------------------------------------------------------
   Return to the yield surface after each stress update (Bui 2008, "tension cracking" and "stress
   scaling back"), tension positive, f = alpha_phi I1 + sqrt(J2) - k_c <= 0 inside:
   (i) tension cracking: if -alpha_phi I1 + k_c < 0, i.e. I1 > k_c/alpha_phi (past the apex on the
       tension side), the hydrostatic part is shifted to the apex: sigma_ii -= (I1 - k_c/alpha_phi)/3,
       so I1 = k_c/alpha_phi. (Only for alpha_phi > 0; for phi = 0 the cylinder has no apex.)
   (ii) stress scaling: if -alpha_phi I1 + k_c < sqrt(J2) (f > 0, outside the cone) the deviator is
       scaled by r = (-alpha_phi I1 + k_c)/sqrt(J2) in [0, 1), keeping I1 and the Lode angle; this
       is a radial return along the deviatoric ray, not the closest-point projection.
   After (i), -alpha_phi I1 + k_c = 0 so (ii) gives r = 0: a cracked state lands on the apex.
   A state with f <= 0 and I1 <= k_c/alpha_phi is returned unchanged (bit for bit). */
enum class ReturnKind { None, Scaled, TensionCracked };

inline Mat3 ReturnToYieldSurface(const Mat3 &sigma, const DruckerPragerParams &dp, ReturnKind &kind)
{
  kind      = ReturnKind::None;
  double I1 = sigma.trace();
  Mat3   s  = Deviator(sigma);
  if (dp.alpha_phi > 0.0 && -dp.alpha_phi * I1 + dp.k_c < 0.0) {
    kind = ReturnKind::TensionCracked;
    I1   = dp.k_c / dp.alpha_phi;
  }
  const double q   = SqrtJ2(s);
  const double lim = -dp.alpha_phi * I1 + dp.k_c; /* the admissible sqrt(J2) at this I1 */
  if (lim < q) {
    if (kind == ReturnKind::None) kind = ReturnKind::Scaled;
    s *= lim > 0.0 ? lim / q : 0.0;
  }
  if (kind == ReturnKind::None) return sigma;
  s.diagonal().array() += I1 / 3.0;
  return s;
}

inline Mat3 ReturnToYieldSurface(const Mat3 &sigma, const DruckerPragerParams &dp)
{
  ReturnKind kind;
  return ReturnToYieldSurface(sigma, dp, kind);
}

/* The same return on a Voigt array, in place and without building tensors: the solver applies it
   to every soil particle after every stress update, and most states are inside the cone, where
   only I1 and J2 are needed. Gives the tensor version's result (tests/unit/test_solid.cpp). */
inline ReturnKind ReturnToYieldSurfaceVoigt(double v[6], const DruckerPragerParams &dp)
{
  ReturnKind kind = ReturnKind::None;
  double     I1   = v[0] + v[1] + v[2];
  const double m  = I1 / 3.0;
  double     s[6] = {v[0] - m, v[1] - m, v[2] - m, v[3], v[4], v[5]};
  if (dp.alpha_phi > 0.0 && -dp.alpha_phi * I1 + dp.k_c < 0.0) {
    kind = ReturnKind::TensionCracked;
    I1   = dp.k_c / dp.alpha_phi;
  }
  const double q   = std::sqrt(0.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  const double lim = -dp.alpha_phi * I1 + dp.k_c;
  if (lim < q) {
    if (kind == ReturnKind::None) kind = ReturnKind::Scaled;
    const double f = lim > 0.0 ? lim / q : 0.0;
    for (double &c : s) c *= f;
  }
  if (kind == ReturnKind::None) return kind;
  for (int c = 0; c < 6; c++) v[c] = s[c] + (c < 3 ? I1 / 3.0 : 0.0);
  return kind;
}

/* ---------------------------------------------------------------------------------------------
   Symmetric 3x3 eigen-decomposition A = Q diag(w) Q^T, after Kopp (2008)'s hybrid method, written
   from the mathematics:
   1. Eigenvalues analytically (Cardano, trigonometric form) from the deviator B = A - m I,
      m = tr(A)/3: with J2 = tr(B^2)/2, J3 = det(B), r = sqrt(J2/3), the roots of
      beta^3 - J2 beta - J3 = 0 are beta = 2 r cos(theta + 2 pi k/3), cos(3 theta) = J3/(2 r^3).
      Working on the deviator (not on the characteristic-polynomial coefficients of A) keeps the
      spread of the eigenvalues from cancelling against m^2 when A is near-hydrostatic.
   2. Eigenvectors by cross products: for an eigenvalue beta, any two rows of B - beta I span the
      plane orthogonal to its eigenvector, so their cross product is the eigenvector (the three
      cross products are the columns of adj(B - beta I)); the largest of the three is used. The
      first vector belongs to the most isolated eigenvalue (the largest or the smallest), the second
      to the middle one (Gram-Schmidt against the first), the third is their cross product.
   3. Fallback (Kopp's criterion): if a cross product has |v|^2 <= 256 eps max(t, t^2)^2,
      t = max|lambda|, the rows were (nearly) parallel - a (near-)degenerate or badly scaled case -
      and the cyclic Jacobi iteration is used instead. Note that the criterion is Kopp's and not
      scale invariant: for t < 1 it is t^2-based, so small-scaled matrices take the fallback more
      often; the result meets the same accuracy either way.
   Refinement (not in Kopp): the two remaining eigenvalues come out of the cubic with an error
   ~eps r^2/gap when they are close, which mixes their cross-product vectors by ~error/gap and
   leaves a residual ~eps r^2/gap. One exact 2x2 Jacobi rotation of B restricted to the span of the
   second and third vectors removes that mixing, and all eigenvalues are then taken as Rayleigh
   quotients; this costs a few dozen flops and makes the residual ~eps max|lambda| for any gap.
   Input: A symmetric (the analytic path reads all nine entries). Output: w ascending, Q's columns
   the unit eigenvectors, Q a rotation (det +1). Returns EigenPath::Fallback when the Jacobi
   iteration was used (for tests and statistics).
   --------------------------------------------------------------------------------------------- */
enum class EigenPath { Analytic, Fallback };

namespace detail {

/* Cyclic Jacobi on a symmetric 3x3 (textbook: each rotation annihilates one off-diagonal pair;
   quadratic convergence). An off-diagonal entry negligible against both its diagonal entries is set
   to zero; the loop ends when all three are zero. */
inline void JacobiEigen3(const Mat3 &A, Vec3 &w, Mat3 &Q)
{
  Mat3 a = 0.5 * (A + A.transpose());
  Q.setIdentity();
  constexpr int pairs[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}}; /* p, q, the remaining index r */
  for (int sweep = 0; sweep < 50; sweep++) {
    if (a(0, 1) == 0.0 && a(0, 2) == 0.0 && a(1, 2) == 0.0) break;
    for (const auto &pq : pairs) {
      const int    p = pq[0], q = pq[1], r = pq[2];
      const double apq = a(p, q);
      if (apq == 0.0) continue;
      const double g = 100.0 * std::fabs(apq);
      if (sweep > 3 && std::fabs(a(p, p)) + g == std::fabs(a(p, p)) && std::fabs(a(q, q)) + g == std::fabs(a(q, q))) {
        a(p, q) = a(q, p) = 0.0;
        continue;
      }
      /* Rotation angle from cot(2 theta) = (a_qq - a_pp)/(2 a_pq); t = tan(theta), the smaller root. */
      const double h = a(q, q) - a(p, p);
      double       t;
      if (std::fabs(h) + g == std::fabs(h)) t = apq / h; /* theta ~ a_pq/h, avoids overflow of h^2 */
      else {
        const double theta = 0.5 * h / apq;
        t = 1.0 / (std::fabs(theta) + std::sqrt(1.0 + theta * theta));
        if (theta < 0.0) t = -t;
      }
      const double c = 1.0 / std::sqrt(1.0 + t * t), s = t * c, tau = s / (1.0 + c);
      a(p, p) -= t * apq;
      a(q, q) += t * apq;
      a(p, q) = a(q, p) = 0.0;
      const double arp = a(r, p), arq = a(r, q);
      a(r, p) = a(p, r) = arp - s * (arq + arp * tau);
      a(r, q) = a(q, r) = arq + s * (arp - arq * tau);
      for (int k = 0; k < 3; k++) {
        const double qp = Q(k, p), qq = Q(k, q);
        Q(k, p) = qp - s * (qq + qp * tau);
        Q(k, q) = qq + s * (qp - qq * tau);
      }
    }
  }
  w = a.diagonal();
}

/* The largest of the three cross products of the rows of M (= columns of adj(M) up to sign). */
inline Vec3 LargestRowCross(const Mat3 &M, double &norm2)
{
  const Vec3   r0 = M.row(0).transpose(), r1 = M.row(1).transpose(), r2 = M.row(2).transpose();
  const Vec3   c01 = r0.cross(r1), c02 = r0.cross(r2), c12 = r1.cross(r2);
  const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  if (n01 >= n02 && n01 >= n12) {
    norm2 = n01;
    return c01;
  }
  if (n02 >= n12) {
    norm2 = n02;
    return c02;
  }
  norm2 = n12;
  return c12;
}

/* Ascending order of (w, Q columns), then det(Q) = +1. */
inline void SortEigen(Vec3 &w, Mat3 &Q)
{
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2 - i; j++)
      if (w[j] > w[j + 1]) {
        std::swap(w[j], w[j + 1]);
        Q.col(j).swap(Q.col(j + 1));
      }
  if (Q.col(0).cross(Q.col(1)).dot(Q.col(2)) < 0.0) Q.col(2) = -Q.col(2);
}

} // namespace detail

namespace detail {
/* Steps 1-2 and the refinement; false when Kopp's criterion asks for the fallback. */
inline bool AnalyticEigen3(const Mat3 &A, Vec3 &w, Mat3 &Q)
{
  const double m = A.trace() / 3.0;
  Mat3         B = A;
  B.diagonal().array() -= m;
  const double j2 = 0.5 * (B(0, 0) * B(0, 0) + B(1, 1) * B(1, 1) + B(2, 2) * B(2, 2)) + B(0, 1) * B(0, 1) + B(0, 2) * B(0, 2) + B(1, 2) * B(1, 2);
  if (!(j2 > 0.0)) return false; /* A = m I up to rounding of m: Jacobi returns its diagonal exactly */

  /* 1. Cardano on the deviator: b_hi >= b_mid >= b_lo. */
  const double r     = std::sqrt(j2 / 3.0);
  const double c3    = std::clamp(B.determinant() / (2.0 * r * r * r), -1.0, 1.0);
  const double theta = std::acos(c3) / 3.0; /* in [0, pi/3] */
  const double ct = std::cos(theta), st = std::sin(theta);
  const double b_hi = 2.0 * r * ct, b_lo = -r * (ct + std::sqrt(3.0) * st); /* 2r cos(theta + 2pi/3) */
  const double b_mid = -b_hi - b_lo; /* trace zero */
  const double t     = std::max(std::fabs(m + b_hi), std::fabs(m + b_lo));
  const double u     = std::max(t, t * t);
  const double thr   = 256.0 * std::numeric_limits<double>::epsilon() * u * u;

  /* 2. First vector: the most isolated eigenvalue; second: the middle one, orthogonalised. */
  const double b_iso = (b_hi - b_mid) >= (b_mid - b_lo) ? b_hi : b_lo;
  double       n2;
  Mat3         M = B;
  M.diagonal().array() -= b_iso;
  Vec3 v0 = LargestRowCross(M, n2);
  if (!(n2 > thr)) return false;
  v0 /= std::sqrt(n2);
  M = B;
  M.diagonal().array() -= b_mid;
  Vec3 v1 = LargestRowCross(M, n2);
  if (!(n2 > thr)) return false;
  v1 -= v0.dot(v1) * v0;
  v1.normalize();
  Vec3 v2 = v0.cross(v1);

  /* Refinement: diagonalise B on span(v1, v2) by one exact rotation; Rayleigh quotients. */
  const double a11 = v1.dot(B * v1), a22 = v2.dot(B * v2), a12 = v1.dot(B * v2);
  double       l1 = a11, l2 = a22;
  if (a12 != 0.0) {
    const double h  = 0.5 * (a22 - a11) / a12;
    double       tt = 1.0 / (std::fabs(h) + std::sqrt(1.0 + h * h));
    if (h < 0.0) tt = -tt;
    const double c = 1.0 / std::sqrt(1.0 + tt * tt), s = tt * c;
    const Vec3   n1 = c * v1 - s * v2, n2v = s * v1 + c * v2;
    v1 = n1;
    v2 = n2v;
    l1 = a11 - tt * a12;
    l2 = a22 + tt * a12;
  }
  w << m + v0.dot(B * v0), m + l1, m + l2;
  Q.col(0) = v0;
  Q.col(1) = v1;
  Q.col(2) = v2;
  return true;
}
} // namespace detail

inline EigenPath SymmetricEigen(const Mat3 &A, Vec3 &w, Mat3 &Q)
{
  EigenPath path = EigenPath::Analytic;
  if (!detail::AnalyticEigen3(A, w, Q)) {
    detail::JacobiEigen3(A, w, Q);
    path = EigenPath::Fallback;
  }
  detail::SortEigen(w, Q);
  return path;
}

/* ---------------------------------------------------------------------------------------------
   Artificial stress against the tensile instability (Monaghan 2000, J. Comput. Phys. 159:290;
   Gray, Monaghan & Swift 2001, CMAME 190:6641): from a particle's stress over rho^2 (Voigt), the
   tensor R = -eps sum_a s_a q_a q_a^T over the principal values s_a > 0 (tension positive), zero in
   compression, in the principal frame of Kopp's decomposition. The pair term adds
   m_j (R_i + R_j) f_ij^n grad W, f_ij = W(r_ij)/W(dp), to the momentum equation.
   --------------------------------------------------------------------------------------------- */
inline Voigt6 ArtificialStress(const Voigt6 &s_over_rho2, double eps)
{
  Vec3 w;
  Mat3 Q;
  SymmetricEigen(ToTensor(s_over_rho2), w, Q);
  if (!(w.maxCoeff() > 0.0)) return Voigt6::Zero();
  Vec3 r;
  for (int a = 0; a < 3; a++) r(a) = w(a) > 0.0 ? -eps * w(a) : 0.0;
  return FromTensor(Q * r.asDiagonal() * Q.transpose());
}

} // namespace solid
} // namespace gsph

#endif
