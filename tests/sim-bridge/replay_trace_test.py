"""tools/replay-trace.py against the real `sim-bridge --tracker`: a trace
with good and garbage lines, replayed at its pace (sped up), reaches the
bridge, which counts the lines and records the poses; a record turns back
into a trace. No robots play over DDS (the bridge does not need them to take
poses). Loopback only, one DDS domain id (given), bounded waits.

usage: replay_trace_test.py BIN_DIR TOOLS_DIR DOMAIN
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, TOOLS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])


# Fixed ports below 7400: every port from 7400 up belongs to some DDS domain
# (7400 + 250 x domain + ...), so an ephemeral port can receive the RTPS
# discovery of a test running in parallel.
TRACKER_PORT = 6916
COMMAND_PORT = 6966


class ReplayTraceTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="replay-trace-test-")
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def test_replays_a_trace_at_its_pace_into_the_bridge(self):
        port = TRACKER_PORT
        record = self.path("record.json")
        log = open(self.path("bridge.log"), "w")
        ctl = os.path.join(BIN_DIR, "swarmctl")
        subprocess.run([ctl, "keygen", "-o", self.path("op")], check=True, capture_output=True)
        subprocess.run([ctl, "enroll", "--key", self.path("op.key"), "--role", "bridge", "--out", self.path("bridge")],
                       check=True, capture_output=True)
        bridge = subprocess.Popen(
            [os.path.join(BIN_DIR, "sim-bridge"), "--tracker", "--domain", str(DOMAIN), "--robots", "2",
             "--tracker-listen", "127.0.0.1:%d" % port, "--command-to", "127.0.0.1:%d" % COMMAND_PORT,
             "--wait-robots-ms", "0", "--speed", "4", "--record", record, "--record-every", "1",
             "--credential", self.path("bridge")],
            stdout=log, stderr=subprocess.STDOUT)
        try:
            # 2 robots x 20 poses, 100 ms apart (2 s of trace), 3 garbage
            # lines, a comment and a blank line (skipped by the script).
            lines = ["# a comment", ""]
            for k in range(20):
                for robot in (1, 2):
                    lines.append(json.dumps({"robot": robot, "x": 0.5 + 0.05 * k, "y": 0.5 * robot, "theta": 0.1 * k,
                                             "t": 1000 + 100 * k}))
                if k == 5:
                    lines += ["garbage", '{"robot": 3, "x": 1, "y": 1, "theta": 0, "t": 1500}', "{"]
            with open(self.path("trace.jsonl"), "w") as f:
                f.write("\n".join(lines) + "\n")
            time.sleep(0.3)  # the bridge binds its socket at start-up
            started = time.monotonic()
            r = subprocess.run([sys.executable, os.path.join(TOOLS_DIR, "replay-trace.py"), self.path("trace.jsonl"),
                                "--to", "127.0.0.1:%d" % port, "--speed", "4"],
                               capture_output=True, text=True, timeout=30)
            took = time.monotonic() - started
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("sent 43 lines (2 without a time)", r.stderr)
            # 1.9 s of trace at x4: about 0.5 s.
            self.assertGreater(took, 0.4)
            self.assertLess(took, 10)
            time.sleep(0.3)  # a few ticks (25 ms each) to take the last poses
        finally:
            bridge.send_signal(signal.SIGTERM)
            code = bridge.wait(timeout=10)
            log.close()
        with open(self.path("bridge.log")) as f:
            bridge_log = f.read()
        self.assertEqual(code, 0, bridge_log)
        with open(record) as f:
            rec = json.load(f)
        self.assertEqual(rec["mode"], "tracker")
        self.assertEqual(rec["tracker_lines_ok"], 40, bridge_log)
        self.assertEqual(rec["tracker_lines_bad"], 3, bridge_log)
        last = rec["trajectories"][0]["points"][-1]
        self.assertAlmostEqual(last[1], 0.5 + 0.05 * 19)
        self.assertAlmostEqual(last[2], 0.5)

        # The record turns back into a trace, in time order, with headings.
        r = subprocess.run([sys.executable, os.path.join(TOOLS_DIR, "replay-trace.py"), record, "--from-record",
                            "--dump"], capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 0, r.stderr)
        poses = [json.loads(line) for line in r.stdout.splitlines()]
        self.assertEqual(len(poses), sum(len(t["points"]) for t in rec["trajectories"]))
        self.assertEqual([p["t"] for p in poses], sorted(p["t"] for p in poses))
        self.assertEqual({p["robot"] for p in poses}, {1, 2})
        ones = [p for p in poses if p["robot"] == 1]
        # Robot 1's trajectory starts at its first tracker pose (before that
        # the bridge has no pose of it to record) and heads along +x.
        self.assertGreaterEqual(ones[0]["x"], 0.5, ones[:3])
        self.assertLessEqual(ones[0]["x"], 0.65, ones[:3])  # a tick may take in several lines under load
        self.assertAlmostEqual(ones[0]["y"], 0.5)
        for p in ones:
            self.assertAlmostEqual(p["theta"], 0.0, places=6, msg=ones)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]])
