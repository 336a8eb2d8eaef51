"""A mission updated mid-run over real DDS: swarmd processes on loopback hold
the maze's first 10 walls, the operator appends the other 6 with
`swarmctl mission update` and `swarmctl push --from`, and every robot keeps
what it held; a robot that was down during the push learns the update from
its peers and keeps its operations too. Forged updates are refused.

Usage: update_test.py BIN_DIR MISSIONS_DIR DOMAIN
"""
import json
import os
import sys
import time
import unittest

from swarm_harness import Swarm, maze_with

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]


class UpdateTest(unittest.TestCase):
    def setUp(self):
        self.swarm = Swarm(BIN_DIR, MISSIONS_DIR, DOMAIN)
        with open(os.path.join(MISSIONS_DIR, "maze.json")) as f:
            whole = json.load(f)
        self.readings = ["(%d,%d)" % (x, y) for x, y in whole["maze"]["order"]]
        self.old_json, self.new_json = self.swarm.path("maze-10.json"), self.swarm.path("maze-16.json")
        for path, walls in ((self.old_json, 10), (self.new_json, 16)):
            with open(path, "w") as f:
                json.dump(maze_with(walls, whole), f)

    def tearDown(self):
        self.swarm.close()

    def push(self, tree, version, extra=()):
        return self.swarm.swarmctl(["push", tree, "--key", self.swarm.path("operator.key"), "--version", str(version),
                                    "--domain", str(self.swarm.domain), "--listen-ms", "700", "--timeout-ms", "8000"]
                                   + list(extra), check=False)

    def test_an_append_mid_run_keeps_every_operation_and_forgeries_are_refused(self):
        s = self.swarm
        old_tree = s.path("maze-10.tree")
        s.swarmctl(["mission", "encode", self.old_json, "-o", old_tree])
        diff = json.loads(s.swarmctl(["mission", "diff", old_tree, self.new_json, "--json"]).stdout)
        self.assertEqual((diff["kind"], diff["common_prefix"]), ("append", 10))
        new_tree = s.path("maze-16.tree")
        upd = s.swarmctl(["mission", "update", old_tree, self.new_json, "-o", new_tree, "--json"])
        upd = json.loads(upd.stdout)
        self.assertEqual((upd["kind"], upd["carried"]), ("append", 10))
        self.assertGreater(len(upd["consistency_proof"]), 0)
        again = s.swarmctl(["mission", "update", old_tree, self.new_json, "-o", new_tree], check=False)
        self.assertEqual(again.returncode, 2, "an existing output is not overwritten")

        robots = [1, 2, 3]
        for k, r in enumerate(robots):
            s.start(r, 0.2 + 0.15 * k, 0.3)
        self.assertEqual(self.push(old_tree, 1).returncode, 0)
        for reading in self.readings[:6]:
            s.inject_sensor(1, reading)
        s.wait_until(lambda st: all(r in st and st[r]["index"] == 6 for r in robots), what="all robots at 6 of 10")
        s.kill(3)  # down during the update: it must learn it from its peers

        # Forged updates, each refused by every robot with its reason.
        p = self.push(new_tree, 2, ["--from", old_tree, "--forge-proof"])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("consistency proof refused", p.stdout)
        wrong = s.path("wrong.tree")
        s.swarmctl(["mission", "encode", os.path.join(MISSIONS_DIR, "foraging-4.json"), "-o", wrong])
        # --restart: push itself would stop an update from a root no robot
        # holds; sent anyway, the robots refuse it.
        p = self.push(new_tree, 3, ["--from", wrong, "--from-version", "1", "--restart"])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("this robot holds", p.stdout)
        shorter = s.path("maze-9.tree")
        with open(self.new_json) as f:
            nine = maze_with(9, json.load(f))
        with open(s.path("maze-9.json"), "w") as f:
            json.dump(nine, f)
        s.swarmctl(["mission", "encode", s.path("maze-9.json"), "-o", shorter])
        p = self.push(new_tree, 4, ["--from", shorter, "--from-version", "1", "--restart"])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("this robot holds", p.stdout)
        st = s.status()
        for r in (1, 2):
            self.assertEqual((st[r]["index"], st[r]["size"], st[r]["mission_version"]), (6, 10, 1), "nothing changed")

        # The operator's update: accepted at once, nothing redone.
        t0 = time.time()
        p = self.push(new_tree, 5, ["--from", old_tree, "--from-version", "1", "--json"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        answer = json.loads(p.stdout)
        self.assertEqual((answer["accepted"], answer["update"]["kind"], answer["update"]["carried"]), (2, "append", 10))
        print("push to every robot holding the new root: %.2f s" % (time.time() - t0))
        st = s.status()
        for r in (1, 2):
            self.assertEqual((st[r]["index"], st[r]["size"], st[r]["root"]), (6, 16, upd["new"]["root"]))

        # A rollback is refused.
        p = self.push(old_tree, 4)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("older than the held version 5", p.stdout)

        # Robot 3 comes back holding version 1 at 6; peers republish version 5.
        s.start(3, 0.5, 0.3)
        try:
            s.wait_until(lambda st: 3 in st and st[3]["size"] == 16 and st[3]["index"] >= 6, what="robot 3 takes the update")
        except AssertionError:
            print("robot 3's log:\n" + s.log(3)[-6000:])
            raise
        self.assertIn("append of version 1", s.log(3))
        self.assertRegex(s.log(3), r"append of version 1 \(\w+\.\.\., 10 operations\): 10 carried over; i = 6/16")
        for reading in self.readings[6:]:
            s.inject_sensor(1, reading)
        st = s.wait_until(lambda st: all(r in st and st[r]["index"] == 16 for r in robots), what="all robots at 16")
        self.assertEqual(st[1]["operations_performed"], 16, "each operation performed once, across the update")
        for r in robots:
            self.assertEqual(st[r]["root"], upd["new"]["root"])
            self.assertEqual(st[r]["proofs_rejected"], 0)
        for r in (2, 3):
            self.assertEqual(st[r]["operations_performed"], 0)


if __name__ == "__main__":
    unittest.main()
