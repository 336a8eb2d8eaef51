#!/usr/bin/env bash
# README's main-job command: sets up, builds, and runs the main job.
# Until the simulated swarm lands, the main job is the operator's side of a
# mission: encode the paper's maze, show the tree robots receive, prove an
# operation and verify it against the root alone.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
swarmctl=build/bin/swarmctl
out=$(mktemp -d)
echo "== encode missions/maze.json (16 walls) into the tree file robots receive"
root=$($swarmctl mission encode missions/maze.json -o "$out/maze.tree")
echo "root: $root"
echo "== what a robot holds"
$swarmctl mission show "$out/maze.tree"
echo "== a robot that built wall 5 proves it; a peer that holds only the root verifies"
$swarmctl mission prove missions/maze.json --op 5 --json >"$out/proof.json"
cat "$out/proof.json"
$swarmctl mission verify --proof "$out/proof.json" --tree "$out/maze.tree"
echo "== a forged proof (operation 5's evidence claimed as operation 6) is refused"
sed 's/"index": 5/"index": 6/' "$out/proof.json" | $swarmctl mission verify --proof - --tree "$out/maze.tree" || true
rm -rf "$out"
