/*
   Checkpoint and restart (PETSc HDF5 viewer, one file for all ranks).

   File layout (format version 4):
     /                    attributes: gsph_checkpoint (format version), gsph_version, dim, bs,
                          nranks, nbodies, bodies (names), materials (each body's material, "wall"
                          for walls, comma separated), dp (each body's spacing, %.17g, comma
                          separated), nhist, nparticles, time, step, dt, amax,
                          next_output, output_count, mass0, hmax, next_id, wall_violations,
                          n_output_times, n_history, history_record (values per history record)
     /particles/state     nparticles x bs, the swarm field "state", ranks' particles in rank order;
                          [x v rho | stress strain displacement | history] (include/gsphmaterial.h),
                          the history variables a model does not checkpoint stored as 0
     /particles/mass, h   nparticles
     /particles/id        nparticles, the INT64 ids as reals (exact: checked < 2^53)
     /particles/body      nparticles, as reals
     /particles/drift     nparticles x (bs - 2 dim), -ts_type sphverlet: the drift rates kept from
                          the last step (src/sph/verlet.cpp); optional (absent: recomputed)
     /partition/count     nranks: particles per rank
     /partition/split     2 (nranks + 1): the Morton splitters as (high, low) 32-bit halves
     /series/output_times n_output_times (absent when empty)
     /series/history      n_history (absent when empty)

     (trailer)            32 bytes after the HDF5 file: "GSPHSUM1", the HDF5 file's length and a
                          64-bit hash of it (little-endian), "GSPHEND1" (io/files.cpp)

   A restart checks, before HDF5 reads the file, that the trailer matches the file (a truncated,
   overwritten or bit-flipped checkpoint is refused with one line naming it, and HDF5 never parses
   a damaged file), then that the checkpoint is one of this case: dimension, bodies (names, in
   order), each body's material and spacing, each particle's smoothing length against its body's
   h = h_factor dp, the attributes in range; then every particle's state (finite, positive density,
   mass and h, below its sound speed: SPHValidateSetUp_Private).

   Older formats are read too (without the trailer, which they lack, and the dp check): version 3
   is version 4 without them; version 2 had the solid state [x v rho | stress strain eps_p
   displacement] (eps_p moves to the history slot of the equivalent plastic strain of the body's
   model) and no materials attribute; version 1 also kept 4 values per output time in
   /series/history instead of 5 (the failure-line angle is read as unknown, NaN).

   Every rank's particles are stored in their order in the swarm, and every floating point value
   in binary64, so a restart on the same number of ranks reads back exactly the state it had
   (each rank its own slice, the same splitters). On another number of ranks each rank reads an
   even slice and the Morton partition is recomputed and the particles migrated.

   The file is written as <file>.tmp and renamed onto <file> once every rank has closed it, so an
   existing checkpoint of the same name is never replaced by a partial one.
*/
#include "io.h"
#include "../material/material.h"
#include <petscviewerhdf5.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <string>
#include <vector>

#if defined(PETSC_USE_COMPLEX) || !defined(PETSC_USE_REAL_DOUBLE)
  #error "GSPH checkpoints assume real double precision PETSc (PetscScalar == PetscReal == double)"
#endif

#define SPH_CHECKPOINT_VERSION 4

/* ids are stored as binary64 reals, exact below 2^53 */
#define SPH_CHECKPOINT_ID_MAX ((PetscInt64)1 << 53)

/* A rank-distributed array of n local entries of bs components, viewed as a plain MPI Vec in the current group. */
static PetscErrorCode WriteArray(MPI_Comm comm, PetscViewer viewer, const char name[], PetscInt n, PetscInt bs, const PetscReal *data)
{
  Vec x;

  PetscFunctionBegin;
  PetscCall(VecCreateMPIWithArray(comm, bs, n * bs, PETSC_DECIDE, data, &x));
  PetscCall(PetscObjectSetName((PetscObject)x, name));
  PetscCall(VecView(x, viewer));
  PetscCall(VecDestroy(&x));
  PetscFunctionReturn(0);
}

static PetscErrorCode WriteArrayOnZero(MPI_Comm comm, PetscViewer viewer, const char name[], const std::vector<PetscReal> &data)
{
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(WriteArray(comm, viewer, name, rank == 0 ? (PetscInt)data.size() : 0, 1, data.data()));
  PetscFunctionReturn(0);
}

