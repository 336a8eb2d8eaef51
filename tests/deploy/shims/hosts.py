"""The deploy rehearsal's hosts, for its ssh, scp and systemctl stand-ins:
SPDEP_HOSTS is "ADDRESS=PID:HOME,..." (PID: a process holding that host's
network and mount namespaces), SPDEP_PATH the PATH to use inside them."""
import os
import subprocess
import sys


def hosts():
    out = {}
    for item in os.environ["SPDEP_HOSTS"].split(","):
        address, _, rest = item.partition("=")
        pid, _, home = rest.partition(":")
        out[address] = (int(pid), home)
    return out


def target(spec):
    """"root@10.77.0.2" or "root@10.77.0.2:/path" -> (pid, home, path)."""
    where = spec.split("@", 1)[-1]
    address, _, path = where.partition(":")
    known = hosts()
    if address not in known:
        sys.exit("stand-in: no host %s in this rehearsal" % address)
    pid, home = known[address]
    return pid, home, path


def run_on(pid, home, command, **kw):
    """`command` (a shell line) on that host, in its home, as root."""
    env = dict(os.environ, HOME=home, PATH=os.environ["SPDEP_PATH"])
    return subprocess.run(["nsenter", "-t", str(pid), "-m", "-n", "--", "bash", "-c",
                           'cd "$HOME" && ' + command], env=env, **kw)
