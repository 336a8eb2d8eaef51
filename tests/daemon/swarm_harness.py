"""A harness for multi-process swarm tests: real swarmd processes talking over
real Cyclone DDS on loopback, driven and observed with swarmctl.

Each test uses its own DDS domain id, so tests can run in parallel.
"""
import hashlib
import json
import os
import signal
import struct
import subprocess
import tempfile
import time


def terminate(procs):
    """SIGTERM to every process, then waits for each (SIGKILL after 10 s)."""
    for p in procs:
        p.send_signal(signal.SIGTERM)
    for p in procs:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def read_state_index(path):
    """The index i a state file holds, or None when there is none or it is
    not a whole file (bad magic or checksum: layout in sync/mission_state.h)."""
    try:
        with open(path, "rb") as f:
            b = f.read()
    except FileNotFoundError:
        return None
    if len(b) < 56 + 32 or b[:8] != b"SWPSTATE" or hashlib.sha256(b[:-32]).digest() != b[-32:]:
        return None
    return struct.unpack_from("<Q", b, 48)[0]


def wait_on_progress(done, mark, stall_s, limit_s, poll_s=0.2):
    """Waits until done() holds, for as long as mark() keeps changing: gives
    up when mark() has not changed for stall_s, or after limit_s in all.
    Under load a run is slower, not stuck, so tests bound stalls, not
    durations. Returns None when done, else why it gave up."""
    start = last_change = time.time()
    last = mark()
    while not done():
        now = time.time()
        if now - start > limit_s:
            return "not done after the %d s limit" % limit_s
        m = mark()
        if m != last:
            last, last_change = m, now
        elif now - last_change > stall_s:
            return "no progress for %d s (after %.0f s)" % (stall_s, now - start)
        time.sleep(poll_s)
    return None


def maze_with(walls, whole):
    """The maze of `whole` (a parsed mission file) with only its first `walls`
    walls in build order."""
    m = json.loads(json.dumps(whole))
    maze = m["maze"]
    rows = [list(r.replace(" ", "")) for r in maze["matrix"]]
    for x, y in maze["order"][walls:]:
        rows[len(rows) - 1 - y][x] = "0"
    maze["matrix"] = ["".join(r) for r in rows]
    maze["order"] = maze["order"][:walls]
    m["name"] = "maze-%d" % walls
    return m


def enroll_lockstep_swarm(ctl, path, robots, mission_file):
    """For a swarm run by hand (swarmd processes and a sim-bridge started by
    the test): the operator's key at path("operator"), credentials for robots
    1..robots (serial = id) and the bridge (serial 1000) under
    path("credentials", name), and mission_file encoded to path("mission.tree"),
    which it returns."""
    subprocess.run([ctl, "keygen", "-o", path("operator")], check=True, capture_output=True)
    for name, role, rid in [("robot-%d" % r, "robot", r) for r in range(1, robots + 1)] + [("bridge", "bridge", None)]:
        args = [ctl, "enroll", "--key", path("operator.key"), "--role", role, "--out", path("credentials", name),
                "--serial", str(rid or 1000)]
        subprocess.run(args + (["--id", str(rid)] if rid else []), check=True, capture_output=True)
    tree = path("mission.tree")
    subprocess.run([ctl, "mission", "encode", mission_file, "-o", tree], check=True, capture_output=True)
    return tree


