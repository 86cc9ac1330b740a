/*
   The compile-time units layer (include/gsphunits.h): each typed function returns the plain
   function's result bit for bit (it is the same arithmetic), and the result types carry the
   dimensions of the physics. That a dimensionally wrong expression does not compile is the
   try-compile test (tests/units/).
*/
#include <gtest/gtest.h>
#include <gsphunits.h>
#include <random>

using namespace gsph::units;
namespace solid = gsph::solid;

namespace
{
solid::Mat3 RandomMatrix(std::mt19937 &g, double scale)
{
  std::uniform_real_distribution<double> u(-1, 1);
  solid::Mat3                             m;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) m(a, b) = scale * u(g);
  return m;
}
} // namespace

TEST(Units, ResultTypesCarryTheirDimensions)
{
  static_assert(std::is_same<decltype(Stress()(0, 0)), Pressure>::value, "a stress component is a pressure");
  static_assert(std::is_same<decltype(StressRate()(0, 0)), PressureRate>::value, "a stress rate component is Pa/s");
  static_assert(std::is_same<decltype(VelocityGradient()(0, 1) * second), Dimensionless>::value, "L dt is dimensionless");
  static_assert(std::is_same<decltype(KernelValue<2>() * meter * meter), Dimensionless>::value, "W in 2D is 1/m^2");
  static_assert(std::is_same<decltype(KernelValue<3>() * meter * meter * meter), Dimensionless>::value, "W in 3D is 1/m^3");
  static_assert(std::is_same<decltype(KernelF<2>() * meter), KernelGradient<2>>::value, "grad W = F x_ij");
  static_assert(std::is_same<decltype(DruckerPragerYield(Stress(), DruckerPrager())), Pressure>::value, "f is a pressure");
  EXPECT_DOUBLE_EQ(SI(Degrees(180.0)), M_PI);
}

TEST(Units, ElasticAndHookeEqualThePlainFunctionsBitForBit)
{
  std::mt19937 g(7);
  const Elastic el = MakeElastic(YoungModulus{1.0e7 * pascal}, PoissonRatio{0.3 * si::si_dimensionless});
  solid::ElasticParams p;
  ASSERT_EQ(solid::ElasticFromAnyTwo(solid::ElasticConstant::YoungModulus, 1.0e7, solid::ElasticConstant::PoissonRatio, 0.3, p), solid::ElasticStatus::Ok);
  EXPECT_EQ(SI(el.K()), p.K);
  EXPECT_EQ(SI(el.G()), p.G);
  EXPECT_EQ(SI(el.lambda()), p.lambda);
  /* the order of the pair does not matter, and K with G gives the same E */
  const Elastic kg = MakeElastic(ShearModulus{el.G()}, BulkModulus{el.K()});
  EXPECT_NEAR(SI(kg.E()), 1.0e7, 1e-6);
  solid::ElasticStatus st;
  MakeElastic(YoungModulus{1.0e7 * pascal}, PoissonRatio{0.5 * si::si_dimensionless}, &st);
  EXPECT_EQ(st, solid::ElasticStatus::PoissonOutOfRange);
  for (int trial = 0; trial < 100; trial++) {
    const solid::Mat3 s = RandomMatrix(g, 1e5), sym = 0.5 * (s + s.transpose()), L = RandomMatrix(g, 1.0);
    const StressRate  r = HookeStressRate(Stress::FromPlain(sym), VelocityGradient::FromPlain(L), el);
    EXPECT_EQ(r.Plain(), solid::HookeStressRate(sym, L, p));
  }
}

