"""End-to-end: `swarmctl run` with real swarmd and sim-bridge processes over
DDS on loopback completes the paper's missions.

Usage: swarm_run_test.py BIN_DIR MISSIONS_DIR DOMAIN CASE
CASE is foraging4 (foraging, n = 4, 4 robots) or maze16 (the 16-wall maze,
16 robots).
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BIN_DIR, MISSIONS_DIR, DOMAIN, CASE = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
del sys.argv[1:5]


def run(mission, robots, seed, out):
    cmd = [os.path.join(BIN_DIR, "swarmctl"), "run", "--mission", os.path.join(MISSIONS_DIR, mission),
           "--robots", str(robots), "--seed", str(seed), "--domain", str(DOMAIN), "--out", out, "--json",
           "--quiet", "--timeout-s", "400"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=480)
    try:
        record = json.loads(r.stdout)
    except ValueError:
        raise AssertionError("swarmctl run printed no record (exit %d): %s %s" % (r.returncode, r.stdout, r.stderr))
    return r.returncode, record


class SwarmRunTest(unittest.TestCase):
    def check_common(self, rc, rec, n, robots):
        self.assertEqual(rc, 0, json.dumps(rec, indent=1))
        self.assertTrue(rec["finished"])
        self.assertLess(rec["F_t_s"], rec["time_cap_s"])
        self.assertTrue(rec["every_robot_holds_all"], "every robot's final state holds all n operations")
        self.assertEqual(len(rec["per_robot"]), robots)
        for r in rec["per_robot"]:
            self.assertEqual(r["index"], n)
            self.assertEqual(r["proofs_rejected"], 0)
        self.assertEqual(sum(r["operations_performed"] for r in rec["per_robot"]), n,
                         "each operation performed exactly once")
        self.assertLessEqual(rec["AC_bytes"], rec["AC_ul_bytes"])
        # AC is the paper's: counted at F_t, not once every robot holds all
        # (which is always AC_ul, since each robot accepts each operation it
        # did not perform exactly once).
        self.assertEqual(rec["AC_counted_at"], "F_t")
        self.assertLessEqual(rec["proofs_accepted_at_F_t"], rec["proofs_accepted"])
        self.assertEqual(rec["proofs_accepted"], n * (robots - 1))
        self.assertEqual(rec["AC_end_bytes"], rec["AC_ul_bytes"])
        per_proof = rec["AC_ul_bytes"] // (n * (robots - 1))
        self.assertEqual(rec["AC_bytes"], rec["proofs_accepted_at_F_t"] * per_proof)
        self.assertGreater(rec["bytes_sent"], 0)

    def test_case(self):
        with tempfile.TemporaryDirectory(prefix="swarm-run-") as out:
            if CASE == "foraging4":
                rc, rec = run("foraging-4.json", 4, 3, out)
                self.check_common(rc, rec, 4, 4)
            else:
                rc, rec = run("maze.json", 16, 2, out)
                self.check_common(rc, rec, 16, 16)
                self.assertAlmostEqual(rec["I_e"], 1.0, places=9)
            self.assertTrue(os.path.exists(os.path.join(out, "run.svg")))
            with open(os.path.join(out, "world.json")) as f:
                world = json.load(f)
            self.assertGreater(len(world["trajectories"]), 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
