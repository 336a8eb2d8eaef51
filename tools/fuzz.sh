#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/) with clang-14, AddressSanitizer
# and UndefinedBehaviorSanitizer into build-fuzz/, and runs them. Any finding
# (crash, sanitizer report, broken invariant, timeout, memory blow-up) makes
# it exit non-zero and print the path of the input that caused it.
#
#   tools/fuzz.sh --smoke                      every target for a few seconds (tools/test.sh runs this)
#   tools/fuzz.sh --target NAME --seconds N    one target for N seconds
#   tools/fuzz.sh --all --seconds N            every target for N seconds each
#   tools/fuzz.sh --list                       the target names
#   tools/fuzz.sh --coverage [--target NAME]   llvm-cov line coverage of the corpora (build-fuzz-cov/)
#   tools/fuzz.sh --make-seeds                 rewrite the seed corpora (needs build/bin/swarmctl)
#   tools/fuzz.sh --build                      build only
# Options: --jobs J (targets run at once; default: the number of cores),
#          --smoke-seconds S (per target in --smoke; default 3).
# Crashing inputs go to build-fuzz/findings/TARGET/; reproduce one with
#   build-fuzz/bin/TARGET_fuzz build-fuzz/findings/TARGET/crash-...
# Inputs the fuzzer finds are kept in build-fuzz/corpus/TARGET/ (the seeds
# in tests/fuzz/corpus/ are only read). See docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."

targets=(inclusion_proof chunk_proof proof_json tree_file state_file announcement_file mission tracker_line codec_sample
         codec_cdr sealed_sample)
build=build-fuzz
mode=""
coverage=0
only=""
seconds=60
smoke_seconds=3
jobs=$(nproc)

usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) mode=run; seconds=""; ;;
    --all) mode=run ;;
    --target) mode=run; only="$2"; shift ;;
    --seconds) seconds="$2"; shift ;;
    --smoke-seconds) smoke_seconds="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --list) printf '%s\n' "${targets[@]}"; exit 0 ;;
    --make-seeds) mode=seeds ;;
    --coverage) coverage=1 ;;
    --build) mode=build ;;
    *) usage ;;
  esac
  shift
done
[ "$coverage" -eq 1 ] && mode=coverage
[ -n "$mode" ] || usage
[ -n "$seconds" ] || seconds=$smoke_seconds
if [ -n "$only" ]; then
  printf '%s\n' "${targets[@]}" | grep -qx "$only" || { echo "fuzz.sh: no target '$only' (--list)" >&2; exit 2; }
  targets=("$only")
fi

for tool in clang-14 clang++-14; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (tools/install-deps.sh installs it)" >&2; exit 1; }
done

# The sources whose coverage --coverage reports for each target.
declare -A covered=(
  [inclusion_proof]="lib/merkle/inclusion_proof.cc lib/mission/mission_tree.cc"
  [chunk_proof]="lib/merkle/chunk_proof.cc lib/merkle/tree_assembler.cc lib/merkle/merkle_tree.cc"
  [proof_json]="lib/mission/proof_json.cc lib/receipt/receipt.cc"
  [tree_file]="lib/mission/tree_file.cc"
  [state_file]="lib/sync/mission_state.cc lib/receipt/performance_record.cc"
  [announcement_file]="lib/mission/announcement.cc"
  [mission]="lib/mission/mission.cc"
  [tracker_line]="sim-bridge/tracker_line.cc"
  [codec_sample]="platform/dds/codec.cc"
  [codec_cdr]="platform/dds/codec.cc"
  [sealed_sample]="lib/trust/credential.cc lib/trust/revocation.cc lib/trust/seal.cc platform/dds/sealed_codec.cc"
)
if [ "$mode" = coverage ]; then
  cov=build-fuzz-cov
  [ -f "$cov/CMakeCache.txt" ] ||
    CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B "$cov" -DCMAKE_BUILD_TYPE=None -DSWARMPROOF_FUZZ_COVERAGE=ON >/dev/null
  cmake --build "$cov" -j "$(nproc)" >"$cov/build.log" 2>&1 || { cat "$cov/build.log" >&2; exit 1; }
  mkdir -p "$cov/profiles"
  for t in "${targets[@]}"; do
    rm -f "$cov/profiles/$t".*
    mkdir -p "$build/corpus/$t"
    LLVM_PROFILE_FILE="$cov/profiles/$t.profraw" "$cov/bin/${t}_fuzz" -runs=0 \
      "$build/corpus/$t" $( [ -d "tests/fuzz/corpus/$t" ] && echo "tests/fuzz/corpus/$t" ) >/dev/null 2>&1 || true
    llvm-profdata-14 merge -o "$cov/profiles/$t.profdata" "$cov/profiles/$t.profraw"
    echo "== $t (corpus: $build/corpus/$t and tests/fuzz/corpus/$t)"
    # shellcheck disable=SC2086
    llvm-cov-14 report "$cov/bin/${t}_fuzz" -instr-profile="$cov/profiles/$t.profdata" ${covered[$t]} |
      sed -n '1p;3,$p'
  done
  exit 0
