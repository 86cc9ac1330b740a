/* An application embedding GSPH through its installed headers and library: a small dam break set
   up from an options string, a few steps, and a check that mass is conserved; then the same case
   stepped by the application with SPHStep to its end time (monitors called at every step, no
   step past the end), an option of the application's own read after SPHSetUp (registered with
   SPHOptionsRegister), and the particle fields' sizes and buffer; then a shape of gsph::geom built
   with the library's CGAL code, so that the link needs what makefile.inc and the CMake package give
   for it (GMP, MPFR). */
#include <gsph.h>
#include <gsphgeometry.h>
#include <cmath>
#include <cstdlib>
#include <vector>

static const char help[] = "Embeds GSPH: runs a tiny dam break for a few steps.\n";

static const char kCase[] = "-sph_dim 2 -sph_domain_lower -0.05,-0.05 -sph_domain_upper 0.64,0.7 -sph_gravity 0,-9.81 "
                            "-sph_dp 0.0146 -sph_bodies water,tank "
                            "-water_lower 0,0 -water_upper 0.146,0.292 -water_density 1000 -water_sound_speed 20 "
                            "-tank_type wall -tank_shape tank -tank_lower 0,0 -tank_upper 0.584,0.6 -tank_density 1000";

typedef struct {
  PetscInt  calls, last_step;
  PetscReal last_time;
} MonitorCount;

static PetscErrorCode CountSteps(SPH sph, PetscInt step, PetscReal t, void *ctx)
{
  MonitorCount *m = (MonitorCount *)ctx;

  PetscFunctionBeginUser;
  (void)sph;
  PetscCheck(step == m->calls, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "monitor called for step %" PetscInt_FMT " after %" PetscInt_FMT " calls", step, m->calls);
  m->calls++;
  m->last_step = step;
  m->last_time = t;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  SPH            sph;
  SPHDiagnostics d0, d1;
  MonitorCount   mon = {0, -1, -1};
  PetscBool      report = PETSC_FALSE;

  setenv("OMPI_MCA_sharedfp", "^sm", 0); /* no semaphore a killed run can leave taken (README, Embedding) */
  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(PetscOptionsInsertString(NULL, kCase));
  PetscCall(PetscOptionsInsertString(NULL, "-sph_end_time 1 -sph_max_steps 20"));
  PetscCall(SPHCreate(PETSC_COMM_WORLD, &sph));
  PetscCall(SPHSetFromOptions(sph));
  PetscCall(SPHOptionsRegister("-app_*")); /* this application's own options, read after SPHSetUp */
  PetscCall(SPHSetUp(sph));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-app_report", &report, NULL));
  PetscCall(SPHGetDiagnostics(sph, &d0));
  PetscCall(SPHSolve(sph));
  PetscCall(SPHGetDiagnostics(sph, &d1));
  PetscCheck(d1.step == 20, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "ran %" PetscInt_FMT " steps, expected 20", d1.step);
  PetscCheck(PetscAbsReal(d1.mass - d0.mass) <= 1e-12 * d0.mass, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "mass changed from %g to %g", (double)d0.mass, (double)d1.mass);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "embedded GSPH: %" PetscInt_FMT " particles, %" PetscInt_FMT " steps, t = %g s, mass %.12g, kinetic energy %.6g J\n", d1.nglobal, d1.step, (double)d1.time, (double)d1.mass, (double)d1.kinetic));
  PetscCall(SPHDestroy(&sph));

  /* the application steps: monitors at step 0 and after every step; the last step ends exactly at
     the end time, and no step is taken after it */
  {
    const PetscReal tend = 0.002;
    PetscReal       t;
    PetscInt        steps = 0, nlocal, nglobal, n, bs, dim;
    const PetscReal *data;
    PetscErrorCode  ierr;
    PetscCall(PetscOptionsSetValue(NULL, "-sph_end_time", "0.002"));
    PetscCall(PetscOptionsSetValue(NULL, "-sph_max_steps", "1000"));
    PetscCall(SPHCreate(PETSC_COMM_WORLD, &sph));
    PetscCall(SPHSetFromOptions(sph));
    PetscCall(SPHMonitorSet(sph, CountSteps, &mon, NULL));
    PetscCall(SPHSetUp(sph));
    for (;;) {
      PetscCall(SPHGetTime(sph, &t));
      if (t >= tend) break;
      PetscCall(SPHStep(sph));
      steps++;
    }
    PetscCheck(mon.calls == steps + 1 && mon.last_step == steps && mon.last_time == t, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%" PetscInt_FMT " steps, but %" PetscInt_FMT " monitor calls (last step %" PetscInt_FMT ")", steps, mon.calls, mon.last_step);
    PetscCheck(t == tend, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "SPHStep ended at t = %.17g, not at the end time %.17g", (double)t, (double)tend);
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SPHStep(sph);
    PetscCall(PetscPopErrorHandler());
    PetscCall(SPHGetTime(sph, &t));
    PetscCheck(ierr && t == tend && mon.calls == steps + 1, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "SPHStep after the end time did not refuse (t = %.17g)", (double)t);
    /* the field buffer: n owned particles, bs values each, one buffer that the next call reuses */
    PetscCall(SPHGetDimension(sph, &dim));
    PetscCall(SPHGetNumberOfParticles(sph, &nlocal, &nglobal));
    PetscCall(SPHGetParticleField(sph, "position", &n, &bs, &data));
    PetscCheck(n == nlocal && bs == dim, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "position: n %" PetscInt_FMT " bs %" PetscInt_FMT ", expected %" PetscInt_FMT " and %" PetscInt_FMT, n, bs, nlocal, dim);
    PetscCall(SPHGetParticleField(sph, "stress", &n, &bs, &data));
    PetscCheck(n == nlocal && bs == 6, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "stress: bs %" PetscInt_FMT, bs);
    PetscCall(SPHGetParticleField(sph, "mass", &n, &bs, &data));
    std::vector<PetscReal> mass(data, data + n);
    PetscCall(SPHGetParticleField(sph, "density", &n, &bs, &data));
    PetscCheck(n == nlocal && bs == 1, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "density: bs %" PetscInt_FMT, bs);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "embedded GSPH stepping: %" PetscInt_FMT " SPHStep calls to t = %g s, %" PetscInt_FMT " monitor calls, %" PetscInt_FMT " particles%s\n", steps, (double)t, mon.calls, nglobal, report ? " (-app_report)" : ""));
    PetscCall(SPHDestroy(&sph));
  }

  /* a flat 1 m x 1 m ground 1 m thick: volume 1 m^3, its centre 0.5 m from the boundary */
  std::unique_ptr<gsph::geom::Shape> ground;
  const gsph::geom::Status           st = gsph::geom::MakeHeightMap(0, 1, 2, 0, 1, 2, {1, 1, 1, 1}, 0, ground);
  PetscCheck(st.ok, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "height map: %s", st.message.c_str());
  PetscCheck(std::fabs(ground->measure() - 1) < 1e-12 && std::fabs(ground->distance({0.5, 0.5, 0.5}) - 0.5) < 1e-12, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%s", ground->describe().c_str());
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "embedded gsph::geom: %s\n", ground->describe().c_str()));
  PetscCall(PetscFinalize());
  return 0;
}
