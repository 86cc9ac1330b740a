/*
   VTK XML output of the particles, one output step k = sph->output_count at a time:

     <output_dir>/vtk/particles_<k>_<rank>.vtu   every rank its own particles (UnstructuredGrid,
                                                 one VTK_VERTEX cell per particle, raw appended
                                                 binary, UInt64 block headers, Float64 data)
     <output_dir>/particles_<k>.pvtu             rank 0: the pieces of step k (relative paths)
     <output_dir>/particles.pvd                  rank 0: every step in sph->output_times

   Points always have 3 components (z = 0 in 2D), and so has the velocity, so ParaView shows it as
   a vector. Every file is written under a temporary name and then renamed onto its final name.
*/
#include "io.h"
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

static const char *VTKByteOrder(void)
{
  const uint16_t one = 1;
  return *(const unsigned char *)&one ? "LittleEndian" : "BigEndian";
}

/* A symmetric tensor has 6 components in VTK's own order (xx yy zz xy yz xz, that of
   vtkMath::TensorFromSymmetricTensor and ParaView's tensor filters), which is GSPH's Voigt order:
   the names say so in the file. */
static const char *ComponentNames(int nc)
{
  return nc == 6 ? " ComponentName0=\"XX\" ComponentName1=\"YY\" ComponentName2=\"ZZ\" ComponentName3=\"XY\" ComponentName4=\"YZ\" ComponentName5=\"XZ\"" : "";
}

/* fwrite that remembers the first failure in *err */
static void Put(FILE *fp, const void *data, size_t size, size_t count, int *err)
{
  if (*err || !count) return;
  if (fwrite(data, size, count, fp) != count) *err = errno ? errno : EIO;
}

/* One appended block: UInt64 byte count, then n*nc Float64 values of a solver field, padded from
   bs to nc components with zeros. */
static PetscErrorCode PutFieldBlock(SPH sph, FILE *fp, const char name[], PetscInt n, int nc, std::vector<double> &buf, int *err)
{
  PetscInt         np, bs;
  const PetscReal *v;

  PetscFunctionBegin;
  PetscCall(SPHGetParticleField(sph, name, &np, &bs, &v));
  PetscCheck(np == n && bs <= nc, PETSC_COMM_SELF, PETSC_ERR_PLIB, "field %s: %" PetscInt_FMT " particles of %" PetscInt_FMT " components, expected %" PetscInt_FMT " of at most %d", name, np, bs, n, nc);
  const uint64_t nbytes = (uint64_t)n * nc * sizeof(double);
  Put(fp, &nbytes, sizeof(nbytes), 1, err);
  if (bs == nc) { /* as it is: no copy */
    Put(fp, v, sizeof(double), (size_t)n * nc, err);
    PetscFunctionReturn(0);
  }
  /* padded to nc components, through a buffer of a block of particles (not a copy of the field) */
  const PetscInt block = 8192;
  buf.resize((size_t)block * nc);
  for (PetscInt p0 = 0; p0 < n; p0 += block) {
    const PetscInt p1 = PetscMin(n, p0 + block);
    for (PetscInt p = p0; p < p1; p++)
      for (PetscInt c = 0; c < nc; c++) buf[(size_t)(p - p0) * nc + c] = c < bs ? (double)v[p * bs + c] : 0.0;
    Put(fp, buf.data(), sizeof(double), (size_t)(p1 - p0) * nc, err);
  }
  PetscFunctionReturn(0);
}