fi

started=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B "$build" -DCMAKE_BUILD_TYPE=None >/dev/null
fi
cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1 || { cat "$build/build.log" >&2; echo "fuzz.sh: build failed" >&2; exit 1; }
echo "fuzz.sh: built the harnesses in $(( $(date +%s) - started )) s"
[ "$mode" = build ] && exit 0

if [ "$mode" = seeds ]; then
  corpus=tests/fuzz/corpus
  cmake --build "$build" --target make_seeds >/dev/null
  "$build/bin/make_seeds" "$corpus"
  swarmctl=build/bin/swarmctl
  [ -x "$swarmctl" ] || { echo "fuzz.sh: $swarmctl not built (tools/build.sh)" >&2; exit 1; }
  mkdir -p "$corpus"/{mission,tree_file,proof_json,tracker_line}
  cp missions/maze.json missions/maze-paper.json missions/foraging-3.json "$corpus/mission/"
  for m in maze maze-paper foraging-3 operations-sha512; do
    "$swarmctl" mission encode "$corpus/mission/$m.json" -o "$corpus/tree_file/$m.tree" >/dev/null 2>&1
  done
  "$swarmctl" mission prove missions/maze.json --op 5 --json >"$corpus/proof_json/maze_op5.json"
  "$swarmctl" mission prove missions/maze-paper.json --op 15 --json >"$corpus/proof_json/maze_paper_op15.json"
  "$swarmctl" mission prove "$corpus/mission/operations-sha512.json" --op 1 --json >"$corpus/proof_json/sha512_location_op1.json"
  grep -v '^#' tests/sim-bridge/data/foraging2_trace.jsonl | head -1 >"$corpus/tracker_line/pose.jsonl"
  grep -v '^#' tests/sim-bridge/data/foraging2_trace.jsonl | head -3 >"$corpus/tracker_line/datagram.jsonl"
  echo "fuzz.sh: seeds written under $corpus"
  exit 0
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-}:print_stacktrace=1"
if command -v llvm-symbolizer-14 >/dev/null; then export ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer-14); fi

# One target: libFuzzer over its working corpus (new inputs) and its seeds.
# -timeout: one input taking more than 10 s is a hang; -rss_limit_mb and
# -malloc_limit_mb: memory growing without bound is a finding too.
run_target() {
  local t=$1
  local work="$build/corpus/$t" findings="$build/findings/$t" log="$build/logs/$t.log"
  mkdir -p "$work" "$findings" "$build/logs"
  local extra=()
  [ -d "tests/fuzz/corpus/$t" ] && extra+=("tests/fuzz/corpus/$t")
  [ -f "tests/fuzz/dict/$t.dict" ] && extra+=(-dict="tests/fuzz/dict/$t.dict")
  if "$build/bin/${t}_fuzz" "$work" "${extra[@]}" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1; then
    local execs cov
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
    echo "fuzz.sh: $t ok: ${execs:-?} runs in ${seconds} s, ${cov:-cov: ?}"
  else
    echo "fuzz.sh: $t FAILED; log $log" >&2
    grep -E 'ERROR|invariant broken|runtime error|Test unit written' "$log" | head -5 >&2 || true
    local artifact
    artifact=$(sed -n 's/.*Test unit written to \(.*\)/\1/p' "$log" | tail -1)
    [ -n "$artifact" ] && echo "fuzz.sh: $t: crashing input: $artifact (reproduce: $build/bin/${t}_fuzz $artifact)" >&2
    return 1
  fi
}

failed=0
running=0
for t in "${targets[@]}"; do
  run_target "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done

echo "fuzz.sh: ${#targets[@]} target(s) in $(( $(date +%s) - started )) s"
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: FINDINGS: see the crashing inputs above and docs/fuzzing.md" >&2
  exit 1
fi
