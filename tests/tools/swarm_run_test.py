"""End-to-end: `swarmctl run` with real swarmd and sim-bridge processes over
DDS on loopback completes the paper's missions, and counts AC at F_t exactly
on the bridge's clock.

Usage: swarm_run_test.py BIN_DIR MISSIONS_DIR DOMAIN CASE
CASE is foraging4 (foraging, n = 4, 4 robots), maze16 (the 16-wall maze,
16 robots), runjson (a run whose record cannot be written), arena (a larger
arena, --arena-side, and the CPU figures of the record) or profile (a
world profile, missions/profiles/authors-code.json, taken by `swarmctl run
--profile` and `swarmctl experiment --profile` alike).
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest

BIN_DIR, MISSIONS_DIR, DOMAIN, CASE = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
del sys.argv[1:5]


TICK_MS = 100  # the bridge's tick: in lockstep every robot time is a multiple of it


def command(mission, robots, seed, out, *extra):
    return [os.path.join(BIN_DIR, "swarmctl"), "run", "--mission", os.path.join(MISSIONS_DIR, mission),
            "--robots", str(robots), "--seed", str(seed), "--domain", str(DOMAIN), "--out", out, "--json",
            "--quiet", "--timeout-s", "400"] + list(extra)


def run(mission, robots, seed, out, *extra):
    r = subprocess.run(command(mission, robots, seed, out, *extra), capture_output=True, text=True, timeout=480)
    try:
        record = json.loads(r.stdout)
    except ValueError:
        raise AssertionError("swarmctl run printed no record (exit %d): %s %s" % (r.returncode, r.stdout, r.stderr))
    return r.returncode, record


class SwarmRunTest(unittest.TestCase):
    def check_common(self, rc, rec, n, robots):
        self.assertEqual(rc, 0, json.dumps(rec, indent=1))
        self.assertTrue(rec["finished"])
        self.assertLess(rec["F_t_s"], rec["time_cap_s"])
        self.assertTrue(rec["every_robot_holds_all"], "every robot's final state holds all n operations")
        self.assertEqual(len(rec["per_robot"]), robots)
        for r in rec["per_robot"]:
            self.assertEqual(r["index"], n)
            self.assertEqual(r["proofs_rejected"], 0)
        self.assertEqual(sum(r["operations_performed"] for r in rec["per_robot"]), n,
                         "each operation performed exactly once")
        self.assertLessEqual(rec["AC_bytes"], rec["AC_ul_bytes"])
        # AC is the paper's: counted at F_t, not once every robot holds all
        # (which is always AC_ul, since each robot accepts each operation it
        # did not perform exactly once).
        self.assertEqual(rec["AC_counted_at"], "F_t")
        self.assertLessEqual(rec["proofs_accepted_at_F_t"], rec["proofs_accepted"])
        self.assertEqual(rec["proofs_accepted"], n * (robots - 1))
        self.assertEqual(rec["AC_end_bytes"], rec["AC_ul_bytes"])
        per_proof = rec["AC_ul_bytes"] // (n * (robots - 1))
        self.assertEqual(rec["AC_bytes"], rec["proofs_accepted_at_F_t"] * per_proof)
        self.assertGreater(rec["bytes_sent"], 0)
        # The reply side: evidence alone between tree-holding
        # robots, so 64 bytes per proof sent; some proofs came from replies
        # overheard; no honest robot ignored another.
        self.assertEqual(rec["AC_sent_counted_at"], "F_t")
        self.assertLessEqual(rec["AC_sent_bytes"], rec["proof_bytes_sent"])
        self.assertEqual(rec["proof_bytes_sent"], 64 * rec["proofs_sent"])
        self.assertGreaterEqual(rec["proofs_sent"] + rec["overheard_accepted"], rec["proofs_accepted"])
        self.assertEqual(rec["suspensions"], 0, "an honest run suspends no one")
        self.check_ac_at_finish(rec, n)

    def check_ac_at_finish(self, rec, n, synced=True):
        """AC at F_t from the robots' own acceptance times, on the bridge's
        clock: recounted here by the documented rule, to the proof. With
        synced, every robot holds all n operations by the end."""
        ft_ms = round(rec["F_t_s"] * 1000)
        self.assertEqual(ft_ms % TICK_MS, 0, "F_t is a tick of the bridge's clock")
        finishers = [r for r in rec["per_robot"] if r["finished_ms"] > 0]
        self.assertEqual(min(r["finished_ms"] for r in finishers), ft_ms)
        performer = min((r["finished_ms"], r["robot"]) for r in finishers)[1]
        simulated_ms = round(rec["simulated_s"] * 1000)
        by_finish = 0
        for r in rec["per_robot"]:
            times = r["accepted_at_ms"]
            # Every acceptance has its time, each on the bridge's clock: one
            # per operation the robot did not perform itself.
            self.assertEqual(len(times), r["proofs_received"], r)
            if synced:
                self.assertEqual(len(times), n - r["operations_performed"], r)
            for t in times:
                self.assertEqual(t % TICK_MS, 0, r)
                self.assertLessEqual(t, simulated_ms, r)
            self.assertEqual(times, sorted(times), "one bridge's clock only goes forward")
            if r["robot"] == performer:
                self.assertTrue(all(t <= ft_ms for t in times), "the performer accepts nothing after F_t")
                by_finish += sum(1 for t in times if t <= ft_ms)
            else:
                by_finish += sum(1 for t in times if t < ft_ms)
        self.assertEqual(rec["proofs_accepted_at_F_t"], by_finish)

    def check_logs(self, out, rec):
        """Smoke: each swarmd logged as many acceptances as it reports."""
        for r in rec["per_robot"]:
            with open(os.path.join(out, "swarmd-%d.log" % r["robot"])) as f:
                logged = len(re.findall(r" proof of operation \d+ (from robot \d+|overheard \(a reply said to be "
                                        r"from robot \d+\)) accepted ", f.read()))
            self.assertEqual(logged, r["proofs_received"], "robot %d's log" % r["robot"])

    def run_unwritable_record(self, out):
        """A run record that cannot be written is an error: one line, exit 2."""
        p = subprocess.Popen(command("foraging-2.json", 1, 1, out, "--time-cap-s", "3"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            # swarmctl run creates --out first, then writes the tree: from
            # then on a directory in run.json's place is there to stay.
            deadline = time.monotonic() + 60
            while not os.path.exists(os.path.join(out, "mission.tree")):
                self.assertIsNone(p.poll(), "swarmctl run ended before writing the tree")
                self.assertLess(time.monotonic(), deadline)
                time.sleep(0.02)
            os.makedirs(os.path.join(out, "run.json", "in-the-way"))
            stdout, stderr = p.communicate(timeout=240)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
        self.assertEqual(p.returncode, 2, stdout + stderr)
        lines = [l for l in stderr.splitlines() if "run record" in l]
        self.assertEqual(len(lines), 1, stderr)
        self.assertTrue(lines[0].startswith("swarmctl: cannot write the run record: "), lines[0])
        self.assertIn("run.json", lines[0])
        self.assertEqual(stdout, "", "no record printed as if it had been written")
        # Run again into the same directory (the main job run twice): the run
        # refills its own directory, enrolling afresh over the credentials it
        # enrolled before, and leaves alone what it did not make.
        os.rmdir(os.path.join(out, "run.json", "in-the-way"))
        os.rmdir(os.path.join(out, "run.json"))
        with open(os.path.join(out, "credentials", "robot-1", "credential"), "rb") as f:
            before = f.read()
        with open(os.path.join(out, "notes.txt"), "w") as f:
            f.write("mine\n")
        again = subprocess.run(command("foraging-2.json", 1, 1, out, "--time-cap-s", "3"), capture_output=True,
                               text=True, timeout=240)
        self.assertIn(again.returncode, (0, 1), again.stderr)
        self.assertNotIn("already exists", again.stderr)
        self.assertTrue(os.path.isfile(os.path.join(out, "run.json")), again.stderr)
        with open(os.path.join(out, "credentials", "robot-1", "credential"), "rb") as f:
            self.assertNotEqual(f.read(), before, "enrolled afresh, under the new run's operator key")
        with open(os.path.join(out, "notes.txt")) as f:
            self.assertEqual(f.read(), "mine\n")

    def run_profile(self, out):
        """swarmctl run --profile hands the file to the sim-bridge and every
        swarmd: the robots start on its circle, C_range and the loss are its,
        and TC is its 21,000 s; swarmctl experiment --profile takes the same
        file, and --profile paper-text.json is exactly no profile."""
        profile = os.path.join(MISSIONS_DIR, "profiles", "authors-code.json")
        # Under this profile's world (robots that hug the walls, 85% of
        # beacons lost) a robot can go thousands of simulated seconds without
        # meeting another: in process, seed 3 synced every robot by 101.6 s,
        # but only 31 of seeds 1..200 synced within the 21,000 s cap, and a
        # DDS run's timing (a chaotic system: docs/agreement.md) can turn
        # seed 3 into one of the others. So the run ends at F_t (--until
        # finished), which the profile's plumbing does not make chaotic, and
        # what is checked holds whoever met whom afterwards.
        rc, rec = run("foraging-2.json", 4, 3, os.path.join(out, "dds"), "--profile", profile, "--until", "finished")
        self.assertEqual(rc, 0, json.dumps({k: v for k, v in rec.items() if k != "view"}, indent=1))
        self.assertEqual(rec["until"], "finished")
        self.assertTrue(rec["finished"])
        self.assertLess(rec["simulated_s"], rec["time_cap_s"], "stopped at F_t, not at the time cap")
        self.assertEqual(len(rec["per_robot"]), 4)
        self.assertEqual(sum(r["operations_performed"] for r in rec["per_robot"]), 2)
        for r in rec["per_robot"]:
            self.assertEqual(r["proofs_rejected"], 0)
            self.assertEqual(r["suspensions"], 0)
            self.assertEqual(len(r["accepted_at_ms"]), r["proofs_received"], r)
            self.assertLessEqual(r["proofs_received"] + r["operations_performed"], 2, r)
            self.assertEqual(r["index"], r["proofs_received"] + r["operations_performed"], r)
        self.assertLessEqual(rec["AC_bytes"], rec["AC_ul_bytes"])
        self.check_ac_at_finish(rec, 2, synced=False)
        self.assertEqual(rec["profile"], "authors-code")
        self.assertEqual(rec["time_cap_s"], 21000)
        with open(os.path.join(out, "dds", "world.json")) as f:
            world = json.load(f)
        for t in world["trajectories"]:
            t_ms, x, y = t["points"][0]
            self.assertAlmostEqual(((x - 1.25) ** 2 + (y - 1.25) ** 2) ** 0.5, 0.30, places=2, msg=t)
        self.assertEqual(world["config"]["time_cap_ms"], 21000 * 1000)
        lost = 0
        for r in rec["per_robot"]:
            with open(os.path.join(out, "dds", "swarmd-%d.log" % r["robot"])) as f:
                m = re.search(r"profile loss: (\d+) received beacons lost", f.read())
            self.assertIsNotNone(m, "robot %d logs its profile loss" % r["robot"])
            lost += int(m.group(1))
        self.assertGreater(lost, 0)
        swarmctl = os.path.join(BIN_DIR, "swarmctl")
        summaries = {}
        for name, extra in (("authors", ["--profile", profile]),
                            ("paper", ["--profile", os.path.join(MISSIONS_DIR, "profiles", "paper-text.json")]),
                            ("none", [])):
            d = os.path.join(out, "exp-" + name)
            r = subprocess.run([swarmctl, "experiment", "foraging", "--n", "2", "--robots", "4", "--runs", "3",
                                "--threads", "1", "--quiet", "--json", "--out", d] + extra,
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(json.loads(r.stdout)["profile"], "authors-code" if name == "authors" else "paper-text")
            with open(os.path.join(d, "runs.csv")) as f:
                summaries[name] = f.read()
        self.assertEqual(summaries["paper"], summaries["none"], "paper-text.json is the default, to the byte")
        self.assertNotEqual(summaries["authors"], summaries["none"])

    def cell_changes(self, run_dir, robots):
        """How many times each swarmd of a run changed DDS cells (its log's last line)."""
        changes = []
        for robot in range(1, robots + 1):
            with open(os.path.join(run_dir, "swarmd-%d.log" % robot)) as f:
                m = re.search(r"stopping after \d+ steps and (\d+) cell changes", f.read())
            self.assertIsNotNone(m, "swarmd %d logged its cell changes as it stopped" % robot)
            changes.append(int(m.group(1)))
        return changes

    def run_arena(self, out):
        """--arena-side reaches the bridge's world, and the record says what
        each daemon's CPU was while the world ran (tools/bench/dds-scale.py
        reads it); with --profile it is refused, as the bridge would."""
        rc, rec = run("foraging-2.json", 4, 5, os.path.join(out, "wide"), "--arena-side", "5", "--time-cap-s", "30")
        self.assertIn(rc, (0, 1), json.dumps({k: v for k, v in rec.items() if k != "view"}, indent=1))
        self.assertEqual(rec["arena_side_m"], 5.0)
        self.assertEqual(rec["view"]["arena"]["side_m"], 5.0)
        with open(os.path.join(out, "wide", "world.json")) as f:
            world = json.load(f)
        self.assertAlmostEqual(world["config"]["arena_side_m"], 5.0)
        xs = [p[1] for t in world["trajectories"] for p in t["points"]]
        self.assertGreater(max(xs), 2.5, "some robot is where the paper's arena has no room")
        self.assertEqual(len(rec["daemon_cpu_s"]), 4)
        self.assertTrue(all(c > 0 for c in rec["daemon_cpu_s"]), rec["daemon_cpu_s"])
        per_sim = rec["daemon_cpu_per_sim_s"]
        self.assertAlmostEqual(per_sim["max"] * rec["simulated_s"], max(rec["daemon_cpu_s"]),
                               delta=0.2 * max(rec["daemon_cpu_s"]) + 0.05)
        self.assertLessEqual(per_sim["mean"], per_sim["max"])
        self.assertGreater(rec["bridge_cpu_s"], 0)
        self.assertGreater(rec["mission_held_s"], 0)
        # Discovery and the world's own wall time, from the bridge's record:
        # together no more than the bridge's whole life.
        self.assertGreater(rec["bridge_matched_s"], 0)
        self.assertGreater(rec["world_wall_s"], 0)
        self.assertLessEqual(rec["bridge_matched_s"] + rec["world_wall_s"], world["wall_s"] + 1e-6)
        self.assertAlmostEqual(world["robots_matched_s"], rec["bridge_matched_s"])
        # Four robots heartbeat at Cyclone's 100 ms (the interval grows only
        # with larger swarms), and each swarmd started where the bridge's
        # world placed it, not at (0, 0).
        self.assertEqual(rec["dds_heartbeat_ms"], 100)
        self.assertEqual(rec["dds_lease_ms"], 10000)
        for t in world["trajectories"]:
            with open(os.path.join(out, "wide", "swarmd-%d.log" % t["robot"])) as f:
                at = re.search(r"swarmd robot \d+ on DDS domain \d+ \(lo\), at \(([-\d.]+), ([-\d.]+)\)", f.read())
            self.assertIsNotNone(at, "robot %d logged where it starts" % t["robot"])
            self.assertAlmostEqual(float(at.group(1)), t["points"][0][1], delta=0.006)
            self.assertAlmostEqual(float(at.group(2)), t["points"][0][2], delta=0.006)
        # One DDS partition cell for the whole arena by default (twice its
        # side): no swarmd changed cells. With 1 m cells some robot did.
        self.assertEqual(rec["dds_cell_size_m"], 10.0)
        self.assertEqual(self.cell_changes(os.path.join(out, "wide"), 4), [0, 0, 0, 0])
        # Beacons by the bridge's radio by default: each robot sent and heard
        # some, the bridge relayed only what it could check, and no robot
        # heard more than the bridge delivered.
        self.assertEqual(rec["radio"], "bridge")
        self.assertEqual(world["radio"]["range_m"], 1.0)
        self.assertGreater(world["radio"]["taken"], 0)
        self.assertEqual(world["radio"]["refused"], 0)
        heard = 0
        for robot in range(1, 5):
            with open(os.path.join(out, "wide", "swarmd-%d.log" % robot)) as f:
                m = re.search(r"by the bridge's radio: (\d+) messages sent, (\d+) heard", f.read())
            self.assertIsNotNone(m, "swarmd %d logged its radio" % robot)
            self.assertGreater(int(m.group(1)), 0)
            heard += int(m.group(2))
        self.assertGreater(heard, 0)
        self.assertLessEqual(heard, world["radio"]["delivered"])
        # On the Beacon topic instead, in 1 m partition cells: some robot
        # changed cells, and the bridge relayed nothing.
        rc, cells = run("foraging-2.json", 4, 5, os.path.join(out, "cells"), "--arena-side", "5", "--time-cap-s", "30",
                        "--cell-size", "1", "--radio", "dds")
        self.assertIn(rc, (0, 1), json.dumps({k: v for k, v in cells.items() if k != "view"}, indent=1))
        self.assertEqual(cells["dds_cell_size_m"], 1.0)
        self.assertEqual(cells["radio"], "dds")
        self.assertGreater(sum(self.cell_changes(os.path.join(out, "cells"), 4)), 0)
        with open(os.path.join(out, "cells", "world.json")) as f:
            self.assertIsNone(json.load(f)["radio"])
        r = subprocess.run(command("foraging-2.json", 2, 1, os.path.join(out, "small-cells"), "--cell-size", "0.5"),
                           capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--cell-size", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "small-cells")), "a refused run makes nothing")
        # The run gave every participant the roster (credentials/); a swarmd
        # given one with a credential the operator did not sign refuses to
        # start, naming the file.
        bad = os.path.join(out, "bad-roster", "robot-9")
        os.makedirs(bad)
        with open(os.path.join(out, "wide", "credentials", "robot-2", "credential"), "rb") as f:
            forged = bytearray(f.read())
        forged[-1] ^= 1  # the operator's signature, one bit off
        with open(os.path.join(bad, "credential"), "wb") as f:
            f.write(forged)
        r = subprocess.run([os.path.join(BIN_DIR, "swarmd"), "--id", "1", "--domain", str(DOMAIN), "--credential",
                            os.path.join(out, "wide", "credentials", "robot-1"), "--roster",
                            os.path.join(out, "bad-roster")], capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0, r.stderr)
        self.assertIn("robot-9/credential", r.stderr)
        r = subprocess.run([os.path.join(BIN_DIR, "swarmd"), "--id", "1", "--domain", str(DOMAIN), "--credential",
                            os.path.join(out, "wide", "credentials", "robot-1"), "--heartbeat-ms", "5"],
                           capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0, r.stderr)
        self.assertIn("--heartbeat-ms", r.stderr)
        r = subprocess.run(command("foraging-2.json", 2, 1, os.path.join(out, "refused"), "--arena-side", "5",
                                   "--profile", os.path.join(MISSIONS_DIR, "profiles", "authors-code.json")),
                           capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--arena-side", r.stderr + r.stdout)
        self.assertFalse(os.path.exists(os.path.join(out, "refused")), "a refused run makes nothing")

    def test_case(self):
        with tempfile.TemporaryDirectory(prefix="swarm-run-") as out:
            if CASE == "runjson":
                self.run_unwritable_record(out)
                return
            if CASE == "profile":
                self.run_profile(out)
                return
            if CASE == "arena":
                self.run_arena(out)
                return
            if CASE == "foraging4":
                rc, rec = run("foraging-4.json", 4, 3, out)
                self.check_common(rc, rec, 4, 4)
            else:
                rc, rec = run("maze.json", 16, 2, out)
                self.check_common(rc, rec, 16, 16)
                self.assertAlmostEqual(rec["I_e"], 1.0, places=9)
            self.check_logs(out, rec)
            self.assertTrue(os.path.exists(os.path.join(out, "run.svg")))
            with open(os.path.join(out, "world.json")) as f:
                world = json.load(f)
            self.assertGreater(len(world["trajectories"]), 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
