# The Python module gsph for Debian's /usr/bin/python3: the package python/gsph/ and its extension
# gsph._gsph (pybind11) over the shared libgsph, with the C APIs of petsc4py (the solver's TS) and
# mpi4py (communicators). Usable from the build tree (PYTHONPATH=<build>/python) and installed by
# cmake --install under <prefix>/lib/python3.X/dist-packages/gsph, next to the library.
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import petsc4py, mpi4py, numpy; print(petsc4py.get_include()); print(mpi4py.get_include())"
                OUTPUT_VARIABLE GSPH_PY_INCLUDES RESULT_VARIABLE GSPH_PY_RESULT ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT pybind11_FOUND OR NOT GSPH_PY_RESULT EQUAL 0)
  message(FATAL_ERROR "The Python module needs pybind11-dev, python3-petsc4py, python3-mpi4py and python3-numpy for "
                      "${Python_EXECUTABLE} (bash tools/gsph-build installs them), or configure with -DGSPH_BUILD_PYTHON=OFF")
endif()
string(REPLACE "\n" ";" GSPH_PY_INCLUDES "${GSPH_PY_INCLUDES}")

pybind11_add_module(gsph_python MODULE NO_EXTRAS src/_gsph.cpp) # NO_EXTRAS: no LTO (a minute of CI for a thin layer)
set_target_properties(gsph_python PROPERTIES OUTPUT_NAME _gsph LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/gsph)
target_include_directories(gsph_python PRIVATE ${GSPH_PY_INCLUDES})
target_link_libraries(gsph_python PRIVATE gsph)

# the package's Python files beside the extension in the build tree
file(GLOB GSPH_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gsph/*.py)
set(GSPH_PY_BUILD_FILES)
foreach(f ${GSPH_PY_FILES})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/gsph/${n} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${PROJECT_BINARY_DIR}/python/gsph/${n} DEPENDS ${f})
  list(APPEND GSPH_PY_BUILD_FILES ${PROJECT_BINARY_DIR}/python/gsph/${n})
endforeach()
add_custom_target(gsph_python_files ALL DEPENDS ${GSPH_PY_BUILD_FILES})

set(GSPH_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages CACHE STRING
    "Where cmake --install puts the Python package gsph, relative to the prefix")
file(RELATIVE_PATH GSPH_PY_TO_LIB ${CMAKE_INSTALL_PREFIX}/${GSPH_PYTHON_INSTALL_DIR}/gsph ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(gsph_python PROPERTIES INSTALL_RPATH "$ORIGIN/${GSPH_PY_TO_LIB}")
install(TARGETS gsph_python LIBRARY DESTINATION ${GSPH_PYTHON_INSTALL_DIR}/gsph)
install(FILES ${GSPH_PY_FILES} DESTINATION ${GSPH_PYTHON_INSTALL_DIR}/gsph)
