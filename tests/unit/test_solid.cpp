/*
   Pointwise solid/soil physics (include/gsphsolid.h) against independent mathematics:
     Voigt packing round trip and component order;
     elastic constants from any two of E, nu, K, G (round trips, invalid input rejected);
     Hooke's law: the elastic rate equals lambda tr(D) I + 2G D (Lame form, independent of the
       K/G form the code uses) for uniaxial strain, pure shear and a general rate;
     Jaumann objectivity: a pre-stressed body spun rigidly through a quarter turn (RK4) keeps its
       principal stresses and ends at R sigma0 R^T;
     Drucker-Prager cones: phi = 0 gives k_c = c; each 3D cone touches the Mohr-Coulomb pyramid
       where it should (compression / extension meridian, tangent to the faces); the plane-strain
       constants reproduce the Mohr-Coulomb failure radius in plane strain under associated flow;
     elastic-plastic rate: consistency (df/dsigma : dsigma/dt = 0), the non-associated flow rule,
       unloading and the elastic range are Hooke's;
     return mapping (tension cracking + stress scaling) on 1e5 random states; a plastic step from
       the surface ends on the surface;
     Kopp-type 3x3 eigen-decomposition: residual and orthogonality bars on 1e5 random matrices
       (REFERENCES.md section 7 asks for 1e6; 1e5 keeps the unit suite fast - the benchmark runs
       1e6), near-degenerate pairs, exact special cases and the fallback path.
   Measured worst errors are attached to each test with RecordProperty (see --gtest_output=xml).
*/
#include <gtest/gtest.h>
#include "gsphsolid.h"
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace {

using namespace gsph::solid;

constexpr double kTolHooke      = 1e-12; /* relative: a few roundings of the K/G vs Lame forms */
constexpr double kTolRoundTrip  = 1e-12; /* relative: elastic constants through another pair */
constexpr double kTolObjective  = 1e-6;  /* relative: RK4 quarter turn, 200 steps (error ~1e-10) */
constexpr double kTolMeridian   = 1e-13; /* relative f on Mohr-Coulomb states where a cone touches */
constexpr double kTolReturn     = 1e-10; /* f after the return, relative to the size of its terms */
constexpr double kTolApex       = 1e-12; /* sqrt(J2) and alpha I1 - k_c at the apex, relative */
constexpr double kTolConsistent = 1e-12; /* df/dsigma:dsigma/dt relative to its elastic value */
constexpr double kTolFlowRule   = 1e-10; /* plastic strain rate vs lambda_dot dg/dsigma, rel. |D| */
constexpr double kTolEigRes     = 1e-12; /* max ||A v - lambda v|| / max|lambda| (REFERENCES 7) */
constexpr double kTolEigOrth    = 1e-12; /* ||Q^T Q - I||_inf (REFERENCES 7) */
constexpr double kTolEigExact   = 1e-14; /* "exact" special cases: a few ulps */
constexpr double kTolTrace      = 1e-13; /* I1 kept by the stress scaling, relative */
constexpr double kTolDiscriminates = 1e-3; /* a wrong cone must miss the plane-strain limit by more */
constexpr double kStepSize      = 1e-4;  /* stress increment of a plastic step, relative to the state */

double Deg(double d) { return d * kPi / 180.0; }

std::string Fmt(double x)
{
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

Mat3 RandomSymmetric(std::mt19937_64 &g, double scale)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Mat3                                   A;
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) A(i, j) = A(j, i) = scale * U(g);
  return A;
}

Mat3 RandomRotation(std::mt19937_64 &g)
{
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Quaterniond               q(N(g), N(g), N(g), N(g));
  q.normalize();
  return q.toRotationMatrix();
}

ElasticParams Elastic(double E, double nu)
{
  ElasticParams el{};
  EXPECT_EQ(ElasticFromAnyTwo(ElasticConstant::YoungModulus, E, ElasticConstant::PoissonRatio, nu, el), ElasticStatus::Ok);
  return el;
}

DruckerPragerParams DP(DPCone cone, double phi_deg, double psi_deg, double c)
{
  DruckerPragerParams dp{};
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(cone, Deg(phi_deg), Deg(psi_deg), c, dp), DruckerPragerStatus::Ok);
  return dp;
}

/* ------------------------------------------------------------------------------------------ */

TEST(SolidVoigt, OrderAndRoundTrip)
{
  Voigt6 v;
  v << 1, 2, 3, 4, 5, 6; /* xx yy zz xy yz xz */
  const Mat3 t = ToTensor(v);
  EXPECT_EQ(t(0, 0), 1);
  EXPECT_EQ(t(1, 1), 2);
  EXPECT_EQ(t(2, 2), 3);
  EXPECT_EQ(t(0, 1), 4);
  EXPECT_EQ(t(1, 0), 4);
  EXPECT_EQ(t(1, 2), 5);
  EXPECT_EQ(t(2, 1), 5);
  EXPECT_EQ(t(0, 2), 6);
  EXPECT_EQ(t(2, 0), 6);
  EXPECT_EQ(FromTensor(t), v);
  std::mt19937_64 g(7);
  for (int k = 0; k < 100; k++) {
    const Mat3 A = RandomSymmetric(g, 1e3);
    EXPECT_EQ(ToTensor(FromTensor(A)), A);
  }
}

/* ------------------------------------------------------------------------------------------ */

/* Hooke in Lame form, sigma_dot = lambda tr(D) I + 2G D: the reference the K/G form must match. */
Mat3 LameRate(const Mat3 &D, const ElasticParams &el) { return el.lambda * D.trace() * Mat3::Identity() + 2.0 * el.G * D; }

