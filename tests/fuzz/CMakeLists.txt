# Fuzz targets of GSPH's file readers (libFuzzer: clang with -fsanitize=fuzzer, and the sanitizers of
# the GSPH_SANITIZE build). Each runs as a test for a fixed time, GSPH_FUZZ_SECONDS, from the
# committed corpus and seeds (tests/fuzz/corpus/<target>, tests/fuzz/seeds/<target>); the corpus
# grows in the build tree, never in the source tree. A crash, a hang, a leak of the input's size
# limit or a sanitizer report fails the test (libFuzzer exits non-zero and prints the input).
set(GSPH_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz test runs")
set(GSPH_FUZZ_MAX_LEN_checkpoint 131072)  # the seeds are whole checkpoints of 65-112 kB
set(GSPH_FUZZ_MAX_LEN_case 16384)
set(GSPH_FUZZ_MAX_LEN_stl 16384)
set(GSPH_FUZZ_MAX_LEN_heightmap 8192)
foreach(t checkpoint case stl heightmap)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE gsph)
  target_compile_definitions(fuzz_${t} PRIVATE GSPH_FUZZ_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${t}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
           ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${t} ${CMAKE_CURRENT_BINARY_DIR}/work_${t} ${GSPH_FUZZ_SECONDS} ${GSPH_FUZZ_MAX_LEN_${t}})
  set_tests_properties(fuzz_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 600 LABELS "fuzz;sanitize")
endforeach()
