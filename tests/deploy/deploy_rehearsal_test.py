"""docs/deploy.md, rehearsed: its sh blocks, read from the document and run
in order, take a fresh lab to a completed mission.

The lab: three network namespaces made here (the operator laptop
10.77.0.1, the tracker PC 10.77.0.2, one robot computer 10.77.0.11 with
robots 1 and 2) on a bridge in a fourth; those addresses exist only inside
them. Each host has its own /etc, /usr, /var and /tmp (overlays on the
machine's, in a private mount namespace, their changes in memory), so the
guide's `dpkg -i` installs the real package (built here by cpack) on each
host and nowhere else. Stand-ins (tests/deploy/shims) for what a namespace
cannot have: ssh and scp enter the other hosts' namespaces; systemctl and
journalctl run a unit's ExecStart as systemd would (User=, environment
files, StateDirectory=), since no systemd runs inside. The tracker's poses
are a recorded foraging run (tests/sim-bridge/data/foraging2_trace.jsonl,
as the CSV the guide's tracker-example.py reads), robot 2 standing near
where robot 1 ends. The one change to the guide's text: DOMAIN=42 becomes
this test's domain id.

Then: the bridge's record (collected by the guide) has both deliveries and
no refused tracker line; both robots were at i = n; the tracker got command
lines; state is owned by the swarmproof user, private; robot 2's revocation
reached robot 1.

Needs root, ip, unshare, nsenter and overlayfs; skips (77) otherwise. The
namespaces are removed at the end, on failure too, and any a killed run
left behind at the start. About 60 s.

usage: deploy_rehearsal_test.py BUILD_DIR SOURCE_DIR DOMAIN
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from netns_lan import kill_inside, remove_stale, wire  # noqa: E402

BUILD, SOURCE, DOMAIN = sys.argv[1], sys.argv[2], int(sys.argv[3])
PREFIX = "spdep"
HOSTS = [("operator", "10.77.0.1"), ("tracker", "10.77.0.2"), ("robots", "10.77.0.11")]
OVERLAID = ("/etc", "/usr", "/var", "/tmp")
SHIMS = os.path.join(SOURCE, "tests", "deploy", "shims")


class Skip(Exception):
    pass


def sh(args, check=True, **kw):
    r = subprocess.run(args, capture_output=True, text=True, timeout=kw.pop("timeout", 120), **kw)
    if check and r.returncode != 0:
        raise RuntimeError("%s: %s%s" % (" ".join(args), r.stdout, r.stderr))
    return r


def guide_blocks(path):
    """[(host, text)] of the ```sh blocks, in order; "```sh host=tracker" runs
    there, a bare ```sh on the operator's laptop."""
    blocks, inside, keep, host, text = [], False, False, None, []
    with open(path) as f:
        for line in f:
            if not line.startswith("```"):
                if inside and keep:
                    text.append(line)
                continue
            if inside:
                if keep:
                    blocks.append((host, "".join(text)))
                inside = False
                continue
            words = line[3:].split()
            inside, keep, text = True, bool(words) and words[0] == "sh", []
            host = dict(w.split("=", 1) for w in words[1:] if "=" in w).get("host", "operator")
    return blocks


def ns_name(host):
    return "%s%d-%s" % (PREFIX, os.getpid(), host)


