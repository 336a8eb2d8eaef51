#!/usr/bin/env bash
# Installs the dependencies and builds swarmproof into build/ (warnings are errors).
# Usage: tools/build.sh [--target NAME]... [extra cmake arguments]
#   --target NAME  build only NAME (and what it needs), e.g. the main job's
#                  programs; repeat for several. Default: everything.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=()
while [ $# -gt 0 ] && [ "$1" = "--target" ]; do
  [ $# -ge 2 ] || { echo "build.sh: --target needs a name" >&2; exit 2; }
  targets+=(--target "$2")
  shift 2
done
bash tools/install-deps.sh
# The build type is CMakeLists.txt's one default (-O2, no debug info); for a
# debuggable build pass -DCMAKE_BUILD_TYPE=RelWithDebInfo.
cmake -S . -B build -DSWARMPROOF_WERROR=ON "$@" >/dev/null
cmake --build build -j "$(nproc)" "${targets[@]}"
