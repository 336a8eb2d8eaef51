"""Job receipts with the real binaries over real DDS on loopback.

1. README's receipt workflow, exactly as written (the shell block between the
   "receipt workflow" markers, with the built programs on PATH and README's
   domain 232 replaced by this test's own): the customer's `receipt verify
   --mission` exits 0. Then the receipt it made is forged in each way a
   dishonest operator or robot could, and `receipt verify` refuses each with
   its reason (offline: no DDS).
2. A swarm of two robots: `receipt collect` before the job is done waits and
   fails naming the missing operation, writing nothing; robot 1, which
   performed two operations, is killed; robot 2 performs the last; the
   receipt still holds robot 1's records (robot 2 relays them) and verifies.
   Robot 1 restarts on its state directory and robot 2 dies: the receipt
   comes whole from robot 1 (its own records from disk, robot 2's relayed).

Usage: receipt_workflow_test.py BIN_DIR SOURCE_DIR BASE_DOMAIN
"""
import json
import os
import re
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, SOURCE_DIR, BASE_DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "daemon"))
from swarm_harness import Swarm  # noqa: E402

CTL = os.path.join(BIN_DIR, "swarmctl")


def readme_block():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    m = re.search(r"<!-- receipt workflow: begin -->\n```sh\n(.*?)```\n<!-- receipt workflow: end -->", text, re.S)
    if not m:
        raise AssertionError("README.md has no receipt workflow block")
    return m.group(1)


def running_in(d):
    """The processes whose working directory is d (what the block started)."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            if os.path.realpath(os.readlink("/proc/%s/cwd" % pid)) == os.path.realpath(d):
                found.append(int(pid))
        except OSError:
            pass
    return found


def records_held(path):
    """How many records a records.bin holds (its count field), 0 without one
    (layout in lib/receipt/performance_record.h)."""
    try:
        with open(path, "rb") as f:
            b = f.read()
    except FileNotFoundError:
        return 0
    return struct.unpack_from("<I", b, 8)[0] if len(b) >= 12 and b[:8] == b"SWPRECS1" else 0


def serial_of(credential_path):
    """A credential file's serial ("SPC1" | role | id u32 | serial u64 ...: lib/trust/credential.h)."""
    with open(credential_path, "rb") as f:
        return struct.unpack_from("<Q", f.read(), 9)[0]


def sign_record(d, op, key_path):
    """The Ed25519 signature (hex), by key_path, of the record `op` (a receipt
    entry) as lib/receipt/performance_record.h lays its signed bytes out;
    signed with openssl, as a robot holding that key could."""
    def digest(field):
        b = bytes.fromhex(field)
        return bytes([len(b)]) + b
    body = b"swarmproof-performance-record-v1\0" + digest(op["root"])
    body += struct.pack("<QQIQQ", op["size"], op["index"], op["robot"], op["serial"], op["at_ms"])
    body += digest(op["h_s"]) + digest(op["h_a"])
    body += (b"\1" + digest(op["h_l"])) if "h_l" in op else b"\0"
    msg = os.path.join(d, "record.bin")
    with open(msg, "wb") as f:
        f.write(body)
    return subprocess.run(["openssl", "pkeyutl", "-sign", "-inkey", key_path, "-rawin", "-in", msg], check=True,
                          capture_output=True).stdout.hex()


def verify(d, receipt, extra=(), json_out=True, tree="job.tree"):
    args = [CTL, "receipt", "verify", receipt, "--tree", tree] + list(extra) + (["--json"] if json_out else [])
    r = subprocess.run(args, cwd=d, capture_output=True, text=True, timeout=60)
    return r.returncode, (json.loads(r.stdout) if json_out and r.stdout.strip() else r.stdout)


