#!/usr/bin/env python3
"""An example motion-tracker client for `sim-bridge --tracker`.

It speaks the tracker protocol (docs/tracker-protocol.md, version 1): it
turns a CSV of poses into pose lines sent over UDP to the bridge, and can
print the command lines the bridge sends back. It is meant to be read and
adapted by people wiring their own camera or motion-capture system: replace
read_poses() with your tracker's output and keep the rest.

The CSV has a header row naming at least the columns robot, x, y, theta and
t (any order, other columns ignored), one row per robot and observation:

    t,robot,x,y,theta
    0,1,0.30,0.40,1.57
    0,2,1.20,0.40,0.00
    100,1,0.31,0.40,1.57

t is the tracker's time in ms. Rows with the same t in a row form one frame
and go out in one datagram; frames are sent at the pace of t (divided by
--speed). --scale and --degrees convert a tracker's units (millimetres:
--scale 0.001) and --offset moves its origin to the arena's corner, so that
what is sent is in the protocol's metres, radians and arena frame. The whole
file is checked before anything is sent: a bad row stops the script (exit
2) with its line number.

    tools/tracker-example.py poses.csv --to 127.0.0.1:7900 --commands 127.0.0.1:7901

--commands binds that address and prints every command line from the bridge
(the bridge's --command-to) on standard output, while the poses play and for
--linger seconds after. Only the addresses given are used (loopback by
default). Debian's python3 alone; no other module.
"""
import argparse
import csv
import json
import math
import socket
import sys
import time

PROTOCOL_VERSION = 1
REQUIRED = ("robot", "x", "y", "theta", "t")


class BadInput(Exception):
    pass


def host_port(text):
    host, sep, port = text.rpartition(":")
    host = host.strip("[]")
    if not sep or not host or not port.isdigit() or not 0 < int(port) <= 65535:
        raise argparse.ArgumentTypeError("%r is not HOST:PORT" % text)
    return host, int(port)


def pair(text):
    try:
        dx, dy = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError("%r is not DX,DY" % text)
    return dx, dy


def finite(value, name, where):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise BadInput("%s: %s %r is not a number" % (where, name, value))
    if not math.isfinite(v):
        raise BadInput("%s: %s is not finite" % (where, name))
    return v


def read_poses(path, scale=1.0, degrees=False, offset=(0.0, 0.0)):
    """The CSV's rows as protocol poses (dicts), in file order."""
    poses = []
    with (sys.stdin if path == "-" else open(path, newline="", encoding="utf-8")) as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise BadInput("%s: no column %s (the header must name %s)" % (path, ", ".join(missing), ", ".join(REQUIRED)))
        for row in reader:
            where = "%s:%d" % (path, reader.line_num)
            robot = (row["robot"] or "").strip()
            if not robot.isdigit() or int(robot) < 1:
                raise BadInput("%s: robot %r is not an id >= 1" % (where, row["robot"]))
            t = finite(row["t"], "t", where)
            if t < 0:
                raise BadInput("%s: t is negative" % where)
            theta = finite(row["theta"], "theta", where)
            poses.append({
                "version": PROTOCOL_VERSION,
                "robot": int(robot),
                "x": finite(row["x"], "x", where) * scale + offset[0],
                "y": finite(row["y"], "y", where) * scale + offset[1],
                "theta": math.radians(theta) if degrees else theta,
                "t": int(t) if t.is_integer() else t,
            })
    return poses


def frames(poses):
    """Consecutive poses of one t, as (t, [lines])."""
    out = []
    for p in poses:
        line = json.dumps(p, separators=(", ", ": "))
        if out and out[-1][0] == p["t"]:
            out[-1][1].append(line)
        else:
            out.append((p["t"], [line]))
    return out


