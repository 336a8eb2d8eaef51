"""A listener on the swarm's network learns no secret: every packet of real
`swarmctl run` missions (swarmd and sim-bridge processes over DDS), captured
with tcpdump on the loopback of a network namespace the test makes, holds no
colour name, token, `COLOUR#TOKEN` label, action or maze cell in clear.

As a control that the capture sees what travels in clear, it must hold the
DDS topic names (discovery is not secret) and enough traffic for the run.

Lengths leak too: a box as long as the label it holds names the label. So
the length of every box of a SensorEvent, Perception and MotionCommand
sample in the capture is read (the sample's writer known from discovery),
and must be one length per type, whatever was sensed or taken; for a
Perception, the length for the number of walls and tasks in range (which
the arena shows anyone), and nothing else.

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
import importlib.util

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]

_spec = importlib.util.spec_from_file_location(
    "rtps_census", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "bench",
                                "rtps-census.py"))
rtps = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(rtps)

# The box lengths the sealed codec pads to (platform/dds/sealed_codec.cc):
# every text field at its IDL bound.
SENSOR_EVENT_BOX = 4 + 8 + 4 + 256
MOTION_COMMAND_BOX = 4 + 8 + 8 + 8 + 4 + 4 + 32 + 8 + 8 + 1
PERCEPTION_FIXED, PERCEPTION_OBSTACLE, PERCEPTION_TASK = 158, 16, 76
BOXED_TOPICS = ("swarmproof_SensorEvent", "swarmproof_Perception", "swarmproof_MotionCommand")


def sample_payloads(capture_path):
    """Yields (topic, serialized payload) of every DATA (and first DATA_FRAG)
    sample of a boxed topic in the capture, the writer's topic taken from
    its participant's SEDP announcement."""
    topic_of = {}
    samples = []
    for _, _, payload in rtps.packets(capture_path):
        if payload[:4] != b"RTPS":
            continue
        prefix = payload[8:20]
        for kind, flags, body in rtps.submessages(payload):
            e = "<" if flags & 1 else ">"
            if kind == 0x0c and len(body) >= 20:  # INFO_SRC: what follows is another participant's
                prefix = body[8:20]
                continue
            if kind not in (0x15, 0x16) or len(body) < 24:
                continue
            writer = body[8:12]
            if kind == 0x15 and writer in rtps.SEDP_WRITERS:
                announced = rtps.sedp_topic(flags, body)
                if announced:
                    topic_of[prefix + bytes.fromhex(announced[0])] = announced[1]
                continue
            q = 4 + struct.unpack(e + "H", body[2:4])[0]
            if kind == 0x16:
                if struct.unpack(e + "I", body[20:24])[0] != 1:
                    continue  # a later fragment: the box's length is in the first
            elif not flags & 4:
                continue  # no serialized data (a dispose or unregister)
            if flags & 2:  # inline QoS
                while q + 4 <= len(body):
                    pid, plen = struct.unpack(e + "HH", body[q:q + 4])
                    q += 4 + plen
                    if pid == rtps.PID_SENTINEL:
                        break
            samples.append((prefix + writer, body[q:]))
    for guid, payload in samples:
        topic = topic_of.get(guid)
        if topic in BOXED_TOPICS:
            yield topic, payload


def box_length(payload):
    """The length of the `box` of a SensorEvent, Perception or
    MotionCommand sample: robot, then the Seal (three u64, the tag's
    sequence), then the box's sequence length, in XCDR1 or XCDR2."""
    kind = struct.unpack(">H", payload[:2])[0]
    e = "<" if kind & 1 else ">"
    data = payload[4:]
    xcdr2 = kind >= 6
    pos = 4 if kind in (8, 9) else 0  # a delimited type's DHEADER

    def align(n):
        nonlocal pos
        n = min(n, 4) if xcdr2 else n
        pos = (pos + n - 1) // n * n

    pos += 4  # robot
    align(8)
    pos += 24  # signer, session, seq
    align(4)
    tag = struct.unpack(e + "I", data[pos:pos + 4])[0]
    pos += 4 + tag
    align(4)
    return struct.unpack(e + "I", data[pos:pos + 4])[0]