/* This rank's .vtu, into the (temporary) file path; I/O failures are returned in *err as an errno. */
static PetscErrorCode WritePiece(SPH sph, const char path[], int *err)
{
  PetscInt         n;
  const PetscReal *dummy;
  FILE            *fp;
  uint64_t         off = 0;
  std::vector<double> buf;

  PetscFunctionBegin;
  *err = 0;
  PetscCall(SPHGetParticleField(sph, "mass", &n, NULL, &dummy));
  fp = fopen(path, "wb");
  if (!fp) {
    *err = errno ? errno : EIO;
    PetscFunctionReturn(0);
  }
  std::vector<char> iobuf(1 << 20);
  setvbuf(fp, iobuf.data(), _IOFBF, iobuf.size());
  fprintf(fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n", VTKByteOrder());
  fprintf(fp, "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"%lld\" NumberOfCells=\"%lld\">\n", (long long)n, (long long)n);
  fprintf(fp, "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n");
  for (PetscInt f = 0; f < SPHOutputNumberOfFields_Private(sph); f++) {
    const char *name = SPHOutputFieldName_Private(sph, f);
    const int   nc   = SPHOutputComponents_Private(sph, name);
    fprintf(fp, "        <DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\"%s format=\"appended\" offset=\"%llu\"/>\n", name, nc, ComponentNames(nc), (unsigned long long)off);
    off += sizeof(uint64_t) + (uint64_t)n * nc * sizeof(double);
  }
  fprintf(fp, "      </PointData>\n      <Points>\n");
  fprintf(fp, "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)off);
  off += sizeof(uint64_t) + (uint64_t)n * 3 * sizeof(double);
  fprintf(fp, "      </Points>\n      <Cells>\n");
  fprintf(fp, "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)off);
  off += sizeof(uint64_t) + (uint64_t)n * sizeof(int64_t);
  fprintf(fp, "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)off);
  off += sizeof(uint64_t) + (uint64_t)n * sizeof(int64_t);
  fprintf(fp, "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)off);
  fprintf(fp, "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _");
  for (PetscInt f = 0; f < SPHOutputNumberOfFields_Private(sph); f++) PetscCall(PutFieldBlock(sph, fp, SPHOutputFieldName_Private(sph, f), n, SPHOutputComponents_Private(sph, SPHOutputFieldName_Private(sph, f)), buf, err));
  PetscCall(PutFieldBlock(sph, fp, "position", n, 3, buf, err));
  {
    std::vector<int64_t> conn(n);
    uint64_t             nbytes = (uint64_t)n * sizeof(int64_t);
    for (PetscInt p = 0; p < n; p++) conn[p] = p;
    Put(fp, &nbytes, sizeof(nbytes), 1, err);
    Put(fp, conn.data(), sizeof(int64_t), conn.size(), err);
    for (PetscInt p = 0; p < n; p++) conn[p] = p + 1;
    Put(fp, &nbytes, sizeof(nbytes), 1, err);
    Put(fp, conn.data(), sizeof(int64_t), conn.size(), err);
    std::vector<uint8_t> types(n, 1); /* VTK_VERTEX */
    nbytes = (uint64_t)n;
    Put(fp, &nbytes, sizeof(nbytes), 1, err);
    Put(fp, types.data(), 1, types.size(), err);
  }
  fprintf(fp, "\n  </AppendedData>\n</VTKFile>\n");
  if (ferror(fp) && !*err) *err = EIO;
  if (fclose(fp) != 0 && !*err) *err = errno ? errno : EIO;
  PetscFunctionReturn(0);
}

static int WritePVTU(SPH sph, const char path[], PetscInt k, PetscMPIInt size)
{
  FILE *fp = fopen(path, "w");
  int   err = 0;

  if (!fp) return errno ? errno : EIO;
  fprintf(fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n", VTKByteOrder());
  fprintf(fp, "  <PUnstructuredGrid GhostLevel=\"0\">\n    <PPointData Scalars=\"density\" Vectors=\"velocity\">\n");
  for (PetscInt f = 0; f < SPHOutputNumberOfFields_Private(sph); f++) {
    const int nc = SPHOutputComponents_Private(sph, SPHOutputFieldName_Private(sph, f));
    fprintf(fp, "      <PDataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\"%s/>\n", SPHOutputFieldName_Private(sph, f), nc, ComponentNames(nc));
  }
  fprintf(fp, "    </PPointData>\n    <PPoints>\n      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n    </PPoints>\n");
  for (PetscMPIInt r = 0; r < size; r++) fprintf(fp, "    <Piece Source=\"vtk/particles_%06lld_%04d.vtu\"/>\n", (long long)k, (int)r);
  fprintf(fp, "  </PUnstructuredGrid>\n</VTKFile>\n");
  if (ferror(fp)) err = EIO;
  if (fclose(fp) != 0 && !err) err = errno ? errno : EIO;
  return err;
}

static int WritePVD(const char path[], const std::vector<PetscReal> &times)
{
  FILE *fp = fopen(path, "w");
  int   err = 0;

  if (!fp) return errno ? errno : EIO;
  fprintf(fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"%s\">\n  <Collection>\n", VTKByteOrder());
  for (size_t i = 0; i < times.size(); i++) fprintf(fp, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"particles_%06lld.pvtu\"/>\n", (double)times[i], (long long)i);
  fprintf(fp, "  </Collection>\n</VTKFile>\n");
  if (ferror(fp)) err = EIO;
  if (fclose(fp) != 0 && !err) err = errno ? errno : EIO;
  return err;
}

PetscErrorCode SPHOutputVTK_Private(SPH sph)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt    rank, size, grank;
  const PetscInt k = sph->output_count;
  char           dir[PETSC_MAX_PATH_LEN + 8], piece[PETSC_MAX_PATH_LEN + 64], tmp[PETSC_MAX_PATH_LEN + 72];
  int            err, gerr;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck((PetscInt)sph->output_times.size() == k + 1, comm, PETSC_ERR_PLIB, "VTK output step %" PetscInt_FMT " with %" PetscInt_FMT " output times: SPHWriteOutput records the time before writing", k, (PetscInt)sph->output_times.size());
  PetscCall(PetscSNPrintf(dir, sizeof(dir), "%s/vtk", sph->output_dir));
  PetscCall(SPHMakeDirectory_Private(comm, dir));

  /* every rank its piece */
  PetscCall(PetscSNPrintf(piece, sizeof(piece), "%s/vtk/particles_%06" PetscInt_FMT "_%04d.vtu", sph->output_dir, k, (int)rank));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", piece));
  PetscCall(WritePiece(sph, tmp, &err));
  PetscCall(SPHReduceErrno_Private(comm, err, &gerr, &grank));
  PetscCheck(gerr == 0, comm, PETSC_ERR_FILE_WRITE, "VTK output: rank %d cannot write %s/vtk/particles_%06" PetscInt_FMT "_%04d.vtu.tmp: %s", (int)grank, sph->output_dir, k, (int)grank, strerror(gerr));
  PetscCall(SPHFileCommit_Private(PETSC_COMM_SELF, tmp, piece));

  /* rank 0: the step's .pvtu, committed after every piece is in place, then the collection */
  PetscCall(PetscSNPrintf(piece, sizeof(piece), "%s/particles_%06" PetscInt_FMT ".pvtu", sph->output_dir, k));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", piece));
  err = rank == 0 ? WritePVTU(sph, tmp, k, size) : 0;
  PetscCall(SPHReduceErrno_Private(comm, err, &gerr, &grank));
  PetscCheck(gerr == 0, comm, PETSC_ERR_FILE_WRITE, "VTK output: cannot write %s: %s", tmp, strerror(gerr));
  PetscCall(SPHFileCommit_Private(comm, tmp, piece));

  PetscCall(PetscSNPrintf(piece, sizeof(piece), "%s/particles.pvd", sph->output_dir));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", piece));
  err = rank == 0 ? WritePVD(tmp, sph->output_times) : 0;
  PetscCall(SPHReduceErrno_Private(comm, err, &gerr, &grank));
  PetscCheck(gerr == 0, comm, PETSC_ERR_FILE_WRITE, "VTK output: cannot write %s: %s", tmp, strerror(gerr));
  PetscCall(SPHFileCommit_Private(comm, tmp, piece));
  PetscFunctionReturn(0);
}