class Swarm:
    def __init__(self, bin_dir, missions_dir, domain):
        self.bin_dir = bin_dir
        self.missions_dir = missions_dir
        self.domain = domain
        self.tmp = tempfile.TemporaryDirectory(prefix="swarm-test-")
        self.dir = self.tmp.name
        self.procs = {}
        self.swarmctl(["keygen", "-o", self.path("operator")])
        self.swarmctl(["keygen", "-o", self.path("intruder")])
        # The bridge role, for `swarmctl inject` (robots believe poses and
        # sensor readings only from an enrolled bridge).
        self.enroll("bridge", "bridge", serial=1000)

    def enroll(self, name, role, robot_id=None, serial=None):
        """Enrolls one participant into credentials/NAME (once); returns the directory."""
        where = self.path("credentials", name)
        if not os.path.exists(os.path.join(where, "credential")):
            args = ["enroll", "--key", self.path("operator.key"), "--role", role, "--out", where]
            if robot_id is not None:
                args += ["--id", str(robot_id)]
            if serial is not None:
                args += ["--serial", str(serial)]
            self.swarmctl(args)
        return where

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def swarmctl(self, args, check=True, timeout=60):
        r = subprocess.run([os.path.join(self.bin_dir, "swarmctl")] + args, capture_output=True, text=True,
                           timeout=timeout)
        if check and r.returncode != 0:
            raise AssertionError("swarmctl %s failed (%d): %s%s" % (" ".join(args), r.returncode, r.stdout, r.stderr))
        return r

    def encode(self, mission, name="mission"):
        tree = self.path(name + ".tree")
        self.swarmctl(["mission", "encode", os.path.join(self.missions_dir, mission), "-o", tree])
        return tree

    def start(self, robot, x, y, comm_range=1.0, extra=(), program="swarmd"):
        state = self.path("state-%d" % robot)
        args = [os.path.join(self.bin_dir, program), "--id", str(robot), "--domain", str(self.domain),
                "--credential", self.enroll("robot-%d" % robot, "robot", robot, serial=robot),
                "--state-dir", state,
                "--position", "%g,%g" % (x, y), "--comm-range", str(comm_range), "--log-level", "debug"]
        args += list(extra)
        with open(self.path("swarmd-%d.log" % robot), "a") as log:
            self.procs[robot] = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
        return self.procs[robot]

    def kill(self, robot, sig=signal.SIGKILL):
        p = self.procs.pop(robot)
        p.send_signal(sig)
        p.wait(timeout=20)
        return p.returncode

    def push(self, tree, version=1, key="operator", extra=()):
        return self.swarmctl(["push", tree, "--key", self.path(key + ".key"), "--version", str(version),
                              "--domain", str(self.domain), "--linger-ms", "1500"] + list(extra), check=False)

    def inject_sensor(self, robot, reading):
        self.swarmctl(["inject", "sensor", "--domain", str(self.domain), "--robot", str(robot), "--credential",
                       self.path("credentials", "bridge"), reading])

    def status(self):
        r = self.swarmctl(["status", "--once", "--json", "--domain", str(self.domain), "--listen-ms", "1200",
                           "--operator-key", self.path("operator.pub")])
        return {row["robot"]: row for row in json.loads(r.stdout)["robots"]}

    def wait_until(self, predicate, timeout=40, what="condition"):
        deadline = time.time() + timeout
        last = None
        while time.time() < deadline:
            last = self.status()
            if predicate(last):
                return last
            time.sleep(0.3)
        raise AssertionError("timed out waiting for %s; last status: %s" % (what, json.dumps(last, indent=1)))

    def log(self, robot):
        with open(self.path("swarmd-%d.log" % robot)) as f:
            return f.read()

    def close(self):
        terminate(list(self.procs.values()))
        self.procs.clear()
        self.tmp.cleanup()


class LockstepRun:
    """One swarm run by hand in directory d (see enroll_lockstep_swarm): robots
    1..robots, each with a state dir and one log file per incarnation, and a
    sim-bridge in lockstep on `colours`, checkpointing every
    `checkpoint_every` ticks (None: no checkpoint)."""

    def __init__(self, bin_dir, domain, d, seed, robots, colours, answer_timeout_ms, checkpoint_every=None):
        self.bin_dir = bin_dir
        self.domain = domain
        self.d = d
        self.seed = seed
        self.robot_count = robots
        self.colours = colours
        self.answer_timeout_ms = answer_timeout_ms
        self.checkpoint_every = checkpoint_every
        self.robots = {}       # id -> Popen
        self.incarnation = {}  # id -> count of starts
        self.bridge = None
        self.bridge_starts = 0
        self.ctl = os.path.join(bin_dir, "swarmctl")

    def path(self, *p):
        return os.path.join(self.d, *p)

    def state(self, r):
        return self.path("state-%d" % r, "state.bin")

    def log_path(self, r, k=None):
        return self.path("swarmd-%d.%d.log" % (r, self.incarnation[r] if k is None else k))

    def start_robot(self, r, program="swarmd", extra=()):
        self.incarnation[r] = self.incarnation.get(r, 0) + 1
        args = [os.path.join(self.bin_dir, program), "--id", str(r), "--domain", str(self.domain), "--credential",
                self.path("credentials", "robot-%d" % r), "--state-dir", self.path("state-%d" % r), "--controller", "foraging",
                "--actions", "carry to target", "--seed", str(self.seed * 1000003 + r),
                "--position", "%g,%g" % (0.3 + 0.35 * r, 1.25), "--log-level", "info"] + list(extra)
        with open(self.log_path(r), "w") as log:
            self.robots[r] = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)

    def kill_robot(self, r):
        p = self.robots.pop(r)
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=20)

    def bridge_log(self, k=None):
        return self.path("sim-bridge.%d.log" % (self.bridge_starts if k is None else k))

    def start_bridge(self, resume):
        self.bridge_starts += 1
        args = [os.path.join(self.bin_dir, "sim-bridge"), "--domain", str(self.domain), "--robots",
                str(self.robot_count), "--seed", str(self.seed), "--mission-kind", "foraging", "--colours",
                ",".join(self.colours), "--lockstep", "--answer-timeout-ms", str(self.answer_timeout_ms),
                "--wait-robots-ms", "5000", "--record", self.path("world.json"), "--credential",
                self.path("credentials", "bridge")]
        if self.checkpoint_every is not None:
            args += ["--checkpoint", self.path("world.ckpt"), "--checkpoint-every", str(self.checkpoint_every)]
        if resume:
            args.append("--resume")
        with open(self.bridge_log(), "w") as log:
            self.bridge = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)

    def kill_bridge(self):
        self.bridge.send_signal(signal.SIGKILL)
        self.bridge.wait(timeout=20)
        self.bridge = None

    def close(self):
        procs = list(self.robots.values()) + ([self.bridge] if self.bridge else [])
        terminate(procs)
        self.robots.clear()
        self.bridge = None
