/*
   Internal helpers shared by the writers in src/io (output, checkpoint). Only GSPH's own sources
   include this.

   Every file GSPH writes is first written under a temporary name and then renamed onto its final
   name (SPHFileCommit_Private), so a reader never sees a half-written output or checkpoint file,
   and an interrupted run leaves the previous version of a shared file (.pvd, .xmf) intact.
*/
#ifndef GSPH_IO_H
#define GSPH_IO_H

#include "../sph/sphimpl.h"

/* Rename the fully written file tmp onto final, with fsync of the file's data before the rename
   and of the directory after it. With a communicator of more than one rank this is
   collective: a barrier (every rank has finished writing and closed the file), then rank 0 syncs
   and renames, and every rank returns the same error. */
PETSC_INTERN PetscErrorCode SPHFileCommit_Private(MPI_Comm, const char[], const char[]);

/* Append the checksum trailer (32 bytes after the HDF5 data: "GSPHSUM1", the length and a 64-bit
   hash of everything before it, "GSPHEND1") to a fully written checkpoint; collective (a barrier,
   then rank 0). HDF5 readers ignore bytes past the file's end of address. */
PETSC_INTERN PetscErrorCode SPHFileAppendChecksum_Private(MPI_Comm, const char[]);
/* On the calling rank: 0 if the file's trailer matches its contents, or it has none
   (*has_trailer 0: a checkpoint of format <= 3, or one cut short); 1 the file cannot be opened; 3
   the trailer does not match (corrupted or truncated). */
PETSC_INTERN int SPHFileVerifyChecksum_Private(const char[], int *);

/* Remove the temporary files (*.tmp of GSPH's names) an interrupted run left in the output
   directory; once per solver, before its first write there. Collective. */
PETSC_INTERN PetscErrorCode SPHOutputCleanStale_Private(SPH);

/* mkdir -p on rank 0 of the communicator, then a barrier; collective, the same error on every rank. */
PETSC_INTERN PetscErrorCode SPHMakeDirectory_Private(MPI_Comm, const char[]);

/* Create the directory that holds file (everything before the last '/'); nothing for a bare name. */
PETSC_INTERN PetscErrorCode SPHMakeParentDirectory_Private(MPI_Comm, const char[]);

/* Combine a rank-local I/O result (0 or an errno) over the communicator: *gerr is the largest errno
   and *grank the rank that had it (collective; lets every rank raise the same error). */
PETSC_INTERN PetscErrorCode SPHReduceErrno_Private(MPI_Comm, int, int *, PetscMPIInt *);

/* The particle fields of every output file (VTK and HDF5/XDMF alike): the 12 of every case, then the
   history outputs the case's material models declare (sph->extra_outputs), then with dynamic
   refinement the particle's level and its mother's id (-1: none); and the components each
   is written with: vectors padded to 3, the stress as the 6 of a symmetric tensor (xx yy zz xy yz
   xz, VTK's order), a model's output with its own size, the rest scalars. */
#define SPH_OUTPUT_NBASE 12
PETSC_INTERN const char *const SPHOutputFields_Private[SPH_OUTPUT_NBASE];
PETSC_INTERN PetscInt          SPHOutputNumberOfFields_Private(SPH);
PETSC_INTERN const char       *SPHOutputFieldName_Private(SPH, PetscInt);
PETSC_INTERN int               SPHOutputComponents_Private(SPH, const char[]);

#endif
