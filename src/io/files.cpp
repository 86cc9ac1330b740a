/*
   File system helpers for the writers: commit a temporary file onto its final name, and create
   output directories. Both run the system call on one rank and broadcast its errno, so every rank
   of the communicator returns the same error and no rank is left waiting in a later collective.
*/
#include "io.h"
#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <dirent.h>
#include <string>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#include <vector>

const char *const SPHOutputFields_Private[SPH_OUTPUT_NBASE] = {"velocity", "density", "pressure", "mass", "h", "id", "body", "kind", "rank", "stress", "plastic_strain", "displacement"};

static const char *const SPHOutputRefineFields[2] = {"level", "mother"};

PetscInt SPHOutputNumberOfFields_Private(SPH sph) { return SPH_OUTPUT_NBASE + (PetscInt)sph->extra_outputs.size() + (sph->refine ? 2 : 0); }

const char *SPHOutputFieldName_Private(SPH sph, PetscInt f)
{
  const PetscInt ne = (PetscInt)sph->extra_outputs.size();
  if (f < SPH_OUTPUT_NBASE) return SPHOutputFields_Private[f];
  if (f < SPH_OUTPUT_NBASE + ne) return sph->extra_outputs[f - SPH_OUTPUT_NBASE].first.c_str();
  return SPHOutputRefineFields[f - SPH_OUTPUT_NBASE - ne];
}

int SPHOutputComponents_Private(SPH sph, const char name[])
{
  if (!strcmp(name, "stress")) return 6;
  for (const auto &o : sph->extra_outputs)
    if (o.first == name) return (int)o.second;
  return (!strcmp(name, "velocity") || !strcmp(name, "position") || !strcmp(name, "displacement")) ? 3 : 1;
}

