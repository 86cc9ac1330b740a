/* Shared by the snippets: a set-up in consistent units. */
#include <gsphunits.h>
using namespace gsph::units;
namespace solid = gsph::solid;
static const gsph::CubicSpline k{10.0 / (7.0 * M_PI), 2};
static const Length            r = 0.005 * meter, h = 0.01 * meter;
static const Elastic           el = MakeElastic(YoungModulus{1.0e7 * pascal}, PoissonRatio{0.3 * si::si_dimensionless});
static const Stress            s  = Stress::Isotropic(-1.0e5 * pascal);
static const VelocityGradient  L  = VelocityGradient::Isotropic(1.0 / second);
