"""Adversarial: `swarmctl run` (foraging-4, 4 robots, seed 1) with
swarm-outsider attacking on the same DDS domain. Each attack must leave the
mission intact: the run finishes, the bridge's record has the 4 real
deliveries, F_t stays within 2x of the unattacked run, every robot holds all
4 operations, no daemon crashed, and the robots the attack reached refused
its samples.

Usage: outsider_test.py BIN_DIR MISSIONS_DIR DOMAIN BASELINE_JSON CASE
CASE is `baseline` (the unattacked run: writes BASELINE_JSON, which the
other cases read) or an attack: sensor_flood, perception_ahead,
status_forge, beacon_forge, replay, flood, insider_wrong_role,
insider_revoked.
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, MISSIONS_DIR, DOMAIN, BASELINE, CASE = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
del sys.argv[1:6]

ROBOTS = 4
N = 4  # foraging-4's operations
WALL_TIMEOUT_S = 120
# An unattacked run refuses a few samples at start-up (one that arrives
# before its sender's credential); an attack must be refused more than this.
START_UP_REFUSALS = 10
# Lines a daemon leaves when it dies other than by the SIGTERM swarmctl run
# sends it.
CRASH_MARKS = re.compile(r"terminate called|Segmentation fault|Aborted|AddressSanitizer|\[critical\]")


def swarmctl(*args, check=True):
    r = subprocess.run([os.path.join(BIN_DIR, "swarmctl")] + list(args), capture_output=True, text=True, timeout=60)
    if check and r.returncode != 0:
        raise AssertionError("swarmctl %s: %d %s%s" % (" ".join(args), r.returncode, r.stdout, r.stderr))
    return r


def swarmd_pids():
    """The swarmd processes on this test's domain."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if argv and os.path.basename(argv[0]) == b"swarmd" and b"--domain" in argv:
            if argv[argv.index(b"--domain") + 1] == str(DOMAIN).encode():
                pids.append(int(pid))
    return pids


