"""A listener on the swarm's network learns no secret: every packet of real
`swarmctl run` missions (swarmd and sim-bridge processes over DDS), captured
with tcpdump on the loopback of a network namespace the test makes, holds no
colour name, token, `COLOUR#TOKEN` label, action or maze cell in clear.

As a control that the capture sees what travels in clear, it must hold the
DDS topic names (discovery is not secret) and enough traffic for the run.

A secret of 8 bytes or more is looked for anywhere. A shorter one ("red")
would turn up by chance in megabytes of ciphertext, and inside clear words
("swarmproof_Credential"), so it is looked for in the form any encoding of
ours would give it: after its little-endian u32 length, as CDR strings and
the sealed codec's byte fields are written.

Usage: eavesdrop_test.py BIN_DIR MISSIONS_DIR DOMAIN
Needs root (ip netns) and tcpdump.
"""
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]


class Namespace:
    def __init__(self):
        self.name = "sp-eaves-%d" % os.getpid()
        subprocess.run(["ip", "netns", "add", self.name], check=True)
        subprocess.run(["ip", "-n", self.name, "link", "set", "lo", "up"], check=True)

    def cmd(self, args):
        return ["ip", "netns", "exec", self.name] + args

    def close(self):
        subprocess.run(["ip", "netns", "del", self.name], check=False)


def capture_run(ns, workdir, mission, robots, extra=()):
    """Runs the mission in the namespace under tcpdump; returns (record, capture bytes)."""
    pcap = os.path.join(workdir, "capture.pcap")
    err = open(os.path.join(workdir, "tcpdump.err"), "w")
    dump = subprocess.Popen(ns.cmd(["tcpdump", "-i", "lo", "-U", "-s", "0", "-w", pcap]), stdout=subprocess.DEVNULL,
                            stderr=err)
    try:
        deadline = time.time() + 20
        while time.time() < deadline:
            with open(err.name) as f:
                if "listening on" in f.read():
                    break
            time.sleep(0.05)
        else:
            raise AssertionError("tcpdump did not start")
        out = os.path.join(workdir, "run")
        r = subprocess.run(ns.cmd([os.path.join(BIN_DIR, "swarmctl"), "run", "--mission",
                                   os.path.join(MISSIONS_DIR, mission), "--robots", str(robots), "--domain",
                                   str(DOMAIN), "--out", out, "--json", "--quiet", "--timeout-s", "300"] + list(extra)),
                           capture_output=True, text=True, timeout=360)
        if r.returncode != 0:
            raise AssertionError("swarmctl run failed (%d): %s" % (r.returncode, r.stderr[-2000:]))
        record = json.loads(r.stdout)
    finally:
        time.sleep(0.5)  # the last packets reach the file (-U: written per packet)
        dump.send_signal(signal.SIGINT)
        dump.wait(timeout=20)
        err.close()
    with open(pcap, "rb") as f:
        return record, f.read()


class EavesdropTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ns = Namespace()

    @classmethod
    def tearDownClass(cls):
        cls.ns.close()

    def check_capture(self, capture, secrets, record):
        self.assertTrue(record["finished"], "the mission finished, so every secret was sensed and acted on")
        self.assertGreater(len(capture), 200000, "the capture holds the run's traffic")
        self.assertIn(b"swarmproof_Perception", capture, "control: discovery's topic names travel in clear")
        def forms(s):
            b = s.encode()
            return [b] if len(b) >= 8 else [struct.pack("<I", len(b)) + b, struct.pack("<I", len(b) + 1) + b + b"\0"]
        found = [s for s in secrets if any(f in capture for f in forms(s))]
        self.assertEqual(found, [], "secrets in clear on the wire")

    # The token mission goes out as the signed head, and its tree in chunks
    # (MissionHead, ChunkRequest, ChunkReply on the wire): those samples
    # carry no secret in clear either.
    def test_token_mission_leaks_no_colour_token_or_action(self):
        with open(os.path.join(MISSIONS_DIR, "foraging-8-tokens.json")) as f:
            mission = json.load(f)["foraging"]
        secrets = list(mission["colours"]) + list(mission["tokens"]) + [mission["action"]]
        secrets += ["%s#%s" % (c, t) for c, t in zip(mission["colours"], mission["tokens"])]
        with tempfile.TemporaryDirectory(prefix="eavesdrop-") as d:
            record, capture = capture_run(self.ns, d, "foraging-8-tokens.json", 8, ["--chunks"])
            self.check_capture(capture, secrets, record)
            self.assertEqual(record["world_deliveries"], 8)
            for r in range(1, 9):  # control: the tree did travel in chunks
                with open(os.path.join(d, "run", "swarmd-%d.log" % r)) as f:
                    self.assertRegex(f.read(), r"fetched mission \w+ in \d+ ms", "robot %d fetched in chunks" % r)
            print("token mission: %d bytes captured, F_t %.1f s, none of %d secrets in clear"
                  % (len(capture), record["F_t_s"], len(secrets)))

    def test_maze_leaks_no_cell(self):
        with open(os.path.join(MISSIONS_DIR, "maze.json")) as f:
            maze = json.load(f)["maze"]
        secrets = ["(%d,%d)" % (x, y) for x, y in maze["order"]]
        with tempfile.TemporaryDirectory(prefix="eavesdrop-") as d:
            record, capture = capture_run(self.ns, d, "maze.json", 16)
            self.check_capture(capture, secrets, record)
            print("maze: %d bytes captured, F_t %.1f s, none of %d cells in clear"
                  % (len(capture), record["F_t_s"], len(secrets)))


if __name__ == "__main__":
    unittest.main(verbosity=2)
