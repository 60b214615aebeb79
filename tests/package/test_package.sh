#!/bin/bash
# Issue 18: facet as an installed C++ package. Installs the build tree into a fresh prefix, builds
# examples/minimal.cpp against it with find_package(facet) and with pkg-config, runs both, and
# checks that neither the installed library nor a rendering process maps a window-system or
# audio library (SPEC §10).
#   test_package.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2") work=$3
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in include/facet/facet.h include/facet/image_file.h lib/cmake/facet/facetConfig.cmake \
         lib/pkgconfig/facet.pc; do
  [[ -f $prefix/$f ]] || { echo "FAIL: $f is not installed"; exit 1; }
done
library=$(ls "$prefix"/lib/libfacet.so.*.*.*)
# One library, not the internals: no facet_* archive or other library is installed.
extra=$(find "$prefix/lib" -maxdepth 1 -name '*.a' -o -maxdepth 1 -name '*.so*' | grep -v '/libfacet\.so' || true)
[[ -z $extra ]] || { echo "FAIL: more than libfacet installed: $extra"; exit 1; }

window_libraries='libSDL|libX11|libxcb|libwayland|libpulse|libasound|libGL|libEGL'
# A sanitized build's library needs its runtime loaded first in the programs built against it,
# which are not sanitized themselves (preset asan).
runtime=$(ldd "$library" | awk '/libasan|libtsan/ {print $3}')
run=()
[[ -z $runtime ]] || run=(env "LD_PRELOAD=$runtime")
if ldd "$library" | grep -E "$window_libraries"; then
  echo "FAIL: libfacet.so links a window-system or audio library"; exit 1
fi

# find_package(facet)
cmake -S "$source/examples" -B "$work/cmake-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_RPATH="$prefix/lib" > "$work/configure.log"
cmake --build "$work/cmake-build" > "$work/build.log"
(cd "$work" && "${run[@]}" ./cmake-build/minimal > cmake.txt && mv minimal.png cmake.png)
[[ -s $work/cmake.png ]] || { echo "FAIL: the find_package build wrote no picture"; exit 1; }

# pkg-config
flags=$(PKG_CONFIG_PATH=$prefix/lib/pkgconfig pkg-config --cflags --libs facet)
g++ "$source/examples/minimal.cpp" $flags -Wl,-rpath,"$prefix/lib" -o "$work/minimal-pc"
(cd "$work" && "${run[@]}" ./minimal-pc > pc.txt && mv minimal.png pc.png)
cmp "$work/cmake.png" "$work/pc.png" || { echo "FAIL: the two builds rendered differently"; exit 1; }

# The maps of a rendering process, read while it works: a grid of 2 million triangles keeps it
# busy for a second.
python3 - "$work/grid.obj" <<'PY'
import sys
n = 1000
with open(sys.argv[1], "w") as f:
    f.write("".join(f"v {i / n} {j / n} 0\n" for j in range(n + 1) for i in range(n + 1)))
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            f.write(f"f {a} {a + 1} {a + n + 2}\nf {a} {a + n + 2} {a + n + 1}\n")
PY
# The example on the installed library, and `facet render` itself.
maps_while_running() {  # NAME_IN_MAPS COMMAND...: the maps of COMMAND once NAME shows in them
  local name=$1; shift
  (cd "$work" && exec "$@" > /dev/null) &
  local pid=$! maps=""
  for _ in $(seq 500); do
    maps=$(cat /proc/$pid/maps 2>/dev/null || true)
    grep -q "$name" <<<"$maps" && break
    sleep 0.005
  done
  wait $pid
  grep -q "$name" <<<"$maps" || { echo "FAIL: could not read the maps of $*" >&2; exit 1; }
  if grep -E "$window_libraries" <<<"$maps"; then
    echo "FAIL: $* mapped a window-system or audio library" >&2; exit 1
  fi
}
maps_while_running libfacet.so "${run[@]}" ./minimal-pc grid.obj grid.png
maps_while_running libspng "$build/facet" render grid.obj -o grid-cli.png
echo "package: installed, built with find_package and pkg-config, renders; no window library mapped"
