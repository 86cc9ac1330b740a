/*
   The velocity-Verlet TS type (sphverlet, src/sph/verlet.cpp) and the oscillation analysis of the
   probe (src/sph/probe.cpp), against independent mathematics:

   (1) sphverlet is second order: on a perturbed fluid block (random velocities and densities, no
       walls, no gravity, no artificial viscosity or density diffusion) the particle positions at
       t = 0.01 s with fixed dt, dt/2, dt/4 differ from a reference run (classical RK4 at dt/32, whose
       own error is negligible) by errors that fall by 4 per halving of dt;
   (2) it integrates the same equations as PETSc's RK4: at dt/4 both agree to the Verlet error;
   (3) SPHAnalyzeOscillation recovers the period, mean and amplitude of damped cosines with a higher
       mode added, sampled coarsely, to a fraction of the sampling interval.
*/
#include <gtest/gtest.h>
#include "../../src/sph/sphimpl.h"
#include "testutil.h"
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace {
using namespace gsphtest;

#define PCHK(call) ASSERT_EQ((PetscErrorCode)(call), 0) << #call

const std::string kBlock = "-sph_dim 2 -sph_domain_lower -0.1,-0.1 -sph_domain_upper 0.2,0.2 -sph_end_time 0.01 -sph_bodies water "
                           "-water_lower 0,0 -water_upper 0.1,0.1 -water_dp 0.01 -water_density 1000 -water_sound_speed 20 "
                           "-sph_av_alpha 0 -sph_av_beta 0 -sph_delta 0 -sph_gravity 0,0 -sph_output_interval 0 ";

/* Positions (sorted by particle id) at the end time, integrated with -ts_type ts and fixed dt. */
PetscErrorCode RunBlock(const std::string &ts, PetscReal dt, std::vector<PetscReal> &pos)
{
  SPH              sph;
  PetscInt         n, bs;
  const PetscReal *x, *id;

  PetscFunctionBeginUser;
  OptionsScope opts(kBlock + "-ts_type " + ts + " -sph_dt " + std::to_string(dt));
  PetscCheck(opts.ok(), PETSC_COMM_SELF, PETSC_ERR_LIB, "options");
  PetscCall(SPHCreate(PETSC_COMM_SELF, &sph));
  PetscCall(SPHSetFromOptions(sph));
  PetscCall(SPHSetUp(sph));
  PetscCall(Perturb(sph, 0.2, 0.01));
  sph->rebuild = PETSC_TRUE; /* the state changed from outside */
  PetscCall(SPHSolve(sph));
  PetscCall(SPHGetParticleField(sph, "id", &n, &bs, &id));
  std::vector<PetscReal> ids(id, id + n);
  PetscCall(SPHGetParticleField(sph, "position", &n, &bs, &x));
  std::vector<PetscInt> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](PetscInt a, PetscInt b) { return ids[a] < ids[b]; });
  pos.clear();
  for (PetscInt p : order)
    for (PetscInt d = 0; d < bs; d++) pos.push_back(x[p * bs + d]);
  PetscCall(SPHDestroy(&sph));
  PetscFunctionReturn(0);
}

