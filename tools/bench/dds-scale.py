#!/usr/bin/env python3
"""The DDS swarm's cost per daemon against the swarm's size, at a fixed
density: `swarmctl run` with R swarmd processes in an arena of side
2.5 m x sqrt(R / 16) (the paper's 16 robots in 2.5 m), foraging with n = 8
in lockstep, the Time Cap cut to --sim-s simulated seconds (the runs are
timed, not finished).

Each run happens in a network namespace of its own, made and removed here,
whose loopback carries nothing else, so its nftables counters are the run's
traffic alone. Cyclone DDS sends discovery (SPDP, SEDP) to a participant's
even unicast port (7400 + 250 x domain + 10 + 2i) and data to the odd one
beside it, so the parity of the destination port splits the two.

Per size it prints: the wall time from the push until every robot was seen
holding the mission (discovery included); the bridge's wait for its robots
to match (its discovery of them); the world's wall ms per tick (from its
first tick: without the wait before it, which is discovery's, for a build
whose bridge records the two apart); each daemon's CPU
per simulated second while the world ran (mean and max over the daemons,
from swarmctl run's record); the bridge's; and UDP bytes per robot, discovery
for the whole run and data per simulated second, over the whole run and
from the world's first tick on (world_data_*: without discovery, the push
and the credentials, most of a short run's data at 100 robots). With --before-bin DIR the
same for another build's programs, in the same run.

  sudo /usr/bin/python3 tools/bench/dds-scale.py [--bin build/bin] [--before-bin DIR]
       [--sizes 16,32,64,100] [--sim-s 60] [--seed 1] [--domain 7] [--cell-size M]
       [--radio dds|bridge] [--before-radio dds|bridge] [--tree chunks|whole]
       [--before-tree chunks|whole] [--speed X] [--json]

--speed X runs every size's world in real time x X (`swarmctl run --speed
X`) rather than in lockstep, as fast as the machine goes: in lockstep the
16-robot world runs ten times faster than the 100-robot one on two cores,
so what a daemon spends per wall second (DDS's timers, statuses) weighs
ten times less per simulated second there. A real robot runs at x1.

--cell-size M gives every run `swarmctl run --cell-size M` (DDS partition
cells of M metres); without it each build uses its own default. --radio
MODE gives this build's runs `swarmctl run --radio MODE` (dds: beacons on
the Beacon topic; bridge: by the bridge's radio, to the robots in range
only), --before-radio MODE the other build's; without them each build's
default. The same build twice compares the two:

  sudo /usr/bin/python3 tools/bench/dds-scale.py --radio bridge --before-bin build/bin --before-radio dds

--tree chunks|whole (and --before-tree) hands the tree over in chunks
(`swarmctl run --chunks`, the default) or whole in the announcement
(`--whole-tree`, which older builds did without a flag: give those none).

Needs root (ip netns, nft). Writes only under a temporary directory.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def sh(*args, check=True, **kw):
    return subprocess.run(list(args), check=check, capture_output=True, text=True, **kw)


class Namespace:
    """A network namespace with loopback up and two nftables counters."""

    def __init__(self, name):
        self.name = name

    def __enter__(self):
        sh("ip", "netns", "add", self.name)
        try:
            self.run("ip", "link", "set", "lo", "up")
            rules = ("table inet swbench {\n chain out {\n  type filter hook output priority 0; policy accept;\n"
                     "  udp dport & 1 == 0 counter comment \"discovery\"\n"
                     "  udp dport & 1 == 1 counter comment \"data\"\n }\n}\n")
            self.run("nft", "-f", "-", input=rules)
        except BaseException:
            sh("ip", "netns", "del", self.name, check=False)
            raise
        return self

    def __exit__(self, *exc):
        sh("ip", "netns", "del", self.name, check=False)

    def run(self, *args, check=True, **kw):
        return sh("ip", "netns", "exec", self.name, *args, check=check, **kw)

    def counters(self):
        out = json.loads(self.run("nft", "-j", "list", "chain", "inet", "swbench", "out").stdout)
        got = {}
        for item in out["nftables"]:
            rule = item.get("rule")
            if not rule:
                continue
            for e in rule["expr"]:
                if "counter" in e:
                    got[rule["comment"]] = e["counter"]
        return got


def measure(bin_dir, robots, sim_s, seed, domain, work, cell_size=None, radio=None, speed=None, tree=None):
    side = 2.5 * math.sqrt(robots / 16.0)
    out = os.path.join(work, "run-%d" % robots)
    shutil.rmtree(out, ignore_errors=True)
    with Namespace("swbench-%d-%d" % (os.getpid(), robots)) as ns:
        cmd = [os.path.join(bin_dir, "swarmctl"), "run", "--mission", os.path.join(ROOT, "missions", "foraging-8.json"),
               "--robots", str(robots), "--seed", str(seed), "--arena-side", "%.6f" % side, "--time-cap-s",
               str(sim_s), "--domain", str(domain), "--out", out, "--json", "--quiet", "--timeout-s", "1800"]
        if cell_size is not None:
            cmd += ["--cell-size", "%g" % cell_size]
        if radio is not None:
            cmd += ["--radio", radio]
        if tree is not None:
            cmd += ["--chunks" if tree == "chunks" else "--whole-tree"]
        if speed is not None:
            cmd += ["--speed", "%g" % speed]
        # The counters at the world's first tick too: the data per simulated
        # second of the world alone, without discovery, the push and the
        # credentials, which at 20 simulated seconds and 100 robots are most
        # of the run's data traffic.
        proc = subprocess.Popen(["ip", "netns", "exec", ns.name] + cmd, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        at_world = None
        first_log = os.path.join(out, "swarmd-1.log")
        while at_world is None and proc.poll() is None:
            try:
                with open(first_log) as f:
                    if "bridge's clock from now on" in f.read():
                        at_world = ns.counters()
            except OSError:
                pass
            time.sleep(0.1)
        stdout, stderr = proc.communicate()
        r = subprocess.CompletedProcess(cmd, proc.returncode, stdout, stderr)
        c = ns.counters()
        try:
            rec = json.loads(r.stdout)
        except ValueError:
            # A run that did not get as far as the world (e.g. not every
            # robot was seen holding the mission) is a row of its own.
            why = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "exit %d" % r.returncode
            return {"robots": robots, "arena_side_m": round(side, 3), "failed": why,
                    "discovery_bytes_per_robot": c["discovery"]["bytes"] / robots,
                    "discovery_packets_per_robot": c["discovery"]["packets"] / robots}
    ticks = rec["simulated_s"] * 10  # 100 ms ticks
    cpu = rec.get("daemon_cpu_per_sim_s") or {"mean": float("nan"), "max": float("nan")}
    return {
        "robots": robots,
        "arena_side_m": round(side, 3),
        "finished": rec["finished"],
        "simulated_s": rec["simulated_s"],
        "mission_held_s": rec.get("mission_held_s"),
        "dds_cell_size_m": rec.get("dds_cell_size_m", cell_size),
        "radio": rec.get("radio", "dds"),
        "tree": tree,
        "speed": speed,
        "bridge_matched_s": rec.get("bridge_matched_s"),
        # The world's own wall time: the bridge's wait for the robots is
        # discovery's (bridge_matched_s), not the ticks'.
        "wall_ms_per_tick": 1000.0 * (rec.get("world_wall_s") or rec["wall_s"]) / ticks if ticks else float("nan"),
        "daemon_cpu_per_sim_s_mean": cpu["mean"],
        "daemon_cpu_per_sim_s_max": cpu["max"],
        "bridge_cpu_per_sim_s": rec.get("bridge_cpu_s", float("nan")) / rec["simulated_s"],
        "discovery_bytes_per_robot": c["discovery"]["bytes"] / robots,
        "discovery_packets_per_robot": c["discovery"]["packets"] / robots,
        "data_bytes_per_robot_per_sim_s": c["data"]["bytes"] / robots / rec["simulated_s"],
        "data_packets_per_robot_per_sim_s": c["data"]["packets"] / robots / rec["simulated_s"],
        # From the world's first tick to the end of the run.
        "world_data_bytes_per_robot_per_sim_s":
            (c["data"]["bytes"] - at_world["data"]["bytes"]) / robots / rec["simulated_s"] if at_world else None,
        "world_data_packets_per_robot_per_sim_s":
            (c["data"]["packets"] - at_world["data"]["packets"]) / robots / rec["simulated_s"] if at_world else None,
        "app_bytes_per_robot_per_sim_s": rec["bytes_sent"] / robots / rec["simulated_s"],
    }


COLUMNS = [("robots", "%d"), ("arena_side_m", "%.2f"), ("mission_held_s", "%.1f"), ("bridge_matched_s", "%.1f"),
           ("wall_ms_per_tick", "%.1f"),
           ("daemon_cpu_per_sim_s_mean", "%.4f"), ("daemon_cpu_per_sim_s_max", "%.4f"),
           ("bridge_cpu_per_sim_s", "%.4f"), ("discovery_bytes_per_robot", "%.0f"),
           ("discovery_packets_per_robot", "%.0f"), ("data_bytes_per_robot_per_sim_s", "%.0f"),
           ("data_packets_per_robot_per_sim_s", "%.1f"), ("world_data_bytes_per_robot_per_sim_s", "%.0f"),
           ("world_data_packets_per_robot_per_sim_s", "%.1f")]


def table(title, rows):
    print("\n" + title)
    print("| " + " | ".join(c for c, _ in COLUMNS) + " | cpu x smallest |")
    print("|" + "---:|" * (len(COLUMNS) + 1))
    base = next((r["daemon_cpu_per_sim_s_mean"] for r in rows if "failed" not in r), None)
    for row in rows:
        cells = [(f % row[c]) if row.get(c) is not None else "-" for c, f in COLUMNS]
        ratio = "%.2f" % (row["daemon_cpu_per_sim_s_mean"] / base) if base and "failed" not in row else "-"
        print("| " + " | ".join(cells) + " | " + ratio + " |")
    for row in rows:
        if "failed" in row:
            print("%d robots: %s" % (row["robots"], row["failed"]))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"), help="the programs to measure")
    p.add_argument("--before-bin", help="another build's bin directory, measured in the same run")
    p.add_argument("--sizes", default="16,32,64,100")
    p.add_argument("--sim-s", type=float, default=60)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--domain", type=int, default=7, help="DDS domain id (inside the namespace: nothing else sees it)")
    p.add_argument("--cell-size", type=float, help="swarmctl run --cell-size for every run (default: each build's)")
    p.add_argument("--radio", choices=["dds", "bridge"], help="swarmctl run --radio for this build's runs")
    p.add_argument("--before-radio", choices=["dds", "bridge"], help="swarmctl run --radio for --before-bin's runs")
    p.add_argument("--tree", choices=["chunks", "whole"], help="the tree in chunks or whole, for this build's runs")
    p.add_argument("--before-tree", choices=["chunks", "whole"], help="the same for --before-bin's runs")
    p.add_argument("--speed", type=float,
                   help="run the world in real time x SPEED (swarmctl run --speed) instead of lockstep, at every size "
                        "the same pace")
    p.add_argument("--json", action="store_true", help="print the figures as JSON instead of tables")
    a = p.parse_args()
    if os.geteuid() != 0:
        raise SystemExit("dds-scale: needs root for ip netns and nft")
    sizes = [int(s) for s in a.sizes.split(",")]
    builds = [("this build", a.bin, a.radio, a.tree)] + (
        [("before", a.before_bin, a.before_radio, a.before_tree)] if a.before_bin else [])
    for _, b, _, _ in builds:
        for prog in ("swarmctl", "swarmd", "sim-bridge"):
            if not os.access(os.path.join(b, prog), os.X_OK):
                raise SystemExit("dds-scale: no %s in %s (build first: bash tools/build.sh)" % (prog, b))
    results = {}
    with tempfile.TemporaryDirectory(prefix="dds-scale-") as work:
        for name, b, radio, tree in builds:
            rows = []
            for r in sizes:
                if sys.stderr.isatty():
                    print("dds-scale: %s, %d robots" % (name, r), file=sys.stderr)
                rows.append(measure(b, r, a.sim_s, a.seed, a.domain, work, a.cell_size, radio, a.speed, tree))
            results[name] = rows
    load = open("/proc/loadavg").read().split()[:3]
    if a.json:
        print(json.dumps({"load": load, "sim_s": a.sim_s, "cell_size": a.cell_size, "speed": a.speed, "radio": a.radio,
                          "before_radio": a.before_radio, "tree": a.tree, "before_tree": a.before_tree,
                          "results": results}, indent=1))
        return
    print("load average at the end: %s; %g s simulated per run" % (" ".join(load), a.sim_s))
    for name, rows in results.items():
        table(name, rows)


if __name__ == "__main__":
    main()