class ReceiptWorkflowTest(unittest.TestCase):
    def test_readme_workflow_then_every_forgery_is_refused(self):
        script = readme_block().replace("--domain 232", "--domain %d" % BASE_DOMAIN)
        self.assertNotIn("232", script)
        with tempfile.TemporaryDirectory(prefix="receipt-workflow-") as d:
            env = dict(os.environ, PATH=BIN_DIR + os.pathsep + os.environ["PATH"])
            try:
                r = subprocess.run(["bash", "-e", "-m", "-c", script], cwd=d, env=env, capture_output=True,
                                   text=True, timeout=150)
            finally:
                # A block that failed half-way leaves its daemons running: ours to stop.
                for _ in range(100):
                    left = running_in(d)
                    if not left:
                        break
                    time.sleep(0.1)
                for pid in left:
                    os.kill(pid, signal.SIGTERM)
            self.assertEqual(r.returncode, 0, "the block failed:\n%s\n%s" % (r.stdout[-3000:], r.stderr[-3000:]))
            self.assertEqual(left, [], "the block left processes running")
            self.assertIn("VALID", r.stdout)
            self.assertNotIn("NOT VALID", r.stdout)
            with open(os.path.join(d, "receipt.json")) as f:
                good = json.load(f)
            self.assertEqual([op["index"] for op in good["operations"]], [0, 1, 2])
            self.assertEqual({op["robot"] for op in good["operations"]}, {1})

            code, rep = verify(d, "receipt.json", ["--mission", "job.json", "--operator-key", "operator.pub"])
            self.assertEqual(code, 0, rep)
            self.assertTrue(rep["valid"])
            self.assertEqual(rep["proven"], 3)
            self.assertEqual(rep["by_robot"], {"1": 3})
            self.assertTrue(rep["mission_checked"])

            def forged(name, change):
                doc = json.loads(json.dumps(good))
                change(doc)
                with open(os.path.join(d, name), "w") as f:
                    json.dump(doc, f)
                return name

            def refused(name, why, extra=("--mission", "job.json", "--operator-key", "operator.pub"), tree="job.tree"):
                code, rep = verify(d, name, extra, tree=tree)
                self.assertEqual(code, 1, "%s: %s" % (name, rep))
                self.assertFalse(rep["valid"])
                self.assertTrue(any(why in p for p in rep["problems"]), "%s: %r not in %s" % (name, why, rep["problems"]))
                return rep

            # A mission not completed: the last operation's record left out.
            rep = refused(forged("missing.json", lambda doc: doc["operations"].pop()), "missing")
            self.assertEqual(rep["missing"], [2])
            # An operation doubled.
            rep = refused(forged("doubled.json", lambda doc: doc["operations"].append(doc["operations"][0])),
                          "more than one record")
            self.assertEqual(rep["doubled"], [0])
            # A forged h_s: H("crate Z") for operation 1. Its leaf no longer
            # leads to the root; with the mission, it is not H(sensor input).
            h_z = subprocess.run(["sha256sum"], input="crate Z", capture_output=True, text=True).stdout.split()[0]
            name = forged("h_s.json", lambda doc: doc["operations"][1].update(h_s=h_z))
            refused(name, "h_s is not the hash of its sensor input")
            refused(name, "operation 1 (robot 1)", extra=("--operator-key", "operator.pub"))
            # A record re-attributed: robot 2's name on robot 1's signature.
            refused(forged("robot.json", lambda doc: doc["operations"][0].update(robot=2)),
                    "operation 0 (robot 2): names robot 2")
            subprocess.run([CTL, "keygen", "-o", "stranger"], cwd=d, check=True, capture_output=True)
            # Re-signing as robots do: robot 1's own key over its own record
            # gives its signature again (Ed25519 is deterministic), so the
            # forgeries below differ from it only where they mean to.
            s1, s2 = serial_of(os.path.join(d, "creds/robot-1/credential")), serial_of(os.path.join(d, "creds/robot-2/credential"))
            self.assertEqual(sign_record(d, good["operations"][0], os.path.join(d, "creds/robot-1/signing.key")),
                             good["operations"][0]["signature"])
            with open(os.path.join(d, "creds/robot-2/credential"), "rb") as f:
                robot2_credential = f.read().hex()

            def resigned(op, key, **fields):
                def change(doc):
                    doc["credentials"].append(robot2_credential)
                    doc["operations"][op].update(fields)
                    doc["operations"][op]["signature"] = sign_record(d, doc["operations"][op], os.path.join(d, key))
                return change

            # A record re-signed by another enrolled robot than the one named:
            # robot 2 signs robot 1's record; or names robot 1 under its own serial.
            refused(forged("resigned.json", resigned(0, "creds/robot-2/signing.key")),
                    "operation 0 (robot 1): the signature is not by robot 1 (serial %d)" % s1)
            refused(forged("serial.json", resigned(0, "creds/robot-2/signing.key", serial=s2)),
                    "operation 0 (robot 1): names robot 1 (serial %d) but is checked against robot 2" % s2)
            # A signature by an unenrolled key, under robot 1's name or a serial of its own.
            refused(forged("unenrolled.json", resigned(1, "stranger.key")),
                    "operation 1 (robot 1): the signature is not by robot 1")
            refused(forged("unenrolled-serial.json", resigned(1, "stranger.key", serial=424242)),
                    "which no credential issued by the operator's key in the receipt has (an unenrolled key)")
            # Another root: the customer's other job's tree.
            with open(os.path.join(d, "other.json"), "w") as f:
                json.dump({"operations": [{"sensor": "crate %s" % c, "action": "carry to target"} for c in "XYZ"]}, f)
            subprocess.run([CTL, "mission", "encode", "other.json", "-o", "other.tree"], cwd=d, check=True,
                           capture_output=True)
            refused("receipt.json", "the receipt is for root", extra=("--operator-key", "operator.pub"),
                    tree="other.tree")
            # A tampered announcement.
            refused(forged("announcement.json", lambda doc: doc["announcement"].update(version=2)),
                    "the announcement (version 2, by head) is not signed")
            # Everything under another operator's key: an unenrolled signer.
            refused("receipt.json", "not issued by the operator's key", extra=("--operator-key", "stranger.pub"))
            # Without a key of one's own, the receipt's own is used, and said so.
            code, rep = verify(d, "receipt.json", ["--mission", "job.json"])
            self.assertEqual((code, rep["operator_key"]), (0, "the receipt's own"))
            # Human output: a short report with the reason; unreadable input is exit 2.
            code, text = verify(d, "missing.json", ["--operator-key", "operator.pub"], json_out=False)
            self.assertEqual(code, 1)
            self.assertIn("NOT VALID", text)
            self.assertIn("refused: 1 operation(s) missing", text)
            with open(os.path.join(d, "garbled.json"), "w") as f:
                f.write("{\"format\": ")
            self.assertEqual(verify(d, "garbled.json", ["--operator-key", "operator.pub"])[0], 2)

    def test_collect_waits_names_what_is_missing_and_outlives_the_performer(self):
        swarm = Swarm(BIN_DIR, os.path.join(SOURCE_DIR, "missions"), BASE_DOMAIN + 1)
        try:
            job = swarm.path("job.json")
            with open(job, "w") as f:
                json.dump({"operations": [{"sensor": "crate %s" % c, "action": "stop"} for c in "ABC"]}, f)
            tree = swarm.path("job.tree")
            swarm.swarmctl(["mission", "encode", job, "-o", tree])
            swarm.start(1, 0.2, 0.3)
            swarm.start(2, 0.4, 0.3)
            self.assertEqual(swarm.push(tree, extra=["--wait-robots", "2"]).returncode, 0)
            swarm.swarmctl(["inject", "sensor", "--domain", str(swarm.domain), "--robot", "1", "--credential",
                            swarm.path("credentials", "bridge"), "crate A", "crate B"])
            swarm.wait_until(lambda s: 2 in s and s[2]["index"] == 2, what="robot 2 learns 2 operations")
            # Pushed by head (the default), the tree in chunks: the announcement
            # carries no tree, so collect is told which without --tree.
            bare = ["receipt", "collect", "--domain", str(swarm.domain), "--operator-key", swarm.path("operator.pub"),
                    "-o", swarm.path("receipt.json"), "--timeout-s", "30"]
            r = swarm.swarmctl(bare, check=False)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("was handed over in chunks, announced by its signed head alone: give its tree file", r.stderr)
            self.assertFalse(os.path.exists(swarm.path("receipt.json")))
            collect = ["receipt", "collect", "--domain", str(swarm.domain), "--operator-key",
                       swarm.path("operator.pub"), "--tree", tree, "-o", swarm.path("receipt.json")]
            r = swarm.swarmctl(collect + ["--timeout-s", "2"], check=False)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("1 of 3 missing, operation(s) 2 (nothing written)", r.stderr)
            self.assertFalse(os.path.exists(swarm.path("receipt.json")))
            # The performer of operations 0 and 1 dies; robot 2 does the last.
            swarm.kill(1)
            swarm.inject_sensor(2, "crate C")
            r = swarm.swarmctl(collect + ["--timeout-s", "30", "--json"], check=False)
            self.assertEqual(r.returncode, 0, r.stderr)
            out = json.loads(r.stdout)
            self.assertEqual(out["by_robot"], {"1": 2, "2": 1})
            code, rep = verify(swarm.dir, "receipt.json", ["--mission", "job.json", "--operator-key", "operator.pub"])
            self.assertEqual(code, 0, rep)
            # Robot 1 restarts on its state directory: it publishes again the
            # records it signed, and relays robot 2's; then robot 2 dies, and
            # the receipt comes whole from robot 1 alone.
            swarm.start(1, 0.2, 0.3)
            deadline = time.time() + 20
            while records_held(swarm.path("state-1", "records.bin")) < 3 and time.time() < deadline:
                time.sleep(0.1)
            self.assertEqual(records_held(swarm.path("state-1", "records.bin")), 3)
            swarm.kill(2)
            again = collect[:-1] + [swarm.path("receipt-2.json"), "--timeout-s", "30", "--json"]
            r = swarm.swarmctl(again, check=False)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(json.loads(r.stdout)["by_robot"], {"1": 2, "2": 1})
            self.assertEqual(verify(swarm.dir, "receipt-2.json", ["--operator-key", "operator.pub"])[0], 0)
            # Never over a file it did not make.
            r = swarm.swarmctl(collect + ["--timeout-s", "5"], check=False)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("receipt.json", r.stderr)
        finally:
            swarm.close()


if __name__ == "__main__":
    unittest.main()
