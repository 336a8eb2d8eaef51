#!/usr/bin/env bash
# grid.sh: times the paper's whole experiment grid with `swarmctl experiment`
# and says where the time goes.
#
#   foraging: n in {2,4,5,6,7,8} x R_n 1..16 x 100 runs (9,600 runs)
#   maze:     R_n 16..28 x 100 runs                      (1,300 runs)
#
# For each half and in total it reports wall time, CPU time (user + sys; on
# a shared machine CPU / wall shows how many cores the run really had),
# robot-ticks (one robot stepped through one 100 ms tick, counted exactly
# from runs.csv) and robot-ticks per second, with the load average before
# and after, against the goal: the whole grid in under 2 minutes.
#
# --profile also records where the time goes, on a subset spread like the
# grid (foraging n = 2,5,8 x R_n 1,2,4,8,16 x --runs runs; the maze at R_n
# 16,20,24,28 x half as many): with `perf record` and DWARF call graphs if
# perf works here, else with valgrind's callgrind on a small configuration
# (foraging n = 8, R_n 8 and 16, 20 runs). It prints the top functions by
# exclusive (self) and inclusive (self + callees) share. --profile-only skips
# the timing.
#
# It builds nothing: it runs the swarmctl in --build (default build/, the
# project's one default build, -O2). The CSVs go to --out.
#
# Usage: tools/bench/grid.sh [--build DIR] [--out DIR] [--runs N]
#          [--threads N] [--goal-s S] [--profile] [--profile-only]
#          [--profiler perf|callgrind]
# Needs: swarmctl built, awk; perf (or valgrind) for --profile.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build_dir="$repo/build"
out_dir="$repo/experiments/grid"
runs=100
threads=0
goal_s=120
profile=0
timing=1
profiler=auto
cap_ticks=51000  # TC = 5,100 s at 10 ticks per second (lib/world/world_config.h)

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
die() { echo "grid.sh: $*" >&2; exit 1; }
is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }

while (($#)); do
  case $1 in
    --build) build_dir=${2:?}; shift 2 ;;
    --out) out_dir=${2:?}; shift 2 ;;
    --runs) runs=${2:?}; shift 2 ;;
    --threads) threads=${2:?}; shift 2 ;;
    --goal-s) goal_s=${2:?}; shift 2 ;;
    --profile) profile=1; shift ;;
    --profile-only) profile=1; timing=0; shift ;;
    --profiler) profiler=${2:?}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
done
for v in runs threads goal_s; do is_uint "${!v}" || die "--${v//_/-} wants a non-negative integer"; done
((runs >= 1)) || die "--runs must be at least 1"
case $profiler in auto|perf|callgrind) ;; *) die "--profiler is perf or callgrind" ;; esac
swarmctl="$build_dir/bin/swarmctl"
[[ -x $swarmctl ]] || die "$swarmctl not found: build it first (cmake --build build --target swarmctl)"
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build_dir/CMakeCache.txt" 2>/dev/null || true)
mkdir -p "$out_dir" || die "cannot create $out_dir"
report="$out_dir/grid-report.txt"

loadavg() { cut -d' ' -f1-3 /proc/loadavg; }

# Exact robot-ticks of a runs.csv: R_n x the ticks each run lasted (to
# synced_s when every robot held every operation, else to the time cap).
robot_ticks() {
  awk -F, -v cap="$cap_ticks" 'NR > 1 { t = ($8 == 1) ? int($9 * 10 + 0.5) : cap; s += $3 * t }
                               END { printf "%.0f\n", s }' "$1"
}

# time_half NAME ARGS...: runs one half, prints "wall cpu ticks load_before load_after".
time_half() {
  local name=$1; shift
  local before after tfile=$out_dir/$name.time
  before=$(loadavg)
  local TIMEFORMAT='%R %U %S' rc=0
  { time "$swarmctl" experiment "$name" "$@" --runs "$runs" --threads "$threads" --out "$out_dir/$name" \
      --quiet >"$out_dir/$name.log" 2>&1 || rc=$?; } 2>"$tfile"
  ((rc == 0)) || die "swarmctl experiment $name failed: $(tail -1 "$out_dir/$name.log")"
  after=$(loadavg)
  local wall user sys
  read -r wall user sys <"$tfile"
  echo "$wall $(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }') $(robot_ticks "$out_dir/$name/runs.csv") $before / $after"
}

