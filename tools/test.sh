#!/usr/bin/env bash
# README's test command: sets up, builds, and runs the whole default test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)" --timeout 300)
# The fuzz harnesses' smoke run: a sanitizer build of tests/fuzz/ and a few
# seconds of each target (docs/fuzzing.md).
bash tools/fuzz.sh --smoke