TEST(SolidElastic, HookeUniaxialStrainAndPureShear)
{
  double worst = 0;
  for (double nu : {-0.5, 0.0, 0.3, 0.45, 0.499}) {
    const ElasticParams el = Elastic(0.84e6, nu);
    const Mat3          sigma0 = Mat3::Zero();
    /* uniaxial strain: D = diag(e, 0, 0) -> (lambda + 2G) e, lambda e, lambda e */
    Mat3 L = Mat3::Zero();
    L(0, 0)      = 1e-3;
    Mat3 r       = HookeStressRate(sigma0, L, el);
    Mat3 ref     = LameRate(L, el);
    double scale = ref.cwiseAbs().maxCoeff();
    worst        = std::max(worst, (r - ref).cwiseAbs().maxCoeff() / scale);
    EXPECT_LE((r - ref).cwiseAbs().maxCoeff(), kTolHooke * scale) << "uniaxial nu " << nu;
    EXPECT_LE(std::fabs(r(0, 0) - (el.lambda + 2 * el.G) * 1e-3), kTolHooke * scale);
    EXPECT_LE(std::fabs(r(1, 1) - el.lambda * 1e-3), kTolHooke * scale);
    /* pure shear: D_xy = D_yx = g/2 (symmetric L, no spin) -> sigma_xy = G g, no normal stress */
    L.setZero();
    L(0, 1) = L(1, 0) = 0.5e-3;
    r               = HookeStressRate(sigma0, L, el);
    ref             = LameRate(L, el);
    scale           = ref.cwiseAbs().maxCoeff();
    worst           = std::max(worst, (r - ref).cwiseAbs().maxCoeff() / scale);
    EXPECT_LE((r - ref).cwiseAbs().maxCoeff(), kTolHooke * scale) << "shear nu " << nu;
    EXPECT_LE(std::fabs(r(0, 1) - el.G * 1e-3), kTolHooke * scale);
    EXPECT_LE(r.diagonal().cwiseAbs().maxCoeff(), kTolHooke * scale);
  }
  /* a general symmetric rate on a pre-stressed state: W = 0, so the state does not enter */
  std::mt19937_64 g(11);
  for (int k = 0; k < 1000; k++) {
    const ElasticParams el = Elastic(1e6 * (1 + k % 7), -0.9 + 1.39 * (k % 10) / 9.0);
    const Mat3          D  = RandomSymmetric(g, 1e-2);
    const Mat3          r  = HookeStressRate(RandomSymmetric(g, 1e5), D, el);
    const Mat3          ref = LameRate(D, el);
    const double        scale = ref.cwiseAbs().maxCoeff();
    worst = std::max(worst, (r - ref).cwiseAbs().maxCoeff() / scale);
    EXPECT_LE((r - ref).cwiseAbs().maxCoeff(), kTolHooke * scale);
  }
  RecordProperty("worst_relative_error", Fmt(worst));
}

TEST(SolidElastic, AnyTwoRoundTrip)
{
  using C = ElasticConstant;
  const C all[4] = {C::YoungModulus, C::PoissonRatio, C::BulkModulus, C::ShearModulus};
  double  worst  = 0;
  for (double E : {1e3, 0.84e6, 2.0e11})
    for (double nu : {-0.9, -0.3, 0.0, 0.2, 0.3, 0.3975, 0.45, 0.499}) {
      const ElasticParams ref = Elastic(E, nu);
      /* textbook relations, checked once on the (E, nu) result */
      EXPECT_LE(std::fabs(ref.E - 9 * ref.K * ref.G / (3 * ref.K + ref.G)), kTolRoundTrip * E);
      EXPECT_LE(std::fabs(ref.lambda - E * nu / ((1 + nu) * (1 - 2 * nu))), kTolRoundTrip * ref.K);
      const double val[4] = {ref.E, ref.nu, ref.K, ref.G};
      for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) {
          if (a == b) continue;
          ElasticParams el{};
          ASSERT_EQ(ElasticFromAnyTwo(all[a], val[a], all[b], val[b], el), ElasticStatus::Ok) << "E " << E << " nu " << nu << " pair " << a << b;
          const double e[5] = {std::fabs(el.E - ref.E) / ref.E, std::fabs(el.nu - ref.nu), std::fabs(el.K - ref.K) / ref.K,
                               std::fabs(el.G - ref.G) / ref.G, std::fabs(el.lambda - ref.lambda) / ref.K};
          for (double x : e) {
            worst = std::max(worst, x);
            EXPECT_LE(x, kTolRoundTrip) << "E " << E << " nu " << nu << " pair " << a << b;
          }
        }
    }
  RecordProperty("worst_relative_error", Fmt(worst));
}

TEST(SolidElastic, InvalidRejected)
{
  using C = ElasticConstant;
  using S = ElasticStatus;
  ElasticParams       el{1, 2, 3, 4, 5};
  const ElasticParams untouched = el;
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, 1e6, C::YoungModulus, 1e6, el), S::SameConstantTwice);
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, 0.0, C::PoissonRatio, 0.3, el), S::NonPositiveModulus);
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, -1e6, C::PoissonRatio, 0.3, el), S::NonPositiveModulus);
  EXPECT_EQ(ElasticFromAnyTwo(C::PoissonRatio, 0.5, C::YoungModulus, 1e6, el), S::PoissonOutOfRange);
  EXPECT_EQ(ElasticFromAnyTwo(C::PoissonRatio, -1.0, C::BulkModulus, 1e6, el), S::PoissonOutOfRange);
  EXPECT_EQ(ElasticFromAnyTwo(C::BulkModulus, 1e6, C::ShearModulus, -1.0, el), S::NonPositiveModulus);
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, 9.1e6, C::BulkModulus, 1e6, el), S::PoissonOutOfRange);  /* E > 9K: nu < -1 */
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, 3.5e6, C::ShearModulus, 1e6, el), S::PoissonOutOfRange); /* E > 3G: nu > 1/2 */
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, 3.0e6, C::ShearModulus, 1e6, el), S::PoissonOutOfRange); /* nu = 1/2 exactly */
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, NAN, C::ShearModulus, 1e6, el), S::NotFinite);
  EXPECT_EQ(ElasticFromAnyTwo(C::YoungModulus, INFINITY, C::ShearModulus, 1e6, el), S::NotFinite);
  EXPECT_EQ(el.E, untouched.E);
  EXPECT_EQ(el.G, untouched.G);
  EXPECT_STRNE(ElasticStatusString(S::PoissonOutOfRange), "unknown");
}

/* ------------------------------------------------------------------------------------------ */

/* Skew matrix [k]x: [k]x x = k cross x. The velocity field v = omega k cross x has L = omega [k]x. */
Mat3 Skew(const Vec3 &k)
{
  Mat3 m;
  m << 0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0;
  return m;
}

