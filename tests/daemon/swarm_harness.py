"""A harness for multi-process swarm tests: real swarmd processes talking over
real Cyclone DDS on loopback, driven and observed with swarmctl.

Each test uses its own DDS domain id, so tests can run in parallel.
"""
import json
import os
import signal
import subprocess
import tempfile
import time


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
        for robot in list(self.procs):
            p = self.procs.pop(robot)
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.tmp.cleanup()
