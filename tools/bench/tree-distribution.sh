#!/usr/bin/env bash
# Tree distribution at scale: a mission of --ops operations (10^6 by default)
# pushed by `swarmctl push` to --robots swarmd processes (16) on this
# machine, over DDS on loopback. Prints, as a table and with --json as one
# object:
#   - the time from the push's send until every robot held the mission (the
#     push's wall time less its --listen-ms: push waits for every robot's
#     answer on its status);
#   - the bytes sent on loopback meanwhile (every process on the machine:
#     /proc/net/dev "lo" transmit counter, so run it on a quiet machine);
#   - each daemon's peak resident memory (VmHWM) and resident memory after
#     (VmRSS), against the bound 2n x 32 B + 16 MiB.
#
#   tools/bench/tree-distribution.sh [--ops N] [--robots R] [--domain D]
#                                    [--bin DIR] [--timeout-s S] [--whole-tree] [--json]
#
# By default it measures the head-and-chunks path (push's default, asked for
# as `--chunks` so that a --bin of builds before it was the default measures
# the same: the signed head only, every robot fetching the tree in chunks
# from push and from its peers); --whole-tree, the whole tree in the
# announcement. --chunks is still accepted.
#
# Not a test (minutes, and R x a few hundred MB at 10^6 operations). Domain
# 220 by default (200..232 are the benchmarks'). Writes only under a temporary
# directory, removed at the end; stops every daemon it started.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin
ops=1000000
robots=16
domain=220
timeout_s=600
json=0
chunks=(--chunks)
while [ $# -gt 0 ]; do
  case "$1" in
    --ops) ops=$2; shift 2 ;;
    --robots) robots=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --timeout-s) timeout_s=$2; shift 2 ;;
    --json) json=1; shift ;;
    --chunks) chunks=(--chunks); shift ;;
    --whole-tree) chunks=(--whole-tree); shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "tree-distribution.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
for p in swarmctl swarmd; do
  [ -x "$bin/$p" ] || { echo "tree-distribution.sh: no $p in $bin (build first: bash tools/build.sh)" >&2; exit 1; }
done

work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

/usr/bin/python3 - "$ops" "$work/mission.json" <<'EOF'
import json, sys
n, path = int(sys.argv[1]), sys.argv[2]
with open(path, "w") as f:
    json.dump({"operations": [{"sensor": "part %d" % i, "action": "place"} for i in range(n)]}, f)
EOF
"$bin/swarmctl" keygen -o "$work/operator" >/dev/null
"$bin/swarmctl" mission encode "$work/mission.json" -o "$work/mission.tree" >/dev/null 2>&1
for i in $(seq 1 "$robots"); do
  "$bin/swarmctl" enroll --key "$work/operator.key" --role robot --id "$i" --out "$work/cred-$i" >/dev/null
  "$bin/swarmd" --id "$i" --domain "$domain" --credential "$work/cred-$i" --state-dir "$work/state-$i" \
    --controller none --actions place --position "$((i % 4)).5,$((i / 4)).5" --log-level warn \
    >"$work/swarmd-$i.log" 2>&1 &
  pids+=($!)
done

lo_tx() { awk -F'[: ]+' '$2 == "lo" { print $11 }' /proc/net/dev; }
listen_ms=1500
before=$(lo_tx)
t0=$(date +%s%N)
set +e
"$bin/swarmctl" push "$work/mission.tree" --key "$work/operator.key" --version 1 --domain "$domain" \
  --wait-robots "$robots" --listen-ms "$listen_ms" --timeout-ms "$((timeout_s * 1000))" ${chunks[@]+"${chunks[@]}"} \
  --json >"$work/push.json"
push_rc=$?
set -e
t1=$(date +%s%N)
after=$(lo_tx)

/usr/bin/python3 - "$work" "$ops" "$robots" "$push_rc" "$(( (t1 - t0) / 1000000 - listen_ms ))" "$((after - before))" \
  "$json" "${pids[@]}" <<'EOF'
import json, sys
work, n, robots, rc, ms, lo_bytes, as_json = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6]), sys.argv[7] == "1"
pids = [int(p) for p in sys.argv[8:]]
bound = 2 * n * 32 + 16 * 2**20
def status(pid):
    fields = {}
    try:
        for line in open("/proc/%d/status" % pid):
            k, _, v = line.partition(":")
            if k in ("VmHWM", "VmRSS"):
                fields[k] = int(v.split()[0]) * 1024
    except OSError:
        pass
    return fields
daemons = []
for i, pid in enumerate(pids, 1):
    s = status(pid)
    daemons.append({"robot": i, "pid": pid, "peak_bytes": s.get("VmHWM"), "rss_bytes": s.get("VmRSS"),
                    "within_bound": s.get("VmHWM") is not None and s["VmHWM"] <= bound})
try:
    push = json.load(open(work + "/push.json"))
except (OSError, ValueError):
    push = None
out = {"operations": n, "robots": robots, "path": "chunks" if push and push.get("by_chunks") else "whole tree",
       "push_exit": rc, "accepted": push and push.get("accepted"),
       "ms_until_all_hold": ms, "loopback_bytes": lo_bytes, "bound_bytes": bound, "daemons": daemons}
if as_json:
    print(json.dumps(out, indent=2))
    sys.exit(0 if rc == 0 else 1)
mib = lambda b: "-" if b is None else "%.1f" % (b / 2**20)
print("%d operations to %d robots (%s): push exit %d, accepted by %s; %.1f s until all held it; %.1f MiB on loopback"
      % (n, robots, out["path"], rc, out["accepted"], ms / 1000, lo_bytes / 2**20))
print("bound 2n x 32 B + 16 MiB = %s MiB" % mib(bound))
print("robot  peak (VmHWM) MiB  after (VmRSS) MiB  within bound")
for d in daemons:
    print("%5d  %16s  %17s  %s" % (d["robot"], mib(d["peak_bytes"]), mib(d["rss_bytes"]), "yes" if d["within_bound"] else "no"))
sys.exit(0 if rc == 0 else 1)
EOF
