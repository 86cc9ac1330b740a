# Compile-time units (include/gsphunits.h): each snippet here has one line that is dimensionally
# right with -DRIGHT and wrong without it. try_compile must succeed for the right one (so the
# snippet is sound) and fail for the wrong one, with Boost.Units in the compiler's message (so it
# fails for its dimensions, not for something else; GCC abbreviates the types to quantity<unit<...). Configured by the CTest test units_try_compile
# (tests/CMakeLists.txt): the test passes when this project configures.
cmake_minimum_required(VERSION 3.18)
project(gsph_units_try_compile LANGUAGES C CXX)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
file(GLOB snippets ${CMAKE_CURRENT_SOURCE_DIR}/wrong_*.cpp)
list(LENGTH snippets n)
if(n LESS 5)
  message(FATAL_ERROR "expected the wrong_*.cpp snippets beside ${CMAKE_CURRENT_LIST_FILE}, found ${n}")
endif()
set(flags CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${GSPH_INCLUDE_DIR}" LINK_LIBRARIES PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen
          CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
# the right variants, all in one library
try_compile(ok ${CMAKE_BINARY_DIR}/right SOURCES ${snippets} COMPILE_DEFINITIONS -DRIGHT ${flags} OUTPUT_VARIABLE out)
if(NOT ok)
  message(FATAL_ERROR "the dimensionally right variants do not compile:\n${out}")
endif()
foreach(src ${snippets})
  get_filename_component(name ${src} NAME_WE)
  try_compile(ok ${CMAKE_BINARY_DIR}/${name} SOURCES ${src} ${flags} OUTPUT_VARIABLE out)
  if(ok)
    message(FATAL_ERROR "${name}: the dimensionally wrong expression compiled")
  elseif(NOT out MATCHES "boost::units|quantity<unit<")
    message(FATAL_ERROR "${name}: the wrong variant failed, but not on Boost.Units types:\n${out}")
  endif()
  message(STATUS "${name}: the right variant compiles, the wrong one is refused")
endforeach()
