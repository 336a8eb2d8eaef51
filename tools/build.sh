#!/usr/bin/env bash
# Installs the dependencies and builds swarmproof into build/ (warnings are errors).
# Usage: tools/build.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
# The build type is CMakeLists.txt's one default (-O2, no debug info); for a
# debuggable build pass -DCMAKE_BUILD_TYPE=RelWithDebInfo.
cmake -S . -B build -DSWARMPROOF_WERROR=ON "$@" >/dev/null
cmake --build build -j "$(nproc)"
