#!/usr/bin/env bash
# tools/plot-communication.py on a quick real grid run both ways (the current
# protocol and --protocol baseline): both figures are real PNGs; the CSVs
# carry what the figures draw (AC_sent after below AC_sent before, which is
# at least the paper's AC); a summary without the AC_sent column, or a
# missing one, is refused in one line naming the file.
# Skips (exit 77) when Debian's matplotlib is not installed.
# Usage: plot_communication_test.sh SWARMCTL PLOT_SCRIPT MAZE_MISSION
set -uo pipefail
usage="usage: plot_communication_test.sh SWARMCTL PLOT_SCRIPT MAZE_MISSION"
swarmctl=${1:?$usage}
script=${2:?$usage}
maze_mission=${3:?$usage}
python=/usr/bin/python3
if ! [[ -x $python ]] || ! "$python" -c 'import matplotlib' 2>/dev/null; then
  echo "SKIP: $python has no matplotlib (apt-get install python3-matplotlib)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

for p in current baseline; do
  mkdir -p "$tmp/$p"
  "$swarmctl" experiment foraging --n 4 --robots 4,8 --runs 4 --threads 1 --protocol "$p" --out "$tmp/f-$p" --quiet \
    >/dev/null || { echo "FAIL: experiment foraging --protocol $p"; exit 1; }
  "$swarmctl" experiment maze --mission "$maze_mission" --robots 16,18 --runs 2 --threads 1 --protocol "$p" \
    --out "$tmp/m-$p" --quiet >/dev/null || { echo "FAIL: experiment maze --protocol $p"; exit 1; }
  cp "$tmp/f-$p/summary.csv" "$tmp/$p/foraging-summary.csv"
  cp "$tmp/m-$p/summary.csv" "$tmp/$p/maze-summary.csv"
done

# The figures' inputs say what the change is: per configuration, fewer proof
# bytes sent after than before, and before at least the paper's AC (a full
# path is the paper's P_l hashes).
"$python" - "$tmp/current" "$tmp/baseline" <<'PY' || fail "the CSVs do not show the change"
import csv, sys
def rows(d, kind):
    return {(r["n"], r["robots"]): r for r in csv.DictReader(open(f"{d}/{kind}-summary.csv"))}
bad = 0
for kind in ("foraging", "maze"):
    after, before = rows(sys.argv[1], kind), rows(sys.argv[2], kind)
    for k in after:
        a, b = float(after[k]["AC_sent_mean_bytes"]), float(before[k]["AC_sent_mean_bytes"])
        ac = float(before[k]["AC_mean_bytes"])
        if not (a < b and b >= ac):
            print(f"{kind} {k}: AC_sent after {a}, before {b}, AC {ac}")
            bad += 1
sys.exit(1 if bad else 0)
PY

out=$("$python" "$script" --after "$tmp/current" --before "$tmp/baseline" --out "$tmp/figs" --n 4 2>"$tmp/err") ||
  fail "plot-communication failed: $(cat "$tmp/err")"
for name in communication equitability; do
  f="$tmp/figs/$name.png"
  [[ -f $f ]] || { fail "$f not written"; continue; }
  signature=$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')
  [[ $signature == 89504e470d0a1a0a ]] || fail "$f is not a PNG"
  (($(stat -c %s "$f") >= 20000)) || fail "$f: only $(stat -c %s "$f") bytes"
  grep -qx "$f" <<<"$out" || fail "$name.png not listed on stdout"
done

# Refusals: one line naming the file, nothing drawn.
mkdir -p "$tmp/old"
cut -d, -f1-14 "$tmp/current/foraging-summary.csv" >"$tmp/old/foraging-summary.csv"
cp "$tmp/current/maze-summary.csv" "$tmp/old/"
for case in old missing; do
  dir="$tmp/$case"
  [[ $case == missing ]] && dir="$tmp/nowhere"
  if "$python" "$script" --after "$dir" --before "$tmp/baseline" --out "$tmp/figs-$case" 2>"$tmp/err" >/dev/null; then
    fail "$case: accepted"
  fi
  [[ $(wc -l <"$tmp/err") -eq 1 ]] || fail "$case: not one line: $(cat "$tmp/err")"
  grep -q "foraging-summary.csv" "$tmp/err" || fail "$case: the file is not named: $(cat "$tmp/err")"
  [[ ! -e "$tmp/figs-$case/communication.png" ]] || fail "$case: drew a figure anyway"
done

if ((failures > 0)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "PASS"
