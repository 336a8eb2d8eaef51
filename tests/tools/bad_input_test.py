#!/usr/bin/env python3
"""Bad input to the real swarmctl, swarmd and sim-bridge, case by case.

Each case runs one command in a fresh directory of files an operator might
have lying around (a mission, notes, a FIFO, a symlink, a directory, an
earlier tree and key), and asserts three things: the exit code
(platform/command_line.h's scheme: 2 for a usage or input error), one line on
stderr that names the offending option or file, and that nothing in the
directory changed (every entry's kind, link target and SHA-256, before and
after).

Usage: bad_input_test.py BIN_DIR MISSIONS_DIR DOMAIN
"""
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
SWARMCTL = os.path.join(BIN_DIR, "swarmctl")
SWARMD = os.path.join(BIN_DIR, "swarmd")
BRIDGE = os.path.join(BIN_DIR, "sim-bridge")
D = str(DOMAIN)

# name, argv (run in the fixture directory), expected exit code, pattern the
# single stderr line must match.
CASES = [
    # Outputs: never over the input, an existing file, or anything not a file.
    ("encode over its own input", [SWARMCTL, "mission", "encode", "m.json", "-o", "m.json", "--force"], 2,
     r"m\.json: is this command's input"),
    ("encode over a hard link to its input", [SWARMCTL, "mission", "encode", "m.json", "-o", "hard.json", "--force"], 2,
     r"hard\.json: is this command's input"),
    ("encode over an existing tree", [SWARMCTL, "mission", "encode", "m.json", "-o", "old.tree"], 2,
     r"old\.tree: exists; pass --force"),
    ("encode default output exists", [SWARMCTL, "mission", "encode", "old.json"], 2, r"old\.tree: exists"),
    ("encode into a FIFO", [SWARMCTL, "mission", "encode", "m.json", "-o", "fifo", "--force"], 2, r"fifo: is a FIFO"),
    ("encode through a symlink", [SWARMCTL, "mission", "encode", "m.json", "-o", "link", "--force"], 2,
     r"link: is a symbolic link"),
    ("encode onto a directory", [SWARMCTL, "mission", "encode", "m.json", "-o", "notes", "--force"], 2,
     r"notes: is a directory"),
    ("encode onto a device", [SWARMCTL, "mission", "encode", "m.json", "-o", "/dev/null", "--force"], 2,
     r"/dev/null: is a device"),
    ("encode into a missing directory", [SWARMCTL, "mission", "encode", "m.json", "-o", "none/m.tree"], 2,
     r"none/m\.tree: directory none does not exist"),
    ("encode to stdout without --json", [SWARMCTL, "mission", "encode", "m.json", "-o", "-"], 2, r"add --json"),
    ("tokens over its own input", [SWARMCTL, "mission", "tokens", "f.json", "-o", "f.json", "--force"], 2,
     r"f\.json: is this command's input"),
    ("tokens over an existing mission", [SWARMCTL, "mission", "tokens", "f.json", "-o", "m.json"], 2,
     r"m\.json: exists"),
    ("keygen over an existing key", [SWARMCTL, "keygen", "-o", "op"], 2, r"op\.key: exists"),
    ("keygen through a symlink", [SWARMCTL, "keygen", "-o", "link-to", "--force"], 2, r"link-to\.key: is a symbolic link"),
    ("run --out the working directory", [SWARMCTL, "run", "--mission", "f.json", "--out", ".", "--domain", D], 2,
     r"\.: is a directory that is not empty.*--force"),
    ("run --out a directory of notes", [SWARMCTL, "run", "--mission", "f.json", "--out", "notes", "--domain", D], 2,
     r"notes: is a directory that is not empty"),
    ("run --out a file", [SWARMCTL, "run", "--mission", "f.json", "--out", "m.json", "--domain", D], 2,
     r"m\.json: is not a regular file|m\.json: is .*not a directory"),
    ("run --out a symlink", [SWARMCTL, "run", "--mission", "f.json", "--out", "dirlink", "--domain", D, "--force"], 2,
     r"dirlink: is a symbolic link"),
    ("experiment --out a directory of notes",
     [SWARMCTL, "experiment", "foraging", "--n", "2", "--robots", "1", "--runs", "1", "--out", "notes", "--quiet"], 2,
     r"notes: is a directory that is not empty"),
    # Numbers: ranges, no wrap-around, checked before anything is allocated.
    ("prove --op -1", [SWARMCTL, "mission", "prove", "m.json", "--op", "-1"], 2, r"--op: \"-1\" is not a whole number"),
    ("prove --op past the end", [SWARMCTL, "mission", "prove", "m.json", "--op", "16"], 2, r"m\.json: --op 16 is out of range"),
    ("bench --sizes 0", [SWARMCTL, "bench", "table1", "--sizes", "0"], 2, r"--sizes"),
    ("bench --sizes -5", [SWARMCTL, "bench", "table1", "--sizes", "-5"], 2, r"--sizes"),
    ("bench --hash md5", [SWARMCTL, "bench", "table1", "--hash", "md5"], 2, r"--hash"),
    ("bench --threads -1", [SWARMCTL, "bench", "table1", "--threads", "-1"], 2, r"--threads"),
    ("push --version -1", [SWARMCTL, "push", "old.tree", "--key", "op.key", "--version", "-1", "--domain", D], 2,
     r"--version"),
    ("push --version 0", [SWARMCTL, "push", "old.tree", "--key", "op.key", "--version", "0", "--domain", D], 2,
     r"--version"),
    ("push --version 2^64-1", [SWARMCTL, "push", "old.tree", "--key", "op.key", "--version", "18446744073709551615",
                               "--domain", D], 2, r"--version"),
    ("push --timeout-ms -5", [SWARMCTL, "push", "old.tree", "--key", "op.key", "--timeout-ms", "-5", "--domain", D], 2,
     r"--timeout-ms"),
    ("push --domain 999", [SWARMCTL, "push", "old.tree", "--key", "op.key", "--domain", "999"], 2, r"--domain"),
    ("status --listen-ms 0", [SWARMCTL, "status", "--once", "--listen-ms", "0", "--domain", D], 2, r"--listen-ms"),
    ("inject --robot 0", [SWARMCTL, "inject", "sensor", "--robot", "0", "red", "--domain", D], 2, r"--robot"),
    ("experiment --threads 100000", [SWARMCTL, "experiment", "foraging", "--threads", "100000", "--out", "x"], 2,
     r"--threads"),
    ("experiment --robots 99999999999", [SWARMCTL, "experiment", "foraging", "--robots", "99999999999", "--out", "x"], 2,
     r"--robots"),
    ("experiment --robots -5", [SWARMCTL, "experiment", "foraging", "--robots", "-5", "--out", "x"], 2, r"--robots"),
    ("experiment --robots 0", [SWARMCTL, "experiment", "foraging", "--robots", "0", "--out", "x"], 2, r"--robots"),
    ("experiment --seed -1", [SWARMCTL, "experiment", "foraging", "--seed", "-1", "--out", "x"], 2, r"--seed"),
    ("experiment maze with a foraging mission", [SWARMCTL, "experiment", "maze", "--mission", "f.json", "--out", "x"], 2,
     r"f\.json: is not a maze mission"),
    ("attack --n 9", [SWARMCTL, "experiment", "attack", "--n", "9", "--out", "x"], 2, r"--n"),
    ("run --speed 0", [SWARMCTL, "run", "--mission", "f.json", "--speed", "0", "--out", "x", "--domain", D], 2,
     r"--speed"),
    ("run --time-cap-s -5", [SWARMCTL, "run", "--mission", "f.json", "--time-cap-s", "-5", "--out", "x", "--domain", D],
     2, r"--time-cap-s"),
    ("run --time-cap-s nan", [SWARMCTL, "run", "--mission", "f.json", "--time-cap-s", "nan", "--out", "x", "--domain",
                              D], 2, r"--time-cap-s"),
    ("run --robots 0", [SWARMCTL, "run", "--mission", "f.json", "--robots", "0", "--out", "x", "--domain", D], 2,
     r"--robots"),
    ("run --timeout-s -1", [SWARMCTL, "run", "--mission", "f.json", "--timeout-s", "-1", "--out", "x", "--domain", D],
     2, r"--timeout-s"),
    ("verify an unreadable proof", [SWARMCTL, "mission", "verify", "--proof", "none.json", "--root", "00"], 2,
     r"none\.json: "),
    ("an unknown subcommand", [SWARMCTL, "encode", "m.json"], 2, r"swarmctl: unknown subcommand \"encode\" \(one of: "),
    ("an unknown nested subcommand", [SWARMCTL, "mission", "encdoe", "m.json"], 2,
     r"unknown subcommand \"encdoe\" of mission \(one of: encode, "),
    ("SWARMPROOF_DOMAIN out of range", ["env", "SWARMPROOF_DOMAIN=999", SWARMCTL, "status", "--once"], 2,
     r"--domain: \"999\""),
    ("an unknown option", [SWARMCTL, "mission", "show", "m.json", "--jsno"], 2, r"--jsno"),
    # swarmd: every number has a range, every word a list.
    ("swarmd --log-level bogus", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--log-level",
                                  "bogus"], 2, r"--log-level"),
    ("swarmd --beacon-ms 0", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--beacon-ms", "0"], 2,
     r"--beacon-ms"),
    ("swarmd --tick-ms 0", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--tick-ms", "0"], 2,
     r"--tick-ms"),
    ("swarmd --id 0", [SWARMD, "--id", "0", "--domain", D, "--credential", "cred-1"], 2, r"--id"),
    ("swarmd --id -1", [SWARMD, "--id", "-1", "--domain", D, "--credential", "cred-1"], 2, r"--id"),
    ("swarmd --comm-range -1", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--comm-range", "-1"], 2,
     r"--comm-range"),
    ("swarmd --lease-ms -1", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--lease-ms", "-1"], 2,
     r"--lease-ms"),
    ("swarmd empty --actions", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--actions", ","], 2,
     r"--actions"),
    ("swarmd --controller bogus", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--controller",
                                   "bogus"], 2, r"--controller"),
    ("swarmd --inject-drop 2", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--inject-drop", "2"], 2,
     r"--inject-drop"),
    ("swarmd --operator-key missing", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--operator-key", "none.pub"], 2,
     r"--operator-key"),
    # Credentials: missing, of another role, of another robot, from another
    # operator, expired (EXPIRED, made once: valid for under a second).
    ("swarmd without a credential dir", [SWARMD, "--id", "1", "--domain", D, "--credential", "nodir"], 2,
     r"credential nodir: .*swarmctl enroll"),
    ("swarmd with the bridge's credential", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-bridge"], 2,
     r"credential cred-bridge: it is the credential of bridge .*not of a robot"),
    ("swarmd with another robot's credential", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-2"], 2,
     r"credential cred-2: it is the credential of robot 2 .*not of robot 1"),
    ("swarmd with another operator's key", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1",
                                            "--operator-key", "other.pub"], 2,
     r"--operator-key other\.pub is not the operator who enrolled cred-1"),
    ("bridge with a robot's credential", [BRIDGE, "--credential", "cred-1", "--domain", D, "--robots", "1",
                                          "--mission-kind", "maze"], 2,
     r"credential cred-1: it is the credential of robot 1 .*not of a bridge"),
    ("inject with a robot's credential", [SWARMCTL, "inject", "sensor", "--domain", D, "--robot", "1", "--credential",
                                          "cred-1", "red"], 2, r"credential cred-1: .*not of a bridge"),
    ("enroll over an existing credential", [SWARMCTL, "enroll", "--key", "op.key", "--role", "robot", "--id", "1",
                                            "--out", "cred-1"], 2, r"cred-1/credential already exists"),
    ("enroll a robot without an id", [SWARMCTL, "enroll", "--key", "op.key", "--role", "robot", "--out", "new"], 2,
     r"--id"),
    ("enroll an unknown role", [SWARMCTL, "enroll", "--key", "op.key", "--role", "operator", "--out", "new"], 2,
     r"--role"),
    ("status without the operator's key", [SWARMCTL, "status", "--once", "--domain", D], 2, r"--operator-key"),
    # World profiles (missions/profiles): refused in one line naming the file and the field, by every
    # program that reads one, before anything starts.
    ("experiment --profile out of range", [SWARMCTL, "experiment", "foraging", "--n", "2", "--robots", "1", "--runs",
                                           "1", "--profile", "lossy.json", "--out", "x"], 2,
     r"lossy\.json: field \"communication\.loss\": must be a number in \[0, 1\]"),
    ("experiment --profile missing a field", [SWARMCTL, "experiment", "maze", "--profile", "short.json", "--out", "x"],
     2, r"short\.json: field \"controller\.cruise_mps\" is missing"),
    ("experiment --profile unknown field", [SWARMCTL, "experiment", "foraging", "--profile", "extra.json", "--out",
                                            "x"], 2, r"extra\.json: unknown field \"sensing\.sonar_m\""),
    ("experiment --profile not JSON", [SWARMCTL, "experiment", "foraging", "--profile", "m.tree.txt", "--out", "x"],
     2, r"m\.tree\.txt: not valid JSON"),
    ("experiment --profile missing file", [SWARMCTL, "experiment", "foraging", "--profile", "none.json", "--out", "x"],
     2, r"--profile"),
    ("experiment --drop with a lossy profile", [SWARMCTL, "experiment", "foraging", "--profile", "authors.json",
                                                "--drop", "0.1", "--out", "x"], 2,
     r"authors\.json: the profile sets a loss \(communication\.loss\); give it there or with --drop"),
    ("run --profile out of range", [SWARMCTL, "run", "--mission", "f.json", "--profile", "lossy.json", "--out", "x",
                                    "--domain", D], 2, r"lossy\.json: field \"communication\.loss\""),
    ("swarmd --profile out of range", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--profile",
                                       "lossy.json"], 2, r"lossy\.json: field \"communication\.loss\""),
    ("swarmd --profile with --comm-range", [SWARMD, "--id", "1", "--domain", D, "--credential", "cred-1", "--profile",
                                            "authors.json", "--comm-range", "2"], 2, r"--profile.*--comm-range|--comm-range.*--profile"),
    ("bridge --profile out of range", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1",
                                       "--mission-kind", "maze", "--profile", "lossy.json"], 2,
     r"lossy\.json: field \"communication\.loss\""),
    ("bridge --profile with --arena-side-m", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1",
                                              "--profile", "authors.json", "--arena-side-m", "3"], 2,
     r"--profile.*--arena-side-m|--arena-side-m.*--profile"),
    # sim-bridge.
    ("bridge --cells-per-side 100000", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--cells-per-side", "100000"], 2,
     r"--cells-per-side"),
    ("bridge --time-cap-s -5", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--time-cap-s", "-5"], 2, r"--time-cap-s"),
    ("bridge --robots 0", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "0"], 2, r"--robots"),
    ("bridge --seed -1", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--seed", "-1"], 2, r"--seed"),
    ("bridge --speed 0", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--speed", "0"], 2, r"--speed"),
    ("bridge --mission-kind bogus", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--mission-kind", "bogus"], 2,
     r"--mission-kind"),
    ("bridge --record into a FIFO", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--mission-kind", "maze", "--record", "fifo"], 2,
     r"--record: fifo: is a FIFO"),
    ("bridge --record through a symlink", [BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--mission-kind", "maze", "--record", "link"], 2,
     r"--record: link: is a symbolic link"),
]


def make_fixture(work):
    shutil.copy(os.path.join(MISSIONS_DIR, "maze.json"), os.path.join(work, "m.json"))
    shutil.copy(os.path.join(MISSIONS_DIR, "foraging-4.json"), os.path.join(work, "f.json"))
    shutil.copy(os.path.join(MISSIONS_DIR, "foraging-2.json"), os.path.join(work, "old.json"))
    os.link(os.path.join(work, "m.json"), os.path.join(work, "hard.json"))
    os.mkfifo(os.path.join(work, "fifo"))
    with open(os.path.join(work, "target.txt"), "w") as f:
        f.write("a symlink points here\n")
    os.symlink("target.txt", os.path.join(work, "link"))
    os.symlink("target.txt", os.path.join(work, "link-to.key"))
    os.makedirs(os.path.join(work, "notes"))
    with open(os.path.join(work, "notes", "todo.txt"), "w") as f:
        f.write("my notes\n")
    with open(os.path.join(MISSIONS_DIR, "profiles", "paper-text.json")) as f:
        profile = json.load(f)
    shutil.copy(os.path.join(MISSIONS_DIR, "profiles", "authors-code.json"), os.path.join(work, "authors.json"))
    for name, edit in (("lossy.json", lambda p: p["communication"].update(loss=2)),
                       ("short.json", lambda p: p["controller"].pop("cruise_mps")),
                       ("extra.json", lambda p: p["sensing"].update(sonar_m=1))):
        edited = json.loads(json.dumps(profile))
        edit(edited)
        with open(os.path.join(work, name), "w") as f:
            json.dump(edited, f)
    with open(os.path.join(work, "m.tree.txt"), "w") as f:
        f.write("not a profile\n")
    os.makedirs(os.path.join(work, "emptydir"))
    os.symlink("emptydir", os.path.join(work, "dirlink"))
    for args in (["mission", "encode", "old.json", "-o", "old.tree"], ["keygen", "-o", "op"], ["keygen", "-o", "other"],
                 ["enroll", "--key", "op.key", "--role", "robot", "--id", "1", "--out", "cred-1"],
                 ["enroll", "--key", "op.key", "--role", "robot", "--id", "2", "--out", "cred-2"],
                 ["enroll", "--key", "op.key", "--role", "bridge", "--out", "cred-bridge"]):
        subprocess.run([SWARMCTL] + args, cwd=work, check=True, capture_output=True)


def read(path):
    with open(path) as f:
        return f.read()


def snapshot(work):
    """Every entry under work: its kind and, for files, a digest of the bytes."""
    seen = {}
    for root, dirs, files in os.walk(work):
        for name in dirs + files:
            path = os.path.join(root, name)
            rel = os.path.relpath(path, work)
            st = os.lstat(path)
            if os.path.islink(path):
                seen[rel] = "link -> " + os.readlink(path)
            elif os.path.isdir(path):
                seen[rel] = "dir"
            elif os.path.isfile(path):
                with open(path, "rb") as f:
                    seen[rel] = "file %s %o" % (hashlib.sha256(f.read()).hexdigest(), st.st_mode)
            else:
                seen[rel] = "special %o" % st.st_mode
    return seen


class BadInputTest(unittest.TestCase):
    def test_each_bad_input_is_refused_in_one_line_and_changes_nothing(self):
        for name, argv, want_rc, pattern in CASES:
            with self.subTest(name), tempfile.TemporaryDirectory(prefix="bad-input-") as work:
                make_fixture(work)
                before = snapshot(work)
                r = subprocess.run(argv, cwd=work, capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL)
                lines = [l for l in r.stderr.splitlines() if l.strip()]
                self.assertEqual(r.returncode, want_rc, "%s\nstdout: %s\nstderr: %s" % (argv, r.stdout, r.stderr))
                self.assertEqual(len(lines), 1, "not one line: %r" % r.stderr)
                self.assertRegex(lines[0], pattern)
                self.assertEqual(snapshot(work), before, "the directory changed")

    def test_an_expired_credential_is_refused(self):
        with tempfile.TemporaryDirectory(prefix="bad-input-") as work:
            make_fixture(work)
            subprocess.run([SWARMCTL, "enroll", "--key", "op.key", "--role", "robot", "--id", "3", "--out", "brief",
                            "--valid-days", "0.00001"], cwd=work, check=True, capture_output=True)  # under a second
            time.sleep(1.5)
            r = subprocess.run([SWARMD, "--id", "3", "--domain", D, "--credential", "brief"], cwd=work,
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertRegex(r.stderr.strip(), r"credential brief: credential of robot 3 \(serial \d+\) expired at")

    def test_a_simulator_with_no_robot_is_not_a_success(self):
        # Nothing to simulate: it stops at once with a negative result (the
        # log says why) instead of running its whole time cap and exiting 0.
        with tempfile.TemporaryDirectory(prefix="bad-input-") as work:
            make_fixture(work)
            r = subprocess.run([BRIDGE, "--credential", "cred-bridge", "--domain", D, "--robots", "1", "--mission-kind",
                                "maze", "--wait-robots-ms", "300", "--record", "world.json"], cwd=work,
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("no robot joined within --wait-robots-ms 300 ms", r.stderr)
            with open(os.path.join(work, "world.json")) as f:
                self.assertEqual(json.load(f)["stopped_by"], "no_robots")

    def test_bash_completion_comes_from_the_command_line(self):
        script = subprocess.run([SWARMCTL, "completion", "bash"], capture_output=True, text=True, check=True).stdout
        def complete(*words):
            probe = script + '\nCOMP_WORDS=(%s); COMP_CWORD=%d; _swarmctl; echo "${COMPREPLY[*]}"\n' % (
                " ".join('"%s"' % w for w in words), len(words) - 1)
            return subprocess.run(["bash", "-c", probe], capture_output=True, text=True, check=True).stdout.split()
        self.assertIn("enroll", complete("swarmctl", "en"))
        self.assertEqual(complete("swarmctl", "mission", "enc"), ["encode"])
        self.assertIn("--force", complete("swarmctl", "mission", "encode", "--f"))
        self.assertIn("--wait-complete", complete("swarmctl", "status", "--wa"))
        self.assertIn("--serial", complete("swarmctl", "revoke", "--se"))

    def test_results_have_json(self):
        with tempfile.TemporaryDirectory(prefix="bad-input-") as work:
            r = subprocess.run([SWARMCTL, "keygen", "-o", "k", "--json"], cwd=work, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(json.loads(r.stdout), {"private_key": "k.key", "public_key": "k.pub"})
            shutil.copy(os.path.join(MISSIONS_DIR, "foraging-2.json"), os.path.join(work, "f.json"))
            r = subprocess.run([SWARMCTL, "mission", "tokens", "f.json", "-o", "t.json", "--json"], cwd=work,
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            out = json.loads(r.stdout)
            self.assertEqual(out["output"], "t.json")
            self.assertEqual([l.split("#")[0] for l in out["labels"]], ["green", "magenta"])

    def test_verify_json_tells_an_error_from_an_invalid_proof(self):
        with tempfile.TemporaryDirectory(prefix="bad-input-") as work:
            r = subprocess.run([SWARMCTL, "mission", "verify", "--proof", os.path.join(work, "none.json"), "--root",
                                "00", "--json"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn('"error"', r.stdout)
            self.assertNotIn('"valid"', r.stdout)

    def test_every_binary_says_its_version(self):
        for binary, name in ((SWARMCTL, "swarmctl"), (SWARMD, "swarmd"), (BRIDGE, "sim-bridge")):
            r = subprocess.run([binary, "--version"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertRegex(r.stdout.strip(), r"^%s \d+\.\d+\.\d+$" % re.escape(name))

    def test_outputs_that_are_allowed_are_written(self):
        with tempfile.TemporaryDirectory(prefix="bad-input-") as work:
            make_fixture(work)
            r = subprocess.run([SWARMCTL, "mission", "encode", "m.json", "-o", "-", "--json"], cwd=work,
                               capture_output=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(r.stdout.startswith(b"SWPTREE\n"), "the tree on standard output")
            self.assertIn(b'"root"', r.stderr)
            r = subprocess.run([SWARMCTL, "mission", "encode", "old.json", "-o", "old.tree", "--force"], cwd=work,
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            # A run directory is made fresh and marked; an empty directory is taken.
            r = subprocess.run([SWARMCTL, "experiment", "foraging", "--n", "2", "--robots", "1", "--runs", "1",
                                "--out", "emptydir", "--quiet"], cwd=work, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(os.path.exists(os.path.join(work, "emptydir", ".swarmproof-output")))
            again = subprocess.run([SWARMCTL, "experiment", "foraging", "--n", "2", "--robots", "1", "--runs", "1",
                                    "--out", "emptydir", "--quiet"], cwd=work, capture_output=True, text=True)
            self.assertEqual(again.returncode, 0, "its own directory is refilled: " + again.stderr)
            # The default maze is the shipped one, whatever the working directory.
            r = subprocess.run([SWARMCTL, "experiment", "maze", "--robots", "16", "--runs", "1", "--out", "maze-out",
                                "--quiet"], cwd=work, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            # With --force, a directory of notes takes the output and keeps the notes.
            r = subprocess.run([SWARMCTL, "experiment", "foraging", "--n", "2", "--robots", "1", "--runs", "1",
                                "--out", "notes", "--quiet", "--force"], cwd=work, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(work, "notes", "todo.txt")) as f:
                self.assertEqual(f.read(), "my notes\n")

    def test_a_second_daemon_on_one_state_dir_is_refused(self):
        with tempfile.TemporaryDirectory(prefix="bad-input-") as work:
            make_fixture(work)
            args = ["--domain", D, "--state-dir", "state"]
            first = subprocess.Popen([SWARMD, "--id", "1", "--credential", "cred-1"] + args, cwd=work, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
            try:
                deadline = time.monotonic() + 20
                lock = os.path.join(work, "state", "lock")
                while not (os.path.exists(lock) and read(lock).strip() == str(first.pid)):
                    self.assertIsNone(first.poll(), "the first daemon ended")
                    self.assertLess(time.monotonic(), deadline, "the first daemon took no lock")
                    time.sleep(0.05)
                before = snapshot(os.path.join(work, "state"))
                second = subprocess.run([SWARMD, "--id", "2", "--credential", "cred-2"] + args, cwd=work, capture_output=True, text=True,
                                        timeout=30)
                self.assertEqual(second.returncode, 2, second.stderr)
                self.assertRegex(second.stderr, r"--state-dir state: .*locked by another process \(pid %d\)" % first.pid)
                self.assertEqual(snapshot(os.path.join(work, "state")), before)
                self.assertIsNone(first.poll(), "the first daemon still runs")
            finally:
                first.send_signal(signal.SIGTERM)
                self.assertEqual(first.wait(timeout=20), 0, "a daemon stopped by SIGTERM exits 0")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
