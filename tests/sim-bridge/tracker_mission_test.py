"""A recorded tracker trace, replayed through sim-bridge's tracker socket,
drives a real swarmd (running the foraging controller on the bridge's
perceptions) through a whole mission: the real-robot set-up of the paper
(S2), with the trace in place of the robots and the camera.

usage: tracker_mission_test.py BIN_DIR TOOLS_DIR MISSIONS_DIR TRACE DOMAIN
"""
import json
import os
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, TOOLS_DIR, MISSIONS_DIR, TRACE, DOMAIN = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5])
del sys.argv[1:6]
TRACKER_PORT, COMMAND_PORT = 6918, 6968  # below 7400: no DDS domain uses them


class TrackerMissionTest(unittest.TestCase):
    def test_replayed_trace_completes_the_mission(self):
        with tempfile.TemporaryDirectory(prefix="tracker-mission-") as d:
            ctl = os.path.join(BIN_DIR, "swarmctl")
            subprocess.run([ctl, "keygen", "-o", os.path.join(d, "op")], check=True, capture_output=True)
            for args in (["--role", "robot", "--id", "1", "--out", os.path.join(d, "robot-1")],
                         ["--role", "bridge", "--out", os.path.join(d, "bridge")]):
                subprocess.run([ctl, "enroll", "--key", os.path.join(d, "op.key")] + args, check=True,
                               capture_output=True)
            tree = os.path.join(d, "f2.tree")
            subprocess.run([ctl, "mission", "encode", os.path.join(MISSIONS_DIR, "foraging-2.json"), "-o", tree],
                           check=True, capture_output=True)
            procs = []
            try:
                with open(os.path.join(d, "swarmd.log"), "w") as log:
                    procs.append(subprocess.Popen(
                        [os.path.join(BIN_DIR, "swarmd"), "--id", "1", "--domain", str(DOMAIN), "--credential",
                         os.path.join(d, "robot-1"), "--controller", "foraging", "--log-level", "debug"],
                        stdout=log, stderr=subprocess.STDOUT))
                r = subprocess.run([ctl, "push", tree, "--key", os.path.join(d, "op.key"), "--domain", str(DOMAIN),
                                    "--wait-robots", "1", "--linger-ms", "500"], capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(os.path.join(d, "bridge.log"), "w") as log:
                    procs.append(subprocess.Popen(
                        [os.path.join(BIN_DIR, "sim-bridge"), "--domain", str(DOMAIN), "--robots", "1", "--tracker",
                         "--mission-kind", "foraging", "--tasks", "green@0,0;magenta@4,4", "--speed", "2",
                         "--tracker-listen", "127.0.0.1:%d" % TRACKER_PORT,
                         "--command-to", "127.0.0.1:%d" % COMMAND_PORT, "--record", os.path.join(d, "world.json"),
                         "--credential", os.path.join(d, "bridge")],
                        stdout=log, stderr=subprocess.STDOUT))
                # The trace starts once the bridge has matched the robot and
                # believes its credential (a fixed sleep raced with it under load).
                deadline = time.time() + 60
                while time.time() < deadline:
                    with open(os.path.join(d, "bridge.log")) as f:
                        if "matched and enrolled" in f.read():
                            break
                    time.sleep(0.1)
                subprocess.run([sys.executable, os.path.join(TOOLS_DIR, "replay-trace.py"), TRACE, "--to",
                                "127.0.0.1:%d" % TRACKER_PORT, "--speed", "2", "--quiet"], check=True, timeout=120)
                deadline, status = time.time() + 30, {}
                while time.time() < deadline:
                    out = subprocess.run([ctl, "status", "--once", "--json", "--domain", str(DOMAIN), "--listen-ms",
                                          "800", "--operator-key", os.path.join(d, "op.pub")], capture_output=True,
                                         text=True).stdout
                    rows = {r["robot"]: r for r in json.loads(out)["robots"]}
                    status = rows.get(1, {})
                    if status.get("index") == 2:
                        break
                self.assertEqual(status.get("index"), 2, "the robot completed both operations: %s" % status)
                self.assertEqual(status.get("operations_performed"), 2)
            finally:
                for p in reversed(procs):
                    p.terminate()
                    p.wait(timeout=10)
            with open(os.path.join(d, "world.json")) as f:
                world = json.load(f)
            self.assertEqual([x["colour"] for x in world["deliveries"]], ["green", "magenta"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
