/*
   The cost of the compile-time units layer (include/gsphunits.h): the same evaluations through the
   plain-double functions and through their typed wrappers, interleaved, best of several repeats.
   Prints ns per evaluation of each and their ratio, and checks that both give the same sums bit for
   bit (the wrappers are the same arithmetic). Timings are machine-specific: printed, never tested.

     build/bench/gsph_bench_units [evaluations per repeat, default 2000000]
*/
#include <gsphunits.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace gsph::units;
namespace solid = gsph::solid;
using Clock = std::chrono::steady_clock;

template <class F>
static double Seconds(F &&f)
{
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int main(int argc, char **argv)
{
  const long n = argc > 1 ? std::atol(argv[1]) : 2000000;
  std::mt19937 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  /* inputs: kernel distances, stresses and velocity gradients, as a pair loop would see them */
  const int          m = 4096;
  std::vector<double> r(m);
  std::vector<solid::Mat3> S(m), L(m);
  for (int i = 0; i < m; i++) {
    r[i] = 0.02 * (0.5 + 0.5 * u(g));
    solid::Mat3 a;
    for (int k = 0; k < 9; k++) a(k / 3, k % 3) = u(g);
    S[i] = 1e4 * (a + a.transpose()) - 3e4 * solid::Mat3::Identity();
    for (int k = 0; k < 9; k++) L[i](k / 3, k % 3) = u(g);
  }
  const gsph::CubicSpline          k{10.0 / (7.0 * M_PI), 2};
  const double                     h  = 0.012;
  const Elastic                    el = MakeElastic(BulkModulus{0.7e6 * pascal}, PoissonRatio{0.3 * si::si_dimensionless});
  const solid::ElasticParams       ep = el.Plain();
  const DruckerPrager              dp = DruckerPragerFromMohrCoulomb(solid::DPCone::PlaneStrain, Degrees(19.8), Degrees(0), 0.0 * pascal);
  const solid::DruckerPragerParams dpp = dp.Plain();

  struct Row { const char *name; double plain = 1e30, typed = 1e30, sp = 0, st = 0; };
  Row rows[3] = {{"kernel W and F (2D cubic)"}, {"Hooke stress rate (Jaumann)"}, {"Drucker-Prager rate + return"}};
  for (int rep = 0; rep < 15; rep++) { /* interleaved, best of 15: the machine may be shared */
    double sp = 0, st = 0;
    rows[0].plain = std::min(rows[0].plain, Seconds([&] { for (long i = 0; i < n; i++) { const double ri = r[i % m]; sp += k.W(ri, h) + k.F(ri, h); } }));
    const Length hq = FromSI<Length>(h);
    rows[0].typed = std::min(rows[0].typed, Seconds([&] { for (long i = 0; i < n; i++) { const Length ri = FromSI<Length>(r[i % m]); st += SI(KernelW<2>(k, ri, hq)) + SI(KernelFOverR<2>(k, ri, hq)); } }));
    rows[0].sp = sp, rows[0].st = st;
    sp = st = 0;
    const long n2 = n / 10;
    rows[1].plain = std::min(rows[1].plain, Seconds([&] { for (long i = 0; i < n2; i++) sp += solid::HookeStressRate(S[i % m], L[i % m], ep).sum(); }));
    rows[1].typed = std::min(rows[1].typed, Seconds([&] { for (long i = 0; i < n2; i++) st += HookeStressRate(Stress::FromPlain(S[i % m]), VelocityGradient::FromPlain(L[i % m]), el).Plain().sum(); }));
    rows[1].sp = sp, rows[1].st = st;
    sp = st = 0;
    rows[2].plain = std::min(rows[2].plain, Seconds([&] {
      for (long i = 0; i < n2; i++) {
        double ld;
        const solid::Mat3 rt = solid::DruckerPragerStressRate(S[i % m], L[i % m], ep, dpp, ld);
        sp += solid::ReturnToYieldSurface(S[i % m] + 1e-3 * rt, dpp).sum() + ld;
      }
    }));
    rows[2].typed = std::min(rows[2].typed, Seconds([&] {
      for (long i = 0; i < n2; i++) {
        Frequency        ld;
        const Stress     s  = Stress::FromPlain(S[i % m]);
        const StressRate rt = DruckerPragerStressRate(s, VelocityGradient::FromPlain(L[i % m]), el, dp, ld);
        st += ReturnToYieldSurface(s + (1e-3 * second) * rt, dp).Plain().sum() + SI(ld);
      }
    }));
    rows[2].sp = sp, rows[2].st = st;
  }
  int bad = 0;
  printf("%-32s %12s %12s %8s  %s\n", "evaluation", "plain ns", "typed ns", "typed/plain", "same result");
  for (int i = 0; i < 3; i++) {
    const double per = i == 0 ? (double)n : (double)(n / 10);
    const bool   same = rows[i].sp == rows[i].st;
    bad += !same;
    printf("%-32s %12.2f %12.2f %8.3f  %s\n", rows[i].name, 1e9 * rows[i].plain / per, 1e9 * rows[i].typed / per, rows[i].typed / rows[i].plain, same ? "yes (bit for bit)" : "NO");
  }
  return bad ? 1 : 0;
}