/* Read this rank's n x bs slice of the dataset <group>/<name>; out has n * bs entries. */
static PetscErrorCode ReadArray(MPI_Comm comm, PetscViewer viewer, const char file[], const char group[], const char name[], PetscInt n, PetscInt bs, PetscReal *out)
{
  Vec                x;
  PetscBool          has;
  const PetscScalar *a;
  char               path[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/%s", group, name));
  PetscCall(PetscViewerHDF5HasDataset(viewer, path, &has));
  PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: not a complete GSPH checkpoint, dataset %s is missing", file, path);
  PetscCall(PetscViewerHDF5PushGroup(viewer, group));
  PetscCall(VecCreate(comm, &x));
  PetscCall(VecSetSizes(x, n * bs, PETSC_DECIDE));
  PetscCall(VecSetBlockSize(x, bs));
  PetscCall(VecSetType(x, VECSTANDARD));
  PetscCall(PetscObjectSetName((PetscObject)x, name));
  PetscCall(VecLoad(x, viewer)); /* replaces the Vec's array with the loaded one: copy out */
  PetscCall(VecGetArrayRead(x, &a));
  for (PetscInt i = 0; i < n * bs; i++) out[i] = PetscRealPart(a[i]);
  PetscCall(VecRestoreArrayRead(x, &a));
  PetscCall(VecDestroy(&x));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscFunctionReturn(0);
}

/* Read an array of len entries written by WriteArrayOnZero onto every rank. */
static PetscErrorCode ReadArrayAll(MPI_Comm comm, PetscViewer viewer, const char file[], const char group[], const char name[], PetscInt len, std::vector<PetscReal> &out)
{
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  out.assign(len, 0.0);
  if (len == 0) PetscFunctionReturn(0);
  PetscCall(ReadArray(comm, viewer, file, group, name, rank == 0 ? len : 0, 1, out.data()));
  PetscCallMPI(MPI_Bcast(out.data(), (PetscMPIInt)len, MPIU_REAL, 0, comm));
  PetscFunctionReturn(0);
}

static PetscErrorCode ReadAttr(MPI_Comm comm, PetscViewer viewer, const char file[], const char name[], PetscDataType type, void *value)
{
  PetscBool has;

  PetscFunctionBegin;
  PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", name, &has));
  PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: not a complete GSPH checkpoint, attribute %s is missing", file, name);
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", name, type, NULL, value));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHWriteCheckpoint(SPH sph, const char file[])
{
  MPI_Comm    comm;
  PetscMPIInt rank, size;
  PetscInt    n;
  PetscViewer viewer;
  char        tmp[PETSC_MAX_PATH_LEN + 8];

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscValidCharPointer(file, 2);
  comm = PetscObjectComm((PetscObject)sph);
  PetscCheck(sph->setupcalled, comm, PETSC_ERR_ORDER, "Call SPHSetUp() before SPHWriteCheckpoint(%s)", file);
  PetscCall(PetscLogEventBegin(SPH_Checkpoint, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCheck(sph->part.split.size() == (size_t)size + 1, comm, PETSC_ERR_PLIB, "partition has %" PetscInt_FMT " splitters for %d ranks", (PetscInt)sph->part.split.size(), (int)size);
  PetscCall(SPHOutputCleanStale_Private(sph));
  PetscCall(SPHMakeParentDirectory_Private(comm, file));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
  PetscCall(PetscViewerHDF5Open(comm, tmp, FILE_MODE_WRITE, &viewer));

  {
    const PetscInt version = SPH_CHECKPOINT_VERSION, nranks = size;
    PetscInt64     nloc = n, nglob = 0;
    long           nparticles, next_id = (long)sph->next_id, nt = (long)sph->output_times.size(), nh = (long)sph->history.size();
    char           ver[32];
    std::string    bodies;

    PetscCallMPI(MPI_Allreduce(&nloc, &nglob, 1, MPIU_INT64, MPI_SUM, comm));
    nparticles = (long)nglob;
    PetscCheck(sph->next_id <= SPH_CHECKPOINT_ID_MAX, comm, PETSC_ERR_SUP, "particle ids reach %" PetscInt64_FMT ", a checkpoint stores ids below 2^53", sph->next_id);
    PetscCall(PetscSNPrintf(ver, sizeof(ver), "%d.%d.%d", GSPH_VERSION_MAJOR, GSPH_VERSION_MINOR, GSPH_VERSION_PATCH));
    std::string materials;
    for (PetscInt b = 0; b < sph->nbodies; b++) bodies += std::string(b ? "," : "") + sph->bodies[b].name;
    for (PetscInt b = 0; b < sph->nbodies; b++) materials += std::string(b ? "," : "") + (sph->bodies[b].kind == SPH_BODY_WALL ? "wall" : sph->bodies[b].material);
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "gsph_checkpoint", PETSC_INT, &version));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "gsph_version", PETSC_STRING, ver));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "dim", PETSC_INT, &sph->dim));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "bs", PETSC_INT, &sph->bs));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "nranks", PETSC_INT, &nranks));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "nbodies", PETSC_INT, &sph->nbodies));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "bodies", PETSC_STRING, bodies.c_str()));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "materials", PETSC_STRING, materials.c_str()));
    {
      std::string dps;
      char        v[64];
      for (PetscInt b = 0; b < sph->nbodies; b++) {
        PetscCall(PetscSNPrintf(v, sizeof(v), "%.17g", (double)sph->bodies[b].dp));
        dps += std::string(b ? "," : "") + v;
      }
      PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "dp", PETSC_STRING, dps.c_str()));
    }
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "nhist", PETSC_INT, &sph->nhist));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "nparticles", PETSC_LONG, &nparticles));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "time", PETSC_REAL, &sph->time));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "step", PETSC_INT, &sph->step));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "dt", PETSC_REAL, &sph->dt));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "amax", PETSC_REAL, &sph->amax));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "next_output", PETSC_REAL, &sph->next_output));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "output_count", PETSC_INT, &sph->output_count));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "mass0", PETSC_REAL, &sph->mass0));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "hmax", PETSC_REAL, &sph->hmax));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "next_id", PETSC_LONG, &next_id));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "wall_violations", PETSC_INT, &sph->wall_violations));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "n_output_times", PETSC_LONG, &nt));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "n_history", PETSC_LONG, &nh));
    {
      const PetscInt rec = SPH_HISTORY_RECORD;
      PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "history_record", PETSC_INT, &rec));
    }
    if (sph->refine) { /* dynamic refinement: the last step checked, the splits so far */
      const long splits = (long)sph->refine_splits;
      PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "refine_checked", PETSC_INT, &sph->refine_checked));
      PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "refine_events", PETSC_INT, &sph->refine_events));
      PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "refine_splits", PETSC_LONG, &splits));
      const long merges = (long)sph->refine_merges;
      PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "refine_merges", PETSC_LONG, &merges));
    }
  }

  PetscCall(PetscViewerHDF5PushGroup(viewer, "/particles"));
  {
    PetscReal  *state, *mass, *h;
    PetscInt64 *id;
    PetscInt   *body;
    PetscInt64  bad = -1;
    std::vector<PetscReal> buf(n);

    {
      /* a copy, with the history a model does not checkpoint cleared */
      std::vector<PetscReal> st((size_t)n * sph->bs);
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
      std::copy(state, state + st.size(), st.begin());
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
      SPHMaterialClearTransient_Private(sph, n, body, st.data());
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
      PetscCall(WriteArray(comm, viewer, "state", n, sph->bs, st.data()));
    }
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(WriteArray(comm, viewer, "mass", n, 1, mass));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    PetscCall(WriteArray(comm, viewer, "h", n, 1, h));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    for (PetscInt p = 0; p < n; p++) {
      if (id[p] < 0 || id[p] >= SPH_CHECKPOINT_ID_MAX) bad = id[p];
      buf[p] = (PetscReal)id[p];
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCheck(bad < 0, PETSC_COMM_SELF, PETSC_ERR_SUP, "particle id %" PetscInt64_FMT " is outside [0, 2^53), which a checkpoint stores", bad);
    PetscCall(WriteArray(comm, viewer, "id", n, 1, buf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    for (PetscInt p = 0; p < n; p++) buf[p] = (PetscReal)body[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscCall(WriteArray(comm, viewer, "body", n, 1, buf.data()));
    if (sph->refine) {
      PetscInt   *level;
      PetscInt64 *mother;
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
      for (PetscInt p = 0; p < n; p++) buf[p] = (PetscReal)level[p];
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
      PetscCall(WriteArray(comm, viewer, "level", n, 1, buf.data()));
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
      for (PetscInt p = 0; p < n; p++) buf[p] = (PetscReal)mother[p];
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
      PetscCall(WriteArray(comm, viewer, "mother", n, 1, buf.data()));
    }
    if (sph->ndrift && sph->drift_kept) { /* the Verlet step's kept drift rates (src/sph/verlet.cpp) */
      PetscReal *fd;
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_DRIFT, NULL, NULL, (void **)&fd));
      PetscCall(WriteArray(comm, viewer, "drift", n, sph->ndrift, fd));
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_DRIFT, NULL, NULL, (void **)&fd));
    }
  }
  PetscCall(PetscViewerHDF5PopGroup(viewer));

  PetscCall(PetscViewerHDF5PushGroup(viewer, "/partition"));
  {
    const PetscReal        cnt = (PetscReal)n;
    std::vector<PetscReal> split;
    PetscCall(WriteArray(comm, viewer, "count", 1, 1, &cnt));
    for (uint64_t s : sph->part.split) {
      split.push_back((PetscReal)(s >> 32));
      split.push_back((PetscReal)(s & 0xffffffffULL));
    }
    PetscCall(WriteArrayOnZero(comm, viewer, "split", split));
  }
  PetscCall(PetscViewerHDF5PopGroup(viewer));

  /* the series are the same on every rank: rank 0's are stored */
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/series"));
  if (!sph->output_times.empty()) PetscCall(WriteArrayOnZero(comm, viewer, "output_times", sph->output_times));
  if (!sph->history.empty()) PetscCall(WriteArrayOnZero(comm, viewer, "history", sph->history));
  if (SPHRigidStateSize_Private(sph)) { /* free walls: their centre, velocities, orientation, mass and inertia */
    std::vector<PetscReal> rs;
    SPHRigidGetState_Private(sph, rs);
    PetscCall(WriteArrayOnZero(comm, viewer, "rigid", rs));
  }
  PetscCall(PetscViewerHDF5PopGroup(viewer));

  PetscCall(PetscViewerDestroy(&viewer));
  PetscCall(SPHFileAppendChecksum_Private(comm, tmp));
  PetscCall(SPHFileCommit_Private(comm, tmp, file));
  PetscCall(PetscInfo(sph, "checkpoint %s at step %" PetscInt_FMT ", t = %g\n", file, sph->step, (double)sph->time));
  PetscCall(PetscLogEventEnd(SPH_Checkpoint, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* rank 0: 0 if file is a readable HDF5 file, 1 missing or unreadable, 2 not HDF5 */
static int CheckFile(const char file[])
{
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  FILE                      *fp     = fopen(file, "rb");
  int                        status = 2;

  if (!fp) return 1;
  /* the superblock is at 0 or, after a user block, at 512, 1024, 2048, ... */
  for (long off = 0; off <= (1L << 20); off = off ? 2 * off : 512) {
    unsigned char buf[8];
    if (fseek(fp, off, SEEK_SET) != 0 || fread(buf, 1, 8, fp) != 8) break;
    if (!memcmp(buf, sig, 8)) {
      status = 0;
      break;
    }
  }
  fclose(fp);
  return status;
}

/* A comma-separated attribute string, split. */
static PetscErrorCode ReadList(PetscViewer viewer, const char name[], std::vector<std::string> &out)
{
  char *v = NULL;

  PetscFunctionBegin;
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", name, PETSC_STRING, NULL, &v));
  std::string m(v ? v : "");
  PetscCall(PetscFree(v));
  out.clear();
  for (;;) {
    const size_t comma = m.find(',');
    out.push_back(m.substr(0, comma));
    if (comma == std::string::npos) break;
    m = m.substr(comma + 1);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode ReadCheckpoint(SPH sph, const char file[], int trailer)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt rank, size;
  PetscViewer viewer;
  PetscInt    version, dim, bs, nranks, nbodies, n = 0;
  long        nparticles, next_id, nt, nh;
  PetscReal   hmax;
  std::vector<PetscReal> split;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscViewerHDF5Open(comm, file, FILE_MODE_READ, &viewer));
  {
    PetscBool has;
    PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", "gsph_checkpoint", &has));
    PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: not a GSPH checkpoint (an HDF5 file without the gsph_checkpoint attribute)", file);
  }
  PetscCall(ReadAttr(comm, viewer, file, "gsph_checkpoint", PETSC_INT, &version));
  PetscCheck(version >= 1 && version <= SPH_CHECKPOINT_VERSION, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: checkpoint format %" PetscInt_FMT ", this GSPH reads formats 1 to %d", file, version, SPH_CHECKPOINT_VERSION);
  PetscCheck(version < 4 || trailer, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the checkpoint (format %" PetscInt_FMT ") has lost its checksum trailer: truncated or corrupted", file, version);
  PetscCall(ReadAttr(comm, viewer, file, "dim", PETSC_INT, &dim));
  PetscCheck(dim == sph->dim, comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: the checkpoint is %" PetscInt_FMT "D, but -sph_dim is %" PetscInt_FMT, file, dim, sph->dim);
  PetscCall(ReadAttr(comm, viewer, file, "nbodies", PETSC_INT, &nbodies));
  {
    std::vector<std::string> names;
    std::string              ours, theirs;
    PetscCall(ReadList(viewer, "bodies", names));
    for (PetscInt b = 0; b < sph->nbodies; b++) ours += std::string(b ? "," : "") + sph->bodies[b].name;
    for (size_t b = 0; b < names.size(); b++) theirs += (b ? "," : "") + names[b];
    PetscCheck(nbodies == sph->nbodies && ours == theirs, comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: the checkpoint is of the bodies %s, -sph_bodies names %s: a checkpoint of another case", file, theirs.c_str(), ours.c_str());
  }
  if (version >= 4) {
    std::vector<std::string> dps;
    PetscCall(ReadList(viewer, "dp", dps));
    PetscCheck((PetscInt)dps.size() == sph->nbodies, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the attribute dp lists %d spacings for %" PetscInt_FMT " bodies", file, (int)dps.size(), sph->nbodies);
    for (PetscInt b = 0; b < sph->nbodies; b++) {
      char ours[64];
      PetscCall(PetscSNPrintf(ours, sizeof(ours), "%.17g", (double)sph->bodies[b].dp));
      PetscCheck(dps[b] == ours, comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: body %s has the spacing %g m in the checkpoint, %g m in this case (-%sdp or -sph_dp)", file, sph->bodies[b].name, atof(dps[b].c_str()), (double)sph->bodies[b].dp, sph->bodies[b].prefix);
    }
  }
  PetscCall(ReadAttr(comm, viewer, file, "bs", PETSC_INT, &bs));
  if (version >= 3) {
    char *mat = NULL;
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "materials", PETSC_STRING, NULL, &mat));
    std::string m(mat ? mat : "");
    PetscCall(PetscFree(mat));
    for (PetscInt b = 0; b < sph->nbodies; b++) {
      const size_t      comma = m.find(',');
      const std::string got   = m.substr(0, comma), want = sph->bodies[b].kind == SPH_BODY_WALL ? "wall" : sph->bodies[b].material;
      PetscCheck(got == want, comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: body %s is %s in the checkpoint, %s in this case (-%smaterial)", file, sph->bodies[b].name, got.c_str(), want.c_str(), sph->bodies[b].prefix);
      m = comma == std::string::npos ? "" : m.substr(comma + 1);
    }
    PetscCheck(bs == sph->bs, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: state block size %" PetscInt_FMT " in the checkpoint, %" PetscInt_FMT " in this solver", file, bs, sph->bs);
  } else {
    /* format 1-2: [x v rho | stress strain eps_p displacement] for solids */
    const PetscInt old = 2 * sph->dim + 1 + (sph->has_solid ? 13 + sph->dim : 0);
    PetscCheck(bs == old, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: state block size %" PetscInt_FMT " in the format-%" PetscInt_FMT " checkpoint, %" PetscInt_FMT " expected for this case", file, bs, version, old);
  }
  PetscCall(ReadAttr(comm, viewer, file, "nranks", PETSC_INT, &nranks));
  PetscCall(ReadAttr(comm, viewer, file, "nparticles", PETSC_LONG, &nparticles));
  PetscCheck(nparticles >= 0 && nparticles <= PETSC_MAX_INT, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: %ld particles", file, nparticles);
  PetscCall(ReadAttr(comm, viewer, file, "time", PETSC_REAL, &sph->time));
  PetscCall(ReadAttr(comm, viewer, file, "step", PETSC_INT, &sph->step));
  PetscCall(ReadAttr(comm, viewer, file, "dt", PETSC_REAL, &sph->dt));
  PetscCall(ReadAttr(comm, viewer, file, "amax", PETSC_REAL, &sph->amax));
  PetscCall(ReadAttr(comm, viewer, file, "next_output", PETSC_REAL, &sph->next_output));
  PetscCall(ReadAttr(comm, viewer, file, "output_count", PETSC_INT, &sph->output_count));
  PetscCall(ReadAttr(comm, viewer, file, "mass0", PETSC_REAL, &sph->mass0));
  PetscCall(ReadAttr(comm, viewer, file, "hmax", PETSC_REAL, &hmax));
  PetscCall(ReadAttr(comm, viewer, file, "next_id", PETSC_LONG, &next_id));
  sph->next_id = next_id;
  PetscCall(ReadAttr(comm, viewer, file, "wall_violations", PETSC_INT, &sph->wall_violations));
  PetscCall(ReadAttr(comm, viewer, file, "n_output_times", PETSC_LONG, &nt));
  PetscCall(ReadAttr(comm, viewer, file, "n_history", PETSC_LONG, &nh));
  if (sph->refine) {
    PetscBool has;
    long      splits = 0, merges = 0;
    PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", "refine_checked", &has));
    sph->refine_checked = -1;
    sph->refine_events  = 0;
    if (has) {
      PetscCall(ReadAttr(comm, viewer, file, "refine_checked", PETSC_INT, &sph->refine_checked));
      PetscCall(ReadAttr(comm, viewer, file, "refine_events", PETSC_INT, &sph->refine_events));
      PetscCall(ReadAttr(comm, viewer, file, "refine_splits", PETSC_LONG, &splits));
      PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", "refine_merges", &has));
      if (has) PetscCall(ReadAttr(comm, viewer, file, "refine_merges", PETSC_LONG, &merges));
    }
    sph->refine_splits = splits;
    sph->refine_merges = merges;
  }
  /* the header in range (a checkpoint of format <= 3 has no checksum: a damaged value shows here) */
  {
    const char *bad = NULL;
    if (!(nranks >= 1)) bad = "nranks";
    else if (!(std::isfinite(sph->time) && sph->time >= 0)) bad = "time";
    else if (!(sph->step >= 0)) bad = "step";
    else if (!(std::isfinite(sph->dt) && sph->dt >= 0)) bad = "dt";
    else if (!std::isfinite(sph->amax)) bad = "amax";
    else if (!std::isfinite(sph->next_output)) bad = "next_output";
    else if (!(sph->output_count >= 0 && sph->output_count <= nt)) bad = "output_count";
    else if (!(std::isfinite(sph->mass0) && sph->mass0 >= 0)) bad = "mass0";
    else if (!(std::isfinite(hmax) && hmax > 0)) bad = "hmax";
    else if (!(next_id >= 0 && next_id <= SPH_CHECKPOINT_ID_MAX && next_id >= nparticles)) bad = "next_id";
    else if (!(sph->wall_violations >= 0)) bad = "wall_violations";
    else if (!(nt >= 0 && nt <= 100000000)) bad = "n_output_times";
    else if (!(nh >= 0 && nh <= 100000000 && nh % (version == 1 ? 4 : SPH_HISTORY_RECORD) == 0)) bad = "n_history";
    PetscCheck(!bad, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the checkpoint's attribute %s is out of range: a corrupted checkpoint", file, bad);
  }
  PetscCall(ReadArrayAll(comm, viewer, file, "/series", "output_times", (PetscInt)nt, sph->output_times));
  PetscCall(ReadArrayAll(comm, viewer, file, "/series", "history", (PetscInt)nh, sph->history));
  if (SPHRigidStateSize_Private(sph)) {
    PetscBool              has;
    std::vector<PetscReal> rs;
    PetscCall(PetscViewerHDF5HasDataset(viewer, "/series/rigid", &has));
    PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the case has free walls (-<body>_motion free) but the checkpoint has no state of them", file);
    PetscCall(ReadArrayAll(comm, viewer, file, "/series", "rigid", SPHRigidStateSize_Private(sph), rs));
    for (PetscReal v : rs) PetscCheck(std::isfinite(v), comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: a free wall's state is not finite: a corrupted checkpoint", file);
    SPHRigidSetState_Private(sph, rs);
  }
  {
    /* records of the history: as many values as the file says (format 1: 4, format 2 and early
       format 3: 5), the ones this GSPH records later unknown (NaN) */
    PetscInt  rec = version == 1 ? 4 : 5;
    PetscBool has;
    PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", "history_record", &has));
    if (has) PetscCall(ReadAttr(comm, viewer, file, "history_record", PETSC_INT, &rec));
    PetscCheck(rec >= 4 && rec <= SPH_HISTORY_RECORD && (size_t)nh % rec == 0, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: history of %ld values in records of %" PetscInt_FMT, file, nh, rec);
    if (rec != SPH_HISTORY_RECORD) {
      std::vector<PetscReal> old;
      old.swap(sph->history);
      for (size_t i = 0; i + rec <= old.size(); i += rec) {
        sph->history.insert(sph->history.end(), old.begin() + i, old.begin() + i + rec);
        for (PetscInt k = rec; k < SPH_HISTORY_RECORD; k++) sph->history.push_back(NAN);
      }
    }
  }

  /* this rank's slice: as saved on the same number of ranks, else an even share */
  if (nranks == size) {
    PetscReal cnt;
    PetscInt  sum;
    PetscCall(ReadArray(comm, viewer, file, "/partition", "count", 1, 1, &cnt));
    n = (PetscInt)cnt;
    PetscCall(MPIU_Allreduce(&n, &sum, 1, MPIU_INT, MPI_SUM, comm));
    PetscCheck(n >= 0 && sum == (PetscInt)nparticles, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the per-rank counts add up to %" PetscInt_FMT ", not %ld particles", file, sum, nparticles);
    PetscCall(ReadArrayAll(comm, viewer, file, "/partition", "split", 2 * (nranks + 1), split));
  } else {
    const PetscInt N = (PetscInt)nparticles;
    n                = N / size + (rank < N % size ? 1 : 0);
  }

  PetscCall(DMSwarmSetLocalSizes(sph->sw, n, 16));
  if (nparticles > 0) {
    std::vector<PetscReal> buf((size_t)n * bs), sbuf((size_t)n * bs);
    PetscReal  *state, *mass, *h;
    PetscInt64 *id;
    PetscInt   *body, badbody = -1, gbad;

    PetscCall(ReadArray(comm, viewer, file, "/particles", "state", n, bs, sbuf.data()));
    PetscCall(ReadArray(comm, viewer, file, "/particles", "mass", n, 1, buf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    for (PetscInt p = 0; p < n; p++) mass[p] = buf[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MASS, NULL, NULL, (void **)&mass));
    std::vector<PetscReal> hbuf(n);
    PetscCall(ReadArray(comm, viewer, file, "/particles", "h", n, 1, hbuf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    for (PetscInt p = 0; p < n; p++) h[p] = hbuf[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    PetscCall(ReadArray(comm, viewer, file, "/particles", "id", n, 1, buf.data()));
    PetscInt64 badid = -1, gbadid;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    for (PetscInt p = 0; p < n; p++) {
      /* an id is an integer below next_id (compared as reals first: a damaged value may not fit) */
      if (!(buf[p] >= 0 && buf[p] < (PetscReal)next_id && buf[p] == PetscFloorReal(buf[p]))) badid = p;
      id[p] = badid == p ? -1 : (PetscInt64)buf[p];
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCallMPI(MPI_Allreduce(&badid, &gbadid, 1, MPIU_INT64, MPI_MAX, comm));
    PetscCheck(gbadid < 0, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: a particle id is not an integer in [0, next_id = %ld): a corrupted checkpoint", file, next_id);
    /* refinement levels (a checkpoint without them: every particle of level 0) */
    std::vector<PetscInt> lev(n, 0);
    {
      PetscBool has;
      PetscCall(PetscViewerHDF5HasDataset(viewer, "/particles/level", &has));
      if (has && sph->refine) {
        PetscInt   *level;
        PetscInt64 *mother;
        PetscInt    badl = -1, gbadl;
        PetscCall(ReadArray(comm, viewer, file, "/particles", "level", n, 1, buf.data()));
        PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
        for (PetscInt p = 0; p < n; p++) {
          if (!(buf[p] >= 0 && buf[p] <= 16 && buf[p] == PetscFloorReal(buf[p]))) badl = p;
          level[p] = lev[p] = badl == p ? 0 : (PetscInt)buf[p];
        }
        PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
        PetscCall(MPIU_Allreduce(&badl, &gbadl, 1, MPIU_INT, MPI_MAX, comm));
        PetscCheck(gbadl < 0, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: a particle's refinement level is not an integer in [0, 16]: a corrupted checkpoint", file);
        PetscCall(ReadArray(comm, viewer, file, "/particles", "mother", n, 1, buf.data()));
        PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
        for (PetscInt p = 0; p < n; p++) mother[p] = (buf[p] >= -1 && buf[p] < (PetscReal)next_id) ? (PetscInt64)buf[p] : -1;
        PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_MOTHER, NULL, NULL, (void **)&mother));
      } else if (sph->refine) PetscCall(SPHRefineInitFields_Private(sph, 0));
    }
    PetscCall(ReadArray(comm, viewer, file, "/particles", "body", n, 1, buf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscInt badh = -1, gbadh;
    for (PetscInt p = 0; p < n; p++) {
      const bool ok = buf[p] >= 0 && buf[p] < sph->nbodies && buf[p] == PetscFloorReal(buf[p]);
      body[p]       = ok ? (PetscInt)buf[p] : 0;
      if (!ok) badbody = PETSC_MAX_INT;
      /* each particle's h is its body's h_factor dp alpha^level (exact: the same products of the same options) */
      else if (hbuf[p] != SPHRefineLevelH_Private(sph, &sph->bodies[body[p]], lev[p])) badh = body[p];
    }
    PetscCall(MPIU_Allreduce(&badbody, &gbad, 1, MPIU_INT, MPI_MAX, comm));
    PetscCall(MPIU_Allreduce(&badh, &gbadh, 1, MPIU_INT, MPI_MAX, comm));
    PetscReal hc = -1, ghc = -1;
    for (PetscInt p = 0; p < n && gbadh >= 0; p++)
      if (body[p] == gbadh && hbuf[p] != SPHRefineLevelH_Private(sph, &sph->bodies[gbadh], lev[p])) hc = hbuf[p];
    if (gbad >= 0 || gbadh >= 0) PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscCheck(gbad < 0, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: a particle's body index is not one of the %" PetscInt_FMT " bodies: a corrupted checkpoint", file, sph->nbodies);
    if (gbadh >= 0) {
      PetscCall(MPIU_Allreduce(&hc, &ghc, 1, MPIU_REAL, MPIU_MAX, comm));
      const SPHBody *B = &sph->bodies[gbadh];
      SETERRQ(comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: body %s has particles of smoothing length %g m in the checkpoint, this case gives h = h_factor dp = %g m (-%sdp, -%sh_factor%s)", file, B->name, (double)ghc, (double)(B->hfac * B->dp), B->prefix, B->prefix, sph->refine ? ", times -sph_refine_alpha per refinement level" : "; a refined run's checkpoint needs its -<body>_refine options");
    }
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    if (version >= 3 || !sph->has_solid) std::copy(sbuf.begin(), sbuf.end(), state);
    else { /* the format-2 solid state: eps_p after the strain, then the displacement */
      const PetscInt dim = sph->dim, nb = sph->bs;
      for (PetscInt p = 0; p < n; p++) {
        const PetscReal *o = sbuf.data() + (size_t)p * bs;
        PetscReal       *u = state + (size_t)p * nb;
        for (PetscInt k = 0; k < nb; k++) u[k] = 0.0;
        for (PetscInt k = 0; k < SPH_UOFF(dim); k++) u[k] = o[k];
        for (PetscInt d = 0; d < dim; d++) u[SPH_UOFF(dim) + d] = o[2 * dim + 14 + d];
        if (sph->bparams[body[p]].ep >= 0) u[sph->bparams[body[p]].ep] = o[2 * dim + 13];
      }
    }
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  }
  sph->drift_kept = PETSC_FALSE;
  if (sph->ndrift) { /* the Verlet step's kept drift rates, where the run that wrote the checkpoint had them (a checkpoint without them: recomputed at the first step) */
    PetscBool has;
    PetscCall(PetscViewerHDF5HasDataset(viewer, "/particles/drift", &has));
    if (has && nparticles > 0) {
      PetscReal *fd;
      PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_DRIFT, NULL, NULL, (void **)&fd));
      PetscCall(ReadArray(comm, viewer, file, "/particles", "drift", n, sph->ndrift, fd));
      PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_DRIFT, NULL, NULL, (void **)&fd));
      sph->drift_kept = PETSC_TRUE;
    }
  }
  PetscCall(PetscViewerDestroy(&viewer));

  sph->hmax = hmax; /* the grid of the run that wrote the checkpoint, even if its largest h has left */
  if (nranks == size) {
    sph->part.split.resize((size_t)size + 1);
    for (PetscMPIInt r = 0; r <= size; r++) sph->part.split[r] = ((uint64_t)split[2 * r] << 32) | (uint64_t)split[2 * r + 1];
    PetscCall(SPHPartitionSetUp_Private(sph)); /* cell grid from h; keeps the saved splitters */
  } else {
    sph->part.split.clear();
    PetscCall(SPHPartitionSetUp_Private(sph));
    PetscCall(SPHPartitionRebalance_Private(sph, PETSC_TRUE));
    PetscCall(SPHMigrate_Private(sph));
  }
  if (sph->hmax != hmax) PetscCall(PetscInfo(sph, "-sph_restart %s: largest smoothing length %g, the run that wrote the checkpoint had %g: the cell grid differs\n", file, (double)sph->hmax, (double)hmax));
  PetscCall(TSSetStepNumber(sph->ts, sph->step));
  PetscCall(TSSetTime(sph->ts, sph->time));
  sph->prepared = PETSC_FALSE;
  PetscCall(PetscInfo(sph, "restarted from %s (written on %" PetscInt_FMT " ranks): step %" PetscInt_FMT ", t = %g, %ld particles\n", file, nranks, sph->step, (double)sph->time, nparticles));
  PetscFunctionReturn(0);
}

/* ---- reading a checkpoint without a checksum in a child process first ------------------------
   HDF5 1.10 does not survive every damaged file: the fuzzer (tests/fuzz/fuzz_checkpoint.cpp) found
   heap over-reads in its attribute decoding on checkpoints of format 3, which have no trailer to
   refuse them with. So rank 0 reads such a file once in a child process (every attribute of every
   object, every dataset, as the reader will) and the solver reads it only if the child survived;
   a file whose trailer matches was written whole by GSPH and is read directly. */
static herr_t ProbeAttribute(hid_t loc, const char *name, const H5A_info_t *, void *)
{
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return -1;
  hid_t       t = H5Aget_type(a), sp = H5Aget_space(a);
  hssize_t    n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
  size_t      sz = t >= 0 ? H5Tget_size(t) : 0;
  herr_t      err = (n < 0 || sz == 0 || n > (1 << 20)) ? -1 : 0;
  if (!err) {
    std::vector<unsigned char> buf((size_t)n * sz + 64);
    if (H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0) err = 0; /* GSPH's strings are fixed length */
    else err = H5Aread(a, t, buf.data());
  }
  if (sp >= 0) H5Sclose(sp);
  if (t >= 0) H5Tclose(t);
  H5Aclose(a);
  return err < 0 ? -1 : 0;
}

static herr_t ProbeLink(hid_t group, const char *name, const H5L_info_t *, void *)
{
  hid_t o = H5Oopen(group, name, H5P_DEFAULT);
  if (o < 0) return -1;
  herr_t err = H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, ProbeAttribute, NULL) < 0 ? -1 : 0;
  H5Oclose(o);
  hid_t d = err ? -1 : H5Dopen2(group, name, H5P_DEFAULT);
  if (d >= 0) { /* a dataset (a group does not open as one): read it whole as doubles */
    hid_t    sp = H5Dget_space(d);
    hssize_t n  = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    if (n < 0 || n > ((hssize_t)1 << 31)) err = -1;
    else {
      std::vector<double> buf((size_t)n + 1);
      err = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    }
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
  }
  return err < 0 ? -1 : 0;
}

/* 0 the file reads whole in a child process, 2 HDF5 refused it there, 3 the child did not survive,
   -1 no child could be made (the file is then read directly). */
static int ProbeInChild(const char file[])
{
  fflush(stdout);
  fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    /* the child only reads: PETSc's and MPI's signal handlers (which would abort the job) off */
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) signal(sig, SIG_DFL);
    const int null = open("/dev/null", O_WRONLY); /* whatever a failure prints: the parent reports it */
    if (null >= 0) {
      dup2(null, 1);
      dup2(null, 2);
    }
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    const hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
    int         ok = f >= 0 && H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, ProbeAttribute, NULL) >= 0 && H5Lvisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, ProbeLink, NULL) >= 0;
    if (f >= 0) H5Fclose(f);
    _exit(ok ? 0 : 2);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(st) ? (WEXITSTATUS(st) ? 2 : 0) : 3;
}

/* Keeps the first message of an error, for the one line that names the file. */
typedef struct {
  char msg[512];
  int  set;
} FirstError;

static PetscErrorCode KeepFirstError(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  FirstError *e = (FirstError *)ctx;
  (void)comm; (void)line; (void)fun; (void)file;
  if (p == PETSC_ERROR_INITIAL && !e->set) {
    snprintf(e->msg, sizeof(e->msg), "%s", mess && mess[0] ? mess : "unknown error");
    e->set = 1;
  }
  return n;
}

PetscErrorCode SPHCheckpointRead_Private(SPH sph, const char file[])
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt    rank;
  int            status[2] = {0, 0}; /* file status, trailer present */
  PetscErrorCode ierr;
  FirstError     first = {{0}, 0};
  H5E_auto2_t    h5func;
  void          *h5data;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Checkpoint, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    status[0] = SPHFileVerifyChecksum_Private(file, &status[1]);
    if (!status[0]) status[0] = CheckFile(file);
    if (!status[0] && !status[1]) {
      const int probe = ProbeInChild(file);
      if (probe > 0) status[0] = 4;
      if (probe < 0) PetscCall(PetscInfo(sph, "-sph_restart %s: no child process to read the checkpoint first (%s); read directly\n", file, strerror(errno)));
    }
  }
  PetscCallMPI(MPI_Bcast(status, 2, MPI_INT, 0, comm));
  PetscCheck(status[0] != 4, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the checkpoint has no checksum (format 3 or older, or its trailer is damaged) and HDF5 cannot read it: truncated or corrupted", file);
  PetscCheck(status[0] != 1, comm, PETSC_ERR_FILE_OPEN, "-sph_restart %s: cannot open the checkpoint (no such file, or not readable)", file);
  PetscCheck(status[0] != 3, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: the checkpoint does not match its checksum: corrupted or truncated", file);
  PetscCheck(status[0] != 2, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: not a GSPH checkpoint (not an HDF5 file)", file);
  /* HDF5's own diagnostics off (a damaged file of an old format would print a page of them), and
     any error while reading reported as one line naming the file */
  H5Eget_auto2(H5E_DEFAULT, &h5func, &h5data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  PetscCall(PetscPushErrorHandler(KeepFirstError, &first));
  ierr = ReadCheckpoint(sph, file, status[1]);
  PetscCall(PetscPopErrorHandler());
  H5Eset_auto2(H5E_DEFAULT, h5func, h5data);
  if (ierr) {
    if (!strncmp(first.msg, "-sph_restart", 12)) SETERRQ(comm, ierr, "%s", first.msg);
    SETERRQ(comm, PETSC_ERR_FILE_READ, "-sph_restart %s: cannot read the checkpoint (truncated, or not a complete GSPH checkpoint): %s", file, first.msg);
  }
  PetscCall(PetscLogEventEnd(SPH_Checkpoint, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
