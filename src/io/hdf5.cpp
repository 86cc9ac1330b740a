/*
   HDF5 + XDMF output of the particles, one output step k = sph->output_count at a time:

     <output_dir>/h5/particles_<k>.h5   (PETSc HDF5 viewer, all ranks, rank order)
        /                    attributes time, step, output_index, npoints, dim
        /particles/position  N x 3 Float64 (z = 0 in 2D)
        /particles/ids       N x 1 PetscInt 0..N-1: the Polyvertex connectivity XDMF needs
        /particle_fields/    velocity (N x 3), density, pressure, mass, h, id, body, rank (N), stress
                             (N x 6: xx yy zz xy yz xz, GSPH's Voigt order) and stress_tensor (N x 9:
                             the same tensor row by row, xx xy xz yx yy yz zx zy zz), the models'
                             own fields (doc/output.md)
     <output_dir>/particles.xmf         rank 0: temporal collection of every step in
                                        sph->output_times, Polyvertex grids over the .h5 files

   Plain MPI Vecs are viewed (not swarm field Vecs, whose viewer forces timestepping, see the PETSc
   notes Q6), so N may change from step to step. Files are written under a temporary name and
   renamed onto their final names.
*/
#include "io.h"
#include <petscviewerhdf5.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

/* View one solver field as a plain MPI Vec named name in the current group, padded to nc components. */
static PetscErrorCode ViewField(SPH sph, PetscViewer viewer, const char field[], const char name[], PetscInt n, std::vector<PetscScalar> &buf)
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)sph);
  const int        nc   = SPHOutputComponents_Private(sph, field);
  PetscInt         np, bs;
  const PetscReal *v;
  Vec              x;

  PetscFunctionBegin;
  PetscCall(SPHGetParticleField(sph, field, &np, &bs, &v));
  PetscCheck(np == n && bs <= nc, PETSC_COMM_SELF, PETSC_ERR_PLIB, "field %s: %" PetscInt_FMT " particles of %" PetscInt_FMT " components, expected %" PetscInt_FMT " of at most %d", field, np, bs, n, nc);
  if (bs < nc) { /* padded to nc components */
    buf.assign((size_t)n * nc, 0.0);
    for (PetscInt p = 0; p < n; p++)
      for (PetscInt c = 0; c < bs; c++) buf[(size_t)p * nc + c] = v[p * bs + c];
  }
  /* as it is where it has nc components: VecView only reads the array, so no copy */
  PetscCall(VecCreateMPIWithArray(comm, nc, n * nc, PETSC_DECIDE, bs < nc ? buf.data() : const_cast<PetscScalar *>(v), &x));
  PetscCall(PetscObjectSetName((PetscObject)x, name));
  PetscCall(VecView(x, viewer));
  PetscCall(VecDestroy(&x));
  if (nc == 6) {
    /* a symmetric tensor also as its full 3 x 3 matrix, row by row, for XDMF's Tensor type: the XDMF
       readers expand XDMF's own Tensor6 as (xx, xy, xz, yy, yz, zz), not GSPH's Voigt order */
    static const int full[9] = {0, 3, 5, 3, 1, 4, 5, 4, 2}; /* xx xy xz / yx yy yz / zx zy zz from xx yy zz xy yz xz */
    char tname[160];
    buf.resize((size_t)n * 9); /* from the field itself: buf holds no copy of it */
    for (PetscInt p = 0; p < n; p++)
      for (int c = 0; c < 9; c++) buf[(size_t)p * 9 + c] = full[c] < bs ? v[(size_t)p * bs + full[c]] : 0.0;
    PetscCall(PetscSNPrintf(tname, sizeof(tname), "%s_tensor", name));
    PetscCall(VecCreateMPIWithArray(comm, 9, n * 9, PETSC_DECIDE, buf.data(), &x));
    PetscCall(PetscObjectSetName((PetscObject)x, tname));
    PetscCall(VecView(x, viewer));
    PetscCall(VecDestroy(&x));
  }
  PetscFunctionReturn(0);
}

/* Number of particles of every output step, composed with the solver, so the .xmf can be rewritten
   each step without opening the earlier files (after a restart, unknown counts are read back from
   the files' npoints attribute once). -1: unknown, -2: no file. */
typedef struct {
  std::vector<long long> count;
} H5Counts;

static PetscErrorCode H5CountsDestroy(void *ctx)
{
  PetscFunctionBegin;
  delete (H5Counts *)ctx;
  PetscFunctionReturn(0);
}

