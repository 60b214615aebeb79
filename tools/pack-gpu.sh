#!/usr/bin/env bash
# Builds, here, what tools/gpu-check.sh runs on a machine with an NVIDIA GPU (PITFALLS: that
# machine reaches no package registry and has no ../shared; at most 64 MiB travel with the
# working tree), and packs it into gpu-pack/ (git-ignored):
#   bin/facet, bin/facet_reference   release build with the CUDA backend (sm_90 + PTX), no viewer
#   lib/ (in payload.tar.xz)         the non-glibc shared libraries both link (ldd)
#   debs/                            the glvnd EGL/GL loader packages, for the GL reference row
#   shared/ (in payload.tar.xz)      the assets of showcase.json and of the golden scenes
#   src/tests/golden, src/tools/     the golden list and scripts, compare.py
#   tools/gpu-check.sh
# Usage: tools/pack-gpu.sh   then carry gpu-pack/ and run gpu-pack/tools/gpu-check.sh there.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build/gpu
pack=gpu-pack
shared=${FACET_SHARED:-../shared}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFACET_CUDA=ON -DBUILD_TESTING=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_SDL2=ON >/dev/null
cmake --build "$build" --target facet_cli facet_reference >/dev/null
rm -rf "$pack"
# The golden scenes name their assets as ../../../../shared/…, and run_golden.py finds compare.py
# at ../../tools/reference: src/ mirrors the repository so both resolve inside the pack.
mkdir -p "$pack/bin" "$pack/lib" "$pack/debs" "$pack/shared/scenes" "$pack/shared/assets" \
  "$pack/src/tests" "$pack/src/tools/reference" "$pack/tools"
cp "$build/facet" "$build/tools/reference/facet_reference" "$pack/bin/"
# Libraries from Debian packages the GPU machine may lack; glibc, libstdc++ and libgcc stay
# (same Debian 12 image), and libEGL/libGL come from the .debs below instead.
for binary in "$pack"/bin/*; do
  ldd "$binary" | awk '/=> \//{print $3}'
done | sort -u | grep -v -E '/(libc|libm|libdl|librt|libpthread|ld-linux[^/]*|libstdc\+\+|libgcc_s|libEGL|libGL|libOpenGL|libGLX|libGLdispatch)\.so' |
  xargs -r cp -L -t "$pack/lib/"
(cd "$pack/debs" && apt-get download libegl1 libopengl0 libglvnd0 libgl1 libglx0 libgles2 >/dev/null)
cp -r tests/golden "$pack/src/tests/"
rm -rf "$pack/src/tests/golden/__pycache__"
cp tools/reference/compare.py "$pack/src/tools/reference/"
cp tools/gpu-check.sh "$pack/tools/"
cp "$shared/scenes/showcase.json" "$shared/scenes/seed.json" "$pack/shared/scenes/"
for asset in spot stanford_bunny stanford_dragon_100k tinyrenderer_african_head \
             tinyrenderer_diablo3_pose tinyrenderer_floor_grid; do
  cp -r "$shared/assets/$asset" "$pack/shared/assets/"
done
# Embree alone is ~40 MB: the libraries and assets travel as one xz archive, unpacked by
# gpu-check.sh, so that the pack stays under the 64 MiB a GPU machine receives.
tar -C "$pack" -cJf "$pack/payload.tar.xz" lib shared
rm -rf "$pack/lib" "$pack/shared"
du -sh "$pack"