TEST(SolidJaumann, RigidRotationQuarterTurn)
{
  const ElasticParams el = Elastic(2e6, 0.3975);
  Mat3                sigma0;
  sigma0 << -3e4, 1.2e4, -0.7e4, 1.2e4, 2e4, 0.4e4, -0.7e4, 0.4e4, -1e4;
  const Eigen::SelfAdjointEigenSolver<Mat3> es0(sigma0);
  const double                              omega = 2.0, T = 0.5 * kPi / omega; /* quarter turn */
  const int                                 nsteps = 200;
  double                                    worst_pr = 0, worst_rot = 0;
  for (const Vec3 &axis : {Vec3(0, 0, 1), Vec3(1, 2, -0.5).normalized(), Vec3(-1, 0.3, 0.2).normalized()}) {
    const Mat3   L  = omega * Skew(axis);
    const double dt = T / nsteps;
    Mat3         s  = sigma0;
    auto         f  = [&](const Mat3 &x) { return HookeStressRate(x, L, el); };
    for (int n = 0; n < nsteps; n++) { /* classical RK4 */
      const Mat3 k1 = f(s), k2 = f(s + 0.5 * dt * k1), k3 = f(s + 0.5 * dt * k2), k4 = f(s + dt * k3);
      s += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> es(s);
    const double                              pr = (es.eigenvalues() - es0.eigenvalues()).cwiseAbs().maxCoeff() / es0.eigenvalues().cwiseAbs().maxCoeff();
    const Mat3                                R  = Eigen::AngleAxisd(omega * T, axis).toRotationMatrix();
    const double rot   = (s - R * sigma0 * R.transpose()).norm() / sigma0.norm();
    const double wrong = (s - R.transpose() * sigma0 * R).norm() / sigma0.norm(); /* opposite spin sign */
    worst_pr  = std::max(worst_pr, pr);
    worst_rot = std::max(worst_rot, rot);
    EXPECT_LE(pr, kTolObjective) << "principal stresses drift, axis " << axis.transpose();
    EXPECT_LE(rot, kTolObjective) << "stress does not rotate with the body, axis " << axis.transpose();
    EXPECT_GT(wrong, 0.1) << "the check cannot tell the spin sign apart";
  }
  RecordProperty("principal_stress_drift", Fmt(worst_pr));
  RecordProperty("rotation_error", Fmt(worst_rot));
}

/* ------------------------------------------------------------------------------------------ */

TEST(SolidDruckerPrager, ConstantsAndInvalid)
{
  using S = DruckerPragerStatus;
  /* phi = 0: alpha = 0 and k_c = 3c/sqrt(9) = c, the Tresca/von Mises limit sqrt(J2) = c. */
  for (DPCone cone : {DPCone::PlaneStrain, DPCone::Inscribed}) {
    const DruckerPragerParams dp = DP(cone, 0, 0, 12.5e3);
    EXPECT_EQ(dp.alpha_phi, 0.0);
    EXPECT_EQ(dp.alpha_psi, 0.0);
    EXPECT_DOUBLE_EQ(dp.k_c, 12.5e3);
  }
  /* the 3D cones at phi = 0 are von Mises cylinders matched to Tresca in triaxial tests: k = 2c/sqrt(3) */
  EXPECT_DOUBLE_EQ(DP(DPCone::Compression, 0, 0, 3.0).k_c, 6.0 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(DP(DPCone::Extension, 0, 0, 3.0).k_c, 6.0 / std::sqrt(3.0));
  /* alpha_psi is the alpha of the same cone at psi; psi = phi is associated */
  const DruckerPragerParams a = DP(DPCone::PlaneStrain, 30, 30, 1.0), b = DP(DPCone::PlaneStrain, 30, 10, 1.0);
  EXPECT_EQ(a.alpha_psi, a.alpha_phi);
  EXPECT_DOUBLE_EQ(b.alpha_psi, std::tan(Deg(10)) / std::sqrt(9 + 12 * std::pow(std::tan(Deg(10)), 2)));
  /* REFERENCES.md section 3 (aluminium bars, phi = 19.8 deg): alpha_phi = 0.110813 (derived by hand
     from tan(19.8 deg) = 0.360021), k_c = 0 for c = 0 */
  EXPECT_NEAR(DP(DPCone::PlaneStrain, 19.8, 0, 0).alpha_phi, 0.110813, 1e-6);
  EXPECT_EQ(DP(DPCone::PlaneStrain, 19.8, 0, 0).k_c, 0.0);

  DruckerPragerParams dp{};
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(DPCone::PlaneStrain, Deg(90), 0, 1, dp), S::FrictionAngleOutOfRange);
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(DPCone::PlaneStrain, Deg(-1), 0, 1, dp), S::FrictionAngleOutOfRange);
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(DPCone::PlaneStrain, Deg(30), Deg(31), 1, dp), S::DilatancyAngleOutOfRange);
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(DPCone::PlaneStrain, Deg(30), Deg(-1), 1, dp), S::DilatancyAngleOutOfRange);
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(DPCone::PlaneStrain, Deg(30), 0, -1, dp), S::NegativeCohesion);
  EXPECT_EQ(DruckerPragerFromMohrCoulomb(DPCone::PlaneStrain, NAN, 0, 1, dp), S::NotFinite);
}

/* A stress on the Mohr-Coulomb surface, tension positive, (s1 >= s2 >= s3):
     (s1 - s3) + (s1 + s3) sin(phi) = 2 c cos(phi),
   built at mean stress p and Lode angle theta in [0, pi/3] with principal deviators
   (2/sqrt 3) sqrt(J2) (cos theta, cos(theta - 2pi/3), cos(theta + 2pi/3)): theta = 0 is the
   extension meridian (s2 = s3), theta = pi/3 the compression meridian (s1 = s2). Along such a ray
   s1 - s3 = 2 sqrt(J2) sin(x) and s1 + s3 = 2p + (2/sqrt 3) sqrt(J2) cos(x), x = theta + pi/3, so
   sqrt(J2)_MC = 2(c cos phi - p sin phi) / (2 sin x + (2/sqrt 3) sin(phi) cos x). Rotated by R. */
Mat3 MohrCoulombState(double p, double theta, double phi, double c, const Mat3 &R)
{
  const double x  = theta + kPi / 3.0;
  const double q  = 2.0 * (c * std::cos(phi) - p * std::sin(phi)) / (2.0 * std::sin(x) + 2.0 / std::sqrt(3.0) * std::sin(phi) * std::cos(x));
  const double k  = 2.0 / std::sqrt(3.0) * q;
  const Vec3   pr = Vec3(p + k * std::cos(theta), p + k * std::cos(theta - 2 * kPi / 3), p + k * std::cos(theta + 2 * kPi / 3));
  return R * pr.asDiagonal() * R.transpose();
}