def perception_counts(length):
    """(walls, tasks) in range that a Perception box of `length` holds, or None."""
    for tasks in range(9):
        rest = length - PERCEPTION_FIXED - tasks * PERCEPTION_TASK
        if rest >= 0 and rest % PERCEPTION_OBSTACLE == 0 and rest // PERCEPTION_OBSTACLE <= 16:
            return rest // PERCEPTION_OBSTACLE, tasks
    return None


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
        return record, f.read(), pcap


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

    def check_lengths(self, pcap):
        """Every box's length, per type; returns {topic: {length: samples}}."""
        lengths = {t: {} for t in BOXED_TOPICS}
        for topic, payload in sample_payloads(pcap):
            n = box_length(payload)
            lengths[topic][n] = lengths[topic].get(n, 0) + 1
        self.assertEqual(sorted(lengths["swarmproof_MotionCommand"]), [MOTION_COMMAND_BOX],
                         "every MotionCommand box is as long, whatever it takes")
        self.assertGreater(sum(lengths["swarmproof_MotionCommand"].values()), 100, "control: commands were read")
        # The simulator senses through Perceptions; SensorEvents are the
        # tracker's and `swarmctl inject`'s. Any that travel are as long.
        self.assertLessEqual(set(lengths["swarmproof_SensorEvent"]), {SENSOR_EVENT_BOX},
                             "every SensorEvent box is as long, whatever was sensed")
        odd = [n for n in lengths["swarmproof_Perception"] if perception_counts(n) is None]
        self.assertEqual(odd, [], "Perception boxes whose length is not that of their walls and tasks in range")
        self.assertGreater(sum(lengths["swarmproof_Perception"].values()), 100, "control: perceptions were read")
        return lengths

    # The token mission goes out as the signed head, and its tree in chunks
    # (MissionHead, ChunkRequest, ChunkReply on the wire): those samples
    # carry no secret in clear either.
    def test_token_mission_leaks_no_colour_token_or_action(self):
        with open(os.path.join(MISSIONS_DIR, "foraging-8-tokens.json")) as f:
            mission = json.load(f)["foraging"]
        secrets = list(mission["colours"]) + list(mission["tokens"]) + [mission["action"]]
        secrets += ["%s#%s" % (c, t) for c, t in zip(mission["colours"], mission["tokens"])]
        with tempfile.TemporaryDirectory(prefix="eavesdrop-") as d:
            record, capture, pcap = capture_run(self.ns, d, "foraging-8-tokens.json", 8, ["--chunks"])
            self.check_capture(capture, secrets, record)
            lengths = self.check_lengths(pcap)
            self.assertEqual(record["world_deliveries"], 8)
            for r in range(1, 9):  # control: the tree did travel in chunks
                with open(os.path.join(d, "run", "swarmd-%d.log" % r)) as f:
                    self.assertRegex(f.read(), r"fetched mission \w+ in \d+ ms", "robot %d fetched in chunks" % r)
            print("token mission: %d bytes captured, F_t %.1f s, none of %d secrets in clear; box lengths %s"
                  % (len(capture), record["F_t_s"], len(secrets), lengths))

    def test_maze_leaks_no_cell(self):
        with open(os.path.join(MISSIONS_DIR, "maze.json")) as f:
            maze = json.load(f)["maze"]
        secrets = ["(%d,%d)" % (x, y) for x, y in maze["order"]]
        with tempfile.TemporaryDirectory(prefix="eavesdrop-") as d:
            record, capture, pcap = capture_run(self.ns, d, "maze.json", 16)
            self.check_capture(capture, secrets, record)
            lengths = self.check_lengths(pcap)
            print("maze: %d bytes captured, F_t %.1f s, none of %d cells in clear; box lengths %s"
                  % (len(capture), record["F_t_s"], len(secrets), lengths))

    # Plain colour names differ in length ("red", "magenta"): the boxes
    # that carry them must not.
    def test_plain_colours_leave_no_length(self):
        with open(os.path.join(MISSIONS_DIR, "foraging-4.json")) as f:
            mission = json.load(f)["foraging"]
        secrets = [c for c in mission["colours"]] + [mission["action"]]
        with tempfile.TemporaryDirectory(prefix="eavesdrop-") as d:
            record, capture, pcap = capture_run(self.ns, d, "foraging-4.json", 4)
            self.check_capture(capture, secrets, record)
            lengths = self.check_lengths(pcap)
            print("foraging-4: F_t %.1f s, box lengths %s" % (record["F_t_s"], lengths))


if __name__ == "__main__":
    unittest.main(verbosity=2)
