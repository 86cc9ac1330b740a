/*
   What the executables set before PetscInitialize, in their own environment, where the user's
   environment does not set it already (Open MPI reads its MCA parameters from there in MPI_Init;
   other MPIs ignore these variables).

   - OMPI_MCA_sharedfp=^sm. Open MPI 4.1's MPI-IO (OMPIO) opens every file with its shared-memory
     shared-file-pointer component, which guards the pointer with a named POSIX semaphore called
     after the file's name alone (/dev/shm/sem.OMPIO_<basename>) and takes it in MPI_File_open. A
     run killed inside that moment (a batch system's SIGKILL, a crash, Ctrl-C twice) leaves the
     semaphore taken, and every later run on the machine that opens a file of that name, in any
     directory (particles_000012.h5.tmp of the next run, say), waits for it forever in
     PetscViewerHDF5Open: measured here, and it is what stopped three CI tests after
     regression_crash_safety's kills. HDF5 never uses a shared file pointer, so GSPH's runs open
     their files without that component (regression_crash_safety plants such a semaphore).
   - OMPI_MCA_ess_singleton_isolated=1, only for a run started without mpiexec (an MPI singleton):
     Open MPI otherwise forks a daemon (orted) in MPI_Init, in a session of its own, which holds
     the run's standard output and error until it exits; 0.19 s of every start (0.57 s against
     0.38 s for a 2-step dam break with output) for MPI_Comm_spawn and its kin, which GSPH never
     calls. Under a launcher (mpiexec sets OMPI_COMM_WORLD_SIZE, PMIx launchers PMIX_RANK, MPICH's
     PMI_RANK) it is left alone.

   The Python package sets the same before it loads MPI (python/gsph/__init__.py); an application
   that embeds GSPH through the C API initialises MPI itself and should set the first (README).
*/
#pragma once
#include <cstdlib>

static inline void GSPHMPIDefaults(void)
{
  setenv("OMPI_MCA_sharedfp", "^sm", 0);
  if (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK")) return;
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
}
