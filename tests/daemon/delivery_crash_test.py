"""The foraging crash window: a swarmd dies after the bridge
applied its release and before it saw the next Perception. Real swarmd
processes and a real sim-bridge in lockstep, over DDS on loopback.

Robot 1 runs swarmd-tampered --crash-after-release: an honest robot whose
daemon kills itself (SIGKILL) right after it wrote its first MotionCommand
carrying a release, before it takes the next Perception (a hook in the
daemon, not a sleep). Its state file then holds no record of that delivery
and the world has consumed the task. It is restarted as plain swarmd with
the same state dir and credential; the bridge, which keeps telling a robot
what it delivered until the robot acknowledges it, tells the fresh daemon,
which records the operation, persists it and acknowledges.

Checked: robot 1 died at its release with the operation not persisted; the
restarted robot logs that it performed that operation and acknowledged the
delivery, and the bridge that it read the acknowledgement; the mission
completes: every robot at i = n, each colour delivered once, in mission
order.

usage: delivery_crash_test.py BIN_DIR MISSIONS_DIR DOMAIN
environment: DELIVERY_CRASH_TEST_KEEP=DIR keeps the logs.
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

from swarm_harness import LockstepRun, enroll_lockstep_swarm, read_state_index, wait_on_progress

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]

ROBOTS = 3
CRASHING = 1                    # the robot whose daemon dies at its release
MISSION = "foraging-4.json"
SEED = 11
ANSWER_TIMEOUT_MS = 500         # a dead robot stalls the bridge this long
CRASH_BY_S = 120                # robot 1 must have released (and died) by then (generous: under load)
STALL_S = 60                    # the mission fails if no robot's index moves this long
LIMIT_S = 200                   # and must be complete by then whatever the load (ctest's TIMEOUT is above)

with open(os.path.join(MISSIONS_DIR, MISSION)) as f:
    COLOURS = json.load(f)["foraging"]["colours"]
N = len(COLOURS)


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except FileNotFoundError:
        return ""


class DeliveryCrashTest(unittest.TestCase):
    def setUp(self):
        keep = os.environ.get("DELIVERY_CRASH_TEST_KEEP")
        self.tmp = None if keep else tempfile.TemporaryDirectory(prefix="delivery-crash-test-")
        self.d = keep or self.tmp.name
        os.makedirs(self.d, exist_ok=True)
        self.run = LockstepRun(BIN_DIR, DOMAIN, self.d, SEED, ROBOTS, COLOURS, ANSWER_TIMEOUT_MS)

    def tearDown(self):
        self.run.close()
        if self.tmp:
            self.tmp.cleanup()

    def test_a_daemon_killed_right_after_its_release_records_the_operation_on_restart(self):
        run = self.run
        ctx = "logs in %s" % self.d
        tree = enroll_lockstep_swarm(run.ctl, run.path, ROBOTS, os.path.join(MISSIONS_DIR, MISSION))
        for r in range(1, ROBOTS + 1):
            if r == CRASHING:
                run.start_robot(r, "swarmd-tampered", ["--crash-after-release"])
            else:
                run.start_robot(r)
        # The whole tree in the announcement (not push's default, the head
        # and chunks), so that a restart from a whole-tree announcement
        # stays driven end to end: crash_test restarts robots on a head.
        push = subprocess.run([run.ctl, "push", tree, "--key", run.path("operator.key"), "--version", "1",
                               "--domain", str(DOMAIN), "--wait-robots", str(ROBOTS), "--linger-ms", "500",
                               "--whole-tree"],
                              capture_output=True, text=True, timeout=90)
        self.assertEqual(push.returncode, 0, push.stderr)
        deadline = time.time() + 30
        while time.time() < deadline and any(read_state_index(run.state(r)) != 0 for r in run.incarnation):
            time.sleep(0.1)
        for r in run.incarnation:
            self.assertEqual(read_state_index(run.state(r)), 0, "robot %d holds the mission (%s)" % (r, ctx))

        run.start_bridge(resume=False)
        bridge_log = run.bridge_log()
        t0 = time.time()

        # Robot 1 dies by its own hand at its first release.
        p = run.robots[CRASHING]
        while p.poll() is None and time.time() - t0 < CRASH_BY_S:
            time.sleep(0.05)
        self.assertIsNotNone(p.poll(), "robot %d never released within %d s (%s)" % (CRASHING, CRASH_BY_S, ctx))
        self.assertEqual(p.returncode, -signal.SIGKILL, read(run.log_path(CRASHING))[-2000:])
        self.assertIn("crash-after-release: the release is written", read(run.log_path(CRASHING, 1)))
        persisted = read_state_index(run.state(CRASHING))
        self.assertIsNotNone(persisted, ctx)
        # The bridge applied the release: it logs the delivery by robot 1.
        deadline = time.time() + 10
        m = None
        while m is None and time.time() < deadline:
            m = re.search(r"robot %d delivered (\S+) at tick (\d+)" % CRASHING, read(bridge_log))
            time.sleep(0.05)
        self.assertIsNotNone(m, "the bridge applied robot %d's release (%s)" % (CRASHING, ctx))
        colour = m.group(1)
        k = COLOURS.index(colour)
        self.assertEqual(persisted, k, "robot %d died before it recorded operation %d (%s)" % (CRASHING, k, ctx))
        del run.robots[CRASHING]
        time.sleep(1.0)  # the bridge gives up waiting for it meanwhile

        # The same robot again: plain swarmd, same state dir and credential.
        run.start_robot(CRASHING)
        indices = lambda: tuple(read_state_index(run.state(r)) for r in sorted(run.incarnation))
        why = wait_on_progress(lambda: all(i == N for i in indices()), indices, STALL_S, LIMIT_S)
        now = {r: read_state_index(run.state(r)) for r in run.incarnation}
        self.assertIsNone(why, "the mission did not complete (%s): state files %s (%s)" % (why, now, ctx))

        log = read(run.log_path(CRASHING, 2))
        self.assertRegex(log, r"resumed mission \w+ version 1: i = %d/%d" % (k, N), ctx)
        self.assertIn("performed operation %d (i = %d/%d)" % (k, k + 1, N), log, ctx)
        self.assertIn("acknowledged the bridge's delivery of %s (i = %d/%d)" % (colour, k + 1, N), log, ctx)
        self.assertIn("robot %d acknowledged its delivery of %s" % (CRASHING, colour), read(bridge_log), ctx)

        # Stop the bridge so that it writes its record.
        run.bridge.send_signal(signal.SIGTERM)
        run.bridge.wait(timeout=20)
        run.bridge = None
        record = json.loads(read(run.path("world.json")))
        self.assertEqual([d["colour"] for d in record["deliveries"]], COLOURS, ctx)
        self.assertEqual([d["robot"] for d in record["deliveries"] if d["colour"] == colour], [CRASHING], ctx)
        print("delivery_crash_test: robot %d died right after releasing %s (operation %d of %d), restarted, recorded "
              "it and acknowledged; mission complete after %.1f s wall" % (CRASHING, colour, k, N, time.time() - t0),
              flush=True)


if __name__ == "__main__":
    unittest.main(verbosity=2)
