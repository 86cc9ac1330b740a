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
foreach(t dambreak2d hydrostatic collapse2d collapse2d_mohrcoulomb soil_collapse2d soil_at_rest shapes soil_collapse_2d3d elastic_beam3d elastic_beam2d oscillating_plate vertical_cut parallel_equivalence restart output bad_input examples ts_types default_case help)
  add_test(NAME regression_${t} COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/regression/gsph_tests.py ${GSPH_TEST_ARGS} ${t})
  set_tests_properties(regression_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 900)
endforeach()

# The installed tree works for applications: CMake package and makefile.inc.
add_test(NAME install_application COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/run_install_test.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tests/install ${PROJECT_BINARY_DIR}/tests/install_work)
set_tests_properties(install_application PROPERTIES TIMEOUT 900)

# tools/gsph-bishop (Bishop's simplified method of slices, circle search) against closed forms and
# published values (tests/tools/test_bishop.py); numpy only, no gsph run.
add_test(NAME tools_bishop COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/tools/test_bishop.py
         --bishop ${PROJECT_SOURCE_DIR}/tools/gsph-bishop --examples ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(tools_bishop PROPERTIES TIMEOUT 300)