TEST(SolidDruckerPrager, ConesTouchMohrCoulomb)
{
  std::mt19937_64 g(3);
  double          worst = 0;
  for (double phi_deg : {5.0, 19.8, 30.0, 45.0, 60.0})
    for (double c : {0.0, 1e3})
      for (double p : {-1e4, -1e3, c > 0 ? 0.5 * c / std::tan(Deg(phi_deg)) : -10.0}) {
        const double phi = Deg(phi_deg);
        const Mat3   R   = RandomRotation(g);
        const auto   rel = [&](const Mat3 &s, const DruckerPragerParams &dp) { return DruckerPragerYield(s, dp) / DruckerPragerScale(s, dp); };
        /* compression cone through the compression meridian, extension cone through the extension one */
        const double fc = rel(MohrCoulombState(p, kPi / 3, phi, c, R), DP(DPCone::Compression, phi_deg, 0, c));
        const double fe = rel(MohrCoulombState(p, 0.0, phi, c, R), DP(DPCone::Extension, phi_deg, 0, c));
        /* inscribed cone: tangent to the faces where 2 sin x + (2/sqrt 3) sin(phi) cos x is largest,
           tan x = sqrt(3)/sin(phi); elsewhere the pyramid lies outside it (f >= 0 on the MC surface) */
        const double               xt = std::atan(std::sqrt(3.0) / std::sin(phi)) - kPi / 3;
        const DruckerPragerParams  di = DP(DPCone::Inscribed, phi_deg, 0, c);
        const double               fi = rel(MohrCoulombState(p, xt, phi, c, R), di);
        for (int i = 0; i <= 60; i++) EXPECT_GE(rel(MohrCoulombState(p, i * kPi / 180.0, phi, c, R), di), -kTolMeridian);
        /* the compression cone circumscribes the pyramid: f <= 0 on the whole MC surface */
        for (int i = 0; i <= 60; i++) EXPECT_LE(rel(MohrCoulombState(p, i * kPi / 180.0, phi, c, R), DP(DPCone::Compression, phi_deg, 0, c)), kTolMeridian);
        for (double f : {fc, fe, fi}) {
          worst = std::max(worst, std::fabs(f));
          EXPECT_LE(std::fabs(f), kTolMeridian) << "phi " << phi_deg << " c " << c << " p " << p;
        }
      }
  RecordProperty("worst_relative_f", Fmt(worst));
}

/* Plane strain: with associated flow the plastic strain rate out of plane vanishes at failure,
   df/dsigma_zz = alpha + s_zz/(2 sqrt(J2)) = 0, which fixes sigma_zz. For the in-plane state with
   mean p_m = (sxx + syy)/2 and Mohr radius R = sqrt(((sxx - syy)/2)^2 + sxy^2) on the Mohr-Coulomb
   limit R = c cos(phi) - p_m sin(phi), the Drucker-Prager function with the plane-strain constants
   (and this sigma_zz) must be zero: the same failure load. sigma_zz is found here by bisection
   (the condition is monotone in sigma_zz because alpha < 1/sqrt(12)), not from a closed form. The
   compression-cone constants at the same state give f != 0, showing the check discriminates. */