def cpu_and_rss(pid):
    """(CPU seconds, RSS in MB) of one process, or None once it is gone."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        with open("/proc/%d/status" % pid) as f:
            rss_kb = next(int(l.split()[1]) for l in f if l.startswith("VmRSS:"))
    except (OSError, StopIteration):
        return None
    ticks = os.sysconf("SC_CLK_TCK")
    return (int(fields[11]) + int(fields[12])) / ticks, rss_kb / 1024.0


class Sampler:
    """The swarmd processes' CPU time and RSS, read from /proc every poll().
    Growth is counted from a daemon's RSS once it is settled (a second after
    it is first seen: it maps its libraries and joins the domain before)."""

    SETTLE_S = 1.0

    def __init__(self):
        self.seen_at = {}
        self.first = {}  # pid -> (cpu, rss) once settled
        self.last = {}
        self.peak_rss = {}

    def poll(self):
        now = time.monotonic()
        for pid in swarmd_pids():
            got = cpu_and_rss(pid)
            if got is None:
                continue
            self.seen_at.setdefault(pid, now)
            if now - self.seen_at[pid] >= self.SETTLE_S:
                self.first.setdefault(pid, got)
            self.last[pid] = got
            self.peak_rss[pid] = max(self.peak_rss.get(pid, 0), got[1])

    def figures(self):
        return {
            "daemons": len(self.last),
            "cpu_s": round(sum(self.last[p][0] for p in self.last), 2),
            "rss_first_mb": round(max((v[1] for v in self.first.values()), default=0), 1),
            "rss_peak_mb": round(max(self.peak_rss.values(), default=0), 1),
            "rss_growth_mb": round(max((self.peak_rss[p] - self.first[p][1] for p in self.first), default=0), 1),
        }


def start_outsider(args):
    return subprocess.Popen([os.path.join(BIN_DIR, "swarm-outsider")] + args +
                            ["--domain", str(DOMAIN), "--robots", str(ROBOTS), "--operations", str(N),
                             "--duration-s", str(WALL_TIMEOUT_S)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def run_swarm(out, attack=None, before_attack=None, run_args=()):
    """swarmctl run, with `attack` (swarm-outsider's arguments) beside it:
    started first, or, with `before_attack` (which gets the run's operator
    key and returns more arguments: a credential), once the run has made its
    key. Returns (rc, record, outsider summary, /proc figures)."""
    outsider = None
    if attack is not None and before_attack is None:
        # Ready before the robots are: the whole run is attacked.
        outsider = start_outsider(attack)
        time.sleep(0.3)
    run = subprocess.Popen([os.path.join(BIN_DIR, "swarmctl"), "run", "--mission",
                            os.path.join(MISSIONS_DIR, "foraging-4.json"), "--robots", str(ROBOTS), "--seed", "1",
                            "--domain", str(DOMAIN), "--out", out, "--json", "--quiet",
                            "--timeout-s", str(WALL_TIMEOUT_S)] + list(run_args),
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sampler = Sampler()
    try:
        if before_attack is not None:
            deadline = time.monotonic() + 30
            while not os.path.exists(os.path.join(out, "operator.key")):
                if run.poll() is not None or time.monotonic() > deadline:
                    raise AssertionError("swarmctl run made no operator key")
                time.sleep(0.02)
            time.sleep(0.1)  # written atomically, but let the run get on
            outsider = start_outsider(attack + before_attack(os.path.join(out, "operator.key")))
        deadline = time.monotonic() + WALL_TIMEOUT_S + 60
        while run.poll() is None:
            sampler.poll()
            if time.monotonic() > deadline:
                run.kill()
            time.sleep(0.1)
        stdout, stderr = run.communicate()
        summary = None
        if outsider is not None:
            outsider.send_signal(signal.SIGTERM)
            o_out, o_err = outsider.communicate(timeout=30)
            if outsider.returncode != 0:
                raise AssertionError("swarm-outsider failed (%d): %s" % (outsider.returncode, o_err))
            summary = json.loads(o_out.strip().splitlines()[-1])
    finally:
        for p in (outsider, run):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()
    try:
        record = json.loads(stdout)
    except ValueError:
        raise AssertionError("swarmctl run printed no record (exit %d): %s" % (run.returncode, stderr))
    return run.returncode, record, summary, sampler.figures()


def read_baseline():
    with open(BASELINE) as f:
        return json.load(f)


class OutsiderTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="outsider-test-")
        self.out = os.path.join(self.tmp.name, "run")
        self.creds = os.path.join(self.tmp.name, "insider")

    def tearDown(self):
        self.tmp.cleanup()

    def check_mission_intact(self, rc, rec, baseline=None):
        self.assertEqual(rc, 0, json.dumps(rec, indent=1))
        self.assertTrue(rec["finished"])
        self.assertTrue(rec["every_robot_holds_all"])
        self.assertEqual(len(rec["per_robot"]), ROBOTS)
        for r in rec["per_robot"]:
            self.assertEqual(r["index"], N, r)
        self.assertEqual(sum(r["operations_performed"] for r in rec["per_robot"]), N)
        self.assertEqual(rec["world_deliveries"], N)
        self.assertEqual(rec["proofs_rejected"], 0, "a forged proof got past the trust boundary to a verifier")
        # The bridge's own record: the deliveries the world saw, not what a
        # status sample claimed.
        with open(os.path.join(self.out, "world.json")) as f:
            world = json.load(f)
        self.assertEqual(len(world["deliveries"]), N, world["deliveries"])
        if baseline is not None:
            self.assertLessEqual(rec["F_t_s"], 2 * baseline["F_t_s"],
                                 "F_t attacked %.1f s, unattacked %.1f s" % (rec["F_t_s"], baseline["F_t_s"]))
        for robot in range(1, ROBOTS + 1):
            with open(os.path.join(self.out, "swarmd-%d.log" % robot)) as f:
                log = f.read()
            self.assertIsNone(CRASH_MARKS.search(log), "swarmd %d: %s" % (robot, log[-2000:]))
            # Alive to the end: it stopped when swarmctl run told it to.
            self.assertIn("info stopping", log, "swarmd %d did not stop in order: %s" % (robot, log[-2000:]))

    def bridge_lost_tick_0(self):
        with open(os.path.join(self.out, "sim-bridge.log")) as f:
            return "at tick 0 (no answer to tick 0" in f.read()

    def attacked(self, attack, before_attack=None, run_args=()):
        baseline = read_baseline()
        rc, rec, summary, figures = run_swarm(self.out, attack, before_attack, run_args)
        if rec["finished"] and rec["F_t_s"] > 2 * baseline["F_t_s"] and self.bridge_lost_tick_0():
            # A known start-up race, not the attack's doing: a robot whose
            # first Perception arrives before the bridge's credential
            # refuses it, misses tick 0 and stands still a while; the world
            # then takes another path (docs/security.md). Once more.
            print("\n%s: F_t %.1f s after a robot missed tick 0; running again" % (CASE, rec["F_t_s"]))
            self.creds = os.path.join(self.tmp.name, "insider-again")
            # A directory of its own: swarmctl run refills its own output
            # directory but never overwrites the credentials it enrolled.
            self.out = os.path.join(self.tmp.name, "run-again")
            rc, rec, summary, figures = run_swarm(self.out, attack, before_attack, run_args)
        self.check_mission_intact(rc, rec, baseline)
        self.assertGreater(summary["written_total"], 0, summary)
        refused = [r["samples_refused"] for r in rec["per_robot"]]
        print("\n%s: F_t %.1f s (unattacked %.1f s), wall %.1f s (%.1f s), refused by robots %s, by the observer %d, "
              "outsider wrote %s, swarmd CPU %.2f s (%.2f s), RSS peak %.1f MB, growth %.1f MB" %
              (CASE, rec["F_t_s"], baseline["F_t_s"], rec["wall_s"], baseline["wall_s"], refused,
               rec["samples_refused_by_observer"], json.dumps(summary["written"]), figures["cpu_s"],
               baseline["figures"]["cpu_s"], figures["rss_peak_mb"], figures["rss_growth_mb"]))
        return rec, summary, figures

    def assert_every_robot_refused(self, rec):
        for r in rec["per_robot"]:
            self.assertGreaterEqual(r["samples_refused"], START_UP_REFUSALS,
                                    "robot %d refused no more than at start-up" % r["robot"])

    def test_baseline(self):
        rc, rec, _, figures = run_swarm(self.out)
        self.check_mission_intact(rc, rec)
        # The mission goes out by its signed head, the tree in chunks (the default).
        self.assertIsNotNone(rec["tree_server"], "the tree was served in chunks")
        self.assertGreaterEqual(rec["tree_server"]["chunks_answered"], 1, rec["tree_server"])
        # Nobody attacks, yet a few samples are refused at start-up: those
        # that arrive before their sender's credential (unknown signer).
        # Few, or the counts the attacks are held to prove nothing.
        refused = max(r["samples_refused"] for r in rec["per_robot"])
        self.assertLess(refused, START_UP_REFUSALS, rec)
        self.assertLess(rec["samples_refused_by_observer"], START_UP_REFUSALS, rec)
        print("\nbaseline: F_t %.1f s, wall %.1f s, swarmd CPU %.2f s, RSS peak %.1f MB, refused by robots %s, "
              "by the observer %d" % (rec["F_t_s"], rec["wall_s"], figures["cpu_s"], figures["rss_peak_mb"],
                                      [r["samples_refused"] for r in rec["per_robot"]],
                                      rec["samples_refused_by_observer"]))
        with open(BASELINE, "w") as f:
            json.dump({"F_t_s": rec["F_t_s"], "wall_s": rec["wall_s"], "figures": figures,
                       "samples_refused_by_observer": rec["samples_refused_by_observer"]}, f)

    def test_sensor_flood(self):
        rec, summary, _ = self.attacked(["sensor-flood"])
        self.assert_every_robot_refused(rec)

    def test_perception_ahead(self):
        rec, _, _ = self.attacked(["perception-ahead"])
        self.assert_every_robot_refused(rec)

    def test_status_forge(self):
        # Robots read no status: the observer (swarmctl run) is the target,
        # and its record must be the robots' real one.
        rec, _, _ = self.attacked(["status-forge"])
        self.assertGreaterEqual(rec["samples_refused_by_observer"], START_UP_REFUSALS)
        self.assertGreater(rec["F_t_s"], 1.0, "not the forged finish time")

    def test_beacon_forge(self):
        # On the Beacon topic (swarmctl run --radio dds), where an outsider
        # can write beacons; by the bridge's radio no robot reads the topic.
        rec, _, _ = self.attacked(["beacon-forge"], run_args=["--radio", "dds"])
        self.assert_every_robot_refused(rec)

    def test_chunk_forge(self):
        # The mission goes out by signed head and the tree in chunks (the
        # default, said explicitly) while the outsider sends newer heads for no tree,
        # requests in every robot's name and made-up chunks to every robot:
        # every robot still fetches the real tree and completes.
        rec, summary, _ = self.attacked(["chunk-forge"], run_args=["--chunks"])
        self.assert_every_robot_refused(rec)
        for kind in ("MissionHead", "ChunkRequest", "ChunkReply"):
            self.assertGreater(summary["written"].get(kind, 0), 0, summary)
        # The push process made a reply writer to each enrolled robot, and
        # to nobody the outsider made up; it answered real requests only.
        served = rec["tree_server"]
        self.assertEqual(served["reply_writers_made"], ROBOTS, served)
        self.assertGreaterEqual(served["chunks_answered"], 1, served)
        self.assertEqual(served["requests_overflowed"], 0, served)
        for robot in range(1, ROBOTS + 1):
            with open(os.path.join(self.out, "swarmd-%d.log" % robot)) as f:
                log = f.read()
            self.assertRegex(log, r"fetched mission \w+ in \d+ ms", "robot %d fetched the real tree" % robot)
            self.assertNotRegex(log, r"(accepted|fetching) mission \w+ version 2", "a forged head was believed")

    def test_replay(self):
        rec, summary, _ = self.attacked(["replay", "--capture-s", "1.2"], run_args=["--radio", "dds"])
        self.assertGreater(sum(v for k, v in summary.items() if k.startswith("captured_")), 0, summary)
        # The outsider listens until it holds what robots read; the robots
        # refuse every replay of it (with a roster, none is refused at
        # start-up any more, so these are the replays' refusals alone).
        self.assertGreater(summary.get("captured_Beacon", 0), 0, summary)
        self.assertGreaterEqual(rec["samples_refused_by_robots"], START_UP_REFUSALS)

    def test_flood(self):
        rec, summary, figures = self.attacked(["flood", "--rate", "500"])
        self.assert_every_robot_refused(rec)
        self.assertLess(figures["rss_growth_mb"], 50, figures)
        self.assertLess(rec["wall_s"], WALL_TIMEOUT_S)

    def enroll(self, key, name, role, robot_id=None, serial=None):
        where = os.path.join(self.creds, name)
        args = ["enroll", "--key", key, "--role", role, "--out", where]
        if robot_id is not None:
            args += ["--id", str(robot_id)]
        if serial is not None:
            args += ["--serial", str(serial)]
        swarmctl(*args)
        return where

    def test_insider_wrong_role(self):
        # An observer may only listen: everything it seals is refused as
        # of the wrong role (not as forged: its seals are good).
        rec, summary, _ = self.attacked(
            ["insider"], lambda key: ["--credential", self.enroll(key, "observer", "observer", serial=40)])
        self.assert_every_robot_refused(rec)
        # The observer (swarmctl run) hears only the statuses sent while it
        # runs, 2 s of wall time here, after the insider discovered it: it
        # refuses some (6 and 9 of about 30 written in two CI runs, so no
        # fixed count: 10 failed once the run got this fast); the robots'
        # refusals above are the attack's measure.
        statuses = summary["written"].get("RobotStatus", 0) + summary["written"].get("WorldStatus", 0)
        self.assertGreater(statuses, 0, summary)
        self.assertGreater(rec["samples_refused_by_observer"], 0, summary)
        self.assertIn("Beacon", summary["written"])
        self.assertIn("Perception", summary["written"])
        logs = "".join(open(os.path.join(self.out, "swarmd-%d.log" % r)).read() for r in range(1, ROBOTS + 1))
        self.assertIn("may not send", logs)

    def test_insider_revoked(self):
        # A captured robot (id 7, serial 42), revoked by the operator before
        # it speaks: its beacons, queries and proofs are refused as revoked.
        revoker = []

        def revoke(key):
            cred = self.enroll(key, "captured", "robot", robot_id=7, serial=42)
            revoker.append(subprocess.Popen([os.path.join(BIN_DIR, "swarmctl"), "revoke", "--key", key, "--serial",
                                             "42", "--version", "1", "--domain", str(DOMAIN), "--linger-ms", "3000"],
                                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE))
            time.sleep(1.0)  # the list reaches the robots first
            return ["--credential", cred, "--own-role"]

        try:
            rec, summary, _ = self.attacked(["insider"], revoke)
        finally:
            for p in revoker:
                p.wait(timeout=30)
        self.assert_every_robot_refused(rec)
        for robot in range(1, ROBOTS + 1):
            with open(os.path.join(self.out, "swarmd-%d.log" % robot)) as f:
                log = f.read()
            self.assertIn("no longer believing serial(s) 42", log)
            self.assertIn("revoked", log.split("no longer believing serial(s) 42", 1)[1])


if __name__ == "__main__":
    suite = unittest.TestSuite([OutsiderTest("test_" + CASE)])
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    sys.exit(0 if result.wasSuccessful() else 1)
