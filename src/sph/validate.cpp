/*
   Checks of a case as a whole, before anything is written: the ones SPHSetFromOptions makes once
   every option is read (counts and ranges that no single option reader sees, the output directory,
   the integrator) and the ones SPHSetUp makes once the particles exist (a finite initial state
   below the sound speed; a restart that continues forward in time). Every message names the option
   (or the file) and the value.
*/
#include "sphimpl.h"
#include <petscts.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

/* Number of values given to a real-array option, -1 if it is not given. */
static PetscErrorCode CountValues(const char prefix[], const char name[], PetscInt *count)
{
  PetscReal buf[64];
  PetscInt  n = 64;
  PetscBool set;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetRealArray(NULL, prefix, name, buf, &n, &set));
  *count = set ? n : -1;
  PetscFunctionReturn(0);
}

/* rank 0: 0 if dir exists as a writable directory or can be created under a writable directory;
   else an errno (ENOTDIR, EACCES, ...) and the path that has the problem. */
static int CheckOutputDirectory(const std::string &dir, std::string &where)
{
  struct stat st;
  std::string path = dir;

  while (path.size() > 1 && path.back() == '/') path.pop_back();
  for (;;) {
    if (stat(path.c_str(), &st) == 0) {
      where = path;
      if (!S_ISDIR(st.st_mode)) return ENOTDIR;
      if (access(path.c_str(), W_OK | X_OK) != 0) return EACCES;
      return 0;
    }
    if (errno != ENOENT) {
      where = path;
      return errno;
    }
    const size_t slash = path.rfind('/');
    if (slash == std::string::npos) path = ".";
    else if (slash == 0) path = "/";
    else path = path.substr(0, slash);
  }
}

