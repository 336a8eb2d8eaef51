#!/usr/bin/env bash
# Installs the dependencies and builds swarmproof into build/ (warnings are errors).
# Usage: tools/build.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWARMPROOF_WERROR=ON "$@" >/dev/null
cmake --build build -j "$(nproc)"
