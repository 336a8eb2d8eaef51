"""Tampered daemons (the test-only swarmd-tampered) among honest swarmd processes, over real Cyclone DDS on
loopback: the honest daemons still reach i = n through proofs, hold only the
mission's true evidence (checked against the mission file's plaintext, not
against anything a robot computed), and no daemon crashes.

Usage: adversary_test.py BIN_DIR MISSIONS_DIR BASE_DOMAIN   (each test case on BASE_DOMAIN + its rank)
"""
import hashlib
import json
import os
import struct
import sys
import time
import unittest

from swarm_harness import Swarm

BIN_DIR, MISSIONS_DIR, BASE_DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]

with open(os.path.join(MISSIONS_DIR, "maze.json")) as f:
    MAZE = json.load(f)["maze"]
READINGS = [MAZE.get("sensor", "({x},{y})").replace("{x}", str(x)).replace("{y}", str(y)) for x, y in MAZE["order"]]
ACTION = MAZE.get("action", "stop")
N = len(READINGS)


def true_evidence():
    """(h_s, h_a) of every operation, hashed here from the plaintext."""
    h_a = hashlib.sha256(ACTION.encode()).digest()
    return [(hashlib.sha256(r.encode()).digest(), h_a) for r in READINGS]


def read_state(path):
    """The records of a state file (lib/sync/mission_state.h), checksum checked."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"SWPSTATE", "not a state file"
    assert hashlib.sha256(data[:-32]).digest() == data[-32:], "bad checksum"
    assert data[9] == 1, "not SHA-256"
    h = 32
    pos = 16 + h
    (index,) = struct.unpack_from("<Q", data, pos)
    pos += 8
    records = []
    for _ in range(index):
        origin, sender, has_l = data[pos], struct.unpack_from("<I", data, pos + 1)[0], data[pos + 5]
        pos += 6
        h_s, h_a = data[pos:pos + h], data[pos + h:pos + 2 * h]
        pos += 2 * h
        if has_l:
            pos += h
        records.append({"origin": origin, "from": sender, "h_s": h_s, "h_a": h_a, "has_l": has_l})
    assert pos == len(data) - 32, "trailing bytes"
    return records


class AdversaryTest(unittest.TestCase):
    domain_offset = -1

    def setUp(self):
        AdversaryTest.domain_offset += 1
        self.swarm = Swarm(BIN_DIR, MISSIONS_DIR, BASE_DOMAIN + AdversaryTest.domain_offset)
        self.tree = self.swarm.encode("maze.json")
        self.root = json.loads(self.swarm.swarmctl(["mission", "show", self.tree, "--json"]).stdout)["root"]

    def tearDown(self):
        self.swarm.close()

    def run_among(self, tampered, honest):
        """Starts the tampered daemons (robot: mode) first and the honest ones,
        all within C_range of each other, and feeds every reading to the
        first honest robot. Returns the final status."""
        robots = list(tampered) + list(honest)
        for k, r in enumerate(robots):
            if r in tampered:
                self.swarm.start(r, 0.15 + 0.1 * k, 0.3, extra=["--adversary", tampered[r]], program="swarmd-tampered")
            else:
                self.swarm.start(r, 0.15 + 0.1 * k, 0.3)
        self.assertEqual(self.swarm.push(self.tree).returncode, 0)
        self.swarm.wait_until(lambda s: all(r in s and s[r]["root"] == self.root for r in robots),
                              what="every robot holds the mission")
        worker = honest[0]
        for reading in READINGS:
            self.swarm.inject_sensor(worker, reading)
        st = self.swarm.wait_until(lambda s: all(s[r]["index"] == N for r in honest), timeout=45,
                                   what="every honest robot at i = n")
        for r, p in self.swarm.procs.items():
            self.assertIsNone(p.poll(), "robot %d is still running" % r)

        self.assertEqual(st[worker]["operations_performed"], N)
        for r in honest[1:]:
            self.assertEqual(st[r]["operations_performed"], 0, "robot %d learned everything from proofs" % r)
        for r in tampered:
            self.assertEqual(st[r]["operations_performed"], 0, "tampered robot %d performed nothing" % r)
            self.assertIn("TAMPERED ROBOT", self.swarm.log(r))

        # What honest robots hold is the mission's plaintext, operation by
        # operation; the tampered robots proved none of it.
        truth = true_evidence()
        for r in honest:
            records = read_state(self.swarm.path("state-%d" % r, "state.bin"))
            self.assertEqual(len(records), N)
            for k, rec in enumerate(records):
                self.assertEqual((rec["h_s"], rec["h_a"]), truth[k], "robot %d operation %d" % (r, k))
                self.assertEqual(rec["has_l"], 0)
                self.assertNotIn(rec["from"], tampered, "robot %d operation %d came from a tampered robot" % (r, k))
        return st

    def test_honest_daemons_complete_among_mixed_and_malformed_ones(self):
        tampered = {1: "mixed", 2: "malformed"}
        honest = [3, 4, 5, 6]
        st = self.run_among(tampered, honest)
        logs = {r: self.swarm.log(r) for r in honest}
        # The tampered robots were asked (they claim most) and refused.
        self.assertTrue(any("asked robot 1 " in logs[r] for r in honest), "robot 1 was queried")
        self.assertTrue(any("asked robot 2 " in logs[r] for r in honest), "robot 2 was queried")
        self.assertTrue(any("ignoring robot 1 for a while" in logs[r] for r in honest))
        self.assertTrue(any("ignoring robot 2 for a while" in logs[r] for r in honest))
        # The malformed samples reached them and were refused by the codec.
        for r in honest:
            self.assertIn("garbled", logs[r], "robot %d refused malformed samples" % r)
        self.assertTrue(any("is not finite" in logs[r] for r in honest))
        self.assertTrue(any("count is 0" in logs[r] for r in honest) or
                        any("ProofReply" in logs[r] and "garbled" in logs[r] for r in honest))
        self.assertGreater(sum(st[r]["proofs_rejected"] for r in honest) +
                           sum(logs[r].count("rejected:") for r in honest), 0)

    def test_honest_daemons_complete_among_flooding_and_forging_ones(self):
        tampered = {1: "flood", 2: "random-hashes", 3: "oversized"}
        honest = [4, 5, 6, 7]
        self.run_among(tampered, honest)
        logs = "".join(self.swarm.log(r) for r in honest)
        self.assertIn("rate limited", logs)
        self.assertIn("invalid proof", logs)
        self.assertIn("oversized", logs)


if __name__ == "__main__":
    unittest.main(verbosity=2)