class Lab:
    def __init__(self, work):
        self.work = work
        self.made = []
        self.holders = {}  # host -> Popen holding its mount namespace
        self.homes = {}

    def create(self):
        bridge = ns_name("br")
        for ns in [bridge] + [ns_name(h) for h, _ in HOSTS]:
            r = sh(["ip", "netns", "add", ns], check=False)
            if r.returncode != 0:
                raise Skip("cannot make a network namespace here: %s" % r.stderr.strip())
            self.made.append(ns)
        wire(bridge, [(ns_name(host), address + "/24") for host, address in HOSTS])
        for host, _ in HOSTS:
            self.start_holder(host, ns_name(host))

    def start_holder(self, host, ns):
        """A process in the host's network namespace and in a private mount
        namespace with /etc, /usr, /var and /tmp overlaid (upper layers in a
        tmpfs of its own); commands join both with nsenter."""
        ovl = os.path.join(self.work, "ovl-" + host)
        home = os.path.join(self.work, "home-" + host)
        os.makedirs(ovl)
        os.makedirs(home)
        self.homes[host] = home
        mounts = ["mount --make-rprivate /", "mount -t tmpfs tmpfs %s" % ovl]
        for d in OVERLAID:
            name = d.strip("/")
            mounts += ["mkdir -p %s/u/%s %s/w/%s" % (ovl, name, ovl, name),
                       "mount -t overlay overlay -o lowerdir=%s,upperdir=%s/u/%s,workdir=%s/w/%s %s" %
                       (d, ovl, name, ovl, name, d)]
        script = " && ".join(mounts) + " && echo ready && exec sleep 100000"
        p = subprocess.Popen(["ip", "netns", "exec", ns, "unshare", "--mount", "sh", "-c", script],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = p.stdout.readline().strip()
        if line != "ready":
            err = p.stderr.read() if p.poll() is not None else ""
            p.kill()
            raise Skip("no private overlays on /etc, /usr, /var here: %s" % (err.strip() or "no answer"))
        # The sleep is the shell itself (exec): its pid holds the namespaces.
        self.holders[host] = p

    def env(self):
        hosts = ",".join("%s=%d:%s" % (a, self.holders[h].pid, self.homes[h]) for h, a in HOSTS)
        path = SHIMS + ":/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
        return dict(os.environ, SPDEP_HOSTS=hosts, SPDEP_PATH=path, PATH=path, NO_COLOR="1")

    def run(self, host, command, timeout=180):
        env = dict(self.env(), HOME=self.homes[host])
        return subprocess.run(["nsenter", "-t", str(self.holders[host].pid), "-m", "-n", "--", "bash", "-c",
                               'cd "$HOME" && ' + command], env=env, capture_output=True, text=True,
                              timeout=timeout)

    def destroy(self):
        for ns in self.made:
            kill_inside(ns)
        for p in self.holders.values():
            p.kill()
            p.wait(timeout=10)
        for ns in reversed(self.made):
            sh(["ip", "netns", "del", ns], check=False)
        self.made = []


def poses_csv(trace, path):
    """The recorded run as the tracker's CSV, with robot 2 standing 0.35 m
    from where robot 1 ends (within C_range, out of its way)."""
    rows = []
    with open(trace) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                p = json.loads(line)
                rows.append((p["t"], p["robot"], p["x"], p["y"], p["theta"]))
    end = rows[-1]
    rows.insert(1, (rows[0][0], 2, end[2], end[3] + 0.35, 0.0))
    with open(path, "w") as f:
        f.write("t,robot,x,y,theta\n")
        for r in rows:
            f.write("%s,%d,%r,%r,%r\n" % r)


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def main():
    if os.geteuid() != 0 or not all(shutil.which(t) for t in ("ip", "unshare", "nsenter", "setpriv")):
        print("SKIP: needs root, ip, unshare, nsenter and setpriv")
        return 77
    remove_stale(PREFIX)
    # A timeout's SIGTERM still runs the clean-up below.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    # Under the build tree, not /tmp: each host has a /tmp of its own.
    work = tempfile.mkdtemp(prefix="deploy-rehearsal-", dir=BUILD)
    lab = Lab(work)
    started = time.monotonic()
    try:
        try:
            lab.create()
        except Skip as e:
            print("SKIP: %s" % e)
            return 77
        # The package, where the guide has it: the operator's working folder.
        r = sh(["cpack", "-G", "DEB", "-B", os.path.join(work, "deb"), "--config",
                os.path.join(BUILD, "CPackConfig.cmake")], cwd=BUILD)
        deb = [f for f in os.listdir(os.path.join(work, "deb")) if f.endswith(".deb")][0]
        swarm = os.path.join(lab.homes["operator"], "swarm")
        shutil.copy(os.path.join(work, "deb", deb), os.path.join(lab.homes["operator"], deb))
        poses_csv(os.path.join(SOURCE, "tests", "sim-bridge", "data", "foraging2_trace.jsonl"),
                  os.path.join(lab.homes["tracker"], "poses.csv"))

        blocks = guide_blocks(os.path.join(SOURCE, "docs", "deploy.md"))
        check(len(blocks) >= 10, "the guide's sh blocks: %d" % len(blocks))
        # The operator's shell lives on from block to block: its variables
        # and working folder are saved at the end of one and restored before
        # the next.
        state = os.path.join(work, "operator-shell")
        for k, (host, text) in enumerate(blocks, start=1):
            text = re.sub(r"(?m)^DOMAIN=42$", "DOMAIN=%d" % DOMAIN, text)
            command = "set -euo pipefail\n" + text
            if host == "operator":
                command = ("if [ -f %s ]; then . %s; fi\n%s\n"
                           "{ declare -p DOMAIN OPERATOR TRACKER ROBOT_HOST ROBOTS NET 2>/dev/null || true; "
                           "echo \"cd $PWD\"; } > %s\n" % (state, state, command, state))
            t0 = time.monotonic()
            r = lab.run(host, command)
            print("block %d (%s, %.1f s): %s" % (k, host, time.monotonic() - t0, text.strip().splitlines()[0][:90]))
            if r.returncode != 0:
                raise AssertionError("block %d on %s failed (%d):\n%s\nstdout:\n%s\nstderr:\n%s" %
                                     (k, host, r.returncode, text, r.stdout[-3000:], r.stderr[-3000:]))
            if "--wait-complete" in text:
                check("complete: 2 robot(s)" in r.stdout, "the mission completed: " + r.stdout + r.stderr)

        with open(os.path.join(swarm, "record.json")) as f:
            record = json.load(f)
        check([d["colour"] for d in record["deliveries"]] == ["green", "magenta"],
              "deliveries: %s" % record["deliveries"])
        check(record["tracker_lines_bad"] == 0 and record["tracker_lines_ok"] > 400, "tracker lines: ok %d, bad %d" %
              (record["tracker_lines_ok"], record["tracker_lines_bad"]))
        with open(os.path.join(swarm, "status.json")) as f:
            status = {row["robot"]: row for row in json.load(f)["robots"]}
        check(status[1]["index"] == 2 and status[2]["index"] == 2, "both robots at i = n: %s" % status)
        check(status[2]["operations_performed"] == 0, "robot 2 learned the mission from proofs")
        with open(os.path.join(lab.homes["tracker"], "commands.jsonl")) as f:
            commands = [json.loads(line) for line in f]
        check(commands and all(c["version"] == 1 for c in commands), "the tracker got version-1 command lines")
        check(any(c["action"] == "take" for c in commands), "a take among the commands")
        r = lab.run("robots", "stat -c '%U %a' /var/lib/swarmproof/robot-1 /etc/swarmproof/robot-1/*.key "
                              "&& cat /var/log/swarmproof-rehearsal/swarmd@1.service.log")
        check(r.returncode == 0, r.stderr)
        owners = r.stdout.splitlines()[:3]
        check(owners[0] == "swarmproof 700", "robot 1's state directory: %s" % owners[0])
        check(all(o == "swarmproof 600" for o in owners[1:]), "robot 1's keys: %s" % owners[1:])
        check("no longer believing serial(s) 2" in r.stdout, "robot 1 applied robot 2's revocation")
        r = lab.run("robots", "ls /var/lib/swarmproof; ls /etc/swarmproof")
        print("rehearsal: mission complete through the guide in %.0f s; robot host has %s" %
              (time.monotonic() - started, " ".join(r.stdout.split())))
        print("1 passed, 0 failed")
        return 0
    finally:
        lab.destroy()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
