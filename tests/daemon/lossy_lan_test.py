"""A lossy LAN: the foraging mission (n = 4, six robots) completes when a
fifth of the UDP packets between hosts is lost, and also when, on top of
that, every robot's own peer messages are delayed and some dropped.

A LAN here is four network namespaces made by this test: a Linux bridge in
one, and three hosts, each with a veth interface `eth0` (10.231.0.K/24) on
the bridge, so nothing outside them is touched. DDS runs over each host's
eth0 with multicast. In each host an nftables rule drops the given share of
the UDP packets arriving on eth0 (netem is not in this kernel); its counters
show how many it dropped. (Unicast between two processes of one host goes
over lo and is not lost; multicast looped back to the sender's host comes in
on eth0 and is.) The sim-bridge runs in host 1; the six swarmd are spread
over the three hosts.

Three LANs run at once, one scenario each, on DDS domains BASE_DOMAIN + 0..2:
no loss (the reference), 20% loss, and 20% loss with every swarmd holding its
outgoing peer messages for an exponential delay (mean 30 ms, at most 120 ms)
and dropping 10% of them (--inject-delay-ms, --inject-drop).

The world runs in real time x 10, not lockstep: lockstep needs every robot's
answer to every tick, and with 20% loss nearly every tick then waits for a
DDS retransmission (about 280 ms a tick here, so a mission would take many
minutes); and in lockstep the robots' protocol timeouts, counted on the
bridge's clock, shrink to a few wall milliseconds, which any LAN latency
exceeds.

Usage: lossy_lan_test.py BIN_DIR MISSIONS_DIR BASE_DOMAIN [--keep]
Exits 77 (ctest's SKIP_RETURN_CODE) when the namespaces cannot be made here:
not root, no `ip` or `nft`, `ip netns add` refused, or no nftables in the
kernel. --keep keeps the logs (they are kept anyway when a run fails).
"""
import atexit
import datetime
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from netns_lan import remove_stale, wire  # noqa: E402

SKIP = 77
PREFIX = "swp-lossy-"
SUBNET = "10.231.0."  # only inside this test's namespaces
TABLE = "swarmproof_lossy"
ROBOTS = 6
HOSTS = 3
SEED = 3
COLOURS = "green,magenta,blue,yellow"
N = 4
LOSS_PERCENT = 20
DELAY_MS = 30
APP_DROP = 0.1
SPEED = 10
TIME_CAP_S = 900        # simulated; 90 s of wall time at SPEED
RUN_TIMEOUT_S = 75      # wall, from the world's start to every robot at i = n
# Cyclone's default multicast address for discovery and data.
MULTICAST_GROUP = "239.255.0.1"
# What a late or repeated reply is refused as. Anything else (an invalid or
# oversized proof) would mean the link corrupted something, and fails.
BENIGN_REJECTIONS = {"unsolicited", "duplicate", "out of order", "rate limited"}

SCENARIOS = [
    # label, UDP loss %, swarmd options
    ("no loss", 0, []),
    ("%d%% UDP loss" % LOSS_PERCENT, LOSS_PERCENT, []),
    ("%d%% loss, app delay+drop" % LOSS_PERCENT, LOSS_PERCENT,
     ["--inject-delay-ms", str(DELAY_MS), "--inject-drop", str(APP_DROP)]),
]


def skip(why):
    print("SKIPPED: " + why, flush=True)
    sys.exit(SKIP)


def sh(args, check=True, input=None):
    r = subprocess.run(args, capture_output=True, text=True, input=input, timeout=30)
    if check and r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(args), r.returncode, (r.stderr or r.stdout).strip()))
    return r


def preclean():
    """Removes the namespaces, and the processes in them, that a killed
    earlier run of this test left behind."""
    remove_stale(PREFIX)


