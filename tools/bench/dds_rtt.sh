#!/usr/bin/env bash
# dds_rtt.sh: the proof query round trip over DDS on loopback
# (swarmproof_dds_bench) beside Cyclone's own ping/pong round trip (ddsperf),
# measured in the same run on the same machine, with one summary.
#
# It builds nothing: it runs the programs already in --bin (default
# build/bin). Three measurements, interleaved so that a change in the
# machine's load shows up as a difference between the two ddsperf figures:
#   1. ddsperf ping/pong, default triggering (listener) and minimal sample
#      (12 B): the baseline the goal is judged against;
#   2. swarmproof_dds_bench: ProofQuery -> ProofReply taken, decoded and
#      verified, through the daemon's wait set, codec and QoS;
#   3. ddsperf ping/pong with wait sets (as swarmd uses) and samples the size
#      of our ProofReply: what DDS alone costs for a comparable exchange;
#   4. swarmproof_dds_bench --no-auth: the same exchange unsealed (the path
#      before the trust boundary), run before and after (2) so that the
#      ratio authenticated / unauthenticated is taken on a like machine.
# Goals: our median round trip within 10x of (1)'s, and the authenticated
# one within 1.5x of the unauthenticated one.
#
# ddsperf prints HALF the round trip (ddsperf.c, update_roundtrip: "(tnow -
# source_timestamp) / 2"), so its figures are doubled here; the summary
# checks it: 2 x mean x round trips per interval comes to about 1 s.
#
# Everything is pinned to loopback: swarmproof through its own
# configuration (platform/dds/config.h), ddsperf through CYCLONEDDS_URI with the
# same settings. Domain ids are D, D+1 and D+2 (default 201; 200..210 only).
# Every process is bounded by counts and `timeout`; the script kills only the
# processes it started.
#
# Usage: tools/bench/dds_rtt.sh [--bin DIR] [--domain D] [--ops N]
#          [--queries N] [--warmup N] [--seconds S] [--json]
# Needs: ddsperf (Debian cyclonedds-tools), jq, timeout.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir="$repo/build/bin"
domain=201
ops=1024
queries=2000
warmup=200
seconds=5
json=0

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
die() { echo "dds_rtt.sh: $*" >&2; exit 1; }
is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }

while (($#)); do
  case $1 in
    --bin) bin_dir=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --ops) ops=$2; shift 2 ;;
    --queries) queries=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
done
for v in domain ops queries warmup seconds; do is_uint "${!v}" || die "--$v wants a non-negative integer"; done
((domain >= 200 && domain + 2 <= 210)) || die "--domain must be in 200..208 (ids D..D+2 are used)"
((seconds >= 2 && seconds <= 60)) || die "--seconds must be in 2..60"
bench="$bin_dir/swarmproof_dds_bench"
[[ -x $bench ]] || die "$bench not found: build first (cmake --build build)"
for tool in ddsperf jq timeout; do command -v "$tool" >/dev/null || die "'$tool' is not installed"; done

