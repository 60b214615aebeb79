#!/usr/bin/env bash
# Installs the Debian 12 packages facet builds and tests with (SPEC §7), and any named as
# arguments, only those missing.
# Needs root (or sudo) the first time; does nothing when everything is there.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config libglm-dev nlohmann-json3-dev libcli11-dev libfmt-dev
          libspng-dev libstb-dev zlib1g-dev libgtest-dev libbenchmark-dev libembree-dev libhwy-dev
          # facet view's SDL2 window (the viewer is left out without it)
          libsdl2-dev
          # tests/golden and tools/reference/compare.py (standard library only); the Python
          # module's build (headers) and tests (venvs, and Debian's numpy 1.24 beside PyPI's 2.x)
          python3 python3-dev python3-venv python3-numpy
          # tools/reference: EGL/GL headers and glvnd loaders, Mesa's EGL and llvmpipe (which
          # --no-install-recommends would otherwise leave out)
          libegl-dev libopengl-dev libgl-dev libegl1 libegl-mesa0 libgl1-mesa-dri)
packages+=("$@")  # extra packages a caller needs (fuzz/run.sh: clang)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
