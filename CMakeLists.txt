cmake_minimum_required(VERSION 3.18)
project(GSPH VERSION 0.1.0 LANGUAGES C CXX)

# GSPH: SPH for soil and other geomaterials on PETSc. Targets only: no global include or link settings.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(GSPH_BUILD_TESTS "Build the test suite" ON)
# The build machine's instruction set (AVX2, AVX-512): 5-7% off the pair loops on this
# project's machine (doc/performance.md). Off for a binary that must run on other CPUs (a package).
# Results differ from a generic build's at round-off only where Eigen's vectorised small-matrix sums
# take another order (solids); floating-point contraction into FMA is off in every build (below).
option(GSPH_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
# A sanitizer build (tools/gsph-build test makes one with clang in build-asan): AddressSanitizer and
# UndefinedBehaviorSanitizer on every target, every undefined-behaviour report fatal; its test suite
# is the unit tests, a short MPI regression and, with GSPH_FUZZ (clang's libFuzzer), the fuzz targets.
option(GSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GSPH_FUZZ "Build the libFuzzer targets of the file readers (clang; with GSPH_SANITIZE)" OFF)
if(GSPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GSPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GSPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link) # coverage of the library's code guides the fuzzers
endif()

include(GNUInstallDirs)
# installed programs find the installed libgsph relative to themselves (any prefix, moved or not)
file(RELATIVE_PATH GSPH_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${GSPH_BIN_TO_LIB}")
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)   # petscviewerhdf5.h includes <hdf5.h>; PETSc.pc lacks its -I

file(GLOB GSPH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*/*.cpp)
list(FILTER GSPH_SOURCES EXCLUDE REGEX ".*/src/driver/.*")
# The sources compile once, into an object library: libgsph is a shared library of those objects
# (what the driver, applications and the Python module link), and the unit tests link the objects
# themselves, since they reach internal functions (PETSC_INTERN) that the shared library hides.
# -fno-semantic-interposition: calls inside the library stay direct and inlinable, as in a static one.
add_library(gsph_objects OBJECT ${GSPH_SOURCES})
set_target_properties(gsph_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(gsph_objects PUBLIC ${PROJECT_SOURCE_DIR}/include ${HDF5_INCLUDE_DIRS})
target_link_libraries(gsph_objects PUBLIC PkgConfig::PETSC MPI::MPI_CXX OpenMP::OpenMP_CXX Eigen3::Eigen ${HDF5_C_LIBRARIES})
target_compile_options(gsph_objects PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wall -Wno-unknown-pragmas -fno-semantic-interposition>)
add_library(gsph SHARED $<TARGET_OBJECTS:gsph_objects>)
add_library(GSPH::gsph ALIAS gsph)
target_include_directories(gsph
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gsph>
         ${HDF5_INCLUDE_DIRS})
target_link_libraries(gsph PUBLIC PkgConfig::PETSC MPI::MPI_CXX OpenMP::OpenMP_CXX Eigen3::Eigen ${HDF5_C_LIBRARIES}) # HDF5: the checkpoint reader silences its diagnostics

# CGAL >= 5.5 (header-only; Debian libcgal-dev) for the closed-mesh shapes of gsph::geom. Its headers
# go on src/geometry/mesh.cpp alone: no other file compiles them, and neither the installed CMake
# package nor makefile.inc needs CGAL. Only CGAL's number-type libraries, GMP and MPFR, are linked.
# -frounding-math: GCC must not assume the default rounding mode where CGAL's interval filters
# change it (what CGAL's own CMake adds).
find_path(GSPH_CGAL_INCLUDE_DIR CGAL/version.h REQUIRED)
file(STRINGS ${GSPH_CGAL_INCLUDE_DIR}/CGAL/version.h GSPH_CGAL_VERSION REGEX "^#define CGAL_VERSION ")
string(REGEX REPLACE "^#define CGAL_VERSION +([0-9.]+).*" "\\1" GSPH_CGAL_VERSION "${GSPH_CGAL_VERSION}")
if(GSPH_CGAL_VERSION VERSION_LESS 5.5)
  message(FATAL_ERROR "GSPH needs CGAL 5.5 or later; ${GSPH_CGAL_INCLUDE_DIR}/CGAL has ${GSPH_CGAL_VERSION}")
endif()
find_path(GSPH_BOOST_INCLUDE_DIR boost/version.hpp REQUIRED)
find_library(GSPH_GMP_LIBRARY gmp REQUIRED)
find_library(GSPH_MPFR_LIBRARY mpfr REQUIRED)
set(GSPH_CGAL_INCLUDE_DIRS ${GSPH_CGAL_INCLUDE_DIR} ${GSPH_BOOST_INCLUDE_DIR})
list(REMOVE_DUPLICATES GSPH_CGAL_INCLUDE_DIRS)
list(REMOVE_ITEM GSPH_CGAL_INCLUDE_DIRS ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES}) # never -I/usr/include
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/geometry/mesh.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${GSPH_CGAL_INCLUDE_DIRS}"
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-frounding-math>")
target_link_libraries(gsph PRIVATE ${GSPH_MPFR_LIBRARY} ${GSPH_GMP_LIBRARY})
target_link_libraries(gsph_objects INTERFACE ${GSPH_MPFR_LIBRARY} ${GSPH_GMP_LIBRARY})
# sqrt and friends inline without the errno branch: no result changes (GSPH reads errno of no math
# call), a branch less per sqrt in the pair loops
target_compile_options(gsph_objects PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
# no a*b + c contracted into one rounding: GSPH's own loops give the same bits with or without FMA
# units (a fluid case is bit for bit the same in a native and a generic build)
target_compile_options(gsph_objects PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
if(GSPH_NATIVE)
  target_compile_options(gsph_objects PRIVATE -march=native)
endif()
set_target_properties(gsph PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

add_executable(gsph_driver src/driver/gsph.cpp)
set_target_properties(gsph_driver PROPERTIES OUTPUT_NAME gsph)
target_link_libraries(gsph_driver PRIVATE gsph)
target_compile_definitions(gsph_driver PRIVATE
  GSPH_SOURCE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  GSPH_INSTALL_EXAMPLES_DIR="${CMAKE_INSTALL_FULL_DATADIR}/gsph/examples"
  GSPH_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}" GSPH_BUILD_DIR="${PROJECT_BINARY_DIR}")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gsph/examples)

# gsph-material: the single-point material driver (SPHMaterialDrive)
add_executable(gsph_material src/driver/gsph_material.cpp)
set_target_properties(gsph_material PROPERTIES OUTPUT_NAME gsph-material)
target_link_libraries(gsph_material PRIVATE gsph)

# gsph-refine-maps: the error and stability maps of a particle split (SPHRefineMapCompute)
add_executable(gsph_refine_maps src/driver/gsph_refine_maps.cpp)
set_target_properties(gsph_refine_maps PROPERTIES OUTPUT_NAME gsph-refine-maps)
target_link_libraries(gsph_refine_maps PRIVATE gsph)

# Install: headers, library, driver, post-processing tool, CMake package, makefile.inc
install(TARGETS gsph EXPORT GSPHTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gsph)
install(TARGETS gsph_driver gsph_material gsph_refine_maps RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gsph FILES_MATCHING PATTERN "*.h")
install(PROGRAMS tools/gsph-post DESTINATION ${CMAKE_INSTALL_BINDIR} OPTIONAL)
install(EXPORT GSPHTargets NAMESPACE GSPH:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/GSPH)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/GSPHConfig.cmake.in ${PROJECT_BINARY_DIR}/GSPHConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/GSPH)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/GSPHConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/GSPHConfig.cmake ${PROJECT_BINARY_DIR}/GSPHConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/GSPH)
install(FILES makefile.inc DESTINATION ${CMAKE_INSTALL_DATADIR}/gsph)

option(GSPH_BUILD_PYTHON "Build the Python module gsph (python/)" ON)
if(GSPH_BUILD_PYTHON)
  add_subdirectory(python)
endif()

option(GSPH_BUILD_BENCH "Build the benchmark programs (bench/)" ON)
if(GSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(GSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
