#!/bin/bash
# Installs the built tree into a scratch prefix, then builds and runs the embedding application
# against it twice: with CMake (find_package(GSPH)) and with PETSc's makefiles (makefile.inc).
set -euo pipefail
build=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
export OMP_NUM_THREADS=1
cmake -S "$src" -B "$work/cmake" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/cmake.log"
cmake --build "$work/cmake" > "$work/cmake-build.log"
"$work/cmake/app" | tee "$work/cmake-run.log"
grep -q "embedded GSPH: .* 20 steps" "$work/cmake-run.log"
grep -q "embedded gsph::geom: height map" "$work/cmake-run.log"
mkdir -p "$work/make" && cp "$src/app.cpp" "$src/Makefile" "$work/make/"
make -C "$work/make" GSPH_DIR="$work/prefix" app > "$work/make.log" 2>&1 || { cat "$work/make.log"; exit 1; }
"$work/make/app" | tee "$work/make-run.log"
grep -q "embedded GSPH: .* 20 steps" "$work/make-run.log"
grep -q "embedded gsph::geom: height map" "$work/make-run.log"
echo "installed tree: CMake and makefile.inc applications built and ran"
# the Python module, installed next to the library
if module=$(find "$work/prefix" -name '_gsph*.so' | head -1) && [ -n "$module" ]; then
  pydir=$(dirname "$(dirname "$module")")
  PYTHONPATH="$pydir" /usr/bin/python3 "$src/app.py" "$work/prefix" | tee "$work/python-run.log"
  grep -q "embedded GSPH from Python .* 20 steps" "$work/python-run.log"
  echo "installed tree: the Python module ran"
fi
