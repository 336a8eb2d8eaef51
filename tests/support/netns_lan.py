"""A LAN of network namespaces for the tests that need one (the lossy LAN,
the deploy rehearsal): a Linux bridge in one namespace and each host's eth0
a veth into it, with the address it is given. The namespaces are the
caller's (made before, deleted after); nothing here touches the machine's
own network."""
import os
import re
import signal
import subprocess


def ip(args):
    r = subprocess.run(["ip"] + args, capture_output=True, text=True, timeout=30)
    if r.returncode != 0:
        raise RuntimeError("ip %s failed (%d): %s" % (" ".join(args), r.returncode, (r.stderr or r.stdout).strip()))
    return r


def wire(bridge_ns, hosts):
    """Joins `hosts`, [(namespace, "ADDRESS/PREFIX")], on br0 in bridge_ns."""
    b = bridge_ns
    ip(["-n", b, "link", "set", "lo", "up"])
    ip(["-n", b, "link", "add", "br0", "type", "bridge"])
    # No IGMP querier on this LAN: snooping could stop forwarding multicast
    # once it has seen the first membership reports.
    ip(["-n", b, "link", "set", "br0", "type", "bridge", "mcast_snooping", "0"])
    ip(["-n", b, "link", "set", "br0", "up"])
    for k, (ns, address) in enumerate(hosts, start=1):
        port = "port%d" % k
        ip(["link", "add", "eth0", "netns", ns, "type", "veth", "peer", "name", port, "netns", b])
        ip(["-n", b, "link", "set", port, "master", "br0"])
        ip(["-n", b, "link", "set", port, "up"])
        ip(["-n", ns, "link", "set", "lo", "up"])
        ip(["-n", ns, "addr", "add", address, "dev", "eth0"])
        ip(["-n", ns, "link", "set", "eth0", "up"])


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def kill_inside(ns):
    """SIGKILLs every process in namespace `ns`."""
    out = subprocess.run(["ip", "netns", "pids", ns], capture_output=True, text=True, timeout=30).stdout
    for pid in out.split():
        try:
            os.kill(int(pid), signal.SIGKILL)
        except (ProcessLookupError, ValueError):
            pass


def remove_stale(prefix):
    """Removes the namespaces named PREFIX<pid>-..., and the processes in
    them, that a killed earlier run (pid no longer alive) left behind."""
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True, timeout=30).stdout
    for line in out.splitlines():
        name = (line.split() or [""])[0]
        m = re.match(re.escape(prefix) + r"(\d+)-", name)
        if m and int(m.group(1)) != os.getpid() and not _pid_alive(int(m.group(1))):
            kill_inside(name)
            subprocess.run(["ip", "netns", "del", name], capture_output=True, timeout=30)
