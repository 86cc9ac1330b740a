# tests added below
if(GSPH_SANITIZE)
  set(GSPH_SANITIZER_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1" "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endif()
add_subdirectory(unit)
if(GSPH_FUZZ)
  add_subdirectory(fuzz)
endif()

# Regression and validation tests of the driver (tests/regression/gsph_tests.py). Python from
# Debian (/usr/bin/python3 with numpy and h5py), not whatever python3 is first on PATH.
find_program(GSPH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GSPH_PYTHON)
  find_program(GSPH_PYTHON NAMES python3 REQUIRED)
endif()
set(GSPH_TEST_ARGS --gsph $<TARGET_FILE:gsph_driver> --post ${PROJECT_SOURCE_DIR}/tools/gsph-post
    --mpiexec ${MPIEXEC_EXECUTABLE} --examples ${PROJECT_SOURCE_DIR}/examples --data ${PROJECT_SOURCE_DIR}/tests/data)
if(GSPH_SANITIZE)
  # under the sanitizers: a short MPI regression (sanitizer_mpi), no validation runs
  set(GSPH_REGRESSION_TESTS sanitizer_mpi)
else()
  set(GSPH_REGRESSION_TESTS dambreak2d hydrostatic collapse2d collapse2d_mohrcoulomb soil_collapse2d soil_at_rest shapes soil_collapse_2d3d elastic_beam3d elastic_beam2d
      oscillating_plate oscillating_plate3d vertical_cut cohesive_collapse periodic infinite_slope slope_fos slope3d
      refine body_force rigid_motion floating_box footing passive_pressure interface_friction cutting_blade cutting_blade3d parallel_equivalence skin_independence pair_once restart crash_safety output viewers malloc_dump bad_input arguments examples ts_types default_case help)
endif()
# The suite runs with ctest -j (tools/gsph-build): each test works in its own directory, and a test
# that runs 2 ranks or 2 threads at once takes 2 of ctest's slots (PROCESSORS), so that no core is
# oversubscribed by two tests; the longest tests start first (COST, seconds measured on 2 cores).
set(GSPH_TWO_CORE_TESTS shapes soil_collapse_2d3d periodic slope3d elastic_beam3d parallel_equivalence skin_independence pair_once refine restart body_force rigid_motion footing
    cutting_blade cutting_blade3d interface_friction floating_box crash_safety viewers malloc_dump output bad_input sanitizer_mpi examples)
set(GSPH_TEST_COST oscillating_plate3d 217 elastic_beam3d 212 vertical_cut 132 oscillating_plate 114 cutting_blade3d 109
    slope_fos 94 refine 89 slope3d 83 soil_collapse_2d3d 71 bad_input 65 elastic_beam2d 54 examples 47 soil_at_rest 47 floating_box 45)
foreach(t ${GSPH_REGRESSION_TESTS})
  add_test(NAME regression_${t} COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/regression/gsph_tests.py ${GSPH_TEST_ARGS}
           --work ${PROJECT_BINARY_DIR}/tests/work/${t} ${t})
  set(slots 1)
  if(t IN_LIST GSPH_TWO_CORE_TESTS)
    set(slots 2)
  endif()
  # GSPH_TEST_SLOTS: gsph_tests.py refuses a run of several ranks or threads in a one-slot test
  set_tests_properties(regression_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;GSPH_TEST_SLOTS=${slots};${GSPH_SANITIZER_ENV}" TIMEOUT 900 LABELS sanitize
                       PROCESSORS ${slots})
  list(FIND GSPH_TEST_COST ${t} k)
  if(k GREATER -1)
    math(EXPR k "${k} + 1")
    list(GET GSPH_TEST_COST ${k} cost)
    set_tests_properties(regression_${t} PROPERTIES COST ${cost})
  endif()
endforeach()

if(NOT GSPH_SANITIZE)
  # The installed tree works for applications: CMake package and makefile.inc.
  add_test(NAME install_application COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/run_install_test.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tests/install ${PROJECT_BINARY_DIR}/tests/install_work)
  set_tests_properties(install_application PROPERTIES TIMEOUT 900)
endif()

# The Python module and the Python tools (tests/python, pytest from Debian): each file one test.
if(GSPH_BUILD_PYTHON AND NOT GSPH_SANITIZE)
  foreach(t solver mpi schema plots refine rigid)
    add_test(NAME python_${t} COMMAND ${GSPH_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${PROJECT_BINARY_DIR}/tests/pytest_${t}
             ${PROJECT_SOURCE_DIR}/tests/python/test_${t}.py)
    set_tests_properties(python_${t} PROPERTIES TIMEOUT 900 ENVIRONMENT
      "OMP_NUM_THREADS=1;GSPH_BUILD=${PROJECT_BINARY_DIR};GSPH_DRIVER=$<TARGET_FILE:gsph_driver>;GSPH_MPIEXEC=${MPIEXEC_EXECUTABLE}")
    if(t STREQUAL mpi)
      set_tests_properties(python_${t} PROPERTIES PROCESSORS 2)
    endif()
  endforeach()
endif()

# Compile-time units: a dimensionally wrong expression does not compile (tests/units, CMake try_compile).
if(NOT GSPH_SANITIZE)
  add_test(NAME units_try_compile COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/tests/units -B ${PROJECT_BINARY_DIR}/tests/units_try_compile
           -DGSPH_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER})
  set_tests_properties(units_try_compile PROPERTIES TIMEOUT 600)
endif()

# tools/gsph-bishop (Bishop's simplified method of slices, circle search) against closed forms and
# published values (tests/tools/test_bishop.py); numpy only, no gsph run.
add_test(NAME tools_bishop COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/tools/test_bishop.py
         --bishop ${PROJECT_SOURCE_DIR}/tools/gsph-bishop --examples ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(tools_bishop PROPERTIES TIMEOUT 300)

# bench/partition_quality.py (Morton and RCB partitions of virtual ranks) against hand counts on a
# cube and a slab, and bad input naming the option (tests/tools/test_partition_quality.py); numpy only.
add_test(NAME tools_partition_quality COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/tools/test_partition_quality.py
         --tool ${PROJECT_SOURCE_DIR}/bench/partition_quality.py)
set_tests_properties(tools_partition_quality PROPERTIES TIMEOUT 300)

# tools/gsph-refine-maps and the executable gsph-refine-maps it runs (tests/tools/test_refine_maps.py):
# coarse maps of both kernels (CSV shape, the stability flags against the seed's conditions, the
# PNGs, minima.csv), a 3D map, and bad input naming the option and the value.
add_test(NAME tools_refine_maps COMMAND ${GSPH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/tools/test_refine_maps.py
         --tool ${PROJECT_SOURCE_DIR}/tools/gsph-refine-maps --exe $<TARGET_FILE:gsph_refine_maps>)
set_tests_properties(tools_refine_maps PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=1;${GSPH_SANITIZER_ENV}")
