#!/usr/bin/env bash
# End-to-end checks of `swarmctl mission ...` with the real binary: the exit
# codes and outputs an operator (or a script) relies on, and one-line errors
# naming the file for malformed input.
# (The table of bad inputs, for all three binaries, is bad_input_test.py.)
# Usage: swarmctl_cli_test.sh SWARMCTL MISSIONS_DIR
set -u
swarmctl=$1
missions=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

check() {  # check NAME EXPECTED_RC COMMAND...
  local name=$1 want=$2
  shift 2
  "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name: exit $rc, expected $want"
    sed 's/^/  stdout: /' "$work/out"
    sed 's/^/  stderr: /' "$work/err"
  fi
}

expect_grep() {  # expect_grep NAME PATTERN FILE
  if grep -q -- "$2" "$3"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $1: no '$2' in $3:"; cat "$3"; fi
}

# Encode every shipped mission; the printed root is 64 hex characters.
for m in "$missions"/*.json; do
  check "encode $(basename "$m")" 0 "$swarmctl" mission encode "$m" -o "$work/$(basename "$m" .json).tree"
  if ! grep -Eq '^[0-9a-f]{64}$' "$work/out"; then failed=$((failed + 1)); echo "FAIL: encode $m printed no root"; fi
done
root=$("$swarmctl" mission encode "$missions/maze.json" -o "$work/maze.tree" --force 2>/dev/null)

# The tree file holds no raw strings.
if grep -aq -e 'stop' -e '(0,0)' "$work/maze.tree"; then failed=$((failed + 1)); echo "FAIL: tree file leaks strings"; else passed=$((passed + 1)); fi

check "show tree" 0 "$swarmctl" mission show "$work/maze.tree"
expect_grep "show prints n" "n: *16 operations" "$work/out"
expect_grep "show prints root" "$root" "$work/out"
check "show json" 0 "$swarmctl" mission show "$work/maze.tree" --json
expect_grep "show json depth" '"depth": 4' "$work/out"

# Prove and verify every operation of the maze.
for i in $(seq 0 15); do
  "$swarmctl" mission prove "$missions/maze.json" --op "$i" --json >"$work/p$i.json" 2>/dev/null
  check "verify op $i against --root" 0 "$swarmctl" mission verify --proof "$work/p$i.json" --root "$root"
  check "verify op $i against --tree" 0 "$swarmctl" mission verify --proof "$work/p$i.json" --tree "$work/maze.tree"
done
check "verify from stdin" 0 bash -c "\"$swarmctl\" mission verify --proof - --root $root < \"$work/p3.json\""
check "prove out of range" 2 "$swarmctl" mission prove "$missions/maze.json" --op 16

# Forgeries: changed index, changed h_s, proof of another mission, wrong root.
sed 's/"index": 3/"index": 5/' "$work/p3.json" >"$work/bad_index.json"
check "verify changed index" 1 "$swarmctl" mission verify --proof "$work/bad_index.json" --root "$root"
expect_grep "reason printed" "invalid:" "$work/err"
sed -E 's/"h_s": "(.)/"h_s": "f/' "$work/p3.json" | sed -E 's/"h_s": "ff/"h_s": "fe/' >"$work/bad_hs.json"
check "verify changed h_s" 1 "$swarmctl" mission verify --proof "$work/bad_hs.json" --root "$root"
"$swarmctl" mission prove "$missions/foraging-8.json" --op 3 --json >"$work/other.json" 2>/dev/null
sed -i 's/"size": 8/"size": 16/' "$work/other.json"
check "verify proof of another mission" 1 "$swarmctl" mission verify --proof "$work/other.json" --tree "$work/maze.tree"
check "verify wrong root" 1 "$swarmctl" mission verify --proof "$work/p3.json" --root "$(printf '%064d' 0)"
check "verify json output" 1 "$swarmctl" mission verify --proof "$work/bad_index.json" --root "$root" --json
expect_grep "json valid false" '"valid":false' "$work/out"

# Malformed files: one line naming the file, exit 2 (an input error).
printf '{"operations": [' >"$work/broken.json"
printf '{"scheme": "nope", "operations": [{"sensor": "s", "action": "a"}]}' >"$work/scheme.json"
printf '{"operations": [{"sensor": "s", "sensor": "t", "action": "a"}]}' >"$work/dup.json"
printf '{"maze": {"matrix": ["1@", "1"], "order": [[0,0]]}}' >"$work/matrix.json"
printf '{"operations": []}' >"$work/empty.json"
for f in broken scheme dup matrix empty; do
  check "malformed $f" 2 "$swarmctl" mission encode "$work/$f.json" -o "$work/$f.tree"
  expect_grep "malformed $f names file" "$work/$f.json: " "$work/err"
  if [ "$(wc -l <"$work/err")" -ne 1 ]; then failed=$((failed + 1)); echo "FAIL: malformed $f: error is not one line"; fi
done
head -c 100 "$work/maze.tree" >"$work/truncated.tree"
check "truncated tree" 2 "$swarmctl" mission show "$work/truncated.tree"
expect_grep "truncated named" "truncated" "$work/err"
check "missing file" 2 "$swarmctl" mission show "$work/none.tree"
check "paper scheme warns" 0 "$swarmctl" mission encode "$missions/maze-paper.json" -o "$work/mp.tree"
expect_grep "paper warning" "domain separation" "$work/err"
check "help explains" 0 "$swarmctl" mission --help
expect_grep "help lists verify" "verify" "$work/out"

# audit: what a captured robot's tree gives away. Small alphabets: all of it.
check "audit foraging-8" 0 "$swarmctl" audit "$missions/foraging-8.json"
expect_grep "audit recovers foraging-8" "8 of 8 operations recovered" "$work/out"
expect_grep "audit verdict" "no secrecy" "$work/out"
expect_grep "audit measured" "whole mission, measured" "$work/out"
check "audit maze json" 0 "$swarmctl" audit "$missions/maze.json" --json
expect_grep "audit json n" '"n": 16' "$work/out"
expect_grep "audit json whole recovered" '"recovered": 16' "$work/out"
expect_grep "audit json per-operation space" '"log2_input_space": 9.04' "$work/out"
expect_grep "audit json rate" '"hashes_per_second"' "$work/out"
expect_grep "audit json not extrapolated" '"extrapolated": false' "$work/out"
check "audit maze-paper" 0 "$swarmctl" audit "$missions/maze-paper.json"
expect_grep "audit recovers maze-paper" "16 of 16 operations recovered" "$work/out"

# Token missions: fresh tokens each time, a valid mission, nothing recovered.
check "mission tokens" 0 "$swarmctl" mission tokens "$missions/foraging-3.json" -o "$work/t1.json" --name t1
expect_grep "tokens prints labels" "task 2  blue#" "$work/out"
"$swarmctl" mission tokens "$missions/foraging-3.json" -o "$work/t2.json" >/dev/null 2>&1
if cmp -s "$work/t1.json" "$work/t2.json"; then failed=$((failed + 1)); echo "FAIL: two token runs gave the same tokens"; else passed=$((passed + 1)); fi
check "token mission encodes" 0 "$swarmctl" mission encode "$work/t1.json" -o "$work/t1.tree"
if [ "$(cat "$work/out")" = "$("$swarmctl" mission encode "$missions/foraging-3.json" -o "$work/f3.tree" 2>/dev/null)" ]; then
  failed=$((failed + 1)); echo "FAIL: tokens did not change the root"
else passed=$((passed + 1)); fi
check "tokens refuse a maze" 2 "$swarmctl" mission tokens "$missions/maze.json" -o "$work/mt.json"
expect_grep "tokens maze reason" "tokens are for foraging missions" "$work/err"
check "audit token mission" 0 "$swarmctl" audit "$work/t1.json" --json --max-seconds 0.3
expect_grep "audit tokens flagged" '"tokens": true' "$work/out"
expect_grep "audit token search ran" '"token_search"' "$work/out"
expect_grep "audit tokens nothing recovered" '"recovered": 0' "$work/out"
expect_grep "audit tokens extrapolated" '"extrapolated": true' "$work/out"
if grep -q '"recovered": true' "$work/out"; then failed=$((failed + 1)); echo "FAIL: a token operation was recovered"; else passed=$((passed + 1)); fi
check "audit token mission human" 0 "$swarmctl" audit "$work/t1.json" --max-seconds 0.3
expect_grep "audit tokens marked extrapolated" "whole mission, extrapolated: 2^" "$work/out"
expect_grep "audit tokens years" "10^[0-9]* years" "$work/out"

# An alphabet file: the paper's block-tower mission falls to the right guesses.
printf '{"operations": [{"sensor": "block (1)", "action": "push"}, {"sensor": "block (2)", "action": "lift"}, {"sensor": "bridge lowered", "action": "cross"}]}' >"$work/tower.json"
printf '{"sensors": ["block (1)", "block (2)", "block (3)", "bridge raised", "bridge lowered"], "actions": ["push", "lift", "cross"]}' >"$work/guesses.json"
check "audit default alphabet misses the tower" 0 "$swarmctl" audit "$work/tower.json"
expect_grep "audit says alphabet too small" "not in the alphabet" "$work/out"
check "audit with alphabet file" 0 "$swarmctl" audit "$work/tower.json" --alphabet "$work/guesses.json"
expect_grep "audit alphabet file recovers" "3 of 3 operations recovered" "$work/out"

# Bad input: one line naming the file, exit 2.
printf '{"sensors": ["a"]}' >"$work/alpha-bad.json"
check "audit bad alphabet" 2 "$swarmctl" audit "$missions/maze.json" --alphabet "$work/alpha-bad.json"
expect_grep "audit bad alphabet named" "alpha-bad.json: the alphabet lacks" "$work/err"
check "audit tree file" 2 "$swarmctl" audit "$work/maze.tree"
expect_grep "audit tree file reason" "needs the mission file" "$work/err"
check "audit malformed mission" 2 "$swarmctl" audit "$work/broken.json"
expect_grep "audit malformed named" "broken.json: not valid JSON" "$work/err"
check "audit bad max-seconds" 2 "$swarmctl" audit "$missions/maze.json" --max-seconds -1
printf '{"foraging": {"colours": ["red"], "tokens": ["nope"]}}' >"$work/badtoken.json"
check "bad token refused" 2 "$swarmctl" mission encode "$work/badtoken.json" -o "$work/bt.tree"
expect_grep "bad token reason" "is not a 128-bit token" "$work/err"
if [ "$(wc -l <"$work/err")" -ne 1 ]; then failed=$((failed + 1)); echo "FAIL: bad token: error is not one line"; fi

# A maze needs a robot per wall (each stops at the one it builds): a swarm
# too small to finish is refused before anything starts or is written.
check "run maze too few robots" 2 "$swarmctl" run --mission "$missions/maze.json" --robots 15 --domain 231 --out "$work/run-small"
expect_grep "run maze too few reason" "maze.json: a maze of 16 walls needs at least 16 robots" "$work/err"
if [ -e "$work/run-small" ]; then failed=$((failed + 1)); echo "FAIL: run maze too few robots wrote $work/run-small"; fi
check "experiment maze too few robots" 2 "$swarmctl" experiment maze --mission "$missions/maze.json" --robots 8-16 --runs 1 --out "$work/exp-small" --quiet
expect_grep "experiment maze too few reason" "needs at least 16 robots (each robot stops at the one wall it builds); got 8" "$work/err"

# swarmctl view refuses what it cannot serve with one line, exit 2, before
# binding anything; a calibration file that is not one is left alone.
check "view without domain" 2 "$swarmctl" view --listen 127.0.0.1:0 --duration-s 1
expect_grep "view without domain reason" "needs --domain" "$work/err"
check "view without credential" 2 env SWARMPROOF_DOMAIN=231 "$swarmctl" view --listen 127.0.0.1:0 --duration-s 1
expect_grep "view without credential reason" "needs --credential" "$work/err"
check "view no record" 2 "$swarmctl" view "$work" --listen 127.0.0.1:0
expect_grep "view no record reason" "run.json" "$work/err"
printf '{"mission": "m.json"}' >"$work/old-run.json"
check "view record without view" 2 "$swarmctl" view "$work/old-run.json" --listen 127.0.0.1:0
expect_grep "view record without view reason" "a run recorded before the view" "$work/err"
printf 'not a calibration\n' >"$work/notes.txt"
printf '{"format": "swarmproof-view-record/1", "arena": {"side_m": 2.5, "cells": 5, "target": [2, 2], "maze": false, "tasks": [], "walls": []}, "robots": [], "exchanges": [], "world": []}' >"$work/view-only.json"
printf '{"view": %s}' "$(cat "$work/view-only.json")" >"$work/empty-run.json"
check "view bad listen" 2 "$swarmctl" view "$work/empty-run.json" --listen nowhere
expect_grep "view bad listen reason" "is not ADDR:PORT" "$work/err"
check "view bad calibration" 2 "$swarmctl" view "$work/empty-run.json" --listen 127.0.0.1:0 --calibration "$work/notes.txt"
expect_grep "view bad calibration reason" "not a calibration file" "$work/err"
expect_grep "view bad calibration untouched" "not a calibration" "$work/notes.txt"
check "view empty replay" 0 "$swarmctl" view "$work/empty-run.json" --listen 127.0.0.1:0 --duration-s 0.5 --json
expect_grep "view prints its url as json" '"url":"http://127.0.0.1:' "$work/out"

# Mission updates: diff and update tell append from edit, refuse what is not
# an update, and never overwrite an output they did not make.
check "diff append" 0 "$swarmctl" mission diff "$missions/foraging-4.json" "$missions/foraging-8.json" --json
expect_grep "diff says append" '"kind": "append"' "$work/out"
expect_grep "diff common prefix" '"common_prefix": 4' "$work/out"
check "diff edit" 0 "$swarmctl" mission diff "$missions/foraging-8.json" "$missions/foraging-4.json"
expect_grep "diff names removed operations" "7: removed" "$work/out"
check "diff unreadable" 2 "$swarmctl" mission diff "$work/absent.json" "$missions/foraging-4.json"
expect_grep "diff names the file" "absent.json" "$work/err"
check "update append" 0 "$swarmctl" mission update "$missions/foraging-4.json" "$missions/foraging-8.json" -o "$work/f8.tree"
expect_grep "update prints the proof" "proof\[0\]" "$work/out"
check "update keeps an existing output" 2 "$swarmctl" mission update "$missions/foraging-4.json" "$missions/foraging-8.json" -o "$work/f8.tree"
check "update identical" 2 "$swarmctl" mission update "$missions/foraging-4.json" "$missions/foraging-4.json" -o "$work/same.tree"
expect_grep "update identical reason" "identical" "$work/err"
if [ -e "$work/same.tree" ]; then failed=$((failed + 1)); echo "FAIL: a refused update wrote its output"; fi
check "update carry beyond the prefix" 2 "$swarmctl" mission update "$missions/foraging-8.json" "$missions/foraging-4.json" -o "$work/f4.tree" --carry 5
expect_grep "update carry reason" "share only the first 4" "$work/err"

echo "swarmctl_cli_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
