#!/usr/bin/env bash
# README's test command: sets up, builds, and runs the whole default test suite:
# ctest in build/; the core's unit tests again with assert() on
# (build-asserts/, docs/architecture.md); the fuzz harnesses' smoke run
# (docs/fuzzing.md).
#
#   tools/test.sh               the default run (README's test command)
#   tools/test.sh --under-load  the same beside a CPU hog on every core (one
#                               busy loop per core at nice 0), again and again
#                               until it passes three times in a row (at most
#                               --attempts N, default 5): tests that wait must
#                               wait on progress, not on a quiet machine.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--under-load" ]; then
  attempts=5
  if [ "${2:-}" = "--attempts" ]; then attempts=${3:?--attempts needs a number}; fi
  [[ $attempts =~ ^[1-9][0-9]*$ ]] || { echo "test.sh: --attempts wants a positive integer" >&2; exit 2; }
  hogs=()
  trap 'kill "${hogs[@]}" 2>/dev/null || true' EXIT
  for _ in $(seq "$(nproc)"); do
    (while :; do :; done) &
    hogs+=($!)
  done
  streak=0
  passes=0
  for attempt in $(seq "$attempts"); do
    echo "test.sh --under-load: attempt $attempt of $attempts (passed $streak in a row; load $(cut -d' ' -f1-3 /proc/loadavg))"
    # The background builds run at the hogs' priority: at nice 19 beside
    # them they would get almost no CPU at all.
    if SWARMPROOF_TEST_NICE=0 bash "$0"; then
      streak=$((streak + 1))
      passes=$((passes + 1))
    else
      streak=0
    fi
    if [ "$streak" -ge 3 ]; then
      echo "test.sh --under-load: passed three times in a row under load"
      exit 0
    fi
  done
  echo "test.sh --under-load: $passes of $attempts attempts passed, never three in a row" >&2
  exit 1
fi
bash tools/build.sh
# Two builds run at the lowest priority beside ctest, whose multi-process tests
# mostly wait on DDS: the sanitizer build of the fuzz harnesses, and the
# core's unit tests with assert() on. That hides most of their time, and the
# suite stays well inside CI's time on 2 cores.
nice_level=${SWARMPROOF_TEST_NICE:-19}
mkdir -p build-fuzz build-asserts
nice -n "$nice_level" bash tools/fuzz.sh --build >build-fuzz/background-build.log 2>&1 &
fuzz_build=$!
# -O1: it compiles faster, and these tests are about the checks, not speed.
(nice -n "$nice_level" cmake -S . -B build-asserts -DSWARMPROOF_ASSERTS=ON -DSWARMPROOF_WERROR=ON -DSWARMPROOF_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_C_FLAGS_RELEASE=-O1 &&
  nice -n "$nice_level" cmake --build build-asserts --target unit_tests -j "$(nproc)") >build-asserts/background-build.log 2>&1 &
asserts_build=$!
ctest_status=0
(cd build && ctest --output-on-failure -j "$(nproc)" --timeout 300) || ctest_status=$?
fuzz_status=0
wait "$fuzz_build" || fuzz_status=$?
asserts_status=0
wait "$asserts_build" || asserts_status=$?
if [ "$ctest_status" -ne 0 ]; then
  echo "test.sh: ctest failed (exit $ctest_status)" >&2
  exit "$ctest_status"
fi
if [ "$fuzz_status" -ne 0 ]; then
  cat build-fuzz/background-build.log
  echo "test.sh: the fuzz harnesses did not build (exit $fuzz_status)" >&2
  exit "$fuzz_status"
fi
if [ "$asserts_status" -ne 0 ]; then
  tail -n 60 build-asserts/background-build.log
  echo "test.sh: the unit tests with assert() on did not build (exit $asserts_status)" >&2
  exit "$asserts_status"
fi
echo "test.sh: the core's unit tests with assert() on (build-asserts/)"
(cd build-asserts && ctest --output-on-failure -L unit -j "$(nproc)" --timeout 300) || {
  status=$?
  echo "test.sh: a unit test failed with assert() on (exit $status)" >&2
  exit "$status"
}
bash tools/fuzz.sh --smoke
