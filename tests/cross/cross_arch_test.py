"""An ARM swarmd (cross-built, run under qemu-user) and a native x86-64
swarmd in one swarm over DDS on loopback: what one architecture writes,
seals, proves or stores, the other reads.

1. Tree files: swarmctl of both architectures encodes the same mission to
   byte-identical trees with the same root.
2. Wire and proofs: the native robot completes the first half of the maze
   mission (sensor readings), the ARM robot learns it from the native one's
   proofs alone; the ARM robot completes the rest, the native one learns it
   from the ARM one's proofs; no proof is refused.
3. State files: each robot is stopped and its state directory given to the
   other architecture's swarmd (same robot id, same credential), which
   starts alone (no peer to resync from) at the same index and root.
4. Load: a lockstep foraging run with the native sim-bridge, robot 1 native
   and robot 2 ARM, for a fixed simulated time; each swarmd's CPU time and
   peak RSS per simulated second are printed (under qemu the figures are
   qemu's: translation included).

Parts 2 to 4 need threads under qemu-user, which hang at the first
pthread_create when qemu is given the cross toolchain's libc (-L
/usr/aarch64-linux-gnu) instead of the multiarch one (-L /, what
tools/cross-build.sh passes); so they first run a threaded probe (ARM
`swarmctl status`, which opens a DDS domain) killed after 30 s, and are
skipped, saying why, when it hangs.

Run by tools/cross-build.sh ARCH --test (not in the default suite: the cross
build takes minutes). Loopback only; one DDS domain id.

usage: cross_arch_test.py --native BIN --cross BIN --qemu QEMU --sysroot DIR --missions DIR --domain N
"""
import argparse
import filecmp
import json
import os
import signal
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "daemon"))
from swarm_harness import Swarm, terminate  # noqa: E402

ap = argparse.ArgumentParser()
for name in ("native", "cross", "qemu", "sysroot", "missions"):
    ap.add_argument("--" + name, required=True)
ap.add_argument("--domain", type=int, required=True)
ap.add_argument("--sim-seconds", type=float, default=60.0)
ARGS, REST = ap.parse_known_args()  # REST: unittest's own (a test name)


class CrossSwarm(Swarm):
    """The harness, with a choice of architecture per swarmd."""

    def command(self, program, arch):
        if arch == "native":
            return [os.path.join(ARGS.native, program)]
        return [ARGS.qemu, "-L", ARGS.sysroot, os.path.join(ARGS.cross, program)]

    def start_on(self, arch, robot, x, y, state=None, extra=()):
        args = self.command("swarmd", arch) + [
            "--id", str(robot), "--domain", str(self.domain),
            "--credential", self.enroll("robot-%d" % robot, "robot", robot, serial=robot),
            "--state-dir", state or self.path("state-%d" % robot), "--position", "%g,%g" % (x, y),
            "--comm-range", "1.0"] + (list(extra) or ["--log-level", "debug"])
        with open(self.path("swarmd-%d.log" % robot), "a") as log:
            self.procs[robot] = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
        return self.procs[robot]


