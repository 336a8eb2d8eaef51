"""tools/tracker-example.py, the example tracker client: a CSV in millimetres
and degrees becomes version-1 pose lines that the real `sim-bridge
--tracker` takes (none refused, the last pose where the CSV puts it, in
metres); command lines sent to its --commands address are printed, those of
another version refused; a bad CSV stops it with the row's line number
before anything is sent. Loopback only; one DDS domain id (given).

usage: tracker_example_test.py BIN_DIR TOOLS_DIR DOMAIN
"""
import json
import os
import signal
import socket
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "daemon"))
from swarm_harness import Swarm  # noqa: E402

BIN_DIR, TOOLS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
PYTHON = "/usr/bin/python3"  # Debian's: the script must need nothing else
SCRIPT = os.path.join(TOOLS_DIR, "tracker-example.py")
# Fixed ports below 7400 (DDS owns 7400 and up), apart from other tests'.
TRACKER_PORT = 6926
COMMAND_PORT = 6976


class TrackerExampleTest(unittest.TestCase):
    def setUp(self):
        # The harness's operator key and enrolled bridge, in a directory of
        # its own; no robot is started.
        self.swarm = Swarm(BIN_DIR, os.path.join(TOOLS_DIR, "..", "missions"), DOMAIN)
        self.path = self.swarm.path

    def tearDown(self):
        self.swarm.close()

    def write_csv(self, rows):
        with open(self.path("poses.csv"), "w") as f:
            f.write("\n".join(rows) + "\n")
        return self.path("poses.csv")

    def test_a_csv_reaches_the_bridge_as_poses(self):
        # 2 robots x 10 frames, 100 ms apart, in mm and degrees, with an
        # extra column, columns in the tracker's own order.
        rows = ["robot,t,theta,x,y,quality"]
        for k in range(10):
            for robot in (1, 2):
                rows.append("%d,%d,90,%d,%d,0.9" % (robot, 5000 + 100 * k, 500 + 50 * k, 500 * robot))
        csv_path = self.write_csv(rows)
        dump = subprocess.run([PYTHON, SCRIPT, csv_path, "--scale", "0.001", "--degrees", "--dump"],
                              capture_output=True, text=True, timeout=30)
        self.assertEqual(dump.returncode, 0, dump.stderr)
        lines = [json.loads(line) for line in dump.stdout.splitlines()]
        self.assertEqual(len(lines), 20)
        self.assertTrue(all(p["version"] == 1 for p in lines))
        self.assertAlmostEqual(lines[-1]["x"], 0.95)
        self.assertAlmostEqual(lines[-1]["theta"], 1.5707963, places=6)

        record = self.path("record.json")
        with open(self.path("bridge.log"), "w") as log:
            bridge = subprocess.Popen(
                [os.path.join(BIN_DIR, "sim-bridge"), "--tracker", "--domain", str(DOMAIN), "--robots", "2",
                 "--tracker-listen", "127.0.0.1:%d" % TRACKER_PORT, "--command-to", "127.0.0.1:%d" % COMMAND_PORT,
                 "--wait-robots-ms", "0", "--speed", "4", "--record", record, "--record-every", "1",
                 "--credential", self.path("credentials", "bridge")],
                stdout=log, stderr=subprocess.STDOUT)
        try:
            time.sleep(0.3)  # the bridge binds its socket at start-up
            r = subprocess.run([PYTHON, SCRIPT, csv_path, "--to", "127.0.0.1:%d" % TRACKER_PORT, "--speed", "4",
                                "--scale", "0.001", "--degrees"], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("sent 20 poses", r.stderr)
            time.sleep(0.3)  # a few ticks to take the last frame
        finally:
            bridge.send_signal(signal.SIGTERM)
            code = bridge.wait(timeout=10)
        with open(self.path("bridge.log")) as f:
            bridge_log = f.read()
        self.assertEqual(code, 0, bridge_log)
        self.assertNotIn("without \"version\"", bridge_log)
        with open(record) as f:
            rec = json.load(f)
        self.assertEqual(rec["tracker_lines_ok"], 20, bridge_log)
        self.assertEqual(rec["tracker_lines_bad"], 0, bridge_log)
        self.assertEqual(rec["tracker_datagrams"], 10, bridge_log)  # one per frame
        last = rec["trajectories"][1]["points"][-1]
        self.assertAlmostEqual(last[1], 0.95)
        self.assertAlmostEqual(last[2], 1.0)

    def test_commands_are_printed_and_other_versions_refused(self):
        csv_path = self.write_csv(["t,robot,x,y,theta", "0,1,0.3,0.4,0"])
        p = subprocess.Popen([PYTHON, SCRIPT, csv_path, "--to", "127.0.0.1:%d" % TRACKER_PORT, "--commands",
                              "127.0.0.1:%d" % COMMAND_PORT, "--linger", "1.5"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        good = '{"version":1,"robot":1,"tick":7,"v":0.1,"omega":0.0,"action":"none","colour":"","x":0.0,"y":0.0}'
        later = good.replace('"version":1', '"version":2')
        time.sleep(0.5)
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for line in (good, later):
                s.sendto((line + "\n").encode(), ("127.0.0.1", COMMAND_PORT))
        out, err = p.communicate(timeout=30)
        self.assertEqual(p.returncode, 0, err)
        self.assertEqual(out.splitlines(), [good])
        self.assertIn("version 2 refused", err)
        self.assertIn("1 command lines received, 1 refused", err)

    def test_a_bad_row_stops_it_before_sending(self):
        for rows, why in ((["t,robot,x,y,theta", "0,1,0.3,0.4,0", "100,one,0.3,0.4,0"], ":3: robot 'one'"),
                          (["t,robot,x,y,theta", "0,1,0.3,nan,0"], ":2: y is not finite"),
                          (["t,robot,x,y", "0,1,0.3,0.4"], "no column theta")):
            r = subprocess.run([PYTHON, SCRIPT, self.write_csv(rows), "--to", "127.0.0.1:%d" % TRACKER_PORT],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(why, r.stderr)
            self.assertNotIn("sent", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]])