work=$(mktemp -d "${TMPDIR:-/tmp}/dds_rtt.XXXXXX")
started=()
cleanup() {
  local pid
  for pid in "${started[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${started[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The loopback pinning of platform/dds/config.h, for ddsperf. Domain id "any":
# the id comes from ddsperf's -i.
cat >"$work/cyclonedds.xml" <<'EOF'
<CycloneDDS><Domain id="any">
  <General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
    <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
</Domain></CycloneDDS>
EOF
export CYCLONEDDS_URI="file://$work/cyclonedds.xml"

# run_ddsperf NAME DOMAIN MODE SIZE: one ping/pong run of `seconds`, its
# per-second statistics turned into one JSON object (round trips, in us).
run_ddsperf() {
  local name=$1 dom=$2 mode=$3 size=$4 pong rc=0
  timeout -s KILL $((seconds + 20)) ddsperf -i "$dom" -D $((seconds + 15)) pong "$mode" >"$work/$name.pong" 2>&1 &
  pong=$!
  started+=("$pong")
  # minmatch/initwait: start pinging once the pong is discovered, so no
  # interval is spent on discovery.
  timeout -s KILL $((seconds + 20)) ddsperf -i "$dom" -D "$seconds" -Qminmatch:1 -Qinitwait:10 \
    ping "$mode" size "$size" >"$work/$name.ping" 2>&1 || rc=$?
  kill -TERM "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  started=()  # reaped: its pid may be reused, never signal it again
  ((rc == 0)) || { cat "$work/$name.ping" >&2; die "ddsperf ping ($name) failed with status $rc"; }
  # Lines like: "[pid] 2.000  host:pid size 12 mean 20.1us min 11.1us 50% 16.2us
  # 90% 18.3us 99% 36.1us max 50856.7us cnt 24607". The pooled median is the
  # median of the per-second medians (ddsperf keeps no global histogram).
  awk -v mode="$mode" '
    function strip(s) { sub(/us$/, "", s); return s + 0 }
    function median(a, n,   i, j, t) {
      for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
      return (n % 2) ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    / 50% / && / cnt / {
      for (i = 1; i < NF; i++) {
        if ($i == "mean") m = strip($(i + 1)); else if ($i == "50%") p50 = strip($(i + 1));
        else if ($i == "90%") p90 = strip($(i + 1)); else if ($i == "99%") p99 = strip($(i + 1));
        else if ($i == "max") mx = strip($(i + 1)); else if ($i == "cnt") c = $(i + 1) + 0;
        else if ($i == "size") sz = $(i + 1) + 0;
      }
      n++; a50[n] = p50; a90[n] = p90; a99[n] = p99; sum += m * c; cnt += c; if (mx > max) max = mx
      busy[n] = 2 * m * c / 1e6
    }
    END {
      if (n == 0) { print "null"; exit }
      printf "{\"mode\":\"%s\",\"size\":%d,\"intervals\":%d,\"round_trips\":%d,", mode, sz, n, cnt
      printf "\"median_us\":%.3f,\"p90_us\":%.3f,\"p99_us\":%.3f,\"mean_us\":%.3f,\"max_us\":%.3f,", \
        2 * median(a50, n), 2 * median(a90, n), 2 * median(a99, n), 2 * sum / cnt, 2 * max
      printf "\"seconds_accounted_per_interval\":%.3f}\n", median(busy, n)
    }' "$work/$name.ping" >"$work/$name.json"
  [[ $(cat "$work/$name.json") != null ]] || { cat "$work/$name.ping" >&2; die "no latency lines from ddsperf ($name)"; }
}

run_ddsperf baseline "$domain" listener 0

run_bench() {
  timeout -s KILL $((120 + (queries + warmup) / 20)) "$bench" --domain $((domain + 1)) --ops "$ops" \
    --queries "$queries" --warmup "$warmup" --json "${@:2}" >"$work/$1.json" ||
    die "swarmproof_dds_bench $1 failed with status $?"
}
run_bench plain_before --no-auth
run_bench ours
run_bench plain_after --no-auth
reply_bytes=$(jq -r '.wire.reply_bytes' "$work/ours.json")

run_ddsperf matched $((domain + 2)) waitset "$reply_bytes"

load=$(cut -d' ' -f1-3 /proc/loadavg)
jq -n --slurpfile ours "$work/ours.json" --slurpfile base "$work/baseline.json" \
  --slurpfile matched "$work/matched.json" --slurpfile p1 "$work/plain_before.json" \
  --slurpfile p2 "$work/plain_after.json" --arg load "$load" --argjson cpus "$(nproc)" '
  ($ours[0]) as $o | ($base[0]) as $b | ($matched[0]) as $m |
  ($o.rtt.median_us / $b.median_us) as $ratio |
  ((($p1[0].rtt.median_us) + ($p2[0].rtt.median_us)) / 2) as $plain |
  {
    ours: $o,
    unauthenticated: [$p1[0], $p2[0]],
    unauthenticated_median_us: $plain,
    ratio_authenticated: ($o.rtt.median_us / $plain),
    goal_ratio_authenticated: 1.5,
    goal_authenticated_met: ($o.rtt.median_us / $plain <= 1.5),
    ddsperf: $b,
    ddsperf_waitset_reply_size: $m,
    ratio_median: $ratio,
    ratio_median_vs_waitset_reply_size: ($o.rtt.median_us / $m.median_us),
    goal_ratio: 10,
    goal_met: ($ratio <= 10),
    machine: {cpus: $cpus, loadavg: $load}
  }' >"$work/summary.json"

if ((json)); then
  cat "$work/summary.json"
  exit 0
fi

jq -r '
  def r1: (. * 10 | round) as $t | "\($t / 10 | floor).\($t % 10)";
  def pad($n): . + ([range(0; [$n - length, 0] | max)] | map(" ") | add // "");
  def row($name; $x): "  \($name | pad(46)) \($x.median_us | r1 | pad(8)) \($x.p99_us | r1 | pad(8)) \($x.mean_us | r1 | pad(8))";
  .ours as $o | .ddsperf as $b | .ddsperf_waitset_reply_size as $m |
  "DDS round trip on loopback, 2 processes each (\(.machine.cpus) CPUs, load \(.machine.loadavg))",
  "  \("round trip, us" | pad(46)) \("median" | pad(8)) \("p99" | pad(8)) \("mean" | pad(8))",
  row("swarmproof: ProofQuery -> ProofReply verified"; $o.rtt) +
    " \($o.rtt.count) queries, \($o.ops) ops, max \($o.rtt.max_us | r1)",
  row("swarmproof unsealed (before the trust boundary)"; .unauthenticated[0].rtt) + " before",
  row("swarmproof unsealed (before the trust boundary)"; .unauthenticated[1].rtt) + " after",
  row("ddsperf ping/pong: listener, 12 B (baseline)"; $b) +
    " \($b.round_trips) round trips, max \($b.max_us | r1)",
  row("ddsperf ping/pong: waitset, \($m.size) B"; $m) +
    " \($m.round_trips) round trips, max \($m.max_us | r1)",
  "  ratio of medians, ours / ddsperf baseline: \(.ratio_median * 100 | round / 100)x; goal <= \(.goal_ratio)x: \(if .goal_met then "MET" else "NOT MET" end)" +
    " (ours / ddsperf waitset \($m.size) B: \(.ratio_median_vs_waitset_reply_size * 100 | round / 100)x)",
  "  authenticated / unsealed (mean of the two medians): \(.ratio_authenticated * 100 | round / 100)x; goal <= 1.5x: \(if .goal_authenticated_met then "MET" else "NOT MET" end)",
  "  per message (in process, medians, us): Ed25519 sign \($o.primitives.ed25519_sign.median_us | r1), check \($o.primitives.ed25519_check.median_us | r1);" +
    " reply MAC \($o.primitives.mac_reply.median_us | r1), check \($o.primitives.check_mac_reply.median_us | r1);" +
    " 600 B box seal \($o.primitives.box_perception_600B.median_us | r1), open \($o.primitives.open_perception_600B.median_us | r1);" +
    " bytes added: \($o.primitives.reply_seal_bytes) B per MACed sample, \($o.primitives.beacon_seal_bytes) B per signed one",
  "  a forged box under a known serial and a new session costs its receiver \($o.primitives.forged_box_new_session.median_us | r1) us before it is refused" +
    " (the X25519 agreement kept per peer; per session it would add \($o.primitives.x25519_agreement.median_us | r1) us:" +
    " x\(($o.primitives.forged_box_new_session.median_us / ($o.primitives.forged_box_new_session.median_us + $o.primitives.x25519_agreement.median_us)) * 1000 | round / 1000) of that)",
  "  ours, medians (us): encode+write \($o.breakdown.write.median_us | r1), wait for the reply \($o.breakdown.wait.median_us | r1)" +
    " (of which the prover, wake-up -> reply written: \(if $o.prover then ($o.prover.service.median_us | r1) else "?" end))," +
    " take+decode \($o.breakdown.take_decode.median_us | r1), verify \($o.breakdown.verify.median_us | r1)",
  "  proof on the wire: ProofReply \($o.wire.reply_bytes) B serialised (Cyclone: \($o.wire.reply_serdata_bytes // "?") B; \($o.wire.mean_path_hashes) path hashes)," +
    " ProofQuery \($o.wire.query_bytes) B; one datagram each way, +88 B RTPS, +28 B IP/UDP",
  "  ddsperf prints half round trips, doubled here (check: 2 x mean x count per 1 s interval = \($b.seconds_accounted_per_interval) s, \($m.seconds_accounted_per_interval) s)"
' "$work/summary.json"