PetscErrorCode SPHValidateOptions_Private(SPH sph)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  const PetscInt dim  = sph->dim;
  PetscInt       cnt;
  PetscBool      set;
  char           buf[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscCheck(sph->max_steps >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_max_steps %" PetscInt_FMT " must be >= 0", sph->max_steps);
  PetscCheck(sph->monitor_interval >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_monitor %" PetscInt_FMT " must be >= 0 (0: off)", sph->monitor_interval);
  PetscCheck(sph->damping_end >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_damping_end_time %g must be >= 0", (double)sph->damping_end);
  PetscCall(CountValues(NULL, "-sph_gravity", &cnt));
  PetscCheck(cnt < 0 || cnt == dim, comm, PETSC_ERR_ARG_SIZ, "-sph_gravity has %" PetscInt_FMT " values, -sph_dim is %" PetscInt_FMT, cnt, dim);
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    const SPHBody *bd = &sph->bodies[b];
    PetscCall(CountValues(bd->prefix, "-velocity", &cnt));
    PetscCheck(cnt < 0 || cnt == dim, comm, PETSC_ERR_ARG_SIZ, "body %s: -%svelocity has %" PetscInt_FMT " values, -sph_dim is %" PetscInt_FMT, bd->name, bd->prefix, cnt, dim);
    if (bd->kind == SPH_BODY_WALL) continue;
    PetscReal v2 = 0;
    for (PetscInt d = 0; d < dim; d++) v2 += bd->velocity[d] * bd->velocity[d];
    PetscCheck(PetscSqrtReal(v2) < bd->p.c0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: the initial speed |-%svelocity| %g m/s is not below the body's sound speed %g m/s (weakly compressible SPH needs |v| << c)", bd->name, bd->prefix, (double)PetscSqrtReal(v2),
               (double)bd->p.c0);
  }

  /* strings that are given but empty */
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sph_output_dir", buf, sizeof(buf), &set));
  PetscCheck(sph->output_dir[0], comm, PETSC_ERR_ARG_WRONG, "-sph_output_dir is empty: give a directory (default: output)");
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sph_restart", buf, sizeof(buf), &set));
  PetscCheck(!set || buf[0], comm, PETSC_ERR_ARG_WRONG, "-sph_restart is empty: give the checkpoint file to continue from");
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sph_output_format", buf, sizeof(buf), &set));
  PetscCheck(!set || buf[0], comm, PETSC_ERR_ARG_WRONG, "-sph_output_format is empty: give vtk, hdf5 or vtk,hdf5");
  PetscCall(PetscOptionsGetString(NULL, NULL, "-sph_summary", buf, sizeof(buf), &set));
  PetscCheck(!set || buf[0], comm, PETSC_ERR_ARG_WRONG, "-sph_summary is empty: give the file of the JSON summary");

  /* the output directory: a directory we can write in, or one we can create (checked, not created) */
  if (sph->output_interval > 0 || sph->checkpoint_interval > 0) {
    PetscMPIInt rank;
    int         err = 0;
    std::string where;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    if (rank == 0) err = CheckOutputDirectory(sph->output_dir, where);
    PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
    if (err) {
      PetscMPIInt len = (PetscMPIInt)where.size();
      PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, comm));
      where.resize((size_t)len);
      PetscCallMPI(MPI_Bcast(&where[0], len, MPI_CHAR, 0, comm));
    }
    PetscCheck(err == 0, comm, PETSC_ERR_FILE_OPEN, "-sph_output_dir %s: %s is %s", sph->output_dir, where.c_str(), err == ENOTDIR ? "not a directory" : (err == EACCES ? "not writable" : strerror(err)));
  }

  /* the integrator: GSPH steps with an explicit TS (an implicit one needs a Jacobian GSPH has not) */
  {
    TSType    type;
    PetscBool ok = PETSC_FALSE;
    PetscCall(TSGetType(sph->ts, &type));
    for (const char *t : {TSSPHVERLET, TSRK, TSSSP, TSEULER}) {
      PetscBool match;
      PetscCall(PetscStrcmp(type, t, &match));
      ok = (PetscBool)(ok || match);
    }
    PetscCheck(ok, comm, PETSC_ERR_ARG_WRONG, "-ts_type %s is not an explicit integrator GSPH can step with: sphverlet (default), rk, ssp or euler", type);
  }
  PetscFunctionReturn(0);
}

/* -ts_type before TSSetFromOptions reads it (PETSc's message would not name the option). */
PetscErrorCode SPHValidateTSType_Private(SPH sph)
{
  char        type[256];
  const char *prefix;
  PetscBool   set;
  PetscErrorCode (*create)(TS) = NULL;

  PetscFunctionBegin;
  PetscCall(TSGetOptionsPrefix(sph->ts, &prefix));
  /* GSPH drives the TS one step at a time: it sets each step's size and the end of each TSSolve
     itself. These TS options would be ignored or, worse (-ts_max_time below -sph_end_time), stop
     every TSSolve before it steps while GSPH's loop waits for -sph_end_time: refuse them. */
  {
    static const char *const ours[][2] = {
      {"-ts_max_time", "-sph_end_time"}, {"-ts_max_steps", "-sph_max_steps"}, {"-ts_dt", "-sph_dt (or -sph_cfl)"}, {"-ts_time_step", "-sph_dt (or -sph_cfl)"}, {"-ts_init_time", "-sph_restart"}, {"-ts_exact_final_time", "-sph_end_time (the last step ends on it)"}, {"-ts_adapt_type", "-sph_cfl, -sph_cfl_force and -sph_dt_max (the step's conditions)"}, {"-ts_max_reject", "-sph_cfl"}, {"-ts_max_snes_failures", "-sph_cfl"}};
    for (const auto &o : ours) {
      char val[256] = "";
      PetscCall(PetscOptionsGetString(NULL, prefix, o[0], val, sizeof(val), &set));
      PetscCheck(!set, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONG, "-%s%s %s: GSPH sets the TS's steps itself and does not use this option; use %s", prefix ? prefix : "", o[0] + 1, val[0] ? val : "(no value)", o[1]);
    }
  }
  PetscCall(PetscOptionsGetString(NULL, prefix, "-ts_type", type, sizeof(type), &set));
  if (!set) PetscFunctionReturn(0);
  PetscCall(PetscFunctionListFind(TSList, type, &create));
  PetscCheck(type[0] && create, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_UNKNOWN_TYPE, "-%sts_type %s is not a PETSc TS type (GSPH steps with sphverlet, the default, rk, ssp or euler)", prefix ? prefix : "", type[0] ? type : "(no value)");
  PetscFunctionReturn(0);
}

