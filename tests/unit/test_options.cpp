/*
   The checked option readers (src/sph/options.h) and the unknown-option check, on their own:
   - values that do not parse, are not finite, have too many components or lie outside an EList
     are errors whose message names the option and the value; good values read as PETSc reads them;
   - an EList value outside the list is refused without PETSc 3.18's PetscOptionsGetEList, whose
     message buffer overflows (the sanitizer build runs this: AddressSanitizer would report it);
   - SPHSetUp refuses an option nothing read, with the nearest known name; SPHOptionsRegister and
     -sph_options_strict 0 let an application keep options of its own;
   - a particle without neighbours (empty Verlet lists: the sanitizer build's UBSan saw
     &nidx[offset] on an empty vector there) steps;
   - SPHStep calls the monitors, and refuses to step once the end time is reached.
*/
#include <gtest/gtest.h>
#include "../../src/sph/sphimpl.h"
#include "testutil.h"
#include <string>

namespace {
using namespace gsphtest;

#define PCHK(call) ASSERT_EQ((PetscErrorCode)(call), 0) << #call

struct Values {
  PetscReal r = 1, a[2] = {0, 0};
  PetscInt  i = 0, n = 2, e = 0;
  PetscBool b = PETSC_FALSE;
};

/* One block of every checked reader, prefix "t_". */
static PetscErrorCode ReadAll(Values *v)
{
  static const char *const list[] = {"noslip", "freeslip", "List", "L_", NULL};
  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_SELF, "t_", "Test", "SPH");
  PetscCall(PetscOptionsReal("-r", "a real", "None", v->r, &v->r, NULL));
  PetscCall(PetscOptionsInt("-i", "an integer", "None", v->i, &v->i, NULL));
  PetscCall(PetscOptionsBool("-b", "a logical", "None", v->b, &v->b, NULL));
  v->n = 2;
  PetscCall(PetscOptionsRealArray("-a", "two reals", "None", v->a, &v->n, NULL));
  PetscCall(PetscOptionsEList("-slip", "a choice", "None", list, 2, list[v->e], &v->e, NULL));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

TEST(OptionReaders, GoodValuesReadAsPETScReadsThem)
{
  OptionsScope opts("-t_r 2.5e-3 -t_i -7 -t_b yes -t_a 1,-2 -t_slip FreeSlip");
  ASSERT_TRUE(opts.ok());
  Values      v;
  std::string msg;
  ASSERT_EQ(Try([&] { return ReadAll(&v); }, &msg), 0) << msg;
  EXPECT_EQ(v.r, 2.5e-3);
  EXPECT_EQ(v.i, -7);
  EXPECT_EQ(v.b, PETSC_TRUE);
  EXPECT_EQ(v.n, 2);
  EXPECT_EQ(v.a[0], 1.0);
  EXPECT_EQ(v.a[1], -2.0);
  EXPECT_EQ(v.e, 1);
}

TEST(OptionReaders, BadValuesNameTheOptionAndTheValue)
{
  const struct {
    const char *opts, *want;
  } cases[] = {
    {"-t_r abc", "-t_r abc is not a number"},
    {"-t_r inf", "-t_r inf is not a finite number"},
    {"-t_r nan", "-t_r nan is not a finite number"},
    {"-t_r 1e400", "-t_r 1e400 is not a finite number"},
    {"-t_r", "-t_r needs a value"},
    {"-t_i 1.5", "-t_i 1.5 is not an integer"},
    {"-t_i 1e3", "-t_i 1e3 is not an integer"},
    {"-t_i 99999999999", "-t_i 99999999999 is outside the integer range"},
    {"-t_b maybe", "-t_b maybe is not a logical value"},
    {"-t_a 1,2,3", "-t_a 1,2,3 has more than the 2 values it takes"},
    {"-t_a 1,abc", "-t_a 1,abc is not a list of numbers"},
    {"-t_a 1,inf", "-t_a 1,inf: value 1 is not a finite number"},
    {"-t_slip sticky", "-t_slip sticky is not one of noslip, freeslip"},
    {"-t_slip", "-t_slip (no value) is not one of noslip, freeslip"},
  };
  for (const auto &c : cases) {
    OptionsScope opts(c.opts);
    ASSERT_TRUE(opts.ok());
    Values      v;
    std::string msg;
    EXPECT_NE(Try([&] { return ReadAll(&v); }, &msg), 0) << c.opts;
    EXPECT_NE(msg.find(c.want), std::string::npos) << c.opts << ": " << msg;
  }
}

const std::string kDrop = "-sph_dim 2 -sph_domain_lower 0,0 -sph_domain_upper 0.1,0.1 -sph_end_time 0.001 -sph_dp 0.01 -sph_bodies drop "
                          "-drop_lower 0.04,0.04 -drop_upper 0.05,0.05 -drop_density 1000 -drop_sound_speed 10 -sph_output_interval 0 ";

TEST(UnknownOptions, RefusedWithTheNearestKnownName)
{
  OptionsScope opts(kDrop + "-sph_end_tme 1 -drp_density 3");
  ASSERT_TRUE(opts.ok());
  SPH         sph = NULL;
  std::string msg;
  PCHK(SPHCreate(PETSC_COMM_SELF, &sph));
  PCHK(SPHSetFromOptions(sph));
  EXPECT_NE(Try([&] { return SPHSetUp(sph); }, &msg), 0);
  EXPECT_NE(msg.find("-sph_end_tme 1 (did you mean -sph_end_time?)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-drp_density 3 (did you mean -drop_density?)"), std::string::npos) << msg;
  PCHK(SPHDestroy(&sph));
}

TEST(UnknownOptions, RegisteredOrNotStrict)
{
  {
    OptionsScope opts(kDrop + "-myapp_steps 4 -myapp_name x");
    ASSERT_TRUE(opts.ok());
    SPH sph = NULL;
    PCHK(SPHOptionsRegister("-myapp_*"));
    PCHK(SPHCreate(PETSC_COMM_SELF, &sph));
    PCHK(SPHSetFromOptions(sph));
    PCHK(SPHSetUp(sph));
    PCHK(SPHDestroy(&sph));
  }
  {
    OptionsScope opts(kDrop + "-sph_options_strict 0 -other_thing 1");
    ASSERT_TRUE(opts.ok());
    SPH sph = NULL;
    PCHK(SPHCreate(PETSC_COMM_SELF, &sph));
    PCHK(SPHSetFromOptions(sph));
    PCHK(SPHSetUp(sph));
    PCHK(SPHDestroy(&sph));
  }
}

/* One particle alone: its Verlet list (and so every list) is empty. */
TEST(NeighbourLists, AParticleWithoutNeighboursSteps)
{
  OptionsScope opts(kDrop);
  ASSERT_TRUE(opts.ok());
  SPH      sph = NULL;
  PetscInt n;
  PCHK(SPHCreate(PETSC_COMM_SELF, &sph));
  PCHK(SPHSetFromOptions(sph));
  PCHK(SPHSetUp(sph));
  PCHK(SPHGetNumberOfParticles(sph, &n, NULL));
  ASSERT_EQ(n, 1);
  PCHK(SPHStep(sph));
  EXPECT_TRUE(sph->nbr_idx.empty());
  EXPECT_EQ(sph->nbr_off.size(), 2u);
  PCHK(SPHDestroy(&sph));
}

static PetscErrorCode Count(SPH, PetscInt step, PetscReal, void *ctx)
{
  PetscInt *calls = (PetscInt *)ctx;
  PetscFunctionBeginUser;
  PetscCheck(step == *calls, PETSC_COMM_SELF, PETSC_ERR_PLIB, "monitor at step %" PetscInt_FMT " after %" PetscInt_FMT " calls", step, *calls);
  (*calls)++;
  PetscFunctionReturn(0);
}

TEST(Stepping, MonitorsUnderSPHStepAndNoStepPastTheEnd)
{
  OptionsScope opts(kDrop + "-sph_gravity 0,-9.81 -sph_dt 0.0003");
  ASSERT_TRUE(opts.ok());
  SPH         sph = NULL;
  PetscInt    calls = 0, steps = 0;
  PetscReal   t;
  std::string msg;
  PCHK(SPHCreate(PETSC_COMM_SELF, &sph));
  PCHK(SPHSetFromOptions(sph));
  PCHK(SPHMonitorSet(sph, Count, &calls, NULL));
  PCHK(SPHSetUp(sph));
  PCHK(SPHGetTime(sph, &t));
  while (t < 0.001) {
    PCHK(SPHStep(sph));
    PCHK(SPHGetTime(sph, &t));
    steps++;
  }
  EXPECT_EQ(steps, 4);        /* 3 steps of 0.3 ms, then the last 0.1 ms to the end time */
  EXPECT_EQ(t, 0.001);
  EXPECT_EQ(calls, steps + 1); /* step 0 and every step */
  EXPECT_NE(Try([&] { return SPHStep(sph); }, &msg), 0);
  EXPECT_NE(msg.find("the end time -sph_end_time 0.001 s is reached"), std::string::npos) << msg;
  PCHK(SPHGetTime(sph, &t));
  EXPECT_EQ(t, 0.001);
  EXPECT_EQ(calls, steps + 1);
  PCHK(SPHDestroy(&sph));
}

} // namespace
