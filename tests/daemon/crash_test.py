"""Crashes during a mission: real swarmd processes and a real sim-bridge in
lockstep, over DDS on loopback, carry out a foraging mission while a seeded
random schedule kills swarmd processes with SIGKILL at random moments and
restarts them, corrupts or truncates a state file before one restart, and
kills the bridge once with SIGKILL and restarts it with --resume.

Checked: every restarted robot resumes with the index it had persisted (read
from its state file after the kill, the honest figure), a corrupt state file
is reported, moved aside and rebuilt from peers, no robot's persisted index
and not the swarm's best ever goes down, the bridge resumes at the tick of
its checkpoint (not 0) and its record keeps every delivery made before the
crash, and the mission completes: every robot at i = n, each colour
delivered once, in mission order.

usage: crash_test.py BIN_DIR MISSIONS_DIR DOMAIN
environment: CRASH_TEST_SEED=S replays a schedule (the seed is printed; the
timing of processes is not replayed); CRASH_TEST_NO_FAULTS=1 runs the same
mission without faults, for comparison; CRASH_TEST_KEEP=DIR keeps the logs.
"""
import hashlib
import json
import os
import random
import re
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

from swarm_harness import LockstepRun, enroll_lockstep_swarm, read_state_index

BIN_DIR, MISSIONS_DIR, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
del sys.argv[1:4]

ROBOTS = 6
MISSION = "foraging-8.json"
CHECKPOINT_EVERY = 20           # ticks
ANSWER_TIMEOUT_MS = 500         # a dead robot stalls the bridge this long
FAULTS_UNTIL_S = 40             # no new faults after this (wall, from the world's start)
STALL_S = 30                    # the mission fails if neither the world nor any robot moves this long
LIMIT_S = 200                   # and must be complete by then whatever the load (ctest's TIMEOUT is above)

with open(os.path.join(MISSIONS_DIR, MISSION)) as f:
    COLOURS = json.load(f)["foraging"]["colours"]
N = len(COLOURS)


def read_checkpoint_tick(path):
    """The world's tick in a sim-bridge checkpoint (sim-bridge/checkpoint.h,
    world/world_snapshot.h), or None."""
    try:
        with open(path, "rb") as f:
            b = f.read()
    except FileNotFoundError:
        return None
    if b[:8] != b"SWPBRCKP" or hashlib.sha256(b[:-32]).digest() != b[-32:]:
        return None
    at = 8 + 4 + 8  # magic, version, world length
    assert b[at:at + 8] == b"SWPWORLD"
    at += 8 + 4 + 8 + 8 + 4 * 3 + 8 * 3 + 4 + 8 * 2 + 8 * 2 + 4 + 8  # up to the task count
    (tasks,) = struct.unpack_from("<Q", b, at)
    at += 8
    for _ in range(tasks):
        (n,) = struct.unpack_from("<I", b, at)
        at += 4 + n + 8
    return struct.unpack_from("<Q", b, at)[0]


def Run(d, seed):
    return LockstepRun(BIN_DIR, DOMAIN, d, seed, ROBOTS, COLOURS, ANSWER_TIMEOUT_MS, CHECKPOINT_EVERY)


def read(path):
    with open(path) as f:
        return f.read()