/* fsync a file or a directory by path; 0 or an errno. */
static int SyncPath(const char path[], bool dir)
{
  const int fd = open(path, dir ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return errno ? errno : EIO;
  int err = fsync(fd) ? (errno ? errno : EIO) : 0;
  /* some file systems cannot fsync a directory (EINVAL): nothing more can be done there */
  if (dir && err == EINVAL) err = 0;
  if (close(fd) && !err) err = errno ? errno : EIO;
  return err;
}

static std::string DirectoryOf(const char path[])
{
  const char *slash = strrchr(path, '/');
  if (!slash) return ".";
  if (slash == path) return "/";
  return std::string(path, (size_t)(slash - path));
}

/* The file's data reach the disk before the rename (so the new name can only ever point at complete
   data), and the directory after it (so the rename itself survives a power loss, and before the
   next commit: a file that names this one, .pvtu or .pvd, is never durable without it). */
static int CommitOnRank(const char tmp[], const char final[])
{
  const std::string dir = DirectoryOf(final);
  int               err = SyncPath(tmp, false);
  if (!err && rename(tmp, final) != 0) err = errno ? errno : EIO;
  if (!err) err = SyncPath(dir.c_str(), true);
  return err;
}

PetscErrorCode SPHFileCommit_Private(MPI_Comm comm, const char tmp[], const char final[])
{
  PetscMPIInt rank, size;
  int         err = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  /* every rank has closed its handle on the shared file before it is renamed */
  if (size > 1) PetscCallMPI(MPI_Barrier(comm));
  if (rank == 0) err = CommitOnRank(tmp, final);
  if (size > 1) PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(err == 0, comm, PETSC_ERR_FILE_WRITE, "cannot commit the written file %s onto %s (fsync and rename): %s", tmp, final, strerror(err));
  PetscFunctionReturn(0);
}

/* ---- the checkpoint's checksum trailer ----------------------------------------------------- */
/* A 64-bit hash of a byte range, 8 bytes at a time (little-endian words, the tail zero-padded),
   each word multiplied in and rotated, then the SplitMix64 finaliser: a check against accidental
   corruption (a flipped bit, a truncated or overwritten block), not a cryptographic one. */
static uint64_t HashBytes(const unsigned char *p, size_t n, uint64_t h)
{
  const uint64_t k1 = 0x9e3779b97f4a7c15ULL, k2 = 0xc2b2ae3d27d4eb4fULL;
  size_t         i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w = 0;
    for (int b = 7; b >= 0; b--) w = (w << 8) | p[i + b];
    h ^= w * k1;
    h = ((h << 31) | (h >> 33)) * k2;
  }
  if (i < n) {
    uint64_t w = 0;
    for (size_t b = n; b > i; b--) w = (w << 8) | p[b - 1];
    h ^= (w ^ (uint64_t)(n - i)) * k1;
    h = ((h << 31) | (h >> 33)) * k2;
  }
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

static const char kSumMagic[9] = "GSPHSUM1", kEndMagic[9] = "GSPHEND1";

static void PutU64(unsigned char *b, uint64_t v)
{
  for (int k = 0; k < 8; k++) b[k] = (unsigned char)(v >> (8 * k));
}
static uint64_t GetU64(const unsigned char *b)
{
  uint64_t v = 0;
  for (int k = 7; k >= 0; k--) v = (v << 8) | b[k];
  return v;
}

/* Hash of the first len bytes of an open file (streamed). */
static int HashFile(FILE *fp, uint64_t len, uint64_t *hash)
{
  std::vector<unsigned char> buf(1 << 20);
  uint64_t                   h = 0x6a09e667f3bcc908ULL, done = 0;
  /* in blocks of 1 MiB (whole words but the last), the same for the writer and the reader */
  if (fseek(fp, 0, SEEK_SET)) return errno ? errno : EIO;
  while (done < len) {
    const size_t want = (size_t)std::min<uint64_t>(buf.size(), len - done);
    if (fread(buf.data(), 1, want, fp) != want) return EIO;
    h = HashBytes(buf.data(), want, h);
    done += want;
  }
  *hash = h;
  return 0;
}

PetscErrorCode SPHFileAppendChecksum_Private(MPI_Comm comm, const char path[])
{
  PetscMPIInt rank, size;
  int         err = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (size > 1) PetscCallMPI(MPI_Barrier(comm)); /* every rank has closed the file */
  if (rank == 0) {
    FILE *fp = fopen(path, "r+b");
    if (!fp) err = errno ? errno : EIO;
    else {
      uint64_t len = 0, h = 0;
      if (fseek(fp, 0, SEEK_END) == 0) len = (uint64_t)ftell(fp);
      else err = errno ? errno : EIO;
      if (!err) err = HashFile(fp, len, &h);
      if (!err) {
        unsigned char t[32];
        memcpy(t, kSumMagic, 8);
        PutU64(t + 8, len);
        PutU64(t + 16, h);
        memcpy(t + 24, kEndMagic, 8);
        if (fseek(fp, 0, SEEK_END) || fwrite(t, 1, 32, fp) != 32) err = errno ? errno : EIO;
      }
      if (fclose(fp) && !err) err = errno ? errno : EIO;
    }
  }
  if (size > 1) PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(err == 0, comm, PETSC_ERR_FILE_WRITE, "cannot write the checksum of %s: %s", path, strerror(err));
  PetscFunctionReturn(0);
}

int SPHFileVerifyChecksum_Private(const char path[], int *has_trailer)
{
  FILE    *fp = fopen(path, "rb");
  int      status = 0;
  uint64_t size   = 0;

  *has_trailer = 0;
  if (!fp) return 1;
  if (fseek(fp, 0, SEEK_END) == 0) size = (uint64_t)ftell(fp);
  if (size >= 32) {
    unsigned char t[32];
    if (fseek(fp, (long)(size - 32), SEEK_SET) == 0 && fread(t, 1, 32, fp) == 32 && !memcmp(t + 24, kEndMagic, 8) && !memcmp(t, kSumMagic, 8)) {
      uint64_t h = 0;
      *has_trailer = 1;
      if (GetU64(t + 8) != size - 32) status = 3;
      else if (HashFile(fp, size - 32, &h) || h != GetU64(t + 16)) status = 3;
    }
  }
  fclose(fp);
  return status;
}

/* mkdir -p of one path on the calling rank; 0 or an errno. */
static int MakeDirectories(const char dir[])
{
  std::string path(dir);
  struct stat st;

  while (path.size() > 1 && path.back() == '/') path.pop_back();
  if (path.empty()) return 0;
  for (size_t pos = 1; pos <= path.size(); pos++) {
    if (pos < path.size() && path[pos] != '/') continue;
    if (path[pos - 1] == '/') continue; /* "a//b" */
    const std::string prefix = path.substr(0, pos);
    if (mkdir(prefix.c_str(), 0777) == 0) continue;
    const int e = errno;
    if (e != EEXIST) {
      /* EACCES etc. on an existing component ("/" or a read-only parent) is not an error */
      if (stat(prefix.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) continue;
      return e;
    }
    if (stat(prefix.c_str(), &st) != 0) return errno ? errno : EIO;
    if (!S_ISDIR(st.st_mode)) return ENOTDIR;
  }
  return 0;
}

PetscErrorCode SPHMakeDirectory_Private(MPI_Comm comm, const char dir[])
{
  PetscMPIInt rank, size;
  int         err = 0;

  PetscFunctionBegin;
  PetscCheck(dir && dir[0], comm, PETSC_ERR_ARG_WRONG, "empty directory name (-sph_output_dir)");
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) err = MakeDirectories(dir);
  if (size > 1) PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(err == 0, comm, PETSC_ERR_FILE_OPEN, "cannot create the directory %s: %s", dir, strerror(err));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHMakeParentDirectory_Private(MPI_Comm comm, const char file[])
{
  const char *slash = strrchr(file, '/');

  PetscFunctionBegin;
  if (!slash || slash == file) PetscFunctionReturn(0); /* bare name or a file in "/" */
  {
    const std::string dir(file, (size_t)(slash - file));
    PetscCall(SPHMakeDirectory_Private(comm, dir.c_str()));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SPHReduceErrno_Private(MPI_Comm comm, int err, int *gerr, PetscMPIInt *grank)
{
  struct {
    int val;
    int rank;
  } in, out;
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  in.val  = err;
  in.rank = rank;
  PetscCallMPI(MPI_Allreduce(&in, &out, 1, MPI_2INT, MPI_MAXLOC, comm));
  *gerr  = out.val;
  *grank = out.rank;
  PetscFunctionReturn(0);
}

/* rank 0: remove the temporary files an interrupted run left (GSPH's own names only: particles*.tmp
   and checkpoint_*.tmp in the directory, particles_*.tmp in vtk/ and h5/); the number removed. */
static int CleanDirectory(const std::string &dir, bool top)
{
  DIR *d = opendir(dir.c_str());
  int  removed = 0;
  if (!d) return 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    const std::string name = e->d_name;
    const bool        tmp  = name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
    const bool        ours = name.compare(0, 9, "particles") == 0 || (top && name.compare(0, 11, "checkpoint_") == 0);
    if (tmp && ours && unlink((dir + "/" + name).c_str()) == 0) removed++;
  }
  closedir(d);
  return removed;
}

PetscErrorCode SPHOutputCleanStale_Private(SPH sph)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt rank;
  int         removed = 0;

  PetscFunctionBegin;
  if (sph->outdir_cleaned) PetscFunctionReturn(0);
  sph->outdir_cleaned = PETSC_TRUE;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    const std::string dir = sph->output_dir;
    removed = CleanDirectory(dir, true) + CleanDirectory(dir + "/vtk", false) + CleanDirectory(dir + "/h5", false);
  }
  PetscCallMPI(MPI_Bcast(&removed, 1, MPI_INT, 0, comm));
  if (removed) PetscCall(PetscInfo(sph, "removed %d temporary files an interrupted run left in %s\n", removed, sph->output_dir));
  PetscFunctionReturn(0);
}
