"""Multi-process tests of swarmd over real Cyclone DDS on loopback.

Usage: swarm_test.py BIN_DIR MISSIONS_DIR BASE_DOMAIN
"""
import json
import os
import subprocess
import sys
import time
import unittest

from swarm_harness import Swarm

BIN_DIR, MISSIONS_DIR, BASE_DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]

with open(os.path.join(MISSIONS_DIR, "maze.json")) as f:
    MAZE_READINGS = ["(%d,%d)" % (x, y) for x, y in json.load(f)["maze"]["order"]]
N = len(MAZE_READINGS)


class SwarmTest(unittest.TestCase):
    domain_offset = -1

    def setUp(self):
        SwarmTest.domain_offset += 1
        self.swarm = Swarm(BIN_DIR, MISSIONS_DIR, BASE_DOMAIN + SwarmTest.domain_offset)
        self.tree = self.swarm.encode("maze.json")
        self.root = self.swarm.swarmctl(["mission", "show", self.tree, "--json"]).stdout
        self.root = json.loads(self.root)["root"]

    def tearDown(self):
        self.swarm.close()

    def has_mission(self, robots):
        return lambda st: all(r in st and st[r]["root"] == self.root for r in robots)

    def test_five_daemons_reach_n_through_proofs_alone(self):
        robots = [1, 2, 3, 4, 5]
        for k, r in enumerate(robots):
            self.swarm.start(r, 0.2 + 0.15 * k, 0.3)  # all within C_range of each other
        self.assertEqual(self.swarm.push(self.tree).returncode, 0)
        self.swarm.wait_until(self.has_mission(robots), what="all robots hold the mission")
        for reading in MAZE_READINGS:
            self.swarm.inject_sensor(1, reading)
        st = self.swarm.wait_until(lambda s: all(r in s and s[r]["index"] == N for r in robots),
                                   what="all robots at i = n")
        done = self.swarm.swarmctl(["status", "--wait-complete", "--timeout-ms", "20000", "--operator-key", self.swarm.path("operator.pub"), "--domain",
                                    str(self.swarm.domain)])
        self.assertIn("complete: 5 robot(s)", done.stdout)
        self.assertEqual(st[1]["operations_performed"], N)
        for r in robots[1:]:
            self.assertEqual(st[r]["operations_performed"], 0, "robot %d learned everything from proofs" % r)
            self.assertGreaterEqual(st[r]["proofs_received"], N)
            self.assertEqual(st[r]["proofs_rejected"], 0)

    def test_daemons_beyond_range_never_exchange_anything(self):
        self.swarm.start(1, 0.25, 0.25)
        self.swarm.start(2, 2.25, 2.25)  # 2.8 m away, C_range = 1 m, cells of 1 m
        self.swarm.push(self.tree)
        self.swarm.wait_until(self.has_mission([1, 2]), what="both robots hold the mission")
        for reading in MAZE_READINGS[:5]:
            self.swarm.inject_sensor(1, reading)
        self.swarm.wait_until(lambda s: s[1]["index"] == 5, what="robot 1 completes 5")
        time.sleep(3)  # several beacon periods
        st = self.swarm.status()
        self.assertEqual(st[2]["index"], 0)
        self.assertEqual(st[2]["messages_received"], 0, "robot 2 heard nothing of robot 1")
        self.assertEqual(st[1]["messages_received"], 0, "robot 1 heard nothing of robot 2")

    def test_sigkill_and_restart_keeps_every_operation(self):
        self.swarm.start(1, 0.3, 0.3)
        self.swarm.start(2, 0.5, 0.3)
        self.swarm.push(self.tree)
        self.swarm.wait_until(self.has_mission([1, 2]), what="both robots hold the mission")
        for reading in MAZE_READINGS[:7]:
            self.swarm.inject_sensor(1, reading)
        self.swarm.wait_until(lambda s: s[2]["index"] == 7, what="robot 2 learns 7")
        self.swarm.kill(2)
        self.swarm.kill(1)  # nobody left who could resync robot 2
        self.swarm.start(2, 0.5, 0.3)
        st = self.swarm.wait_until(lambda s: 2 in s, what="robot 2 back")
        self.assertEqual(st[2]["index"], 7)
        self.assertEqual(st[2]["root"], self.root)

    def test_corrupt_state_file_is_reported_and_rebuilt_from_peers(self):
        self.swarm.start(1, 0.3, 0.3)
        self.swarm.start(2, 0.5, 0.3)
        self.swarm.push(self.tree)
        self.swarm.wait_until(self.has_mission([1, 2]), what="both robots hold the mission")
        for reading in MAZE_READINGS[:4]:
            self.swarm.inject_sensor(1, reading)
        self.swarm.wait_until(lambda s: s[2]["index"] == 4, what="robot 2 learns 4")
        self.swarm.kill(2)
        state = self.swarm.path("state-2", "state.bin")
        with open(state, "r+b") as f:
            f.truncate(os.path.getsize(state) - 10)
        self.swarm.start(2, 0.5, 0.3)
        self.swarm.wait_until(lambda s: 2 in s and s[2]["index"] == 4, what="robot 2 resynced from robot 1")
        self.assertIn("checksum", self.swarm.log(2))

    def test_unsigned_or_wrongly_signed_push_changes_nothing(self):
        self.swarm.start(1, 0.3, 0.3)
        self.swarm.start(2, 0.5, 0.3)
        # push tells the truth: every refusal is named and the exit is 1.
        for extra in (dict(key="intruder"), dict(extra=["--unsigned"])):
            p = self.swarm.push(self.tree, **extra)
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("accepted by 0 of 2 robot(s) listening", p.stdout)
            for r in (1, 2):
                self.assertIn("robot %d refused it: signature is not the operator's" % r, p.stdout)
        p = self.swarm.push(self.tree, key="intruder", extra=["--json"])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        answer = json.loads(p.stdout)
        self.assertEqual((answer["listening"], answer["accepted"]), (2, 0))
        self.assertEqual(sorted(r["robot"] for r in answer["refused"]), [1, 2])
        st = self.swarm.wait_until(lambda s: 1 in s and 2 in s, what="robots 1 and 2 report")
        self.assertEqual(st[1]["size"], 0, "no mission accepted")
        self.assertIn("signature is not the operator's", st[1]["refused_reason"])
        log = self.swarm.log(1)
        self.assertIn("signature is not the operator's", log)
        # The operator's own push still works afterwards, and says so.
        p = self.swarm.push(self.tree, version=2)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("accepted by 2 of 2 robot(s) listening", p.stdout)
        self.swarm.wait_until(self.has_mission([1, 2]), what="robots accept the signed mission")
        # An older version is refused, and push says so.
        other = self.swarm.encode("foraging-4.json", "other")
        p = self.swarm.push(other, version=1)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("refused it: version 1 is older than the held version 2", p.stdout)
        # A higher version of another mission is a restart: refused before it
        # is sent unless the operator says --restart.
        p = self.swarm.push(other, version=3)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("pass --restart", p.stderr)
        time.sleep(1)
        self.assertEqual(self.swarm.status()[1]["root"], self.root)
        self.assertIn("older than the held version", self.swarm.log(1))
        p = self.swarm.push(other, version=3, extra=["--restart"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("accepted by 2 of 2", p.stdout)

    def test_push_to_no_robot_fails_unless_none_is_expected(self):
        wait = self.swarm.swarmctl(["status", "--wait-complete", "--timeout-ms", "800", "--listen-ms", "200",
                                    "--operator-key", self.swarm.path("operator.pub"),
                                    "--domain", str(self.swarm.domain)], check=False)
        self.assertEqual(wait.returncode, 1, "no robot, so not complete: " + wait.stderr)
        self.assertIn("not complete within --timeout-ms 800", wait.stderr)
        p = self.swarm.push(self.tree, extra=["--timeout-ms", "1000", "--listen-ms", "200"])
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("accepted by 0 of 0", p.stdout)
        self.assertIn("no robot listened", p.stderr)
        p = self.swarm.push(self.tree, extra=["--timeout-ms", "1000", "--listen-ms", "200", "--expect-none"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        # In a pipe, status prints one JSON line per refresh (--once --json's schema).
        watch = subprocess.Popen([os.path.join(BIN_DIR, "swarmctl"), "status", "--domain", str(self.swarm.domain),
                                  "--operator-key", self.swarm.path("operator.pub")],
                                 stdout=subprocess.PIPE, text=True)
        try:
            line = watch.stdout.readline()
        finally:
            watch.terminate()
            watch.wait(timeout=20)
        self.assertEqual(json.loads(line), {"robots": [], "refused": 0})

    def test_revoked_robot_is_ignored_while_the_others_sync(self):
        # C (robot 3) is captured: the operator revokes its serial. D (4)
        # learned from C before; E (5), started after, hears only C (C is
        # 0.8 m away, D 1.6 m, the range is 1 m) and must learn nothing,
        # while A and B, far away, keep syncing.
        self.swarm.start(1, 0.3, 0.3)
        self.swarm.start(2, 0.5, 0.3)
        self.swarm.start(3, 3.5, 3.5)
        self.swarm.start(4, 3.5, 4.3)
        self.swarm.push(self.tree)
        self.swarm.wait_until(self.has_mission([1, 2, 3, 4]), what="all robots hold the mission")
        for reading in MAZE_READINGS[:5]:
            self.swarm.inject_sensor(3, reading)
        st = self.swarm.wait_until(lambda s: s[4]["index"] == 5, what="robot 4 learns 5 from robot 3")
        self.assertEqual(st[4]["samples_refused"], 0)
        self.swarm.swarmctl(["revoke", "--key", self.swarm.path("operator.key"), "--serial", "3", "--version", "1",
                             "--domain", str(self.swarm.domain), "--linger-ms", "1500"])
        deadline = time.time() + 20
        while not all("no longer believing serial(s) 3" in self.swarm.log(r) for r in (1, 2, 4)):
            self.assertLess(time.time(), deadline, "every robot applies the revocation")
            time.sleep(0.2)
        self.swarm.start(5, 3.5, 2.7)
        self.swarm.wait_until(lambda s: 5 in s and s[5]["root"] == self.root, what="robot 5 holds the mission")
        for reading in MAZE_READINGS[:5]:
            self.swarm.inject_sensor(1, reading)
        self.swarm.wait_until(lambda s: s[2]["index"] == 5, what="robot 2 learns 5 from robot 1")
        time.sleep(3)  # several of robot 3's beacon periods
        st = self.swarm.status()
        self.assertNotIn(3, st, "the observer, too, ignores the revoked robot's status")
        self.assertEqual(st[5]["index"], 0, "robot 5 learned nothing from the revoked robot")
        self.assertEqual(st[5]["proofs_received"], 0)
        self.assertGreater(st[5]["samples_refused"], 0)
        self.assertGreater(st[4]["samples_refused"], 0, "robot 4 hears robot 3 too, and refuses it now")
        self.assertIn("revoked", self.swarm.log(5))
        self.assertIn("performed operation 4", self.swarm.log(3), "robot 3 did its operations")


if __name__ == "__main__":
    unittest.main(verbosity=2)