TEST(Units, DruckerPragerAndMohrCoulombEqualThePlainFunctionsBitForBit)
{
  std::mt19937 g(11);
  const Elastic       el = MakeElastic(BulkModulus{0.7e6 * pascal}, PoissonRatio{0.3 * si::si_dimensionless});
  const DruckerPrager dp = DruckerPragerFromMohrCoulomb(solid::DPCone::PlaneStrain, Degrees(19.8), Degrees(0), 1.0e3 * pascal);
  solid::DruckerPragerParams pd;
  ASSERT_EQ(solid::DruckerPragerFromMohrCoulomb(solid::DPCone::PlaneStrain, 19.8 * M_PI / 180, 0, 1.0e3, pd), solid::DruckerPragerStatus::Ok);
  EXPECT_EQ(SI(dp.alpha_phi()), pd.alpha_phi);
  EXPECT_EQ(SI(dp.k_c()), pd.k_c);
  for (int trial = 0; trial < 100; trial++) {
    const solid::Mat3 s = RandomMatrix(g, 1e4), sym = 0.5 * (s + s.transpose()) - 2e4 * solid::Mat3::Identity(), L = RandomMatrix(g, 1.0);
    Frequency         ld;
    double            ldp;
    const StressRate  r = DruckerPragerStressRate(Stress::FromPlain(sym), VelocityGradient::FromPlain(L), el, dp, ld);
    EXPECT_EQ(r.Plain(), solid::DruckerPragerStressRate(sym, L, el.Plain(), pd, ldp));
    EXPECT_EQ(SI(ld), ldp);
    EXPECT_EQ(SI(DruckerPragerYield(Stress::FromPlain(sym), dp)), solid::DruckerPragerYield(sym, pd));
    EXPECT_EQ(ReturnToYieldSurface(Stress::FromPlain(sym), dp).Plain(), solid::ReturnToYieldSurface(sym, pd));
  }
  const MohrCoulomb mc = MohrCoulombFromAngles(1.0e4 * pascal, Degrees(30), Degrees(0));
  EXPECT_NEAR(SI(mc.k()), 3.0, 1e-12); /* (1 + sin 30)/(1 - sin 30) */
  EXPECT_NEAR(SI(mc.sigma_c()), 2.0e4 * std::sqrt(3.0), 1e-8);
  /* triaxial compression at failure: s1 = s2 = -p0, s3 = -(k p0 + sigma_c) */
  const Pressure p0 = 1.0e5 * pascal;
  EXPECT_NEAR(SI(MohrCoulombYield(-p0, -p0, -(mc.k() * p0 + mc.sigma_c()), mc)), 0.0, 1e-9);
}

TEST(Units, KernelsEqualThePlainFunctionsBitForBit)
{
  for (const char *type : {"cubic", "wendlandc2"}) {
    SPHKernel k2, k3;
    ASSERT_EQ(SPHKernelSetUp(type, 2, &k2), 0);
    ASSERT_EQ(SPHKernelSetUp(type, 3, &k3), 0);
    gsph::CubicSpline c2, c3;
    gsph::WendlandC2  w2, w3;
    const bool        cubic = !strcmp(type, "cubic");
    EXPECT_EQ(MakeCubic<2>(k2, c2), cubic);
    EXPECT_EQ(MakeCubic<3>(k2, c3), false); /* a 2D kernel is not a 3D one */
    EXPECT_EQ(MakeWendland<2>(k2, w2), !cubic);
    MakeCubic<3>(k3, c3);
    MakeWendland<3>(k3, w3);
    const Length h = 0.01 * meter;
    for (int i = 0; i <= 50; i++) {
      const Length r = (0.0005 * i) * meter;
      if (cubic) {
        EXPECT_EQ(SI(KernelW<2>(c2, r, h)), SPHKernelW(&k2, SI(r), SI(h)));
        EXPECT_EQ(SI(KernelW<3>(c3, r, h)), SPHKernelW(&k3, SI(r), SI(h)));
        EXPECT_EQ(SI(KernelFOverR<2>(c2, r, h)), SPHKernelF(&k2, SI(r), SI(h)));
      } else {
        EXPECT_EQ(SI(KernelW<2>(w2, r, h)), SPHKernelW(&k2, SI(r), SI(h)));
        EXPECT_EQ(SI(KernelW<3>(w3, r, h)), SPHKernelW(&k3, SI(r), SI(h)));
        EXPECT_EQ(SI(KernelFOverR<3>(w3, r, h)), SPHKernelF(&k3, SI(r), SI(h)));
      }
    }
  }
}