def cpu_and_peak_rss(pid):
    """(user + system CPU seconds, peak RSS in KiB) of a live process."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    ticks = os.sysconf("SC_CLK_TCK")
    cpu = (int(fields[11]) + int(fields[12])) / ticks
    with open("/proc/%d/status" % pid) as f:
        hwm = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
    return cpu, hwm


_threads_work = None


def threads_work(swarm):
    """Whether the cross-built programs can start threads under this qemu."""
    global _threads_work
    if _threads_work is None:
        try:
            r = subprocess.run(swarm.command("swarmctl", "cross") + [
                "status", "--once", "--domain", str(ARGS.domain), "--listen-ms", "500",
                "--operator-key", swarm.path("operator.pub")], capture_output=True, timeout=30)
            _threads_work = r.returncode in (0, 1)
        except subprocess.TimeoutExpired:  # run() kills it (SIGKILL)
            _threads_work = False
    return _threads_work


class CrossArchTest(unittest.TestCase):
    def setUp(self):
        self.swarm = CrossSwarm(ARGS.native, ARGS.missions, ARGS.domain)
        if self._testMethodName != "test_0_tree_files_are_byte_identical" and not threads_work(self.swarm):
            self.skipTest("the cross-built programs hang at their first thread under this qemu-user "
                          "(a DDS domain never opens; is --sysroot the multiarch root, /?)")

    def tearDown(self):
        self.swarm.close()

    def ctl(self, arch, args):
        r = subprocess.run(self.swarm.command("swarmctl", arch) + args, capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return r.stdout

    def trees(self, mission):
        trees = {}
        for arch in ("native", "cross"):
            trees[arch] = self.swarm.path("%s-%s.tree" % (os.path.basename(mission), arch))
            self.ctl(arch, ["mission", "encode", mission, "-o", trees[arch]])
        self.assertTrue(filecmp.cmp(trees["native"], trees["cross"], shallow=False), "tree files differ")
        root = json.loads(self.ctl("cross", ["mission", "show", trees["native"], "--json"]))["root"]
        self.assertEqual(root, json.loads(self.ctl("native", ["mission", "show", trees["cross"], "--json"]))["root"])
        return trees, root

    def test_0_tree_files_are_byte_identical(self):
        for mission in ("maze.json", "foraging-8.json"):
            self.trees(os.path.join(ARGS.missions, mission))

    def test_1_proofs_and_state_files_cross_architectures(self):
        s = self.swarm
        mission = os.path.join(ARGS.missions, "maze.json")
        with open(mission) as f:
            readings = ["(%d,%d)" % (x, y) for x, y in json.load(f)["maze"]["order"]]
        n, half = len(readings), len(readings) // 2
        trees, root = self.trees(mission)

        s.start_on("native", 1, 0.3, 0.3)
        s.start_on("cross", 2, 0.5, 0.3)
        self.assertEqual(s.push(trees["cross"]).returncode, 0)
        s.wait_until(lambda st: all(r in st and st[r]["root"] == root for r in (1, 2)), timeout=90,
                     what="both robots hold the mission")
        for reading in readings[:half]:
            s.inject_sensor(1, reading)
        s.wait_until(lambda st: st[2]["index"] == half, timeout=90, what="the ARM robot learns the native one's half")
        for reading in readings[half:]:
            s.inject_sensor(2, reading)
        st = s.wait_until(lambda st: st[1]["index"] == n and st[2]["index"] == n, timeout=90,
                          what="the native robot learns the ARM one's half")
        for r in (1, 2):
            self.assertEqual(st[r]["proofs_rejected"], 0, r)
            self.assertGreaterEqual(st[r]["proofs_received"], half, r)
        self.assertEqual(st[1]["operations_performed"], half)
        self.assertEqual(st[2]["operations_performed"], n - half)

        # Each state directory to the other architecture, one robot at a time.
        for robot, arch in ((1, "cross"), (2, "native")):
            for r in list(s.procs):
                s.kill(r, signal.SIGTERM)
            s.start_on(arch, robot, 0.3, 0.3)
            st = s.wait_until(lambda st: robot in st, timeout=90, what="robot %d back on %s" % (robot, arch))
            self.assertEqual((st[robot]["index"], st[robot]["root"]), (n, root),
                             "robot %d's state, written by the other architecture" % robot)
        print("cross-architecture: trees identical, %d proofs each way, state files read both ways" % half,
              file=sys.stderr)

    def test_2_load_per_simulated_second(self):
        s = self.swarm
        with open(os.path.join(ARGS.missions, "foraging-2.json")) as f:
            colours = json.load(f)["foraging"]["colours"]
        tree = s.encode("foraging-2.json")
        extra = ["--controller", "foraging", "--actions", "carry to target", "--log-level", "info"]
        s.start_on("native", 1, 0.65, 1.25, extra=extra)
        s.start_on("cross", 2, 1.0, 1.25, extra=extra)
        # The mission first, then the world: lockstep starts as soon as both
        # robots are matched. qemu starts a swarmd in seconds.
        s.wait_until(lambda st: 1 in st and 2 in st, timeout=90, what="both robots up")
        push = s.swarmctl(["push", tree, "--key", s.path("operator.key"), "--version", "1", "--domain",
                           str(s.domain), "--wait-robots", "2", "--linger-ms", "500"], check=False, timeout=120)
        self.assertEqual(push.returncode, 0, push.stdout + push.stderr)
        bridge_log = open(s.path("bridge.log"), "w")
        before = {r: cpu_and_peak_rss(p.pid) for r, p in s.procs.items()}
        started = time.monotonic()
        bridge = subprocess.Popen(
            [os.path.join(ARGS.native, "sim-bridge"), "--domain", str(s.domain), "--robots", "2", "--seed", "7",
             "--mission-kind", "foraging", "--colours", ",".join(colours), "--lockstep", "--answer-timeout-ms",
             "2000", "--wait-robots-ms", "60000", "--time-cap-s", str(ARGS.sim_seconds), "--record",
             s.path("world.json"), "--credential", s.enroll("bridge", "bridge", serial=1000)],
            stdout=bridge_log, stderr=subprocess.STDOUT)
        try:
            while bridge.poll() is None and time.monotonic() - started < 900:
                time.sleep(0.05)
            # Right at the end of the run: the robots idle from now on.
            last = {r: cpu_and_peak_rss(p.pid) for r, p in s.procs.items()}
            self.assertEqual(bridge.wait(timeout=60), 0)
            wall = time.monotonic() - started
        finally:
            terminate([bridge])
            bridge_log.close()
        with open(s.path("world.json")) as f:
            record = json.load(f)
        sim_s = record["time_ms"] / 1000.0
        self.assertGreater(sim_s, 0)
        for r in (1, 2):
            self.assertGreater(record["robots"][r - 1]["answers"], 0.5 * record["ticks"], "robot %d kept up" % r)
        arch = os.path.basename(os.path.dirname(os.path.abspath(ARGS.cross))).replace("build-", "")
        for r, name in ((1, "x86-64 native"), (2, "%s under qemu-user" % arch)):
            cpu = last[r][0] - before[r][0]
            print("load: robot %d (%s): %.1f ms CPU per simulated second, peak RSS %.1f MiB "
                  "(%.0f simulated s, %d ticks, %.1f s wall, 2 robots, lockstep foraging)" %
                  (r, name, 1000 * cpu / sim_s, last[r][1] / 1024, sim_s, record["ticks"], wall), file=sys.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + REST, verbosity=2)
