/*
   GoogleTest main for the GSPH unit tests: PETSc (and MPI) are initialised once for the whole run
   from argv, so tests may create SPH objects. Each test that builds a solver fills a fresh options
   database of its own (pushed as the default for the test's life), so tests never see each other's
   options.

   Under MPI every rank runs every test; only rank 0 prints, and the exit status is the worst over
   all ranks, so a failure on any rank fails the run.
*/
#include <gtest/gtest.h>
#include <petscsys.h>
#include "../../src/driver/launch.h"

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  GSPHMPIDefaults(); /* as the executables: no MPI-IO semaphore a killed run can leave taken */
  if (PetscInitialize(&argc, &argv, NULL, NULL)) return 1;
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank) {
    ::testing::TestEventListeners &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int rc = RUN_ALL_TESTS(), grc = rc;
  MPI_Allreduce(&rc, &grc, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  if (PetscFinalize()) return 1;
  return grc;
}
