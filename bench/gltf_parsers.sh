#!/usr/bin/env bash
# The measurement behind facet's choice of glTF parser (issue 17, SPEC §7): parse time of
# tinygltf 2.7, facet's own JSON tree, nlohmann's and simdjson's DOMs on the shared CAD
# assemblies (2CylinderEngine plain and Draco, Buggy and GearboxAssy, which are Draco only),
# median of 21 runs each, one thread. Needs the release build (build/release) and
#   apt-get install libtinygltf-dev libsimdjson-dev
#   bench/gltf_parsers.sh [SHARED]
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${1:-../shared}
out=build/bench_gltf_parsers
mkdir -p "$out"
g++ -std=c++17 -O2 -DNDEBUG -Isrc -Iinclude bench/gltf_parsers.cpp \
  src/scene/json_reader.cpp build/release/libfacet_core.a \
  -ltinygltf -lsimdjson -lfmt -o "$out/gltf_parsers"
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
"$out/gltf_parsers" "$shared/assets/gltf_2CylinderEngine/glTF/2CylinderEngine.gltf" \
  "$shared/assets/gltf_2CylinderEngine/glTF-Draco/2CylinderEngine.gltf" \
  "$shared"/assets/gltf_Buggy/glTF-Draco/*.gltf "$shared"/assets/gltf_GearboxAssy/glTF-Draco/*.gltf
