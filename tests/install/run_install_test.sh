#!/bin/bash
# Installs the built tree into a scratch prefix, then builds and runs the embedding application
# against it twice: with CMake (find_package(GSPH) from a C++-only project, located with GSPH_ROOT
# set to the prefix) and with PETSc's makefiles (makefile.inc, GSPH_DIR set to the prefix). Then
# the installed driver: with no case it runs the default case installed beside it.
set -euo pipefail
build=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
work=$(cd "$work" && pwd -P)
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
export OMP_NUM_THREADS=1
check_run() {  # the application's two solvers and its geometry ran
  grep -q "embedded GSPH: .* 20 steps" "$1"
  grep -q "embedded GSPH stepping: .* SPHStep calls to t = 0.002 s, .* monitor calls, .* particles (-app_report)" "$1"
  grep -q "embedded gsph::geom: height map" "$1"
}
cmake -S "$src" -B "$work/cmake" -DGSPH_ROOT="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/cmake.log"
cmake --build "$work/cmake" > "$work/cmake-build.log"
"$work/cmake/app" -app_report | tee "$work/cmake-run.log"
check_run "$work/cmake-run.log"
mkdir -p "$work/make" && cp "$src/app.cpp" "$src/Makefile" "$work/make/"
make -C "$work/make" GSPH_DIR="$work/prefix" app > "$work/make.log" 2>&1 || { cat "$work/make.log"; exit 1; }
"$work/make/app" -app_report | tee "$work/make-run.log"
check_run "$work/make-run.log"
# an option nothing reads is refused, also in an application (-app_* is registered, -sph_* is not)
if "$work/make/app" -sph_end_tme 1 > "$work/strict.log" 2>&1; then echo "FAIL: an unknown option was accepted"; exit 1; fi
grep -q "unknown option -sph_end_tme 1 (did you mean -sph_end_time?)" "$work/strict.log" || { cat "$work/strict.log"; exit 1; }
# the installed driver finds the installed default case (not the source tree's)
"$work/prefix/bin/gsph" -sph_max_steps 1 -sph_output_interval 0 -sph_dp 0.01 -sph_monitor 0 > "$work/default.log"
grep -q "running the default case $work/prefix/share/gsph/examples/aluminium_bars2d.yaml" "$work/default.log" || { cat "$work/default.log"; exit 1; }
echo "installed tree: CMake (C++ only, GSPH_ROOT) and makefile.inc (GSPH_DIR) applications built and ran; the installed gsph ran its installed default case"
# the Python module, installed next to the library
if module=$(find "$work/prefix" -name '_gsph*.so' | head -1) && [ -n "$module" ]; then
  pydir=$(dirname "$(dirname "$module")")
  PYTHONPATH="$pydir" /usr/bin/python3 "$src/app.py" "$work/prefix" | tee "$work/python-run.log"
  grep -q "embedded GSPH from Python .* 20 steps" "$work/python-run.log"
  echo "installed tree: the Python module ran"
fi
