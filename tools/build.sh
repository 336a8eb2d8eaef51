#!/usr/bin/env bash
# Installs the dependencies and builds swarmproof into build/ (warnings are errors).
# Usage: tools/build.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
# -O2 without debug info: -g nearly doubles the compile time of the JSON- and
# CLI-heavy files, and the suite must build and run in under 10 minutes on 2
# cores. For a debuggable build pass -DCMAKE_BUILD_TYPE=RelWithDebInfo.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG" -DSWARMPROOF_WERROR=ON "$@" >/dev/null
cmake --build build -j "$(nproc)"