def print_commands(sock, out, counts):
    """Every command line waiting on `sock`, checked for the version."""
    while True:
        try:
            data = sock.recv(65535)
        except BlockingIOError:
            return
        for line in data.decode("utf-8", errors="replace").splitlines():
            try:
                version = json.loads(line).get("version")
            except (ValueError, AttributeError):
                version = None
            if version != PROTOCOL_VERSION:
                counts["refused"] += 1
                print("tracker-example: command line of version %r refused: %s" % (version, line), file=sys.stderr)
                continue
            counts["commands"] += 1
            print(line, file=out, flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="the poses: a CSV file with a header row ('-' for standard input)")
    ap.add_argument("--to", type=host_port, default=("127.0.0.1", 7900),
                    help="the bridge's --tracker-listen address (default 127.0.0.1:7900)")
    ap.add_argument("--commands", type=host_port, metavar="HOST:PORT",
                    help="bind this address (the bridge's --command-to) and print the command lines received")
    ap.add_argument("--linger", type=float, default=0.0, help="with --commands: keep printing this many seconds after "
                    "the last pose (default 0)")
    ap.add_argument("--speed", type=float, default=1.0, help="play this many times faster than t says (default 1)")
    ap.add_argument("--scale", type=float, default=1.0, help="multiply x and y by this to get metres (default 1)")
    ap.add_argument("--degrees", action="store_true", help="theta in the CSV is in degrees")
    ap.add_argument("--offset", type=pair, default=(0.0, 0.0), metavar="DX,DY",
                    help="add this (metres) to x, y after scaling: the arena corner's place in the tracker's frame, negated")
    ap.add_argument("--dump", action="store_true", help="print the pose lines instead of sending them")
    args = ap.parse_args()
    for name in ("speed", "scale"):
        if not (getattr(args, name) > 0) or not math.isfinite(getattr(args, name)):
            ap.error("--%s must be positive" % name)
    if not (args.linger >= 0):
        ap.error("--linger must be >= 0")

    try:
        poses = read_poses(args.csv, args.scale, args.degrees, args.offset)
    except (BadInput, OSError, csv.Error, UnicodeDecodeError) as e:
        print("tracker-example: %s" % e, file=sys.stderr)
        return 2
    if args.dump:
        for _, lines in frames(poses):
            print("\n".join(lines))
        return 0

    family = socket.AF_INET6 if ":" in args.to[0] else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    commands = None
    counts = {"commands": 0, "refused": 0}
    if args.commands:
        commands = socket.socket(socket.AF_INET6 if ":" in args.commands[0] else socket.AF_INET, socket.SOCK_DGRAM)
        try:
            commands.bind(args.commands)
        except OSError as e:
            print("tracker-example: --commands %s:%d: %s" % (args.commands + (e,)), file=sys.stderr)
            return 2
        commands.setblocking(False)
    start = time.monotonic()
    sent = errors = 0
    try:
        t0 = frames(poses)[0][0] if poses else 0
        for t, lines in frames(poses):
            due = start + (t - t0) / 1000.0 / args.speed
            while True:
                if commands:
                    print_commands(commands, sys.stdout, counts)
                delay = due - time.monotonic()
                if delay <= 0:
                    break
                time.sleep(min(delay, 0.01))
            try:
                sock.sendto(("\n".join(lines) + "\n").encode("utf-8"), args.to)
                sent += len(lines)
            except OSError as e:
                errors += 1
                if errors <= 5:
                    print("tracker-example: send: %s" % e, file=sys.stderr)
        end = time.monotonic() + args.linger
        while commands and time.monotonic() < end:
            print_commands(commands, sys.stdout, counts)
            time.sleep(0.01)
        if commands:
            print_commands(commands, sys.stdout, counts)
    except KeyboardInterrupt:
        pass
    finally:
        sock.close()
        if commands:
            commands.close()
    print("tracker-example: sent %d poses to %s:%d in %.1f s; %d command lines received%s%s" %
          (sent, args.to[0], args.to[1], time.monotonic() - start, counts["commands"],
           ", %d refused" % counts["refused"] if counts["refused"] else "",
           ", %d send errors" % errors if errors else ""), file=sys.stderr)
    return 0 if errors == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