PetscReal MaxDiff(const std::vector<PetscReal> &a, const std::vector<PetscReal> &b)
{
  PetscReal m = 0;
  for (size_t k = 0; k < a.size(); k++) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

TEST(VerletIntegrator, SecondOrderAgainstRK4Reference)
{
  const PetscReal        dt = 4e-4; /* CFL 0.6 with h = 0.013 and c = 20 */
  std::vector<PetscReal> ref, x1, x2, x3, rk;
  PCHK(RunBlock("rk -ts_rk_type 4", dt / 32, ref));
  PCHK(RunBlock("sphverlet", dt, x1));
  PCHK(RunBlock("sphverlet", dt / 2, x2));
  PCHK(RunBlock("sphverlet", dt / 4, x3));
  PCHK(RunBlock("rk -ts_rk_type 4", dt / 4, rk));
  ASSERT_EQ(ref.size(), x1.size());
  const PetscReal e1 = MaxDiff(x1, ref), e2 = MaxDiff(x2, ref), e3 = MaxDiff(x3, ref), erk = MaxDiff(rk, ref);
  const PetscReal p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  RecordProperty("errors", std::to_string(e1) + " " + std::to_string(e2) + " " + std::to_string(e3));
  std::printf("sphverlet max position error at dt, dt/2, dt/4: %.3e %.3e %.3e (orders %.2f %.2f); RK4 at dt/4: %.3e\n", e1, e2, e3, p1, p2, erk);
  EXPECT_GT(e1, 0.0);
  EXPECT_GT(p1, 1.8);
  EXPECT_LT(p1, 2.3);
  EXPECT_GT(p2, 1.8);
  EXPECT_LT(p2, 2.3);
  EXPECT_LT(erk, 0.05 * e3); /* both schemes converge to the same solution */
}

TEST(ProbeAnalysis, DampedCosineWithHigherMode)
{
  const PetscReal T = 0.125, omega = 2 * PETSC_PI / T, delta = 5e-3, zeta = 0.3;
  /* a tip released at rest under a step load, with a 6.27x faster second mode of 3% (which moves
     the extrema by a few ms: the reference extrema are those of the signal itself) */
  auto signal = [&](PetscReal t) { return -delta * (1 - std::exp(-zeta * t) * std::cos(omega * t)) + 0.03 * delta * std::sin(6.27 * omega * t); };
  /* reference: the extrema of the signal by dense search in windows of T/4 around k T/2 */
  std::vector<PetscReal> et, ey;
  for (int k = 1; k <= 5; k++) {
    PetscReal best_t = 0, best_y = k % 2 ? PETSC_MAX_REAL : -PETSC_MAX_REAL;
    for (int j = -50000; j <= 50000; j++) {
      const PetscReal t = k * T / 2 + j * (T / 4) / 100000, y = signal(t);
      if (k % 2 ? y < best_y : y > best_y) {
        best_y = y;
        best_t = t;
      }
    }
    et.push_back(best_t);
    ey.push_back(best_y);
  }
  const PetscReal ref_period = ((et[2] - et[0]) + (et[3] - et[1]) + (et[4] - et[2])) / 3;
  PetscReal       ref_mean   = 0;
  for (int e = 1; e < 5; e++) ref_mean += 0.5 * (ey[e] + ey[e - 1]) / 4;
  const PetscReal ref_amp = 0.5 * std::fabs(ey[1] - ey[0]);
  for (PetscInt nper : {20, 50}) { /* samples per period */
    std::vector<PetscReal> t, y;
    const PetscReal        h = T / nper;
    for (PetscInt k = 0; k <= 3 * nper; k++) {
      t.push_back(k * h);
      y.push_back(signal(k * h));
    }
    SPHOscillation osc;
    PCHK(SPHAnalyzeOscillation((PetscInt)t.size(), t.data(), y.data(), 1, &osc));
    EXPECT_EQ(osc.nmin, 3); /* minima near T/2, 3T/2, 5T/2, maxima near T, 2T */
    EXPECT_EQ(osc.nmax, 2);
    EXPECT_NEAR(osc.first_extremum_time, et[0], 0.1 * h);
    EXPECT_NEAR(osc.period, ref_period, 0.05 * h);
    EXPECT_NEAR(osc.mean, ref_mean, 0.02 * delta);
    EXPECT_NEAR(osc.amplitude, ref_amp, 0.02 * delta);
    EXPECT_NEAR(osc.mean, -delta, 0.05 * delta); /* and the mean is the static deflection */
  }
  /* no oscillation: a ramp has no extrema */
  std::vector<PetscReal> t = {0, 1, 2, 3, 4}, y = {0, 1, 2, 3, 4};
  SPHOscillation         osc;
  PCHK(SPHAnalyzeOscillation(5, t.data(), y.data(), 1, &osc));
  EXPECT_EQ(osc.period, 0.0);
  EXPECT_EQ(osc.nmax + osc.nmin, 0);
}

} // namespace