class Lan:
    """One LAN: its namespaces, bridge, veth pairs and nftables rules."""

    def __init__(self, tag):
        base = "%s%d-%s" % (PREFIX, os.getpid(), tag)
        self.bridge_ns = base + "-br"
        self.hosts = ["%s-h%d" % (base, k) for k in range(1, HOSTS + 1)]
        self.made = []

    def create(self):
        for ns in [self.bridge_ns] + self.hosts:
            r = sh(["ip", "netns", "add", ns], check=False)
            if r.returncode != 0:
                raise Skip("cannot make a network namespace here (ip netns add: %s)" % r.stderr.strip())
            self.made.append(ns)
        wire(self.bridge_ns, [(ns, SUBNET + "%d/24" % k) for k, ns in enumerate(self.hosts, start=1)])

    def set_loss(self, percent):
        """In every host: count the UDP arriving on eth0 (all, multicast) and drop `percent`% of it."""
        drop = ""
        if percent > 0:
            drop = '  iifname "eth0" meta l4proto udp numgen random mod 100 < %d counter drop\n' % percent
        rules = ('table inet %s {\n chain input {\n  type filter hook input priority 0; policy accept;\n'
                 '  iifname "eth0" meta l4proto udp counter\n'
                 '  iifname "eth0" meta l4proto udp ip daddr %s counter\n%s }\n}\n') % (TABLE, MULTICAST_GROUP, drop)
        for ns in self.hosts:
            r = sh(["ip", "netns", "exec", ns, "nft", "-f", "-"], check=False, input=rules)
            if r.returncode != 0 and re.search(r"not supported|No such file or directory", r.stderr):
                raise Skip("nftables does not work in a network namespace here: " + r.stderr.strip())
            if r.returncode != 0:
                raise RuntimeError("nft -f in %s: %s" % (ns, r.stderr.strip()))

    def counters(self):
        """Per host: (UDP packets that arrived on eth0, of them to the multicast group, dropped)."""
        out = []
        for ns in self.hosts:
            listing = json.loads(sh(["ip", "netns", "exec", ns, "nft", "-j", "list", "table", "inet", TABLE]).stdout)
            packets = []
            for item in listing["nftables"]:
                for e in item.get("rule", {}).get("expr", []):
                    if "counter" in e:
                        packets.append(e["counter"]["packets"])
            packets += [0] * (3 - len(packets))
            out.append(tuple(packets[:3]))
        return out

    def destroy(self):
        for ns in reversed(self.made):
            sh(["ip", "netns", "del", ns], check=False)
        self.made = []


class Skip(Exception):
    pass


LOG_TIME = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}) ")
FAULTS_LINE = re.compile(r"injected link faults: (\d+) peer messages, (\d+) dropped, (\d+) sent after ([\d.]+) ms "
                         r"on average \(at most (\d+) ms\)")
REJECTED = re.compile(r"message from robot \d+ rejected: ([a-z ]+)")


def log_time(line):
    m = LOG_TIME.match(line)
    return datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f") if m else None