static PetscErrorCode H5CountsGet(SPH sph, H5Counts **counts)
{
  PetscContainer c;

  PetscFunctionBegin;
  PetscCall(PetscObjectQuery((PetscObject)sph, "GSPH_HDF5_output_counts", (PetscObject *)&c));
  if (!c) {
    H5Counts *h = new H5Counts;
    PetscCall(PetscContainerCreate(PETSC_COMM_SELF, &c));
    PetscCall(PetscContainerSetPointer(c, h));
    PetscCall(PetscContainerSetUserDestroy(c, H5CountsDestroy));
    PetscCall(PetscObjectCompose((PetscObject)sph, "GSPH_HDF5_output_counts", (PetscObject)c));
    PetscCall(PetscContainerDestroy(&c)); /* the solver holds the reference */
    *counts = h;
  } else PetscCall(PetscContainerGetPointer(c, (void **)counts));
  PetscFunctionReturn(0);
}

/* rank 0: the particle count of an earlier step's file, -2 when there is none */
static PetscErrorCode ReadCount(const char path[], long long *count)
{
  PetscBool   exists, has;
  PetscViewer v;
  long        N;

  PetscFunctionBegin;
  *count = -2;
  PetscCall(PetscTestFile(path, 'r', &exists));
  if (!exists) PetscFunctionReturn(0);
  PetscCall(PetscViewerHDF5Open(PETSC_COMM_SELF, path, FILE_MODE_READ, &v));
  PetscCall(PetscViewerHDF5HasAttribute(v, "/", "npoints", &has));
  if (has) {
    PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "npoints", PETSC_LONG, NULL, &N));
    *count = N;
  }
  PetscCall(PetscViewerDestroy(&v));
  PetscFunctionReturn(0);
}

