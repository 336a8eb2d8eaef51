#!/usr/bin/python3
"""swarmctl view's server under bad clients, beside a live swarm.

A raw socket opens the event stream and never reads; meanwhile a well-behaved
client keeps reading. The server must keep serving the well-behaved client
(its updates keep coming, their swarm time keeps rising: the DDS side is not
held up), must cut the stalled one off once its queue is full (its queue
never passes the bound), must refuse event streams beyond --max-clients, and
must refuse requests from another origin or to another host name.

usage: view_slow_client_test.py BIN_DIR MISSIONS_DIR DOMAIN
"""
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def get(url, headers=None, timeout=5, body=None):
    req = urllib.request.Request(url, headers=headers or {}, data=body)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def stalled_stream(host, port):
    """Opens /events with a tiny receive buffer and never reads from it."""
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.connect((host, port))
    s.sendall(f"GET /events HTTP/1.1\r\nHost: {host}:{port}\r\nAccept: text/event-stream\r\n\r\n".encode())
    return s


class Reader:
    """A well-behaved client: reads the stream, keeps the swarm time of each update."""

    def __init__(self, host, port):
        self.sock = socket.create_connection((host, port), timeout=10)
        self.sock.sendall(f"GET /events HTTP/1.1\r\nHost: {host}:{port}\r\n\r\n".encode())
        self.buf = b""
        self.times = []

    def pump(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.sock.settimeout(max(0.05, end - time.monotonic()))
            try:
                chunk = self.sock.recv(65536)
            except socket.timeout:
                continue
            if not chunk:
                fail("the well-behaved client's stream was closed")
            self.buf += chunk
            for m in re.finditer(rb"data: (\{.*?\})\n\n", self.buf):
                try:
                    self.times.append(json.loads(m.group(1))["t"])
                except (ValueError, KeyError):
                    pass
            cut = self.buf.rfind(b"\n\n")
            if cut >= 0:
                self.buf = self.buf[cut + 2:]


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    bin_dir, missions, domain = sys.argv[1], sys.argv[2], sys.argv[3]
    swarmctl = os.path.join(bin_dir, "swarmctl")
    work = tempfile.mkdtemp(prefix="view-slow-")
    max_clients = 3
    # A live swarm for the view to follow: a run with its own view, and a
    # separate `swarmctl view` on the same domain as an enrolled observer.
    run = subprocess.Popen(
        [swarmctl, "run", "--mission", os.path.join(missions, "maze.json"), "--robots", "16", "--seed", "1",
         "--domain", domain, "--out", os.path.join(work, "run"), "--speed", "2", "--quiet", "--timeout-s", "200"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    view = None
    try:
        # The run enrolls its participants with its own operator key; wait for
        # it, then enroll an observer with that key.
        key = os.path.join(work, "run", "operator.key")
        start = time.monotonic()
        while not os.path.exists(key) and time.monotonic() - start < 30:
            time.sleep(0.1)
        time.sleep(0.2)
        observer = os.path.join(work, "observer")
        calibration = os.path.join(work, "corners.json")
        e = subprocess.run([swarmctl, "enroll", "--key", key, "--role", "observer", "--out", observer],
                           capture_output=True, text=True)
        if e.returncode != 0:
            fail(f"enroll: {e.stderr}")
        view = subprocess.Popen(
            [swarmctl, "view", "--domain", domain, "--credential", observer, "--listen", "127.0.0.1:0", "--json",
             "--max-clients", str(max_clients), "--max-queue-kib", "64", "--calibration", calibration],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        announced = json.loads(view.stdout.readline())
        url = announced["url"]
        host, port = re.match(r"http://([\d.]+):(\d+)/", url).groups()
        port = int(port)
        print(f"live view at {url}")

        # Other origins and host names are refused; the page itself is served.
        if get(url)[0] != 200:
            fail("the page is not served")
        for headers, what in (({"Origin": "http://evil.example"}, "another origin"),
                              ({"Host": f"evil.example:{port}"}, "another host name"),
                              ({"Origin": "null"}, "the null origin")):
            status, _ = get(url + "state", headers)
            if status != 403:
                fail(f"a request from {what} got {status}, not 403")
        print("other origins and host names: 403")

        # The projector's calibration: saved from the page's own origin only,
        # and only four corners that make a homography.
        own = {"Origin": f"http://{host}:{port}", "Content-Type": "application/json"}
        corners = {"corners": [[0.1, 0.9], [0.9, 0.92], [0.88, 0.1], [0.12, 0.08]]}
        status, body = get(url + "calibration", own, body=json.dumps(corners).encode())
        if status != 200 or len(json.loads(body)["matrix"]) != 3:
            fail(f"saving a calibration: {status} {body!r}")
        with open(calibration) as f:
            saved = json.load(f)
        if saved.get("format") != "swarmproof-view-calibration/1" or saved["corners"] != corners["corners"]:
            fail(f"the calibration file holds {saved}")
        evil = dict(own, Origin="http://evil.example")
        if get(url + "calibration", evil, body=json.dumps({"corners": [[0, 0], [1, 0], [1, 1], [0, 1]]}).encode())[0] != 403:
            fail("a calibration from another origin was not refused")
        line = {"corners": [[0, 0], [0.5, 0.5], [1, 1], [0, 1]]}
        if get(url + "calibration", own, body=json.dumps(line).encode())[0] != 400:
            fail("three corners on a line were not refused")
        with open(calibration) as f:
            if json.load(f) != saved:
                fail("a refused calibration changed the file")
        print("calibration: saved from the page's origin; another origin 403, collinear corners 400")

        stalled = stalled_stream(host, port)
        stalled_at = time.monotonic()
        reader = Reader(host, port)
        # The swarm may still be starting (16 daemons, discovery): wait on
        # progress, with a generous bound, not on a fixed time.
        deadline = time.monotonic() + 90
        while len(reader.times) < 5 and time.monotonic() < deadline:
            reader.pump(1)
        if len(reader.times) < 5:
            fail(f"the well-behaved client got {len(reader.times)} updates in 90 s")
        # Streams beyond the bound are refused. The stalled client may be cut
        # off at any moment (on a loaded machine it can happen before this
        # check), freeing its place: so the streams are topped up until the
        # server counts max_clients open, and an admission is only a failure
        # when no stream was cut off meanwhile.
        extras = []
        refused = None
        for _ in range(10):
            stats = json.loads(get(url + "stats")[1])
            deadline = time.monotonic() + 30
            while stats["clients"] < max_clients and time.monotonic() < deadline:
                served = stats["clients_served"]
                extras.append(Reader(host, port))
                wait_until = time.monotonic() + 10  # until the server has admitted it
                while stats["clients_served"] == served and time.monotonic() < wait_until:
                    time.sleep(0.05)
                    stats = json.loads(get(url + "stats")[1])
            dropped_before = stats["clients_dropped"]
            sock = socket.create_connection((host, port), timeout=5)
            sock.sendall(f"GET /events HTTP/1.1\r\nHost: {host}:{port}\r\n\r\n".encode())
            head = sock.recv(200)
            sock.close()
            refused = head.split(b"\r\n", 1)[0]
            if b"503" in refused:
                break
            if json.loads(get(url + "stats")[1])["clients_dropped"] == dropped_before:
                fail(f"a stream beyond --max-clients {max_clients} was not refused: {refused!r}")
        if b"503" not in refused:
            fail(f"no stream beyond --max-clients {max_clients} was refused in 10 tries: {refused!r}")
        print(f"stream {max_clients + 1} refused: {refused.decode()}")
        for extra in extras:
            extra.sock.close()

        # The stalled client fills its queue and is cut off; the reader goes on.
        before = len(reader.times)
        t_before = reader.times[-1]
        dropped = 0
        stats = {}
        deadline = time.monotonic() + 40
        while time.monotonic() < deadline:
            reader.pump(1)
            stats = json.loads(get(url + "stats")[1])
            dropped = stats["clients_dropped"]
            if dropped >= 1:
                break
        if dropped < 1:
            fail(f"the client that never reads was not cut off: {stats}")
        reader.pump(3)
        after = len(reader.times)
        print(f"the stalled client was cut off {time.monotonic() - stalled_at:.1f} s after it stopped reading; "
              f"its queue peaked at {stats['peak_queue_bytes']} B "
              f"(bound {stats['max_queued_bytes']} B, {stats['max_queued_messages']} updates)")
        if stats["peak_queue_bytes"] > stats["max_queued_bytes"]:
            fail("a queue passed its bound")
        if after - before < 20:
            fail(f"the well-behaved client got only {after - before} updates while the other stalled")
        if reader.times[-1] <= t_before:
            fail(f"the swarm's time did not advance in the updates ({t_before} -> {reader.times[-1]}): "
                 "the DDS side was held up")
        print(f"the well-behaved client kept getting updates: {after - before} more, swarm time "
              f"{t_before} -> {reader.times[-1]} ms")
        # The stalled socket is closed by the server: reading it now ends.
        stalled.settimeout(10)
        try:
            while stalled.recv(1 << 20):
                pass
        except (socket.timeout, ConnectionResetError):
            pass
        stalled.close()
        # A new stream may open again: the stalled client's place was freed.
        again = Reader(host, port)
        again.pump(2)
        if not again.times:
            fail("no stream could open after the stalled client was cut off")
        print("PASS")
        return 0
    finally:
        for p in (view, run):
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    p.kill()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
