"""Tree distribution over real DDS: `swarmctl push --chunks` announces only
the operator's signed head, and swarmd processes on loopback fetch the tree
in chunks, from the push process and from each other, each chunk checked
against the signed root. A robot started after the push process has exited
gets the tree from its peers; tampered robots that serve bad chunks (a
wrong leaf, a wrong path, a genuine chunk of another tree) are refused,
logged as forgers, and do not keep it from the honest peers' tree; a robot
restarted with its state holds the tree without fetching.

Usage: tree_fetch_test.py BIN_DIR MISSIONS_DIR DOMAIN
"""
import json
import os
import re
import sys
import unittest

from swarm_harness import Swarm, maze_with

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]

OPERATIONS = 20000  # 20 chunks of 1024 leaves
FORGERS = {3: "wrong-leaf", 4: "wrong-path", 5: "other-tree"}


class TreeFetchTest(unittest.TestCase):
    def setUp(self):
        self.swarm = Swarm(BIN_DIR, MISSIONS_DIR, DOMAIN)
        mission = self.swarm.path("big.json")
        with open(mission, "w") as f:
            json.dump({"operations": [{"sensor": "part %d" % i, "action": "place"} for i in range(OPERATIONS)]}, f)
        self.tree = self.swarm.path("big.tree")
        self.swarm.swarmctl(["mission", "encode", mission, "-o", self.tree])
        self.root = json.loads(self.swarm.swarmctl(["mission", "show", self.tree, "--json"]).stdout)["root"]

    def tearDown(self):
        self.swarm.close()

    def start(self, robot):
        x = 0.2 + 0.1 * robot  # all within C_range of each other, in one cell
        if robot in FORGERS:
            return self.swarm.start(robot, x, 0.3, program="swarmd-tampered",
                                    extra=["--bad-chunks", FORGERS[robot]])
        return self.swarm.start(robot, x, 0.3)

    def holds(self, robots):
        return lambda st: all(r in st and st[r]["root"] == self.root for r in robots)

    def test_a_tree_reaches_every_robot_in_chunks_and_forgers_are_refused(self):
        s = self.swarm
        for r in [1, 2, 3, 4, 5]:
            self.start(r)
        pushed = s.swarmctl(["push", self.tree, "--key", s.path("operator.key"), "--domain", str(s.domain), "--chunks",
                             "--json", "--listen-ms", "800", "--linger-ms", "300"], check=False)
        self.assertEqual(pushed.returncode, 0, pushed.stdout + pushed.stderr)
        answer = json.loads(pushed.stdout)
        self.assertEqual((answer["accepted"], answer["listening"], answer["by_chunks"]), (5, 5, True))
        self.assertGreater(answer["chunks_served"], 0)
        for r in [1, 2, 3, 4, 5]:
            self.assertRegex(s.log(r), r"fetched mission %s in \d+ ms" % self.root[:12])
            self.assertIn("accepted mission %s version 1 (%d operations" % (self.root[:12], OPERATIONS), s.log(r))

        # The push process has exited: a robot that joins now fetches from
        # its peers. Robot 2 leaves, so that one honest robot serves among
        # three forgers. A newcomer learns its sources from their beacons
        # (one a second) and may finish before a late one is offered, so
        # newcomers join one at a time (each leaving before the next, so
        # robot 1 stays the only honest source) until every forger has been
        # asked by some newcomer; each refused every forger it asked and
        # kept only checked chunks.
        s.kill(2)
        refused = set()
        for newcomer in range(6, 10):
            self.start(newcomer)
            s.wait_until(self.holds([newcomer]), timeout=30, what="robot %d holds the fetched mission" % newcomer)
            log = s.log(newcomer)
            s.kill(newcomer)
            kept = re.search(r"fetched mission \w+ in \d+ ms: (\d+) chunk\(s\) kept \(\d+ late\) of \d+ request\(s\) \(\d+ to peers not heard holding it\), (\d+) forged",
                             log)
            self.assertIsNotNone(kept, log)
            self.assertEqual(int(kept.group(1)), 20)
            named = {f for f in FORGERS if re.search(r"forged chunk \d+ of mission %s from robot %d \(serial %d\)" %
                                                   (self.root[:12], f, f), log)}
            # One forged answer per forger: a forger is not asked again.
            self.assertEqual(int(kept.group(2)), len(named), log)
            self.assertNotRegex(log, r"forged chunk \d+ of mission \w+ from robot 1 ", "the honest robot is no forger")
            refused |= named
            if refused == set(FORGERS):
                break
        self.assertEqual(refused, set(FORGERS), "every forger (%s) was asked and refused" % FORGERS)

        # Restarted with its state: the tree is held, nothing is fetched.
        before = len(s.log(6))
        self.start(6)
        s.wait_until(self.holds([6]), timeout=20, what="robot 6 resumes the mission")
        again = s.log(6)[before:]
        self.assertIn("resumed mission %s version 1 (fetched in chunks, held whole)" % self.root[:12], again)
        self.assertNotIn("fetching mission", again)

    def push(self, tree, version, extra=()):
        s = self.swarm
        return s.swarmctl(["push", tree, "--key", s.path("operator.key"), "--version", str(version), "--domain",
                           str(s.domain), "--chunks", "--listen-ms", "700", "--timeout-ms", "8000"] + list(extra),
                          check=False)

    def test_an_update_fetched_in_chunks_keeps_every_operation_and_a_forged_proof_is_refused(self):
        s = self.swarm
        with open(os.path.join(MISSIONS_DIR, "maze.json")) as f:
            whole = json.load(f)
        readings = ["(%d,%d)" % (x, y) for x, y in whole["maze"]["order"]]
        old_json, new_json = s.path("maze-10.json"), s.path("maze-16.json")
        for path, walls in ((old_json, 10), (new_json, 16)):
            with open(path, "w") as f:
                json.dump(maze_with(walls, whole), f)
        old_tree, new_tree = s.path("maze-10.tree"), s.path("maze-16.tree")
        s.swarmctl(["mission", "encode", old_json, "-o", old_tree])
        new_root = json.loads(s.swarmctl(["mission", "update", old_tree, new_json, "-o", new_tree, "--json"])
                              .stdout)["new"]["root"]
        for r in (1, 2):
            s.start(r, 0.2 + 0.15 * r, 0.3)
        p = self.push(old_tree, 1)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        for reading in readings[:6]:
            s.inject_sensor(1, reading)
        s.wait_until(lambda st: all(r in st and st[r]["index"] == 6 for r in (1, 2)), what="both robots at 6 of 10")

        # A forged consistency proof under the operator's signature: the
        # tree is fetched (it is the signed one), then the update refused.
        p = self.push(new_tree, 2, ["--from", old_tree, "--forge-proof"])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("consistency proof refused", p.stdout)

        p = self.push(new_tree, 3, ["--from", old_tree, "--from-version", "1", "--json"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        answer = json.loads(p.stdout)
        self.assertEqual((answer["accepted"], answer["by_chunks"], answer["update"]["carried"]), (2, True, 10))
        st = s.status()
        for r in (1, 2):
            self.assertEqual((st[r]["index"], st[r]["size"], st[r]["root"], st[r]["mission_version"]),
                             (6, 16, new_root, 3))
            self.assertRegex(s.log(r), r"append of version 1 \(\w+\.\.\., 10 operations\): 10 carried over; i = 6/16")
        self.assertEqual(st[1]["operations_performed"], 6)


if __name__ == "__main__":
    unittest.main()
