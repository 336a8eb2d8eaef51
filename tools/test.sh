#!/usr/bin/env bash
# README's test command: sets up, builds, and runs the whole default test suite:
# ctest in build/, then the fuzz harnesses' smoke run (docs/fuzzing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
# The sanitizer build of the fuzz harnesses runs at the lowest priority
# beside ctest, whose multi-process tests mostly wait on DDS: that hides
# most of its minute, and the suite stays under 10 minutes on 2 cores.
mkdir -p build-fuzz
nice -n 19 bash tools/fuzz.sh --build >build-fuzz/background-build.log 2>&1 &
fuzz_build=$!
ctest_status=0
(cd build && ctest --output-on-failure -j "$(nproc)" --timeout 300) || ctest_status=$?
fuzz_status=0
wait "$fuzz_build" || fuzz_status=$?
cat build-fuzz/background-build.log
if [ "$ctest_status" -ne 0 ]; then
  echo "test.sh: ctest failed (exit $ctest_status)" >&2
  exit "$ctest_status"
fi
if [ "$fuzz_status" -ne 0 ]; then
  echo "test.sh: the fuzz harnesses did not build (exit $fuzz_status)" >&2
  exit "$fuzz_status"
fi
bash tools/fuzz.sh --smoke
