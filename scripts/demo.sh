#!/usr/bin/env bash
# README command 1: build everything and render the built-in demo scene to out/demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
mkdir -p out
build/release/facet render demo -o out/demo.png
echo "wrote out/demo.png"