class Run:
    """One scenario on one LAN: six swarmd, the push, the sim-bridge, a status monitor."""

    def __init__(self, lan, bin_dir, missions_dir, domain, out_dir, swarmd_extra):
        self.lan = lan
        self.bin_dir = bin_dir
        self.missions_dir = missions_dir
        self.domain = domain
        self.dir = out_dir
        self.swarmd_extra = swarmd_extra
        self.procs = []  # (name, Popen)
        self.lock = threading.Lock()
        self.latest = {}  # robot -> its latest status row

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def bin(self, name):
        return os.path.join(self.bin_dir, name)

    def net_args(self):
        return ["--domain", str(self.domain), "--interface", "eth0", "--multicast"]

    def swarmctl(self, args):
        r = subprocess.run([self.bin("swarmctl")] + args, capture_output=True, text=True, timeout=30)
        if r.returncode != 0:
            raise AssertionError("swarmctl %s: %s%s" % (" ".join(args), r.stdout, r.stderr))
        return r

    def spawn(self, ns, name, args, stdout=None):
        with open(self.path(name + ".log"), "w") as log:
            p = subprocess.Popen(["ip", "netns", "exec", ns] + args, stdout=stdout or log, stderr=log, text=True)
        with self.lock:
            self.procs.append((name, p))
        return p

    def check_alive(self):
        """Fails at once, with the log, when a process has died (or the push failed)."""
        for name, p in list(self.procs):
            rc = p.poll()
            if rc is not None and (rc != 0 or name != "push"):
                with open(self.path(name + ".log")) as f:
                    tail = f.read()[-2000:]
                raise AssertionError("%s exited with %d:\n%s" % (name, rc, tail))

    def monitor(self):
        """`swarmctl status --json` in host 1, one line a second."""
        p = self.spawn(self.lan.hosts[0], "status-monitor", [self.bin("swarmctl"), "status", "--json", "--operator-key", self.path("operator.pub")]
                       + self.net_args(),
                       stdout=subprocess.PIPE)

        def read():
            for line in p.stdout:
                try:
                    self.latest = {r["robot"]: r for r in json.loads(line)["robots"]}
                except (ValueError, KeyError):
                    pass

        threading.Thread(target=read, daemon=True).start()

    def wait(self, predicate, timeout, what):
        deadline = time.time() + timeout
        while time.time() < deadline:
            latest = self.latest
            if len(latest) == ROBOTS and all(predicate(r) for r in latest.values()):
                return latest
            self.check_alive()
            time.sleep(0.2)
        raise AssertionError("timed out (%d s) waiting for %s; last status: %s" %
                             (timeout, what, json.dumps(self.latest, indent=1)))

    def stop(self, p, timeout=10):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def stop_all(self):
        with self.lock:
            procs, self.procs = self.procs, []
        for _, p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for _, p in procs:
            self.stop(p)

    def go(self):
        """Runs the mission; returns what was measured."""
        os.makedirs(self.dir, exist_ok=True)
        self.swarmctl(["keygen", "-o", self.path("operator")])
        for r in list(range(1, ROBOTS + 1)) + [None]:
            self.swarmctl(["enroll", "--key", self.path("operator.key"), "--out",
                           self.path("credentials", "robot-%d" % r if r else "bridge"), "--serial", str(r or 1000)]
                          + (["--role", "robot", "--id", str(r)] if r else ["--role", "bridge"]))
        tree = self.path("mission.tree")
        self.swarmctl(["mission", "encode", os.path.join(self.missions_dir, "foraging-4.json"), "-o", tree])
        root = json.loads(self.swarmctl(["mission", "show", tree, "--json"]).stdout)["root"]
        for r in range(1, ROBOTS + 1):
            self.spawn(self.lan.hosts[(r - 1) % HOSTS], "swarmd-%d" % r,
                       [self.bin("swarmd"), "--id", str(r), "--credential", self.path("credentials", "robot-%d" % r),
                        "--state-dir", self.path("state-%d" % r), "--controller", "foraging", "--actions",
                        "carry to target", "--seed", str(SEED * 1000003 + r), "--log-level", "debug"]
                       + self.net_args() + self.swarmd_extra)
        self.monitor()
        self.wait(lambda r: True, 30, "every robot's status over the LAN")
        pusher = self.spawn(self.lan.hosts[0], "push",
                            [self.bin("swarmctl"), "push", tree, "--key", self.path("operator.key"), "--version", "1",
                             "--linger-ms", "2000"] + self.net_args())
        self.wait(lambda r: r["root"] == root, 30, "every robot to hold the mission")
        bridge = self.spawn(self.lan.hosts[0], "sim-bridge",
                            [self.bin("sim-bridge"), "--robots", str(ROBOTS), "--seed", str(SEED), "--mission-kind",
                             "foraging", "--colours", COLOURS, "--speed", str(SPEED), "--time-cap-s", str(TIME_CAP_S),
                             "--record", self.path("world.json"), "--credential", self.path("credentials", "bridge")]
                            + self.net_args())
        final = self.wait(lambda r: r["index"] == N, RUN_TIMEOUT_S, "every robot to reach i = n")
        self.stop(bridge)  # writes the record
        self.stop(pusher)
        self.stop_all()  # swarmd log their injected faults as they stop
        return self.measure(final)

    def measure(self, final):
        with open(self.path("world.json")) as f:
            world = json.load(f)
        matched = None
        with open(self.path("sim-bridge.log")) as f:
            for line in f:
                if "robots are matched" in line:
                    matched = log_time(line)
        last_sync, queries, faults, rejections = None, 0, [], {}
        for r in range(1, ROBOTS + 1):
            with open(self.path("swarmd-%d.log" % r)) as f:
                for line in f:
                    if "(i = %d/%d)" % (N, N) in line:
                        t = log_time(line)
                        last_sync = t if last_sync is None or t > last_sync else last_sync
                    queries += " asked robot " in line
                    m = FAULTS_LINE.search(line)
                    if m:
                        faults.append(tuple(float(x) for x in m.groups()))
                    m = REJECTED.search(line)
                    if m:
                        reason = m.group(1).strip()
                        rejections[reason] = rejections.get(reason, 0) + 1
        deliveries = world["deliveries"]
        return {
            "final": final,
            "ticks": world["ticks"],
            "F_t_s": max(d["time_ms"] for d in deliveries) / 1000.0 if len(deliveries) >= N else None,
            "wall_s": (last_sync - matched).total_seconds() if last_sync and matched else None,
            "queries_sent": queries,
            "rejections": rejections,
            "link_faults": faults,
            "nft": self.lan.counters(),
        }


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def check_run(label, loss, extra, m):
    final = m["final"]
    check(sorted(final) == list(range(1, ROBOTS + 1)), "%s: statuses from robots %s" % (label, sorted(final)))
    for r, row in final.items():
        check(row["index"] == N, "%s: robot %d at i = %d" % (label, r, row["index"]))
    check(m["F_t_s"] is not None, "%s: the world recorded fewer than %d deliveries" % (label, N))
    bad = {k: v for k, v in m["rejections"].items() if k not in BENIGN_REJECTIONS}
    check(not bad, "%s: messages rejected for %s" % (label, bad))
    # DDS really ran over the LAN with multicast, and the rule dropped its share.
    for k, (udp, multicast, dropped) in enumerate(m["nft"], start=1):
        check(udp > 1000 and multicast > 0, "%s: host %d saw %d UDP (%d multicast) on eth0" % (label, k, udp, multicast))
        share = dropped / udp
        if loss:
            check(abs(share - loss / 100.0) < 0.05, "%s: host %d dropped %d of %d UDP packets (%.1f%%), not about %d%%" %
                  (label, k, dropped, udp, 100 * share, loss))
        else:
            check(dropped == 0, "%s: host %d dropped %d" % (label, k, dropped))
    if extra:
        faults = m["link_faults"]
        check(len(faults) == ROBOTS, "%s: %d of %d swarmd reported their injected faults" % (label, len(faults), ROBOTS))
        submitted = sum(f[0] for f in faults)
        dropped = sum(f[1] for f in faults)
        released = sum(f[2] for f in faults)
        check(submitted > 100, "%s: only %d peer messages went through the fault injector" % (label, submitted))
        check(abs(dropped / submitted - APP_DROP) < 0.05, "%s: %d of %d dropped in the application" %
              (label, dropped, submitted))
        mean = sum(f[2] * f[3] for f in faults) / released
        check(0.7 * DELAY_MS < mean < 1.3 * DELAY_MS, "%s: mean injected delay %.1f ms" % (label, mean))
        check(max(f[4] for f in faults) <= 4 * DELAY_MS, "%s: a delay beyond the bound: %s" % (label, faults))


