/*
   Checkpoint and restart (PETSc HDF5 viewer, one file for all ranks).

   File layout (format version 3):
     /                    attributes: gsph_checkpoint (format version), gsph_version, dim, bs,
                          nranks, nbodies, bodies (names), materials (each body's material, "wall"
                          for walls, comma separated), nhist, nparticles, time, step, dt, amax,
                          next_output, output_count, mass0, hmax, next_id, wall_violations,
                          n_output_times, n_history, history_record (values per history record)
     /particles/state     nparticles x bs, the swarm field "state", ranks' particles in rank order;
                          [x v rho | stress strain displacement | history] (include/gsphmaterial.h),
                          the history variables a model does not checkpoint stored as 0
     /particles/mass, h   nparticles
     /particles/id        nparticles, the INT64 ids as reals (exact: checked < 2^53)
     /particles/body      nparticles, as reals
     /partition/count     nranks: particles per rank
     /partition/split     2 (nranks + 1): the Morton splitters as (high, low) 32-bit halves
     /series/output_times n_output_times (absent when empty)
     /series/history      n_history (absent when empty)

   Older formats are read too: version 2 had the solid state [x v rho | stress strain eps_p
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
#include <cstring>
#include <string>
#include <vector>

#if defined(PETSC_USE_COMPLEX) || !defined(PETSC_USE_REAL_DOUBLE)
  #error "GSPH checkpoints assume real double precision PETSc (PetscScalar == PetscReal == double)"
#endif

#define SPH_CHECKPOINT_VERSION 3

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
  PetscCall(PetscViewerHDF5PopGroup(viewer));

  PetscCall(PetscViewerDestroy(&viewer));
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

PetscErrorCode SPHCheckpointRead_Private(SPH sph, const char file[])
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt rank, size;
  PetscViewer viewer;
  PetscInt    version, dim, bs, nranks, nbodies, n = 0;
  long        nparticles, next_id, nt, nh;
  PetscReal   hmax;
  int         status = 0;
  std::vector<PetscReal> split;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPH_Checkpoint, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (rank == 0) status = CheckFile(file);
  PetscCallMPI(MPI_Bcast(&status, 1, MPI_INT, 0, comm));
  PetscCheck(status != 1, comm, PETSC_ERR_FILE_OPEN, "-sph_restart %s: cannot open the checkpoint (no such file, or not readable)", file);
  PetscCheck(status != 2, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: not a GSPH checkpoint (not an HDF5 file)", file);
  PetscCall(PetscViewerHDF5Open(comm, file, FILE_MODE_READ, &viewer));
  {
    PetscBool has;
    PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", "gsph_checkpoint", &has));
    PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: not a GSPH checkpoint (an HDF5 file without the gsph_checkpoint attribute)", file);
  }
  PetscCall(ReadAttr(comm, viewer, file, "gsph_checkpoint", PETSC_INT, &version));
  PetscCheck(version >= 1 && version <= SPH_CHECKPOINT_VERSION, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: checkpoint format %" PetscInt_FMT ", this GSPH reads formats 1 to %d", file, version, SPH_CHECKPOINT_VERSION);
  PetscCall(ReadAttr(comm, viewer, file, "dim", PETSC_INT, &dim));
  PetscCheck(dim == sph->dim, comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: the checkpoint is %" PetscInt_FMT "D, but -sph_dim is %" PetscInt_FMT, file, dim, sph->dim);
  PetscCall(ReadAttr(comm, viewer, file, "nbodies", PETSC_INT, &nbodies));
  PetscCheck(nbodies == sph->nbodies, comm, PETSC_ERR_ARG_INCOMP, "-sph_restart %s: the checkpoint has %" PetscInt_FMT " bodies, -sph_bodies names %" PetscInt_FMT, file, nbodies, sph->nbodies);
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
  PetscCall(ReadArrayAll(comm, viewer, file, "/series", "output_times", (PetscInt)nt, sph->output_times));
  PetscCall(ReadArrayAll(comm, viewer, file, "/series", "history", (PetscInt)nh, sph->history));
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
    PetscCall(ReadArray(comm, viewer, file, "/particles", "h", n, 1, buf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    for (PetscInt p = 0; p < n; p++) h[p] = buf[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_H, NULL, NULL, (void **)&h));
    PetscCall(ReadArray(comm, viewer, file, "/particles", "id", n, 1, buf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    for (PetscInt p = 0; p < n; p++) id[p] = (PetscInt64)buf[p];
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_ID, NULL, NULL, (void **)&id));
    PetscCall(ReadArray(comm, viewer, file, "/particles", "body", n, 1, buf.data()));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    for (PetscInt p = 0; p < n; p++) {
      body[p] = (PetscInt)buf[p];
      if (body[p] < 0 || body[p] >= sph->nbodies) badbody = body[p] < 0 ? PETSC_MAX_INT : body[p];
    }
    PetscCall(MPIU_Allreduce(&badbody, &gbad, 1, MPIU_INT, MPI_MAX, comm));
    if (gbad >= 0) PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
    PetscCheck(gbad < 0, comm, PETSC_ERR_FILE_UNEXPECTED, "-sph_restart %s: a particle has body index %" PetscInt_FMT ", -sph_bodies names %" PetscInt_FMT " bodies", file, gbad, sph->nbodies);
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
  PetscCall(PetscLogEventEnd(SPH_Checkpoint, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
