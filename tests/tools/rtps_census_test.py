"""tools/bench/rtps-census.py: a capture made here, byte by byte (an SEDP
announcement of a Beacon writer, that writer's DATA and HEARTBEAT, a
reader's ACKNACK, and a datagram that is not RTPS), is counted by kind and
by writer, the writer named by the topic its announcement gave, and the
discovery/data split follows the destination port's parity.

Usage: rtps_census_test.py CENSUS
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest

CENSUS = sys.argv[1]
PREFIX = bytes(range(12))
BEACON_WRITER = bytes.fromhex("00000d02")
SEDP_PUB = bytes.fromhex("000003c2")


def submessage(kind, body, flags=0x01):  # little-endian
    return struct.pack("<BBH", kind, flags, len(body)) + body


def rtps(*subs):
    return b"RTPS" + bytes([2, 1, 1, 16]) + PREFIX + b"".join(subs)


def parameter(pid, value):
    value += b"\0" * (-len(value) % 4)
    return struct.pack("<HH", pid, len(value)) + value


def sedp_data(entity, topic):
    name = topic.encode() + b"\0"
    plist = (parameter(0x0005, struct.pack("<I", len(name)) + name) + parameter(0x005a, PREFIX + entity) +
             struct.pack("<HH", 0x0001, 0))
    payload = b"\x00\x03\x00\x00" + plist  # PL_CDR_LE
    body = struct.pack("<HH", 0, 16) + bytes(4) + SEDP_PUB + struct.pack("<iI", 0, 1) + payload
    return submessage(0x15, body, flags=0x05)


def data(writer):
    return submessage(0x15, struct.pack("<HH", 0, 16) + bytes(4) + writer + struct.pack("<iI", 0, 1) + b"\0" * 8,
                      flags=0x05)


def heartbeat(writer):
    return submessage(0x07, bytes(4) + writer + struct.pack("<iIiIi", 0, 1, 0, 3, 1))


def acknack(writer):
    return submessage(0x06, bytes.fromhex("00000d07") + writer + struct.pack("<iII", 0, 4, 0) + struct.pack("<i", 1))


def info_ts():
    return submessage(0x09, struct.pack("<II", 1, 2))


def udp_frame(dport, payload):
    udp = struct.pack(">HHHH", 40000, dport, 8 + len(payload), 0) + payload
    ip = struct.pack(">BBHHHBBH4s4s", 0x45, 0, 20 + len(udp), 0, 0, 64, 17, 0, bytes([127, 0, 0, 1]),
                     bytes([127, 0, 0, 1]))
    return bytes(12) + b"\x08\x00" + ip + udp  # Ethernet, as tcpdump -i lo


def write_pcap(path, frames):
    with open(path, "wb") as f:
        f.write(struct.pack("<IHHiIII", 0xa1b2c3d4, 2, 4, 0, 0, 262144, 1))
        for k, frame in enumerate(frames):
            f.write(struct.pack("<IIII", 1000 + k, 0, len(frame), len(frame)) + frame)


class CensusTest(unittest.TestCase):
    def test_a_capture_is_counted_by_kind_writer_and_topic(self):
        frames = [udp_frame(7410, rtps(info_ts(), sedp_data(BEACON_WRITER, "swarmproof_Beacon")))]  # discovery
        frames += [udp_frame(7411, rtps(info_ts(), data(BEACON_WRITER))) for _ in range(3)]
        frames += [udp_frame(7413, rtps(heartbeat(BEACON_WRITER))) for _ in range(2)]
        frames += [udp_frame(7411, rtps(acknack(BEACON_WRITER)))]
        frames += [udp_frame(7411, b"not RTPS at all")]
        with tempfile.TemporaryDirectory(prefix="census-") as d:
            path = os.path.join(d, "run.pcap")
            write_pcap(path, frames)
            r = subprocess.run([sys.executable, CENSUS, path, "--json"], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            c = json.loads(r.stdout)
            self.assertEqual(c["packets"], 7)  # the non-RTPS datagram is not one
            self.assertAlmostEqual(c["seconds"], 6.0)  # first to last RTPS datagram
            rows = {(x["port"], x["lead"], x["writer"]): x for x in c["by_packet"]}
            self.assertEqual(rows[("disc", "DATA", "000003c2")]["topic"], "SEDP publications")
            self.assertEqual(rows[("data", "DATA", "00000d02")]["packets"], 3)
            self.assertEqual(rows[("data", "DATA", "00000d02")]["topic"], "swarmproof_Beacon")
            self.assertEqual(rows[("data", "HEARTBEAT", "00000d02")]["packets"], 2)
            self.assertEqual(rows[("data", "ACKNACK", "00000d02")]["packets"], 1)
            subs = {(x["kind"], x["writer"]): x["count"] for x in c["by_submessage"]}
            self.assertEqual(subs[("DATA", "00000d02")], 3)
            self.assertEqual(subs[("HEARTBEAT", "00000d02")], 2)

            # The human table says the same.
            r = subprocess.run([sys.executable, CENSUS, path], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| data | DATA | 00000d02 | swarmproof_Beacon | 3 |", r.stdout)

            # Not a pcap: a clear refusal, no traceback.
            with open(path, "wb") as f:
                f.write(b"\x0a\x0d\x0d\x0a" + bytes(40))  # pcapng's magic
            r = subprocess.run([sys.executable, CENSUS, path], capture_output=True, text=True, timeout=60)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("not a pcap file", r.stderr)
            self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
