/*
   Compile-time units for GSPH's public C++ physics (Boost.Units, Debian libboost-dev).

   A typed layer over the plain-double functions of gsphsolid.h (elastic constants, Hooke's law in
   Jaumann form, Drucker-Prager), gsphmohrcoulomb.h (Mohr-Coulomb parameters and yield function)
   and gsphkernel.h (kernel values and gradients): every argument and result carries its SI
   dimension, so that a dimensionally wrong expression (a length passed as a modulus, degrees mixed
   with a pressure, a kernel value taken for a gradient) is a compile error. Each typed function
   unwraps its arguments, calls the plain function and wraps the result: the same arithmetic in
   the same order, so the results are the plain ones bit for bit, and the wrappers inline away
   (bench/bench_units.cpp measures both). The solver's hot loops keep calling the plain functions
   on plain doubles; this layer is for applications, tests and new physics written against units.

     using namespace gsph::units;
     const Elastic  el = MakeElastic(YoungModulus{10.0e6 * pascal}, PoissonRatio{0.3});
     const Stress   s0 = Stress::Isotropic(-1.0e5 * pascal);
     const StressRate r = HookeStressRate(s0, VelocityGradient::FromPlain(L), el);
     const auto     W  = KernelW<2>(cubic, 0.5e-2 * meter, 1.0e-2 * meter);   // quantity of 1/m^2

   Not covered yet: the refinement split pattern (DESIGN.md; issue 10), which does not exist in
   GSPH today, and the solver-internal physics (the Tait EOS, the pair terms in src/sph/rates.cpp).
*/
#ifndef GSPH_UNITS_H
#define GSPH_UNITS_H

#include "gsphkernel.h"
#include "gsphmohrcoulomb.h"
#include "gsphsolid.h"

#include <boost/units/cmath.hpp>
#include <boost/units/io.hpp>
#include <boost/units/pow.hpp>
#include <boost/units/quantity.hpp>
#include <boost/units/systems/si.hpp>
#include <cmath>
#include <type_traits>

namespace gsph {
namespace units {

namespace bu = boost::units;
namespace si = boost::units::si;

/* Units and quantities (SI throughout, as the options and the output files). */
using bu::quantity;
using Dimensionless = quantity<si::dimensionless>;
using Length        = quantity<si::length>;
using Time          = quantity<si::time>;
using Mass          = quantity<si::mass>;
using Velocity      = quantity<si::velocity>;
using Acceleration  = quantity<si::acceleration>;
using Pressure      = quantity<si::pressure>;
using MassDensity   = quantity<si::mass_density>;
using Angle         = quantity<si::plane_angle>;
using Frequency     = quantity<si::frequency>; /* 1/s: strain rates, velocity gradients, plastic multiplier rates */
using PressureRate  = decltype(Pressure() / Time());

BOOST_UNITS_STATIC_CONSTANT(meter, si::length);
BOOST_UNITS_STATIC_CONSTANT(meters, si::length);
BOOST_UNITS_STATIC_CONSTANT(second, si::time);
BOOST_UNITS_STATIC_CONSTANT(seconds, si::time);
BOOST_UNITS_STATIC_CONSTANT(kilogram, si::mass);
BOOST_UNITS_STATIC_CONSTANT(pascal, si::pressure);
BOOST_UNITS_STATIC_CONSTANT(radian, si::plane_angle);
BOOST_UNITS_STATIC_CONSTANT(radians, si::plane_angle);

/* A plain value from its SI quantity and back: the only doors between the typed and plain layers. */
template <class U> inline double SI(const quantity<U> &q) { return q.value(); }
template <class Q> inline Q FromSI(double v) { return Q::from_value(v); }

/* An angle in degrees, as the options take it (-<body>_friction_angle 30). */
inline Angle Degrees(double deg) { return FromSI<Angle>(deg * M_PI / 180.0); }

/* A 3x3 tensor whose components share one unit: the stress [Pa], the stress rate [Pa/s], the
   velocity gradient L_ab = dv_a/dx_b [1/s]. It holds the plain Mat3 of SI values; component access
   and the arithmetic below keep the unit. */
template <class Unit>
struct Tensor {
  solid::Mat3 plain;