TEST(SolidDruckerPrager, PlaneStrainMatchesMohrCoulomb)
{
  std::mt19937_64                        g(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double                                 worst = 0;
  for (int k = 0; k < 200; k++) {
    const double phi_deg = 1.0 + 59.0 * U(g), c = (k % 3 == 0) ? 0.0 : 1e4 * U(g);
    const double phi = Deg(phi_deg), pm = -1e5 * U(g), R = c * std::cos(phi) - pm * std::sin(phi), ang = kPi * U(g);
    const DruckerPragerParams dp = DP(DPCone::PlaneStrain, phi_deg, phi_deg, c);
    Mat3                      s  = Mat3::Zero();
    s(0, 0)                      = pm + R * std::cos(2 * ang);
    s(1, 1)                      = pm - R * std::cos(2 * ang);
    s(0, 1) = s(1, 0) = R * std::sin(2 * ang);
    auto flowzz       = [&](double szz) {
      s(2, 2)      = szz;
      const Mat3 d = Deviator(s);
      return dp.alpha_phi + d(2, 2) / (2.0 * SqrtJ2(d));
    };
    double lo = pm - 10 * R - 1, hi = pm + 10 * R + 1;
    ASSERT_LT(flowzz(lo), 0.0);
    ASSERT_GT(flowzz(hi), 0.0);
    for (int it = 0; it < 200; it++) {
      const double mid = 0.5 * (lo + hi);
      (flowzz(mid) < 0 ? lo : hi) = mid;
    }
    flowzz(0.5 * (lo + hi));
    const double f = DruckerPragerYield(s, dp) / DruckerPragerScale(s, dp);
    worst          = std::max(worst, std::fabs(f));
    EXPECT_LE(std::fabs(f), kTolMeridian) << "phi " << phi_deg << " c " << c << " pm " << pm;
    if (phi_deg > 5) {
      EXPECT_GT(std::fabs(DruckerPragerYield(s, DP(DPCone::Compression, phi_deg, phi_deg, c))), kTolDiscriminates * DruckerPragerScale(s, dp));
    }
  }
  RecordProperty("worst_relative_f", Fmt(worst));
}

/* ------------------------------------------------------------------------------------------ */

struct ReturnCase {
  Mat3                sigma;
  DruckerPragerParams dp;
};

ReturnCase RandomReturnCase(std::mt19937_64 &g)
{
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double                           S   = std::pow(10.0, 6.0 * U(g));
  const double                           phi = 60.0 * U(g), psi = phi * U(g), c = (U(g) < 0.1) ? 0.0 : S * U(g);
  const DPCone cones[4] = {DPCone::PlaneStrain, DPCone::Compression, DPCone::Extension, DPCone::Inscribed};
  Mat3         sigma    = RandomSymmetric(g, S);
  sigma.diagonal().array() += S * (4.0 * U(g) - 3.0);
  return {sigma, DP(cones[static_cast<int>(4 * U(g)) % 4], phi, psi, c)};
}

TEST(SolidDruckerPrager, ReturnMappingRandom)
{
  std::mt19937_64 g(2008);
  long            n_in = 0, n_scaled = 0, n_cracked = 0;
  double          worst_f = 0, worst_apex = 0;
  for (int k = 0; k < 100000; k++) {
    const ReturnCase rc = RandomReturnCase(g);
    ReturnKind       kind;
    const Mat3       out   = ReturnToYieldSurface(rc.sigma, rc.dp, kind);
    const double     scale = DruckerPragerScale(rc.sigma, rc.dp);
    const double     f_in = DruckerPragerYield(rc.sigma, rc.dp), f = DruckerPragerYield(out, rc.dp);
    worst_f = std::max(worst_f, f / scale);
    ASSERT_LE(f, kTolReturn * scale) << "k " << k;
    const double I1 = rc.sigma.trace(), limit = -rc.dp.alpha_phi * I1 + rc.dp.k_c;
    if (f_in <= 0 && limit >= 0) { /* admissible: untouched, bit for bit */
      n_in++;
      ASSERT_EQ(kind, ReturnKind::None);
      ASSERT_EQ(out, rc.sigma);
    } else if (limit < 0) { /* beyond the apex: lands on it */
      n_cracked++;
      ASSERT_EQ(kind, ReturnKind::TensionCracked);
      const double q = SqrtJ2(Deviator(out)), e = std::fabs(rc.dp.alpha_phi * out.trace() - rc.dp.k_c);
      worst_apex = std::max(worst_apex, std::max(q, e) / scale);
      ASSERT_LE(q, kTolApex * scale);
      ASSERT_LE(e, kTolApex * scale);
    } else { /* outside the cone: I1 kept, deviator scaled by r in [0, 1), now on the surface */
      n_scaled++;
      ASSERT_EQ(kind, ReturnKind::Scaled);
      const Mat3   s = Deviator(rc.sigma), so = Deviator(out);
      const double r = limit / SqrtJ2(s);
      ASSERT_LE(std::fabs(out.trace() - I1), kTolTrace * scale);
      ASSERT_LE((so - r * s).cwiseAbs().maxCoeff(), kTolApex * scale);
      ASSERT_LE(std::fabs(f), kTolReturn * scale);
    }
  }
  EXPECT_GT(n_in, 1000);
  EXPECT_GT(n_scaled, 1000);
  EXPECT_GT(n_cracked, 1000);
  RecordProperty("worst_relative_f", Fmt(worst_f));
  RecordProperty("worst_relative_apex", Fmt(worst_apex));
  RecordProperty("counts_inside_scaled_cracked", std::to_string(n_in) + " " + std::to_string(n_scaled) + " " + std::to_string(n_cracked));
}

/* phi = 0 (alpha = 0): a von Mises cylinder with no apex, so no tension cracking however large the
   tension; sqrt(J2) is scaled to k_c = c and I1 kept. c = 0 as well leaves only the hydrostatic part. */
TEST(SolidDruckerPrager, ReturnMappingFrictionless)
{
  std::mt19937_64 g(2009);
  for (double c : {0.0, 5e3}) {
    const DruckerPragerParams dp = DP(DPCone::PlaneStrain, 0, 0, c);
    for (int k = 0; k < 1000; k++) {
      Mat3 sigma = RandomSymmetric(g, 1e5);
      sigma.diagonal().array() += 1e6 * (k % 2 ? 1.0 : -1.0); /* strong tension or compression */
      ReturnKind   kind;
      const Mat3   out   = ReturnToYieldSurface(sigma, dp, kind);
      const double scale = DruckerPragerScale(sigma, dp) + std::fabs(sigma.trace());
      ASSERT_NE(kind, ReturnKind::TensionCracked);
      ASSERT_LE(std::fabs(out.trace() - sigma.trace()), kTolTrace * scale);
      if (kind == ReturnKind::Scaled) ASSERT_LE(std::fabs(SqrtJ2(Deviator(out)) - c), kTolApex * scale);
      else ASSERT_EQ(out, sigma);
    }
  }
}

/* The solver's in-place Voigt return equals the tensor return on inside, scaled and cracked states. */
TEST(SolidDruckerPrager, ReturnMappingVoigtMatchesTensor)
{
  std::mt19937_64 g(77);
  int             kinds[3] = {0, 0, 0};
  for (double phi : {10.0, 30.0, 45.0}) {
    const DruckerPragerParams dp = DP(DPCone::PlaneStrain, phi, 0, 2e3);
    for (int k = 0; k < 20000; k++) {
      static const double mean[4] = {-3e4, -3e3, -1e3, 1e4}; /* inside, either side, cracked */
      Mat3 sigma = RandomSymmetric(g, 2e3);
      sigma.diagonal().array() += mean[k % 4];
      ReturnKind kind;
      const Mat3 out = ReturnToYieldSurface(sigma, dp, kind);
      Voigt6     v   = FromTensor(sigma);
      ASSERT_EQ(ReturnToYieldSurfaceVoigt(v.data(), dp), kind);
      kinds[(int)kind]++;
      const double scale = DruckerPragerScale(sigma, dp) + sigma.norm();
      ASSERT_LE((ToTensor(v) - out).norm(), 1e-13 * scale);
    }
  }
  EXPECT_GT(kinds[0], 1000);
  EXPECT_GT(kinds[1], 1000);
  EXPECT_GT(kinds[2], 1000);
}

/* An on-surface state (not at the apex) and a velocity gradient under which it loads plastically. */
struct PlasticCase {
  Mat3                sigma, L;
  ElasticParams       el;
  DruckerPragerParams dp;
};

bool RandomPlasticCase(std::mt19937_64 &g, PlasticCase &pc)
{
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const ReturnCase                       rc = RandomReturnCase(g);
  ReturnKind                             kind;
  pc.sigma = ReturnToYieldSurface(rc.sigma, rc.dp, kind);
  if (kind != ReturnKind::Scaled || !(SqrtJ2(Deviator(pc.sigma)) > 1e-3 * DruckerPragerScale(pc.sigma, rc.dp))) return false; /* not at the apex */
  pc.dp = rc.dp;
  pc.el = Elastic(1e6 * std::pow(10.0, 3 * U(g)), -0.5 + 0.99 * U(g));
  Eigen::Matrix3d L;
  for (int i = 0; i < 9; i++) L(i / 3, i % 3) = 2 * U(g) - 1;
  pc.L = L;
  return true;
}

TEST(SolidDruckerPrager, RateConsistencyAndFlowRule)
{
  std::mt19937_64 g(21);
  long            n_plastic = 0, n_unload = 0;
  double          worst_cons = 0, worst_flow = 0;
  for (int k = 0; k < 20000; k++) {
    PlasticCase pc;
    if (!RandomPlasticCase(g, pc)) continue;
    double     ld;
    const Mat3 rate    = DruckerPragerStressRate(pc.sigma, pc.L, pc.el, pc.dp, ld);
    const Mat3 elastic = HookeStressRate(pc.sigma, pc.L, pc.el);
    const Mat3 s       = Deviator(pc.sigma);
    const double q     = SqrtJ2(s);
    auto       dfdt    = [&](const Mat3 &r) { return pc.dp.alpha_phi * r.trace() + s.cwiseProduct(r).sum() / (2 * q); };
    if (ld > 0) {
      n_plastic++;
      /* consistency: the rate is tangent to the cone */
      const double cons = std::fabs(dfdt(rate)) / std::fabs(dfdt(elastic));
      worst_cons        = std::max(worst_cons, cons);
      ASSERT_LE(cons, kTolConsistent) << "k " << k;
      /* flow rule: D - C^-1 (objective rate) = lambda_dot (alpha_psi I + s/(2 sqrt J2)) */
      const Mat3 D = StrainRate(pc.L), sj = rate - JaumannSpinTerms(pc.sigma, Spin(pc.L));
      Mat3       De = Deviator(sj) / (2 * pc.el.G);
      De.diagonal().array() += sj.trace() / (9 * pc.el.K);
      Mat3 flow = s / (2 * q);
      flow.diagonal().array() += pc.dp.alpha_psi;
      const double e = ((D - De) - ld * flow).norm() / D.norm();
      worst_flow     = std::max(worst_flow, e);
      ASSERT_LE(e, kTolFlowRule) << "k " << k;
      /* reversing the velocity gradient unloads: Hooke's rate, lambda_dot = 0 */
      double     ld2;
      const Mat3 back = DruckerPragerStressRate(pc.sigma, -pc.L, pc.el, pc.dp, ld2);
      if (dfdt(HookeStressRate(pc.sigma, -pc.L, pc.el)) < 0) {
        n_unload++;
        ASSERT_EQ(ld2, 0.0);
        ASSERT_EQ(back, HookeStressRate(pc.sigma, -pc.L, pc.el));
      }
    } else {
      ASSERT_EQ(ld, 0.0);
      ASSERT_EQ(rate, elastic);
    }
  }
  EXPECT_GT(n_plastic, 1000);
  EXPECT_GT(n_unload, 1000);
  /* psi = 0: no plastic volume change, tr(D^p) = 0 */
  {
    const ElasticParams       el = Elastic(0.84e6, 0.3);
    const DruckerPragerParams dp = DP(DPCone::PlaneStrain, 19.8, 0, 0);
    Mat3                      sigma;
    sigma << -2e3, 300, 0, 300, -1e3, 0, 0, 0, -1.5e3;
    sigma = ReturnToYieldSurface(sigma * 10 + 5e3 * Mat3::Identity(), dp);
    Mat3 L = Mat3::Zero();
    L(0, 0) = -1e-2; /* compress in x, shear */
    L(0, 1) = 3e-2;
    double     ld;
    const Mat3 rate = DruckerPragerStressRate(sigma, L, el, dp, ld);
    ASSERT_GT(ld, 0);
    const Mat3   sj  = rate - JaumannSpinTerms(sigma, Spin(L));
    const double dpv = StrainRate(L).trace() - sj.trace() / (3 * el.K);
    EXPECT_LE(std::fabs(dpv), kTolFlowRule * StrainRate(L).norm());
  }
  /* strictly inside: Hooke's rate */
  {
    const ElasticParams       el = Elastic(0.84e6, 0.3);
    const DruckerPragerParams dp = DP(DPCone::PlaneStrain, 30, 0, 1e3);
    const Mat3                sigma = -1e4 * Mat3::Identity();
    double                    ld;
    Mat3                      L = Mat3::Constant(1e-2);
    EXPECT_EQ(DruckerPragerStressRate(sigma, L, el, dp, ld), HookeStressRate(sigma, L, el));
    EXPECT_EQ(ld, 0.0);
  }
  RecordProperty("worst_consistency", Fmt(worst_cons));
  RecordProperty("worst_flow_rule", Fmt(worst_flow));
}

/* A forward-Euler step of the elastic-plastic rate from the surface, then the return: the state
   ends ON the surface. (The consistent rate is tangent to the cone and sqrt(J2) is convex, so the
   trial state is outside by O(dt^2) and the return brings it back exactly.) */
/* The solver's Voigt stress rates (written out, no tensors) equal the tensor forms above, which the
   tests before check against Lame's form, rigid rotation, consistency and the flow rule: Hooke with
   the Jaumann terms for any velocity gradient (spin included), Drucker-Prager on plastically loading,
   unloading and inside states, with the same lambda_dot. */
TEST(SolidDruckerPrager, StressRateVoigtMatchesTensor)
{
  std::mt19937_64                        g(31);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double                                 worst = 0;
  long                                   n_plastic = 0, n_elastic = 0;
  auto check = [&](const Mat3 &ref, const double r[6], double scale) {
    const double e = (ToTensor(Eigen::Map<const Voigt6>(r)) - ref).cwiseAbs().maxCoeff() / scale;
    worst          = std::max(worst, e);
    return e;
  };
  for (int k = 0; k < 20000; k++) {
    /* Hooke: a general state and a general (non-symmetric) velocity gradient */
    const ElasticParams el    = Elastic(1e6 * std::pow(10.0, 3 * U(g)), -0.5 + 0.99 * U(g));
    const Mat3          sigma = RandomSymmetric(g, 1e5);
    Mat3                L;
    for (int i = 0; i < 9; i++) L(i / 3, i % 3) = 2 * U(g) - 1;
    if (k % 3 == 0) L.row(2).setZero(), L.col(2).setZero(); /* plane strain */
    const Voigt6 sv = FromTensor(sigma);
    double       r[6], d[6];
    HookeStressRateVoigt(sv.data(), L, el, r, d);
    const double scale = (2 * el.G + std::fabs(el.lambda)) * L.norm() + sigma.norm() * L.norm();
    ASSERT_LE(check(HookeStressRate(sigma, L, el), r, scale), 1e-14) << "k " << k;
    ASSERT_LE((ToTensor(Eigen::Map<const Voigt6>(d)) - StrainRate(L)).cwiseAbs().maxCoeff(), 1e-15 * L.norm());
    /* Drucker-Prager: on the cone, loading or unloading, and the same state pulled inside */
    PlasticCase pc;
    if (!RandomPlasticCase(g, pc)) continue;
    for (int variant = 0; variant < 3; variant++) {
      Mat3 sg = pc.sigma, Lg = variant == 1 ? Mat3(-pc.L) : pc.L;
      if (variant == 2) sg.diagonal().array() -= 0.5 * DruckerPragerScale(pc.sigma, pc.dp) / std::max(pc.dp.alpha_phi, 1e-3); /* inside */
      double       ld;
      const Mat3   ref = DruckerPragerStressRate(sg, Lg, pc.el, pc.dp, ld);
      const Voigt6 v   = FromTensor(sg);
      const double ldv = DruckerPragerStressRateVoigt(v.data(), Lg, pc.el, pc.dp, r);
      const double sc  = (2 * pc.el.G + std::fabs(pc.el.lambda) + 3 * pc.el.K) * Lg.norm() + sg.norm() * Lg.norm();
      /* the size of lambda_dot's terms: a loading state near neutral loading may land either side */
      const double Dn  = StrainRate(Lg).norm();
      const double lds = (3 * pc.dp.alpha_phi * pc.el.K * std::sqrt(3.0) + std::sqrt(2.0) * pc.el.G) * Dn / (9 * pc.dp.alpha_phi * pc.dp.alpha_psi * pc.el.K + pc.el.G);
      ASSERT_LE(std::fabs(ldv - ld), 1e-13 * lds) << "k " << k << " variant " << variant;
      if (std::fabs(ld) > 1e-10 * lds) {
        ASSERT_EQ(ldv > 0, ld > 0) << "k " << k << " variant " << variant;
        ASSERT_LE(check(ref, r, sc), 1e-13) << "k " << k << " variant " << variant;
      } else {
        ASSERT_LE(check(ref, r, sc), 1e-9) << "k " << k << " variant " << variant; /* lambda_dot's share is below that */
      }
      (ld > 0 ? n_plastic : n_elastic)++;
    }
  }
  EXPECT_GT(n_plastic, 1000);
  EXPECT_GT(n_elastic, 1000);
  RecordProperty("worst_relative_error", Fmt(worst));
}

TEST(SolidDruckerPrager, PlasticStepStaysOnSurface)
{
  std::mt19937_64 g(22);
  long            n = 0;
  double          worst = 0, worst_trial = 0;
  for (int k = 0; k < 20000; k++) {
    PlasticCase pc;
    if (!RandomPlasticCase(g, pc)) continue;
    double     ld;
    const Mat3 rate = DruckerPragerStressRate(pc.sigma, pc.L, pc.el, pc.dp, ld);
    if (!(ld > 0)) continue;
    n++;
    const double scale = DruckerPragerScale(pc.sigma, pc.dp);
    const double dt    = kStepSize * scale / rate.norm(); /* stress increment 1e-4 of the state */
    const Mat3   trial = pc.sigma + dt * rate;
    const Mat3   out   = ReturnToYieldSurface(trial, pc.dp);
    const double f     = DruckerPragerYield(out, pc.dp);
    worst              = std::max(worst, std::fabs(f) / scale);
    worst_trial        = std::max(worst_trial, DruckerPragerYield(trial, pc.dp) / scale);
    ASSERT_LE(std::fabs(f), kTolReturn * scale) << "k " << k;
    ASSERT_GE(DruckerPragerYield(trial, pc.dp), -kTolReturn * scale) << "trial inside the cone, k " << k;
  }
  EXPECT_GT(n, 1000);
  RecordProperty("worst_relative_f", Fmt(worst));
  RecordProperty("worst_trial_f", Fmt(worst_trial));
}

/* ------------------------------------------------------------------------------------------ */

struct EigenError {
  double res, orth;
};

EigenError EigenCheck(const Mat3 &A, const Vec3 &w, const Mat3 &Q)
{
  const double t   = w.cwiseAbs().maxCoeff();
  double       res = 0;
  for (int i = 0; i < 3; i++) res = std::max(res, (A * Q.col(i) - w[i] * Q.col(i)).norm());
  return {t > 0 ? res / t : res, (Q.transpose() * Q - Mat3::Identity()).cwiseAbs().rowwise().sum().maxCoeff()};
}

TEST(SolidEigen, RandomScaledMatrices)
{
  std::mt19937_64                        g(523);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double                                 worst_res = 0, worst_orth = 0, worst_w = 0;
  long                                   n_fallback = 0;
  for (int k = 0; k < 100000; k++) {
    const Mat3 A = RandomSymmetric(g, std::pow(10.0, -6.0 + 15.0 * U(g))); /* 1e-6 ... 1e9 */
    Vec3       w;
    Mat3       Q;
    n_fallback += SymmetricEigen(A, w, Q) == EigenPath::Fallback;
    const EigenError e = EigenCheck(A, w, Q);
    worst_res          = std::max(worst_res, e.res);
    worst_orth         = std::max(worst_orth, e.orth);
    ASSERT_LE(e.res, kTolEigRes) << "k " << k << "\n" << A;
    ASSERT_LE(e.orth, kTolEigOrth) << "k " << k << "\n" << A;
    ASSERT_LE(w[0], w[1]);
    ASSERT_LE(w[1], w[2]);
    ASSERT_GT(Q.determinant(), 0.0);
    if (k % 10 == 0) { /* eigenvalues against Eigen's iterative solver */
      const Eigen::SelfAdjointEigenSolver<Mat3> es(A);
      const double                              d = (es.eigenvalues() - w).cwiseAbs().maxCoeff() / w.cwiseAbs().maxCoeff();
      worst_w                                     = std::max(worst_w, d);
      ASSERT_LE(d, kTolEigRes);
    }
  }
  RecordProperty("worst_residual", Fmt(worst_res));
  RecordProperty("worst_orthogonality", Fmt(worst_orth));
  RecordProperty("worst_eigenvalue_vs_eigen", Fmt(worst_w));
  RecordProperty("fallbacks", std::to_string(n_fallback));
}

/* Two eigenvalues 1e-2 ... 1e-12 apart (and equal) in a random frame, and near-hydrostatic states:
   where the cubic's roots are ill-conditioned and plain cross products lose digits. */
TEST(SolidEigen, NearDegenerate)
{
  std::mt19937_64                        g(524);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double                                 worst_res = 0, worst_orth = 0;
  for (double gap : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-10, 1e-12, 0.0})
    for (int k = 0; k < 2000; k++) {
      const Mat3 R = RandomRotation(g);
      const Vec3 d = (k % 2) ? Vec3(1.0, 1.0 + gap, -0.7) : Vec3(-2e5, -2e5 * (1 + gap), 3e4 * U(g)); /* stress-like */
      const Vec3 h = Vec3::Constant(1.0) + gap * Vec3(U(g), U(g), U(g));                              /* near-hydrostatic */
      for (const Mat3 &A : {Mat3(R * d.asDiagonal() * R.transpose()), Mat3(R * (-1e5 * h).asDiagonal() * R.transpose())}) {
        Vec3 w;
        Mat3 Q;
        SymmetricEigen(A, w, Q);
        const EigenError e = EigenCheck(A, w, Q);
        worst_res          = std::max(worst_res, e.res);
        worst_orth         = std::max(worst_orth, e.orth);
        ASSERT_LE(e.res, kTolEigRes) << "gap " << gap << "\n" << A;
        ASSERT_LE(e.orth, kTolEigOrth) << "gap " << gap << "\n" << A;
      }
    }
  RecordProperty("worst_residual", Fmt(worst_res));
  RecordProperty("worst_orthogonality", Fmt(worst_orth));
}