PetscErrorCode SPHValidateSetUp_Private(SPH sph)
{
  MPI_Comm        comm = PetscObjectComm((PetscObject)sph);
  const PetscInt  dim = sph->dim, bs = sph->bs;
  PetscInt        n;
  PetscReal      *state, *mass, *h;
  PetscInt64     *id, bad = INT64_MAX, gbad;
  PetscInt       *body;

  PetscFunctionBegin;
  if (sph->restart_file[0]) {
    PetscCheck(sph->end_time > sph->time * (1 + 1e-12), comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_end_time %g s is not after the time of the checkpoint -sph_restart %s (t = %.10g s, step %" PetscInt_FMT "): the run would end before it starts", (double)sph->end_time,
               sph->restart_file, (double)sph->time, sph->step);
    PetscCheck(sph->max_steps > sph->step, comm, PETSC_ERR_ARG_OUTOFRANGE, "-sph_max_steps %" PetscInt_FMT " is not after the step of the checkpoint -sph_restart %s (step %" PetscInt_FMT ")", sph->max_steps, sph->restart_file, sph->step);
  }
  /* the initial state: finite, positive density, moving particles below their sound speed */
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *u = state + (size_t)p * bs;
    bool             ok = std::isfinite(mass[p]) && mass[p] > 0 && std::isfinite(h[p]) && h[p] > 0 && u[2 * dim] > 0;
    PetscReal        v2 = 0;
    for (PetscInt k = 0; k < bs; k++) ok = ok && std::isfinite(u[k]);
    for (PetscInt d = 0; d < dim; d++) v2 += u[dim + d] * u[dim + d];
    if (sph->bparams[body[p]].kind != SPH_BODY_WALL && !(v2 < sph->bparams[body[p]].c0 * sph->bparams[body[p]].c0)) ok = false;
    if (!ok && id[p] < bad) bad = id[p];
  }
  PetscInt badbody = -1;
  for (PetscInt p = 0; p < n; p++)
    if (id[p] == bad) badbody = body[p];
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCallMPI(MPI_Allreduce(&bad, &gbad, 1, MPIU_INT64, MPI_MIN, comm));
  if (gbad != INT64_MAX) {
    PetscInt gbody;
    if (bad != gbad) badbody = -1;
    PetscCall(MPIU_Allreduce(&badbody, &gbody, 1, MPIU_INT, MPI_MAX, comm));
    if (sph->restart_file[0]) SETERRQ(comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: particle id %" PetscInt64_FMT " (body %s) has a non-finite or non-physical state (density <= 0, mass or h <= 0, speed at its sound speed): a corrupted checkpoint", sph->restart_file, gbad, gbody >= 0 ? sph->bodies[gbody].name : "?");
    SETERRQ(comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: the initial state of particle id %" PetscInt64_FMT " is not finite or not physical (density <= 0, or speed at its sound speed): check -sph_gravity, -%sdensity, -%svelocity and the sound speed", gbody >= 0 ? sph->bodies[gbody].name : "?", gbad,
            gbody >= 0 ? sph->bodies[gbody].prefix : "<body>_", gbody >= 0 ? sph->bodies[gbody].prefix : "<body>_");
  }
  PetscFunctionReturn(0);
}
