# tests added below
add_subdirectory(unit)

# Regression and validation tests of the driver (tests/regression/gsph_tests.py). Python from
# Debian (/usr/bin/python3 with numpy and h5py), not whatever python3 is first on PATH.
find_program(GSPH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GSPH_PYTHON)
  find_program(GSPH_PYTHON NAMES python3 REQUIRED)
endif()
set(GSPH_TEST_ARGS --gsph $<TARGET_FILE:gsph_driver> --post ${PROJECT_SOURCE_DIR}/tools/gsph-post
    --mpiexec ${MPIEXEC_EXECUTABLE} --examples ${PROJECT_SOURCE_DIR}/examples --data ${PROJECT_SOURCE_DIR}/tests/data
    --work ${PROJECT_BINARY_DIR}/tests/work)
foreach(t dambreak2d hydrostatic collapse2d collapse2d_mohrcoulomb soil_collapse2d soil_at_rest shapes soil_collapse_2d3d elastic_beam3d elastic_beam2d oscillating_plate parallel_equivalence restart output bad_input examples ts_types default_case help)
  add_test(NAME regression_${t} COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/regression/gsph_tests.py ${GSPH_TEST_ARGS} ${t})
  set_tests_properties(regression_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 900)
endforeach()

# The installed tree works for applications: CMake package and makefile.inc.
add_test(NAME install_application COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/run_install_test.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tests/install ${PROJECT_BINARY_DIR}/tests/install_work)
set_tests_properties(install_application PROPERTIES TIMEOUT 900)

# The Python module and the Python tools (tests/python, pytest from Debian): each file one test.
if(GSPH_BUILD_PYTHON)
  foreach(t solver mpi schema plots)
    add_test(NAME python_${t} COMMAND ${GSPH_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${PROJECT_BINARY_DIR}/tests/pytest_${t}
             ${PROJECT_SOURCE_DIR}/tests/python/test_${t}.py)
    set_tests_properties(python_${t} PROPERTIES TIMEOUT 900 ENVIRONMENT
      "OMP_NUM_THREADS=1;GSPH_BUILD=${PROJECT_BINARY_DIR};GSPH_DRIVER=$<TARGET_FILE:gsph_driver>;GSPH_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  endforeach()
endif()

# Compile-time units: a dimensionally wrong expression does not compile (tests/units, CMake try_compile).
add_test(NAME units_try_compile COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/tests/units -B ${PROJECT_BINARY_DIR}/tests/units_try_compile
         -DGSPH_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER})
set_tests_properties(units_try_compile PROPERTIES TIMEOUT 600)
