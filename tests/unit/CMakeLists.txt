# GSPH unit tests (GoogleTest). gsph_unit: kernels, EOS, geometry and solver tests on PETSC_COMM_SELF;
# gsph_halo_mpi: halo and neighbour lists across ranks, run at 2 and 4 ranks; gsph_neighbours: the
# neighbour search with mixed smoothing lengths, at 1 and 2 ranks.
# OpenMP is pinned to one thread: the runs share the machine's cores, and busy-waiting OpenMP
# threads on an oversubscribed machine slow MPI runs down by orders of magnitude.
find_package(GTest REQUIRED)

add_executable(gsph_unit main.cpp test_units.cpp test_kernel.cpp test_eos.cpp test_solver.cpp test_solid.cpp test_integrator.cpp test_hourglass.cpp test_mohrcoulomb.cpp test_material.cpp test_geometry.cpp test_options.cpp test_refine_maps.cpp)
target_link_libraries(gsph_unit PRIVATE gsph_objects GTest::gtest) # the objects: the tests reach internal functions

add_executable(gsph_halo_mpi main.cpp test_halo_mpi.cpp)
target_link_libraries(gsph_halo_mpi PRIVATE gsph_objects GTest::gtest)
add_executable(gsph_neighbours main.cpp test_neighbours.cpp)
target_link_libraries(gsph_neighbours PRIVATE gsph_objects GTest::gtest)
foreach(t gsph_unit gsph_halo_mpi gsph_neighbours)
  target_compile_options(${t} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wall -Wextra -Wno-unknown-pragmas>)
endforeach()

set(GSPH_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG})
add_test(NAME gsph_unit COMMAND ${GSPH_MPIEXEC} 1 $<TARGET_FILE:gsph_unit>)
set_tests_properties(gsph_unit PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;${GSPH_SANITIZER_ENV}" TIMEOUT 600)
foreach(np 2 4)
  if(GSPH_SANITIZE AND np GREATER 2)
    continue()
  endif()
  add_test(NAME gsph_halo_mpi_${np} COMMAND ${GSPH_MPIEXEC} ${np} $<TARGET_FILE:gsph_halo_mpi>)
  set_tests_properties(gsph_halo_mpi_${np} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;${GSPH_SANITIZER_ENV}" PROCESSORS ${np} TIMEOUT 600)
endforeach()
foreach(np 1 2)
  add_test(NAME gsph_neighbours_${np} COMMAND ${GSPH_MPIEXEC} ${np} $<TARGET_FILE:gsph_neighbours>)
  set_tests_properties(gsph_neighbours_${np} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;${GSPH_SANITIZER_ENV}" PROCESSORS ${np} TIMEOUT 600)
endforeach()