static void XMFDataItem(FILE *fp, const char *indent, long long N, int nc, const char *type, int prec, long long k, const char *dataset)
{
  if (nc > 1) fprintf(fp, "%s<DataItem Dimensions=\"%lld %d\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">h5/particles_%06lld.h5:%s</DataItem>\n", indent, N, nc, type, prec, k, dataset);
  else fprintf(fp, "%s<DataItem Dimensions=\"%lld\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">h5/particles_%06lld.h5:%s</DataItem>\n", indent, N, type, prec, k, dataset);
}

static int WriteXMF(SPH sph, const char path[], const std::vector<PetscReal> &times, const std::vector<long long> &count)
{
  FILE *fp = fopen(path, "w");
  int   err = 0;

  if (!fp) return errno ? errno : EIO;
  fprintf(fp, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n");
  fprintf(fp, "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (size_t i = 0; i < times.size(); i++) {
    const long long N = i < count.size() ? count[i] : -2, k = (long long)i;
    if (N <= 0) continue; /* no file for this step, or no particles (XDMF has no empty Polyvertex) */
    fprintf(fp, "      <Grid Name=\"particles_%06lld\" GridType=\"Uniform\">\n        <Time Value=\"%.17g\"/>\n", k, (double)times[i]);
    fprintf(fp, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%lld\" NodesPerElement=\"1\">\n", N);
    fprintf(fp, "          <DataItem Dimensions=\"%lld 1\" NumberType=\"Int\" Precision=\"%d\" Format=\"HDF\">h5/particles_%06lld.h5:/particles/ids</DataItem>\n", N, (int)sizeof(PetscInt), k);
    fprintf(fp, "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n");
    XMFDataItem(fp, "          ", N, 3, "Float", (int)sizeof(PetscScalar), k, "/particles/position");
    fprintf(fp, "        </Geometry>\n");
    for (PetscInt f = 0; f < SPHOutputNumberOfFields_Private(sph); f++) {
      const char *fname = SPHOutputFieldName_Private(sph, f);
      char dataset[128];
      const int nc = SPHOutputComponents_Private(sph, fname);
      /* a symmetric tensor (6 components in the .h5) is given as its full 3 x 3 Tensor, which both of
         ParaView's XDMF readers read as written; XDMF's Tensor6 has another component order */
      snprintf(dataset, sizeof(dataset), "/particle_fields/%s%s", fname, nc == 6 ? "_tensor" : "");
      fprintf(fp, "        <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n", fname, nc == 3 ? "Vector" : (nc == 6 ? "Tensor" : (nc == 1 ? "Scalar" : "Matrix")));
      XMFDataItem(fp, "          ", N, nc == 6 ? 9 : nc, "Float", (int)sizeof(PetscScalar), k, dataset);
      fprintf(fp, "        </Attribute>\n");
    }
    fprintf(fp, "      </Grid>\n");
  }
  fprintf(fp, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  if (ferror(fp)) err = EIO;
  if (fclose(fp) != 0 && !err) err = errno ? errno : EIO;
  return err;
}

PetscErrorCode SPHOutputHDF5_Private(SPH sph)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  PetscMPIInt    rank, grank;
  const PetscInt k = sph->output_count;
  char           dir[PETSC_MAX_PATH_LEN + 8], file[PETSC_MAX_PATH_LEN + 64], tmp[PETSC_MAX_PATH_LEN + 72];
  PetscInt       n;
  PetscInt64     n64, rstart = 0, N = 0;
  const PetscReal *dummy;
  PetscViewer    viewer;
  std::vector<PetscScalar> buf;
  H5Counts      *counts;
  int            err, gerr;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCheck((PetscInt)sph->output_times.size() == k + 1, comm, PETSC_ERR_PLIB, "HDF5 output step %" PetscInt_FMT " with %" PetscInt_FMT " output times: SPHWriteOutput records the time before writing", k, (PetscInt)sph->output_times.size());
  PetscCall(PetscSNPrintf(dir, sizeof(dir), "%s/h5", sph->output_dir));
  PetscCall(SPHMakeDirectory_Private(comm, dir));
  PetscCall(SPHGetParticleField(sph, "mass", &n, NULL, &dummy));
  n64 = n;
  PetscCallMPI(MPI_Exscan(&n64, &rstart, 1, MPIU_INT64, MPI_SUM, comm));
  if (rank == 0) rstart = 0;
  PetscCallMPI(MPI_Allreduce(&n64, &N, 1, MPIU_INT64, MPI_SUM, comm));

  PetscCall(PetscSNPrintf(file, sizeof(file), "%s/h5/particles_%06" PetscInt_FMT ".h5", sph->output_dir, k));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
  PetscCall(PetscViewerHDF5Open(comm, tmp, FILE_MODE_WRITE, &viewer));
  {
    const long npoints = (long)N;
    const PetscInt kk  = k;
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "time", PETSC_REAL, &sph->time));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "step", PETSC_INT, &sph->step));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "output_index", PETSC_INT, &kk));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "npoints", PETSC_LONG, &npoints));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "dim", PETSC_INT, &sph->dim));
  }
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/particles"));
  PetscCall(ViewField(sph, viewer, "position", "position", n, buf));
  {
    IS is;
    PetscCall(ISCreateStride(comm, n, (PetscInt)rstart, 1, &is));
    PetscCall(ISToGeneral(is)); /* a stride IS writes nothing to HDF5 */
    PetscCall(PetscObjectSetName((PetscObject)is, "ids"));
    PetscCall(ISView(is, viewer));
    PetscCall(ISDestroy(&is));
  }
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/particle_fields"));
  for (PetscInt f = 0; f < SPHOutputNumberOfFields_Private(sph); f++) PetscCall(ViewField(sph, viewer, SPHOutputFieldName_Private(sph, f), SPHOutputFieldName_Private(sph, f), n, buf));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(PetscViewerDestroy(&viewer));
  PetscCall(SPHFileCommit_Private(comm, tmp, file));

  /* rank 0: the temporal collection over every step so far */
  PetscCall(H5CountsGet(sph, &counts));
  if (counts->count.size() < sph->output_times.size()) counts->count.resize(sph->output_times.size(), -1);
  counts->count[k] = (long long)N;
  err = 0;
  if (rank == 0) {
    for (size_t i = 0; i < sph->output_times.size(); i++) {
      PetscErrorCode ierr;
      if (counts->count[i] != -1) continue;
      PetscCall(PetscSNPrintf(file, sizeof(file), "%s/h5/particles_%06lld.h5", sph->output_dir, (long long)i));
      PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
      ierr = ReadCount(file, &counts->count[i]);
      PetscCall(PetscPopErrorHandler());
      if (ierr) {
        PetscCall(PetscInfo(sph, "cannot read the particle count of %s (error %d); step left out of particles.xmf\n", file, (int)ierr));
        counts->count[i] = -2;
      }
    }
    PetscCall(PetscSNPrintf(file, sizeof(file), "%s/particles.xmf", sph->output_dir));
    PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
    err = WriteXMF(sph, tmp, sph->output_times, counts->count);
  }
  PetscCall(SPHReduceErrno_Private(comm, err, &gerr, &grank));
  PetscCheck(gerr == 0, comm, PETSC_ERR_FILE_WRITE, "HDF5 output: cannot write %s/particles.xmf.tmp: %s", sph->output_dir, strerror(gerr));
  PetscCall(PetscSNPrintf(file, sizeof(file), "%s/particles.xmf", sph->output_dir));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
  PetscCall(SPHFileCommit_Private(comm, tmp, file));
  PetscFunctionReturn(0);
}