class CrashTest(unittest.TestCase):
    def test_random_kills_and_a_bridge_crash_lose_nothing_and_the_mission_completes(self):
        no_faults = os.environ.get("CRASH_TEST_NO_FAULTS") == "1"
        seed = int(os.environ.get("CRASH_TEST_SEED", random.SystemRandom().randrange(1, 1 << 31)))
        print("crash_test: seed %d (replay with CRASH_TEST_SEED=%d)%s" % (seed, seed,
              ", no faults" if no_faults else ""), flush=True)
        rng = random.Random(seed)
        keep = os.environ.get("CRASH_TEST_KEEP")
        tmp = tempfile.TemporaryDirectory(prefix="crash-test-")
        run = Run(keep or tmp.name, seed)
        if keep:
            os.makedirs(keep, exist_ok=True)
        try:
            self.scenario(run, rng, seed, no_faults)
        finally:
            run.close()
            tmp.cleanup()

    def scenario(self, run, rng, seed, no_faults):
        ctx = "seed %d, logs in %s" % (seed, run.d)
        tree = enroll_lockstep_swarm(run.ctl, run.path, ROBOTS, os.path.join(MISSIONS_DIR, MISSION))
        for r in range(1, ROBOTS + 1):
            run.start_robot(r)
        push = subprocess.run([run.ctl, "push", tree, "--key", run.path("operator.key"), "--version", "1", "--domain",
                               str(DOMAIN), "--wait-robots", str(ROBOTS), "--linger-ms", "500"],
                              capture_output=True, text=True, timeout=90)
        self.assertEqual(push.returncode, 0, push.stderr)
        deadline = time.time() + 30
        while time.time() < deadline and any(read_state_index(run.state(r)) is None for r in run.incarnation):
            time.sleep(0.1)
        for r in run.incarnation:
            self.assertEqual(read_state_index(run.state(r)), 0, "robot %d holds the mission (%s)" % (r, ctx))

        run.start_bridge(resume=False)
        t0 = time.time()
        best = {r: 0 for r in run.incarnation}   # each robot's highest persisted index
        swarm_best = 0                           # the swarm's highest ever
        rebuilding = {}                          # robot -> index to get back to (its state file was destroyed)
        rebuild_start = {}                       # robot -> when it restarted without its state
        rebuilt_s = []
        kills = restarts = corrupted = 0
        bridge_resume = None                     # (checkpoint tick read after the kill, resumed tick logged)
        checks = []                              # (robot, incarnation, persisted index, corrupted)

        def sample():
            nonlocal swarm_best
            now = {r: read_state_index(run.state(r)) for r in run.incarnation}
            for r, i in now.items():
                if i is None:
                    continue
                if r in rebuilding:
                    if i >= rebuilding[r]:
                        rebuilt_s.append(time.time() - rebuild_start.pop(r))
                        del rebuilding[r]
                else:
                    self.assertGreaterEqual(i, best[r], "robot %d's persisted index went down (%s)" % (r, ctx))
                best[r] = max(best[r], i)
            held = max([i for i in now.values() if i is not None] + [0])
            self.assertGreaterEqual(held, swarm_best, "the swarm lost operation %d (%s)" % (held, ctx))
            swarm_best = held
            return now

        def done(now):
            # Every robot at n and running, its latest start past its restore.
            return (all(now[r] == N for r in run.incarnation) and len(run.robots) == ROBOTS and run.bridge and
                    all("swarmd robot %d on DDS" % r in read(run.log_path(r)) for r in run.incarnation))

        def pause(seconds):
            end = time.time() + seconds
            while time.time() < end:
                sample()
                time.sleep(0.05)

        events = 0
        schedule = rng.randint(10, 14)      # fault events in all
        bridge_event = rng.randrange(2, 5)  # the bridge dies at this one
        # Waits on progress, not on a quiet machine: under load the lockstep
        # world runs slower, so the bound is a stall (neither the world's
        # checkpointed tick nor any robot's persisted index moved for
        # STALL_S), with LIMIT_S as the last resort.
        progress = None
        progress_at = time.time()
        stalled = False
        while time.time() - t0 < LIMIT_S:
            now = sample()
            # Not before the faults are all out: a fast run can complete
            # before them, and what is tested is that nothing is lost
            # whenever they strike, the end of the mission included.
            faults_over = no_faults or events >= schedule or time.time() - t0 > FAULTS_UNTIL_S
            if done(now) and faults_over:
                break
            mark = (read_checkpoint_tick(run.path("world.ckpt")), tuple(sorted((r, i) for r, i in now.items())))
            if mark != progress:
                progress, progress_at = mark, time.time()
            elif time.time() - progress_at > STALL_S:
                stalled = True
                break
            if no_faults or events >= schedule or time.time() - t0 > FAULTS_UNTIL_S:
                time.sleep(0.1)
                continue
            pause(rng.uniform(0.4, 1.5))
            events += 1
            if events == bridge_event:
                run.kill_bridge()
                tick = read_checkpoint_tick(run.path("world.ckpt"))
                pause(rng.uniform(0.3, 1.0))
                run.start_bridge(resume=True)
                bridge_resume = (tick, None)
                continue
            victims = rng.sample(sorted(run.robots), 2 if rng.random() < 0.25 else 1)
            for r in victims:
                run.kill_robot(r)
                kills += 1
            now = sample()
            # Destroy one victim's state file, at least once: one whose index
            # a live robot also holds, so that peers can rebuild it (and not
            # while another destroyed one is still rebuilding).
            corrupt = None
            if not rebuilding:
                for r in victims:
                    i = now[r]
                    if i and any((now[p] or 0) >= i for p in run.robots):
                        if corrupted == 0 or rng.random() < 0.2:
                            corrupt = r
                            break
            pause(rng.uniform(0.2, 1.0))
            for r in victims:
                # No state file (a robot killed again before it relearned
                # anything after losing its file) resumes at 0.
                persisted = read_state_index(run.state(r)) or 0
                if r == corrupt:
                    size = os.path.getsize(run.state(r))
                    with open(run.state(r), "r+b") as f:
                        if rng.random() < 0.5:
                            f.truncate(rng.randrange(1, size))
                        else:
                            at = rng.randrange(size)
                            f.seek(at)
                            byte = f.read(1)
                            f.seek(at)
                            f.write(bytes([byte[0] ^ (1 << rng.randrange(8))]))
                    corrupted += 1
                    rebuilding[r] = persisted
                    rebuild_start[r] = time.time()
                run.start_robot(r)
                restarts += 1
                checks.append((r, run.incarnation[r], persisted, r == corrupt))
        wall = time.time() - t0
        now = sample()
        self.assertTrue(done(now), "the mission did not complete (%s after %.0f s): state files %s (%s)" % (
            "no progress for %d s" % STALL_S if stalled else "the %d s limit" % LIMIT_S, wall, now, ctx))
        # The mission can complete just as the bridge was crashed and
        # restarted: let the new bridge get as far as its run (its first log
        # line from Run) before it is stopped, or it writes no record.
        deadline = time.time() + 60
        while run.bridge is not None and " mode, " not in read(run.bridge_log()) and time.time() < deadline:
            time.sleep(0.1)
        run.close()

        # Every restart: the index persisted before it, resumed as such, or
        # reported corrupt, moved aside and rebuilt from peers. A start
        # killed again before it logged anything has nothing to show (its
        # state file was checked all along).
        silent = 0
        for r, k, persisted, was_corrupted in checks:
            log = read(run.log_path(r, k))
            if not log and k < run.incarnation[r] and not was_corrupted:
                silent += 1
                continue
            if was_corrupted:
                self.assertRegex(log, r"state\.bin: (state file checksum does not match: truncated or corrupt|"
                                      r"not a swarmproof state file \(bad magic or too short\)) \(moved aside\); "
                                      r"starting the mission clean", "robot %d, start %d (%s)" % (r, k, ctx))
                # Rebuilt from peers, by this start or a later one.
                later = "".join(read(run.log_path(r, j)) for j in range(k, run.incarnation[r] + 1))
                self.assertIn("proof of operation 0 from robot", later, "rebuilt from peers (%s)" % ctx)
                self.assertTrue(os.path.exists(run.state(r) + ".corrupt"))
            else:
                m = re.search(r"resumed mission \w+ version 1 \(fetched in chunks, held whole\): i = (\d+)/%d" % N, log)
                self.assertIsNotNone(m, "robot %d, start %d resumed its mission (%s)" % (r, k, ctx))
                self.assertEqual(int(m.group(1)), persisted,
                                 "robot %d, start %d resumed at the persisted index (%s)" % (r, k, ctx))
        self.assertEqual(rebuilding, {}, "every destroyed state file was rebuilt (%s)" % ctx)

        # The bridge resumed at its checkpoint's tick, not 0, and the robots
        # followed its clock back by less than a checkpoint period.
        record = json.loads(read(run.path("world.json")))
        if not no_faults:
            self.assertGreaterEqual(kills, 3, ctx)
            self.assertGreaterEqual(corrupted, 1, ctx)
            self.assertIsNotNone(bridge_resume, ctx)
            blog = read(run.bridge_log(2))
            m = re.search(r"resumed from checkpoint \S+ at tick (\d+)", blog)
            self.assertIsNotNone(m, blog[-2000:])
            resumed = int(m.group(1))
            self.assertEqual(resumed, bridge_resume[0], "the tick of the checkpoint it died with (%s)" % ctx)
            self.assertGreater(resumed, 0, ctx)
            self.assertEqual(record["resumed_at_ticks"], [resumed])
            self.assertGreater(record["ticks"], resumed)
            for r in run.incarnation:
                for k in range(1, run.incarnation[r] + 1):
                    for back in re.finditer(r"clock went back from (\d+) ms to (\d+) ms", read(run.log_path(r, k))):
                        seen, to = int(back.group(1)), int(back.group(2))
                        self.assertTrue(resumed * 100 <= to < seen < (resumed + CHECKPOINT_EVERY) * 100,
                                        "robot %d went back from %d to %d ms (%s)" % (r, seen, to, ctx))
            bridge_resume = (bridge_resume[0], resumed)
        # The world kept every delivery, made before or after the crash:
        # each colour once, in the mission's order.
        self.assertEqual([d["colour"] for d in record["deliveries"]], COLOURS, ctx)
        world_done_tick = record["deliveries"][-1]["tick"]
        before_crash = sum(1 for d in record["deliveries"] if bridge_resume and d["tick"] < bridge_resume[0])
        print("crash_test: %s: %d robots, n = %d; %d swarmd kills, %d restarts (%d killed again before logging), "
              "%d state files destroyed "
              "(rebuilt from peers in %s s), bridge killed %d time(s) and resumed at tick %s (%d deliveries before "
              "it); mission complete after %.1f s wall, last delivery at %.1f s simulated, %d ticks in all" % (
                  "no faults" if no_faults else "faults", ROBOTS, N, kills, restarts, silent, corrupted,
                  ", ".join("%.1f" % s for s in rebuilt_s) or "-", 1 if bridge_resume else 0,
                  bridge_resume[1] if bridge_resume else "-", before_crash, wall, world_done_tick / 10.0,
                  record["ticks"]), flush=True)


if __name__ == "__main__":
    unittest.main(verbosity=2)