TEST(SolidEigen, ExactSpecialCases)
{
  Vec3 w;
  Mat3 Q;
  /* p I: exact eigenvalues, Q = I */
  for (double p : {0.0, 1.0, -3.7, 0.1, 2.5e9, -1e-6}) {
    SymmetricEigen(p * Mat3::Identity(), w, Q);
    EXPECT_EQ(w, Vec3::Constant(p)) << "p " << p;
    EXPECT_EQ(Q, Mat3::Identity()) << "p " << p;
  }
  /* diag(1, 1, 2) in each order: eigenvalues (1, 1, 2), e_k for the 2 */
  for (int k = 0; k < 3; k++) {
    Vec3 d = Vec3::Constant(1.0);
    d[k]   = 2.0;
    SymmetricEigen(Mat3(d.asDiagonal()), w, Q);
    EXPECT_LE((w - Vec3(1, 1, 2)).cwiseAbs().maxCoeff(), kTolEigExact);
    EXPECT_LE(std::fabs(std::fabs(Q(k, 2)) - 1.0), kTolEigExact);
    EXPECT_LE(EigenCheck(Mat3(d.asDiagonal()), w, Q).res, kTolEigExact);
  }
  /* rank 1: A = s a a^T has eigenvalues 0, 0, s|a|^2 with eigenvector a/|a| */
  std::mt19937_64                        g(525);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double                                 worst = 0;
  for (int k = 0; k < 1000; k++) {
    const Vec3   a = Vec3(U(g), U(g), U(g));
    const double s = (k % 2 ? 1.0 : -1.0) * std::pow(10.0, 6 * U(g));
    const Mat3   A = s * a * a.transpose();
    SymmetricEigen(A, w, Q);
    const double t   = std::fabs(s) * a.squaredNorm();
    const int    big = s > 0 ? 2 : 0;
    const double e1  = std::fabs(w[big] - s * a.squaredNorm()) / t;
    const double e0  = std::max(std::fabs(w[1]), std::fabs(w[2 - big])) / t;
    const double ev  = 1.0 - std::fabs(Q.col(big).dot(a.normalized()));
    const EigenError e = EigenCheck(A, w, Q);
    worst = std::max({worst, e1, e0, ev, e.res, e.orth});
    EXPECT_LE(std::max({e1, e0, ev, e.res, e.orth}), kTolEigExact) << A;
  }
  /* plane strain (sigma_xz = sigma_yz = 0): e_z is an eigenvector, for any sigma_zz including
     values equal or close to an in-plane principal stress */
  double worst_ez = 0;
  for (int k = 0; k < 10000; k++) {
    Mat3 A = Mat3::Zero();
    A(0, 0) = U(g);
    A(1, 1) = U(g);
    A(0, 1) = A(1, 0) = (k % 5 == 0) ? 0.0 : U(g);
    const double l_in = 0.5 * (A(0, 0) + A(1, 1)) + std::hypot(0.5 * (A(0, 0) - A(1, 1)), A(0, 1));
    A(2, 2)           = (k % 3 == 0) ? l_in * (1 + 1e-9 * U(g)) : (k % 7 == 0 ? A(0, 0) : U(g));
    A *= 1e5;
    SymmetricEigen(A, w, Q);
    int iz;
    Q.row(2).cwiseAbs().maxCoeff(&iz);
    const double ez = std::max(std::fabs(1.0 - std::fabs(Q(2, iz))), std::max(std::fabs(Q(0, iz)), std::fabs(Q(1, iz))));
    worst_ez        = std::max(worst_ez, ez);
    EXPECT_LE(ez, kTolEigExact) << A;
    EXPECT_LE(EigenCheck(A, w, Q).res, kTolEigRes);
  }
  RecordProperty("worst_rank1", Fmt(worst));
  RecordProperty("worst_plane_strain_ez", Fmt(worst_ez));
}