if ((timing)); then
  {
    echo "grid.sh: $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(nproc) cores, swarmctl from $build_dir (${build_type:-unknown build type})"
    echo "runs per configuration: $runs; threads: $([[ $threads == 0 ]] && echo "one per core" || echo "$threads")"
  } | tee "$report"
  read -r fw fc ft fl1 fl2 fl3 _ fa1 fa2 fa3 < <(time_half foraging --n 2,4,5,6,7,8 --robots 1-16)
  read -r mw mc mt ml1 ml2 ml3 _ ma1 ma2 ma3 < <(time_half maze --robots 16-28)
  [[ -n ${fw:-} && -n ${mw:-} ]] || exit 1  # time_half said why
  awk -v fw="$fw" -v fc="$fc" -v ft="$ft" -v mw="$mw" -v mc="$mc" -v mt="$mt" -v goal="$goal_s" \
      -v fl="$fl1 $fl2 $fl3" -v fa="$fa1 $fa2 $fa3" -v ml="$ml1 $ml2 $ml3" -v ma="$ma1 $ma2 $ma3" 'BEGIN {
    fmt = "%-9s %8.1f s wall %8.1f s CPU (%.2f cores) %15.0f robot-ticks %8.2f M robot-ticks/s   load %s -> %s\n"
    printf fmt, "foraging", fw, fc, fc / fw, ft, ft / fw / 1e6, fl, fa
    printf fmt, "maze", mw, mc, mc / mw, mt, mt / mw / 1e6, ml, ma
    tw = fw + mw; tc = fc + mc; tt = ft + mt
    printf "%-9s %8.1f s wall %8.1f s CPU (%.2f cores) %15.0f robot-ticks %8.2f M robot-ticks/s\n", "total", tw, tc, tc / tw, tt, tt / tw / 1e6
    printf "goal: the whole grid in under %d s: %s (%.1f s)\n", goal, (tw < goal) ? "met" : "NOT met", tw
  }' | tee -a "$report"
  echo "CSVs in $out_dir/{foraging,maze}/; this report in $report"
fi

((profile)) || exit 0

# The subset: about a sixth of the grid's CPU time, split between the halves
# as the grid is (about half each): short and long missions, lone robots to
# large swarms, the maze across its range.
maze_runs=$((runs / 2 > 0 ? runs / 2 : 1))
profile_cmds=(
  "$swarmctl experiment foraging --n 2,5,8 --robots 1,2,4,8,16 --runs $runs --threads 2 --out $out_dir/profile/foraging --quiet"
  "$swarmctl experiment maze --robots 16,20,24,28 --runs $maze_runs --threads 2 --out $out_dir/profile/maze --quiet"
)
subset="foraging n = 2,5,8 x R_n 1,2,4,8,16 x $runs runs, maze R_n 16,20,24,28 x $maze_runs runs, 2 threads"
mkdir -p "$out_dir/profile"
prof_txt="$out_dir/profile.txt"

# The first N rows of a perf report, without unresolved frames (libstdc++'s
# thread trampoline) and clipped to a readable width.
top_rows() {
  awk -v max="$1" '/^ +[0-9]/ && !/\] 0x[0-9a-f]+( |$)/ && ++k <= max { s = substr($0, 1, 120); sub(/ +$/, "", s); print s }'
}

perf_works() { command -v perf >/dev/null && perf record -q -o "$out_dir/profile/probe.data" -- true >/dev/null 2>&1; }

if [[ $profiler == perf || ($profiler == auto && $(perf_works && echo y) == y) ]]; then
  data="$out_dir/profile/perf.data"
  echo "profiling with perf (DWARF call graphs) on: $subset" >&2
  perf record -q -F 400 --call-graph dwarf,8192 -o "$data" -- \
    bash -c "${profile_cmds[0]} && ${profile_cmds[1]}" >/dev/null 2>"$out_dir/profile/perf-record.log" ||
    die "perf record failed: $(tail -1 "$out_dir/profile/perf-record.log") (try --profiler callgrind)"
  {
    echo "perf profile ($(date -u +%Y-%m-%dT%H:%M:%SZ), load $(loadavg)): $subset"
    perf report -i "$data" --stdio --no-children --sort symbol -g none 2>/dev/null | grep -m1 '^# Samples' || true
    perf report -i "$data" --stdio --header-only 2>/dev/null | grep -m1 '^# sample duration' || true
    echo
    echo "== exclusive (self) share, top functions"
    perf report -i "$data" --stdio --no-children --no-inline --sort symbol -g none --percent-limit 0.7 2>/dev/null |
      top_rows 25
    echo
    echo "== inclusive (self + callees) share, then self share, top functions"
    perf report -i "$data" --stdio --children --no-inline --sort symbol -g none --percent-limit 2 2>/dev/null |
      top_rows 30
  } >"$prof_txt"
else
  command -v valgrind >/dev/null || die "neither perf nor valgrind works here"
  data="$out_dir/profile/callgrind.out"
  echo "profiling with callgrind on: foraging n = 8, R_n 8,16 x 20 runs, one thread (slow: about a minute)" >&2
  valgrind --tool=callgrind --callgrind-out-file="$data" \
    "$swarmctl" experiment foraging --n 8 --robots 8,16 --runs 20 --threads 1 \
    --out "$out_dir/profile/callgrind-foraging" --quiet >"$out_dir/profile/callgrind.log" 2>&1 ||
    die "valgrind failed: $(tail -1 "$out_dir/profile/callgrind.log")"
  {
    echo "callgrind profile: foraging n = 8, R_n 8,16, 20 runs, 1 thread ($(date -u +%Y-%m-%dT%H:%M:%SZ))"
    echo
    echo "== inclusive"
    callgrind_annotate --inclusive=yes "$data" 2>/dev/null | awk '/^Ir/ { on = 1 } on && ++k <= 30 { print substr($0, 1, 140) }'
    echo
    echo "== exclusive"
    callgrind_annotate "$data" 2>/dev/null | awk '/^Ir/ { on = 1 } on && ++k <= 30 { print substr($0, 1, 140) }'
  } >"$prof_txt"
fi
cat "$prof_txt"
echo "profile in $prof_txt (raw data: $data)"