def report(label, m):
    nft = ", ".join("h%d %d/%d" % (k, d, u) for k, (u, mc, d) in enumerate(m["nft"], 1))
    # Retransmissions show as more packets per tick than without loss.
    per_tick = sum(u for u, _, _ in m["nft"]) / max(1, m["ticks"])
    line = "%-26s F_t %5.1f s simulated, every robot at i = n %4.1f s wall after the world started; " \
           "%d queries, rejected %s; UDP dropped/arrived %s (%.1f arrived per tick)" % (
               label, m["F_t_s"], m["wall_s"] if m["wall_s"] is not None else -1, m["queries_sent"],
               m["rejections"] or "none", nft, per_tick)
    if m["link_faults"]:
        faults = m["link_faults"]
        mean = sum(f[2] * f[3] for f in faults) / max(1, sum(f[2] for f in faults))
        line += "; app: %d of %d peer messages dropped, the rest delayed %.1f ms on average (max %d)" % (
            sum(f[1] for f in faults), sum(f[0] for f in faults), mean, max(f[4] for f in faults))
    print(line, flush=True)


def main():
    keep = "--keep" in sys.argv
    args = [a for a in sys.argv[1:] if a != "--keep"]
    if len(args) != 3:
        print(__doc__)
        return 2
    bin_dir, missions_dir, base_domain = os.path.abspath(args[0]), os.path.abspath(args[1]), int(args[2])
    if os.geteuid() != 0:
        skip("needs root to make network namespaces")
    for tool in ("ip", "nft"):
        if shutil.which(tool) is None:
            skip("`%s` is not installed (tools/install-deps.sh installs it)" % tool)
    preclean()
    lans = [Lan(chr(ord("a") + k)) for k in range(len(SCENARIOS))]
    atexit.register(lambda: [lan.destroy() for lan in lans])
    # ctest's timeout sends SIGTERM: unwind, so that every finally runs.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    runs, ok, out = [], False, None
    try:
        try:
            for lan, (label, loss, extra) in zip(lans, SCENARIOS):
                lan.create()
                lan.set_loss(loss)
        except Skip as s:
            skip(str(s))
        out = tempfile.mkdtemp(prefix="lossy-lan-")
        started = time.time()
        results = {}

        def scenario(k, lan, label, extra):
            try:
                results[label] = runs[k].go()
            except BaseException as e:  # reported by the main thread
                results[label] = e
            finally:
                runs[k].stop_all()

        threads = []
        for k, (lan, (label, loss, extra)) in enumerate(zip(lans, SCENARIOS)):
            runs.append(Run(lan, bin_dir, missions_dir, base_domain + k, os.path.join(out, "run%d" % k), extra))
            threads.append(threading.Thread(target=scenario, args=(k, lan, label, extra), daemon=True))
            threads[-1].start()
        for t in threads:
            t.join()
        failures = []
        for label, loss, extra in SCENARIOS:
            m = results[label]
            if isinstance(m, BaseException):
                failures.append("%s: %s" % (label, m))
                continue
            report(label, m)
            try:
                check_run(label, loss, extra, m)
            except AssertionError as e:
                failures.append(str(e))
        print("lossy LAN: %d scenarios in parallel, %.1f s wall" % (len(SCENARIOS), time.time() - started), flush=True)
        if failures:
            print("FAILED:\n  " + "\n  ".join(failures), flush=True)
            return 1
        ok = True
    finally:
        for run in runs:
            run.stop_all()
        for lan in lans:
            lan.destroy()
        if out is None:
            pass
        elif keep or not ok:
            print("logs in " + out, flush=True)
        else:
            shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