/* Entries differing by 1e8 in magnitude: the small eigenvalues' cross products fall under Kopp's
   threshold, the Jacobi fallback runs, and the bars still hold. */
TEST(SolidEigen, FallbackOnWideRange)
{
  Vec3 w;
  Mat3 Q;
  Mat3 A;
  A << 1e8, 1, 1, 1, 1, 1, 1, 1, 1;
  EXPECT_EQ(SymmetricEigen(A, w, Q), EigenPath::Fallback);
  EigenError e = EigenCheck(A, w, Q);
  EXPECT_LE(e.res, kTolEigRes);
  EXPECT_LE(e.orth, kTolEigOrth);
  std::mt19937_64                        g(526);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  long                                   n_fallback = 0, n = 0;
  double                                 worst_res = 0, worst_orth = 0;
  for (int k = 0; k < 10000; k++) {
    Mat3 B = RandomSymmetric(g, 1.0);
    B(k % 3, k % 3) = 1e8 * (U(g) > 0 ? 1 : -1) * (1 + 0.5 * U(g));
    const EigenPath path = SymmetricEigen(B, w, Q);
    n_fallback += path == EigenPath::Fallback;
    n++;
    e          = EigenCheck(B, w, Q);
    worst_res  = std::max(worst_res, e.res);
    worst_orth = std::max(worst_orth, e.orth);
    ASSERT_LE(e.res, kTolEigRes) << B;
    ASSERT_LE(e.orth, kTolEigOrth) << B;
  }
  EXPECT_GT(n_fallback, n / 2);
  RecordProperty("fallbacks", std::to_string(n_fallback) + "/" + std::to_string(n));
  RecordProperty("worst_residual", Fmt(worst_res));
  RecordProperty("worst_orthogonality", Fmt(worst_orth));
}

} // namespace

