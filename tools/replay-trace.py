#!/usr/bin/env python3
"""Replay a motion-tracker trace into `sim-bridge --tracker`.

A trace is a file of JSON lines, one pose per line, as the tracker sends them
(docs/tracker-protocol.md):

    {"version": 1, "robot": 1, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1234}

Lines are sent as they are: an old trace without "version" is read by the
bridge as version 1. tools/tracker-example.py makes a stream from a CSV.

Each line goes out as one UDP datagram to the bridge's --tracker-listen
address, at the pace its "t" (ms) says: a line with t is sent (t - t0) /
speed after the start, t0 being the first line's t. Lines whose t cannot be
read (garbage, on purpose or not) are sent as they are, right after the line
before them, so a trace can test the bridge's robustness too. Blank lines and
lines starting with '#' are skipped.

--from-record turns a sim-bridge record (--record FILE, ideally written with
--record-every 1) into such a trace: every robot's trajectory points, merged
in time order, with theta taken from the direction of motion. With --dump the
lines are printed instead of sent, e.g. to save a trace:

    tools/replay-trace.py --from-record world.json --dump > trace.jsonl
    tools/replay-trace.py trace.jsonl --to 127.0.0.1:7900 --speed 4

Pair --speed with the bridge's own --speed (sim-bridge --tracker --speed 4),
so that a tick still covers tick_ms of trace time. Only the address given is
used (default loopback); nothing is bound.
"""
import argparse
import json
import math
import socket
import sys
import time


def parse_host_port(text):
    if text.startswith("["):
        host, _, port = text[1:].partition("]:")
    else:
        host, _, port = text.rpartition(":")
    if not host or not port.isdigit() or int(port) > 65535 or int(port) == 0:
        raise argparse.ArgumentTypeError("%r is not HOST:PORT" % text)
    return host, int(port)


def line_time(line):
    """The line's "t" in ms, or None when it has none (or is not JSON)."""
    try:
        t = json.loads(line).get("t")
    except (ValueError, AttributeError):
        return None
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t):
        return None
    return float(t)


def lines_from_trace(path):
    stream = sys.stdin if path == "-" else open(path, encoding="utf-8", errors="surrogateescape")
    with stream:
        for raw in stream:
            line = raw.rstrip("\r\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            yield line


def lines_from_record(path):
    with open(path, encoding="utf-8") as f:
        record = json.load(f)
    events = []
    for k, trajectory in enumerate(record.get("trajectories", [])):
        points = trajectory["points"] if isinstance(trajectory, dict) else trajectory
        robot = trajectory.get("robot", k + 1) if isinstance(trajectory, dict) else k + 1
        theta = 0.0
        for i, (t, x, y) in enumerate(points):
            # Heading: towards the next point; held while the robot stands.
            if i + 1 < len(points):
                dx, dy = points[i + 1][1] - x, points[i + 1][2] - y
                if math.hypot(dx, dy) > 1e-9:
                    theta = math.atan2(dy, dx)
            events.append((t, robot, json.dumps({"version": 1, "robot": robot, "x": x, "y": y, "theta": theta, "t": t})))
    events.sort(key=lambda e: (e[0], e[1]))
    for _, _, line in events:
        yield line


def encode(line):
    return (line + "\n").encode("utf-8", errors="surrogateescape")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trace", help="JSON-lines trace file ('-' for standard input), or a record with --from-record")
    ap.add_argument("--to", type=parse_host_port, default=("127.0.0.1", 7900),
                    help="the bridge's --tracker-listen address (default 127.0.0.1:7900)")
    ap.add_argument("--speed", type=float, default=1.0, help="replay this many times faster than recorded (default 1)")
    ap.add_argument("--from-record", action="store_true", help="the input is a sim-bridge record, not a trace")
    ap.add_argument("--dump", action="store_true", help="print the lines to standard output instead of sending them")
    ap.add_argument("--quiet", action="store_true", help="no summary on standard error")
    args = ap.parse_args()
    if not (args.speed > 0) or not math.isfinite(args.speed):
        ap.error("--speed must be positive")

    lines = lines_from_record(args.trace) if args.from_record else lines_from_trace(args.trace)
    if args.dump:
        for line in lines:
            print(line)
        return 0

    family = socket.AF_INET6 if ":" in args.to[0] else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    start = time.monotonic()
    t0 = None
    sent = untimed = errors = 0
    try:
        for line in lines:
            t = line_time(line)
            if t is None:
                untimed += 1
            else:
                if t0 is None:
                    t0 = t
                due = start + (t - t0) / 1000.0 / args.speed
                delay = due - time.monotonic()
                if delay > 0:  # a t that goes backwards is sent at once
                    time.sleep(delay)
            try:
                sock.sendto(encode(line), args.to)
                sent += 1
            except OSError as e:
                errors += 1
                if errors <= 5:
                    print("replay-trace: send: %s" % e, file=sys.stderr)
    except KeyboardInterrupt:
        pass
    finally:
        sock.close()
    if not args.quiet:
        print("replay-trace: sent %d lines (%d without a time) to %s:%d in %.1f s%s" %
              (sent, untimed, args.to[0], args.to[1], time.monotonic() - start,
               ", %d send errors" % errors if errors else ""), file=sys.stderr)
    return 0 if errors == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
