#!/usr/bin/env bash
# The in-process runner's cost per robot-tick against the swarm's size, at a
# fixed density: R robots in an arena of side 2.5 m x sqrt(R / 16), the
# paper's 16 robots in 2.5 m, foraging with n = 8, the paper-text profile with
# the Time Cap cut to --sim-s simulated seconds (the runs are timed, not
# finished). Prints microseconds per robot-tick for each size, each size's
# ratio to the smallest, and, with --before, the same for another build of
# swarmctl measured in the same run (ratios, not absolute figures: this
# machine is shared and noisy).
#
#   tools/bench/scale.sh [--swarmctl PATH] [--before REV | --before-swarmctl PATH]
#                        [--sizes 16,100,1000,10000] [--sim-s 30] [--robot-ticks N]
#
#   --before REV  builds REV's swarmctl (a git revision of this repository)
#                 into build-scale-before/ first, from a worktree made and
#                 removed there; the before figures use a tenth of the runs.
# Writes only under a temporary directory (and build-scale-before/).
set -euo pipefail
cd "$(dirname "$0")/../.."
swarmctl=build/bin/swarmctl
before=""
before_rev=""
sizes="16,100,1000,10000"
sim_s=30
robot_ticks=6000000   # per size: runs = robot_ticks / (R * ticks), at least 1
while [ $# -gt 0 ]; do
  case "$1" in
    --swarmctl) swarmctl=$2; shift 2 ;;
    --before-swarmctl) before=$2; shift 2 ;;
    --before) before_rev=$2; shift 2 ;;
    --sizes) sizes=$2; shift 2 ;;
    --sim-s) sim_s=$2; shift 2 ;;
    --robot-ticks) robot_ticks=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "scale.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$swarmctl" ] || { echo "scale.sh: no swarmctl at $swarmctl (build first: bash tools/build.sh)" >&2; exit 1; }

if [ -n "$before_rev" ]; then
  rev=$(git rev-parse --verify "$before_rev^{commit}") || { echo "scale.sh: no revision $before_rev" >&2; exit 2; }
  # The worktree lives in build-scale-before/ (ignored by git) with its build
  # inside it, as build/ is here: a compiler cache sees the same relative paths.
  src=build-scale-before/src
  git worktree remove --force "$src" 2>/dev/null || true
  git worktree add --detach "$src" "$rev" >/dev/null
  echo "scale.sh: building swarmctl at ${rev:0:12} into build-scale-before/" >&2
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S "$src" -B "$src/build" -DSWARMPROOF_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
  cmake --build "$src/build" -j "$(nproc)" --target swarmctl >/dev/null
  cp "$src/build/bin/swarmctl" build-scale-before/swarmctl
  git worktree remove --force "$src"
  before=build-scale-before/swarmctl
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# us per robot-tick of one binary at one size, or "-" when it refuses the size.
measure() {
  local bin=$1 robots=$2 side=$3 runs=$4 profile=$work/profile-$2.json
  /usr/bin/python3 - "$profile" "$side" "$sim_s" <<'EOF'
import json, sys
path, side, sim_s = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
with open("missions/profiles/paper-text.json") as f:
    p = json.load(f)
p["profile"] = "scale-bench"
p["arena"]["side_m"] = side
p["time"]["time_cap_s"] = sim_s
with open(path, "w") as f:
    json.dump(p, f)
EOF
  local out
  if ! out=$("$bin" experiment foraging --n 8 --robots "$robots" --runs "$runs" --threads 1 --quiet --json \
               --profile "$profile" --out "$work/out-$robots-$RANDOM" 2>"$work/err"); then
    echo "-"
    return
  fi
  /usr/bin/python3 -c 'import json,sys; print("%.3f" % (1e6 / json.loads(sys.argv[1])["robot_ticks_per_s"]))' "$out"
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); foraging n = 8, fixed density (16 robots per 6.25 m^2), ${sim_s} s simulated per run"
printf "%8s %9s %6s %14s %9s" robots "side (m)" runs "us/robot-tick" "x first"
[ -n "$before" ] && printf " %14s %9s %8s" "before" "x first" "after/before"
printf "\n"
first="" first_before=""
IFS=, read -ra list <<<"$sizes"
for r in "${list[@]}"; do
  side=$(/usr/bin/python3 -c "import math; print(round(2.5 * math.sqrt($r / 16), 4))")
  runs=$(/usr/bin/python3 -c "print(max(1, $robot_ticks // ($r * $sim_s * 10)))")
  after=$(measure "$swarmctl" "$r" "$side" "$runs")
  [ -z "$first" ] && first=$after
  ratio=$(/usr/bin/python3 -c "print('%.2f' % ($after / $first))" 2>/dev/null || echo "-")
  printf "%8s %9s %6s %14s %9s" "$r" "$side" "$runs" "$after" "$ratio"
  if [ -n "$before" ]; then
    # A tenth of the runs: the all-pairs code is that much slower at scale.
    b=$(measure "$before" "$r" "$side" "$(( runs / 10 > 0 ? runs / 10 : 1 ))")
    [ -z "$first_before" ] && first_before=$b
    bratio=$(/usr/bin/python3 -c "print('%.2f' % ($b / $first_before))" 2>/dev/null || echo "-")
    ab=$(/usr/bin/python3 -c "print('%.2f' % ($after / $b))" 2>/dev/null || echo "-")
    printf " %14s %9s %8s" "$b" "$bratio" "$ab"
  fi
  printf "\n"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