  Tensor() : plain(solid::Mat3::Zero()) {}
  /* from a Mat3 or any Eigen expression of one, evaluated straight into the tensor */
  template <class E>
  explicit Tensor(const Eigen::MatrixBase<E> &m) : plain(m) {}
  template <class E>
  static Tensor FromPlain(const Eigen::MatrixBase<E> &m) { return Tensor(m); }
  static Tensor Isotropic(const quantity<Unit> &v) { return Tensor(v.value() * solid::Mat3::Identity()); }
  const solid::Mat3 &Plain() const { return plain; }
  quantity<Unit> operator()(int a, int b) const { return quantity<Unit>::from_value(plain(a, b)); }
  void Set(int a, int b, const quantity<Unit> &v) { plain(a, b) = v.value(); }
  quantity<Unit> Trace() const { return quantity<Unit>::from_value(plain.trace()); }
  Tensor operator+(const Tensor &o) const { return Tensor(plain + o.plain); }
  Tensor operator-(const Tensor &o) const { return Tensor(plain - o.plain); }
};
template <class Unit, class Other>
inline Tensor<typename bu::multiply_typeof_helper<Unit, Other>::type> operator*(const quantity<Other> &q, const Tensor<Unit> &t)
{
  return Tensor<typename bu::multiply_typeof_helper<Unit, Other>::type>::FromPlain(q.value() * t.plain);
}

using Stress           = Tensor<si::pressure>;
using StressRate       = Tensor<typename bu::divide_typeof_helper<si::pressure, si::time>::type>;
using VelocityGradient = Tensor<si::frequency>;

/* ---------------------------------------------------------------- elastic constants (gsphsolid.h) */
/* The four constants as distinct types, so that any two of them name themselves (E and K are both
   pressures: the type says which is which). */
struct YoungModulus { Pressure value; };
struct BulkModulus  { Pressure value; };
struct ShearModulus { Pressure value; };
struct PoissonRatio { Dimensionless value; };

/* The elastic constants of a solid: the plain solid::ElasticParams (what the plain functions take,
   so that passing it costs nothing), read through typed accessors. */
struct Elastic {
  solid::ElasticParams p{0, 0, 0, 0, 0};
  Pressure      E() const { return FromSI<Pressure>(p.E); }
  Pressure      K() const { return FromSI<Pressure>(p.K); }
  Pressure      G() const { return FromSI<Pressure>(p.G); }
  Pressure      lambda() const { return FromSI<Pressure>(p.lambda); }
  Dimensionless nu() const { return FromSI<Dimensionless>(p.nu); }
  const solid::ElasticParams &Plain() const { return p; }
};

namespace detail {
template <class A> struct ConstantOf;
template <> struct ConstantOf<YoungModulus> { static constexpr solid::ElasticConstant c = solid::ElasticConstant::YoungModulus; };
template <> struct ConstantOf<BulkModulus> { static constexpr solid::ElasticConstant c = solid::ElasticConstant::BulkModulus; };
template <> struct ConstantOf<ShearModulus> { static constexpr solid::ElasticConstant c = solid::ElasticConstant::ShearModulus; };
template <> struct ConstantOf<PoissonRatio> { static constexpr solid::ElasticConstant c = solid::ElasticConstant::PoissonRatio; };
} // namespace detail

/* Any two distinct constants (solid::ElasticFromAnyTwo, with its checks: status in st). */
template <class A, class B>
inline Elastic MakeElastic(const A &a, const B &b, solid::ElasticStatus *st = nullptr)
{
  static_assert(!std::is_same<A, B>::value, "MakeElastic: give two different elastic constants");
  Elastic                    el;
  const solid::ElasticStatus s = solid::ElasticFromAnyTwo(detail::ConstantOf<A>::c, SI(a.value), detail::ConstantOf<B>::c, SI(b.value), el.p);
  if (st) *st = s;
  return el;
}

/* Hooke's law in Jaumann-rate form (solid::HookeStressRate). */
inline StressRate HookeStressRate(const Stress &sigma, const VelocityGradient &L, const Elastic &el)
{
  return StressRate::FromPlain(solid::HookeStressRate(sigma.plain, L.plain, el.Plain()));
}

/* ---------------------------------------------------------------- Drucker-Prager (gsphsolid.h) */
struct DruckerPrager {
  solid::DruckerPragerParams p{0, 0, 0};
  Dimensionless alpha_phi() const { return FromSI<Dimensionless>(p.alpha_phi); }
  Dimensionless alpha_psi() const { return FromSI<Dimensionless>(p.alpha_psi); }
  Pressure      k_c() const { return FromSI<Pressure>(p.k_c); }
  const solid::DruckerPragerParams &Plain() const { return p; }
};

inline DruckerPrager DruckerPragerFromMohrCoulomb(solid::DPCone cone, const Angle &phi, const Angle &psi, const Pressure &c, solid::DruckerPragerStatus *st = nullptr)
{
  DruckerPrager                    dp;
  const solid::DruckerPragerStatus s = solid::DruckerPragerFromMohrCoulomb(cone, SI(phi), SI(psi), SI(c), dp.p);
  if (st) *st = s;
  return dp;
}

inline Pressure DruckerPragerYield(const Stress &sigma, const DruckerPrager &dp) { return FromSI<Pressure>(solid::DruckerPragerYield(sigma.plain, dp.Plain())); }

/* The elastic-perfectly plastic stress rate; lambda_dot, the plastic multiplier rate, in 1/s. */
inline StressRate DruckerPragerStressRate(const Stress &sigma, const VelocityGradient &L, const Elastic &el, const DruckerPrager &dp, Frequency &lambda_dot)
{
  double           ld = 0;
  const StressRate r  = StressRate::FromPlain(solid::DruckerPragerStressRate(sigma.plain, L.plain, el.Plain(), dp.Plain(), ld));
  lambda_dot          = FromSI<Frequency>(ld);
  return r;
}

inline Stress ReturnToYieldSurface(const Stress &sigma, const DruckerPrager &dp) { return Stress::FromPlain(solid::ReturnToYieldSurface(sigma.plain, dp.Plain())); }

/* ---------------------------------------------------------------- Mohr-Coulomb (gsphmohrcoulomb.h) */
struct MohrCoulomb {
  solid::MohrCoulombParams p{0, 0, 0, 0};
  Dimensionless k() const { return FromSI<Dimensionless>(p.k); }
  Dimensionless m() const { return FromSI<Dimensionless>(p.m); }
  Pressure      sigma_c() const { return FromSI<Pressure>(p.sigma_c); }
  Pressure      apex() const { return FromSI<Pressure>(p.apex); }
  const solid::MohrCoulombParams &Plain() const { return p; }
};

inline MohrCoulomb MohrCoulombFromAngles(const Pressure &c, const Angle &phi, const Angle &psi, solid::MohrCoulombStatus *st = nullptr)
{
  MohrCoulomb                    mc;
  const solid::MohrCoulombStatus s = solid::MohrCoulombFromAngles(SI(c), SI(phi), SI(psi), mc.p);
  if (st) *st = s;
  return mc;
}

/* f = k s1 - s3 - sigma_c of ordered principal stresses s1 >= s2 >= s3 (tension positive). */
inline Pressure MohrCoulombYield(const Pressure &s1, const Pressure &s2, const Pressure &s3, const MohrCoulomb &p)
{
  return FromSI<Pressure>(solid::MohrCoulombYield(solid::Vec3(SI(s1), SI(s2), SI(s3)), p.Plain()));
}

/* ---------------------------------------------------------------- kernels (gsphkernel.h) */
/* The kernel of a DIM-dimensional case: W in 1/m^DIM, F = (dW/dr)/r in 1/m^(DIM+2) (so that
   grad W = F x_ij is in 1/m^(DIM+1)). DIM is a template parameter because the dimension of W is;
   the kernel struct's own dim must agree (checked when the kernel is made). */
template <int DIM> using KernelValue    = quantity<typename bu::power_typeof_helper<si::length, bu::static_rational<-DIM>>::type>;
template <int DIM> using KernelGradient = quantity<typename bu::power_typeof_helper<si::length, bu::static_rational<-(DIM + 1)>>::type>;
template <int DIM> using KernelF        = quantity<typename bu::power_typeof_helper<si::length, bu::static_rational<-(DIM + 2)>>::type>;

template <int DIM, class K>
inline KernelValue<DIM> KernelW(const K &k, const Length &r, const Length &h)
{
  static_assert(DIM == 2 || DIM == 3, "GSPH kernels are 2D or 3D");
  return KernelValue<DIM>::from_value(k.W(SI(r), SI(h)));
}
template <int DIM, class K>
inline KernelF<DIM> KernelFOverR(const K &k, const Length &r, const Length &h)
{
  static_assert(DIM == 2 || DIM == 3, "GSPH kernels are 2D or 3D");
  return KernelF<DIM>::from_value(k.F(SI(r), SI(h)));
}
/* The typed kernel of a set-up SPHKernel, its dimension checked against DIM. */
template <int DIM>
inline bool MakeCubic(const SPHKernel &k, gsph::CubicSpline &out)
{
  out = gsph::CubicSpline{k.sigma, k.dim};
  return k.type == SPH_KERNEL_CUBIC && k.dim == DIM;
}
template <int DIM>
inline bool MakeWendland(const SPHKernel &k, gsph::WendlandC2 &out)
{
  out = gsph::WendlandC2{k.sigma, k.dim};
  return k.type == SPH_KERNEL_WENDLANDC2 && k.dim == DIM;
}

} // namespace units
} // namespace gsph

#endif
