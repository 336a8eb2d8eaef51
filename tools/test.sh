#!/usr/bin/env bash
# README's test command: sets up, builds, and runs the whole default test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 300
