#!/usr/bin/env bash
# tools/plot-figures.py on the CSVs of a quick real `swarmctl experiment`
# (a few runs of each half): every figure is written as a real, non-trivial
# PNG (and SVG), from both input layouts; a missing or malformed CSV is
# refused in one line naming the file and nothing is drawn.
# Skips (exit 77) when Debian's matplotlib is not installed.
# Usage: plot_figures_test.sh SWARMCTL PLOT_SCRIPT MAZE_MISSION
set -uo pipefail

usage="usage: plot_figures_test.sh SWARMCTL PLOT_SCRIPT MAZE_MISSION"
swarmctl=${1:?$usage}
script=${2:?$usage}
maze_mission=${3:?$usage}
python=/usr/bin/python3  # Debian's, which has python3-matplotlib
if ! [[ -x $python ]] || ! "$python" -c 'import matplotlib' 2>/dev/null; then
  echo "SKIP: $python has no matplotlib (apt-get install python3-matplotlib)"
  exit 77
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
figures=(foraging-ft foraging-ps foraging-ac-ie maze)

"$swarmctl" experiment foraging --n 2,4 --robots 1-3 --runs 3 --threads 1 --out "$tmp/foraging" --quiet >/dev/null ||
  { echo "FAIL: swarmctl experiment foraging"; exit 1; }
"$swarmctl" experiment maze --mission "$maze_mission" --robots 16,17 --runs 2 --threads 1 --out "$tmp/maze" \
  --quiet >/dev/null ||
  { echo "FAIL: swarmctl experiment maze"; exit 1; }

# check_png FILE: a PNG signature, an IHDR of a figure-sized image, and
# enough bytes that it is not a blank canvas (a blank 1500 x 1000 figure
# compresses to a few KB; these carry tens of KB of lines and text).
check_png() {
  local f=$1
  [[ -f $f ]] || { fail "$f not written"; return; }
  local size signature width height
  size=$(stat -c %s "$f")
  signature=$(head -c 16 "$f" | od -An -tx1 | tr -d ' \n')
  [[ $signature == 89504e470d0a1a0a0000000d49484452 ]] || fail "$f: not a PNG (starts $signature)"
  width=$((16#$(tail -c +17 "$f" | head -c 4 | od -An -tx1 | tr -d ' \n')))
  height=$((16#$(tail -c +21 "$f" | head -c 4 | od -An -tx1 | tr -d ' \n')))
  ((width >= 800 && height >= 400)) || fail "$f: ${width} x ${height} px is too small for a figure"
  ((size >= 20000)) || fail "$f: only $size bytes"
}

# 1. The directories swarmctl wrote, with SVGs.
out=$("$python" "$script" --foraging "$tmp/foraging" --maze "$tmp/maze" --out "$tmp/figs" --svg 2>"$tmp/err") ||
  fail "plot-figures failed: $(cat "$tmp/err")"
for name in "${figures[@]}"; do
  check_png "$tmp/figs/$name.png"
  grep -q "<svg" "$tmp/figs/$name.svg" 2>/dev/null || fail "$tmp/figs/$name.svg is not an SVG"
  grep -qx "$tmp/figs/$name.png" <<<"$out" || fail "$name.png not listed on stdout"
done

# 2. The docs/data layout, holding the maze half only: its figure alone.
mkdir -p "$tmp/data"
for f in summary ps runs; do cp "$tmp/maze/$f.csv" "$tmp/data/maze-$f.csv"; done
"$python" "$script" --data "$tmp/data" --out "$tmp/figs2" >/dev/null 2>"$tmp/err" ||
  fail "plot-figures --data failed: $(cat "$tmp/err")"
check_png "$tmp/figs2/maze.png"
! compgen -G "$tmp/figs2/foraging-*" >/dev/null || fail "foraging figures drawn without foraging data"

# 2b. Two world profiles from the same script: --prefix and --label name a
# profile's figures, --versus draws both profiles' F_t side by side.
mkdir -p "$tmp/data2"
for half in foraging maze; do
  for f in summary ps runs; do cp "$tmp/$half/$f.csv" "$tmp/data2/$half-$f.csv"; done
done
"$python" "$script" --data "$tmp/data2" --versus "$tmp/data2" --labels one,two --prefix two- --label two \
  --out "$tmp/figs3" >/dev/null 2>"$tmp/err" || fail "plot-figures --versus failed: $(cat "$tmp/err")"
for name in "${figures[@]}"; do check_png "$tmp/figs3/two-$name.png"; done
check_png "$tmp/figs3/profiles-ft.png"
"$python" "$script" --foraging "$tmp/foraging" --versus "$tmp/data2" --out "$tmp/figs4" >/dev/null 2>&1 &&
  fail "--versus without --data was accepted"

# 3. Bad input: exit 1, one line on stderr that names the file and the
# problem, and no figure drawn.
# expect_refusal WHAT PATTERN: runs the script on $tmp/bad.
expect_refusal() {
  local what=$1 pattern=$2 rc
  rm -rf "$tmp/badfigs"
  "$python" "$script" --foraging "$tmp/bad" --out "$tmp/badfigs" >/dev/null 2>"$tmp/err"
  rc=$?
  ((rc == 1)) || fail "$what: exit $rc, expected 1 ($(head -c 300 "$tmp/err"))"
  [[ $(wc -l <"$tmp/err") -eq 1 ]] || fail "$what: stderr is not one line: $(head -c 300 "$tmp/err")"
  grep -q -- "$pattern" "$tmp/err" || fail "$what: stderr lacks '$pattern': $(cat "$tmp/err")"
  ! compgen -G "$tmp/badfigs/*.png" >/dev/null || fail "$what: a figure was drawn anyway"
}
reset_bad() { rm -rf "$tmp/bad"; cp -r "$tmp/foraging" "$tmp/bad"; }

reset_bad; rm "$tmp/bad/ps.csv"
expect_refusal "missing ps.csv" "bad/ps.csv: no such file"
reset_bad; cut -d, -f1-6 "$tmp/foraging/summary.csv" >"$tmp/bad/summary.csv"
expect_refusal "summary without columns" "bad/summary.csv: not a swarmctl experiment CSV: missing column(s) F_t_sd_s"
reset_bad; awk -F, -v OFS=, 'NR == 3 { $6 = "fast" } { print }' "$tmp/foraging/summary.csv" >"$tmp/bad/summary.csv"
expect_refusal "a word for a number" "bad/summary.csv: line 3: column F_t_mean_s: 'fast' is not a number"
reset_bad; head -n 4 "$tmp/foraging/ps.csv" >"$tmp/bad/ps.csv"; echo "foraging,2,1,40" >>"$tmp/bad/ps.csv"
expect_refusal "a short row" "bad/ps.csv: line 5: 4 fields, the header has 5"
reset_bad; cp "$tmp/maze/summary.csv" "$tmp/bad/summary.csv"
expect_refusal "the maze's summary as foraging's" "kind is 'maze', expected 'foraging'"
reset_bad; : >"$tmp/bad/runs.csv"
expect_refusal "empty runs.csv" "bad/runs.csv: empty file"

"$python" "$script" --help | grep -q -- "--foraging DIR" || fail "--help does not describe --foraging"

if ((failures)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "plot-figures: all checks passed"
