#!/usr/bin/env bash
# Installs what the viewer's window tests need on top of scripts/install-deps.sh (only what is
# missing): Xvfb, xdotool and ImageMagick to drive and capture `facet view`, and MinGW-w64 and
# Wine to cross-build facet.exe and run it. Without them those tests skip; .ci/run installs
# them and makes them required.
set -euo pipefail
packages=(xvfb xdotool imagemagick g++-mingw-w64-x86-64-posix wine wine64)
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
