# Benchmarks (not tests): timings are machine-specific and never go into expected outputs.
add_executable(gsph_bench_eigen bench_eigen.cpp)
target_include_directories(gsph_bench_eigen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(gsph_bench_eigen PRIVATE Eigen3::Eigen)

# The compile-time units layer against the plain functions (include/gsphunits.h): same results, same time.
add_executable(gsph_bench_units bench_units.cpp)
target_link_libraries(gsph_bench_units PRIVATE gsph)