/* Artificial stress (Monaghan 2000, Gray et al. 2001): in the principal frame R = -eps diag(s_a)
   over the tensile principal values only. Built here from a known frame: random rotations of
   diag(s1, s2, s3) with mixed signs; all-compressive states give R = 0. */
TEST(ArtificialStress, TensilePrincipalPartOnly)
{
  std::mt19937_64                  g(2000);
  std::uniform_real_distribution<> u(-1.0, 1.0);
  const double                     eps = 0.3;
  for (int k = 0; k < 2000; k++) {
    const Mat3 Rot = RandomRotation(g);
    Vec3       s(u(g), u(g), u(g));
    if (k % 4 == 0) s = -s.cwiseAbs(); /* all compressive */
    const Mat3 S = Rot * s.asDiagonal() * Rot.transpose();
    Vec3       r;
    for (int a = 0; a < 3; a++) r(a) = s(a) > 0 ? -eps * s(a) : 0.0;
    const Mat3 expect = Rot * r.asDiagonal() * Rot.transpose();
    const Mat3 got    = ToTensor(ArtificialStress(FromTensor(S), eps));
    ASSERT_LE((got - expect).norm(), 1e-12) << "state " << k;
    if (k % 4 == 0) ASSERT_EQ(got.norm(), 0.0);
  }
}
