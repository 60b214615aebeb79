#!/usr/bin/env bash
# Installs what the viewer's window tests need on top of scripts/install-deps.sh (only what is
# missing): Xvfb, xdotool and ImageMagick to drive and capture `facet view`, and MinGW-w64 and
# Wine to cross-build facet.exe and run it. Without them those tests skip; .ci/run installs
# them and makes them required.
set -euo pipefail
exec "$(dirname "$0")/install-deps.sh" xvfb xdotool imagemagick g++-mingw-w64-x86-64-posix wine wine64
