#!/usr/bin/env python3
"""What a DDS swarm's datagrams are: a census of the RTPS submessages in a
packet capture (pcap, as tcpdump -w writes it) by kind (DATA, HEARTBEAT,
ACKNACK, ...) and by the writer they concern, with the writer's topic where
the capture holds its discovery (SEDP) announcement.

  ip netns exec NS tcpdump -i lo -s 0 -w run.pcap udp   # beside a swarmctl run
  /usr/bin/python3 tools/bench/rtps-census.py run.pcap [--top 30] [--json]

Writers are named by entity id (the last 4 bytes of the GUID). Cyclone DDS
numbers a participant's endpoints in the order they are made, so every
swarmd's writer of one topic has the same id; a writer made anew (a beacon
writer moving to another cell) gets a new one. The builtin ones are named
here: SPDP (participants), SEDP (publications, subscriptions), P2P
(participant messages, liveliness). Topic names need the SEDP samples whole:
capture with -s 0 (a short snap length still counts every submessage that
fits).

Cyclone sends discovery to a participant's even port and data to the odd one
beside it; "disc" and "data" below are that split.
"""
import argparse
import collections
import json
import struct
import sys

KINDS = {0x01: "PAD", 0x06: "ACKNACK", 0x07: "HEARTBEAT", 0x08: "GAP", 0x09: "INFO_TS", 0x0c: "INFO_SRC",
         0x0e: "INFO_DST", 0x0f: "INFO_REPLY", 0x12: "NACK_FRAG", 0x13: "HEARTBEAT_FRAG", 0x15: "DATA",
         0x16: "DATA_FRAG"}
BUILTIN = {"000100c2": "SPDP", "000003c2": "SEDP publications", "000004c2": "SEDP subscriptions",
           "000200c2": "P2P participant messages", "000300c3": "type lookup requests",
           "000301c3": "type lookup replies"}
SEDP_WRITERS = (bytes.fromhex("000003c2"), bytes.fromhex("000004c2"))
PID_SENTINEL, PID_TOPIC_NAME, PID_ENDPOINT_GUID = 0x0001, 0x0005, 0x005a


def packets(path):
    """Yields (time, destination port, UDP payload) for each UDP/IPv4 packet."""
    with open(path, "rb") as f:
        header = f.read(24)
        if len(header) < 24:
            raise SystemExit("rtps-census: %s: not a pcap file" % path)
        magic = struct.unpack("<I", header[:4])[0]
        if magic in (0xa1b2c3d4, 0xa1b23c4d):
            order = "<"
        elif magic in (0xd4c3b2a1, 0x4d3cb2a1):
            order = ">"
        else:
            raise SystemExit("rtps-census: %s: not a pcap file (pcapng is not read; tcpdump -w writes pcap)" % path)
        nanos = magic in (0xa1b23c4d, 0x4d3cb2a1)
        link = struct.unpack(order + "I", header[20:24])[0]
        link_len = {1: 14, 113: 16, 0: 4, 101: 0}.get(link)
        if link_len is None:
            raise SystemExit("rtps-census: link type %d is not read (capture on lo or an Ethernet interface)" % link)
        while True:
            rec = f.read(16)
            if len(rec) < 16:
                return
            sec, frac, incl, _ = struct.unpack(order + "IIII", rec)
            data = f.read(incl)
            if len(data) < incl:
                return
            ip = link_len
            if len(data) < ip + 20 or data[ip] >> 4 != 4 or data[ip + 9] != 17:
                continue
            udp = ip + (data[ip] & 15) * 4
            if len(data) < udp + 8:
                continue
            dport = struct.unpack(">H", data[udp + 2:udp + 4])[0]
            yield sec + frac / (1e9 if nanos else 1e6), dport, data[udp + 8:]


def submessages(rtps):
    """Yields (kind id, flags, body) for each submessage that fits."""
    p = 20
    while p + 4 <= len(rtps):
        kind, flags = rtps[p], rtps[p + 1]
        length = struct.unpack("<H" if flags & 1 else ">H", rtps[p + 2:p + 4])[0]
        body = rtps[p + 4:p + 4 + length] if length else rtps[p + 4:]
        yield kind, flags, body
        if length == 0:
            return
        p += 4 + length


def sedp_topic(flags, body):
    """(writer or reader entity id, topic) announced by an SEDP DATA body, or None."""
    e = "<" if flags & 1 else ">"
    if len(body) < 20:
        return None
    q = 4 + struct.unpack(e + "H", body[2:4])[0]
    if flags & 2:  # inline QoS first
        while q + 4 <= len(body):
            pid, plen = struct.unpack(e + "HH", body[q:q + 4])
            q += 4 + plen
            if pid == PID_SENTINEL:
                break
    if q + 4 > len(body):
        return None
    pe = "<" if body[q + 1] in (1, 3) else ">"  # CDR_LE / PL_CDR_LE
    q += 4
    topic = entity = None
    while q + 4 <= len(body):
        pid, plen = struct.unpack(pe + "HH", body[q:q + 4])
        value = body[q + 4:q + 4 + plen]
        q += 4 + plen
        if pid == PID_SENTINEL:
            break
        if pid == PID_TOPIC_NAME and len(value) >= 4:
            n = struct.unpack(pe + "I", value[:4])[0]
            topic = value[4:4 + n].rstrip(b"\0").decode("utf-8", "replace")
        elif pid == PID_ENDPOINT_GUID and len(value) >= 16:
            entity = value[12:16].hex()
    return (entity, topic) if entity and topic else None


def census(path):
    by_packet = collections.Counter()
    bytes_by_packet = collections.Counter()
    by_submessage = collections.Counter()
    topics = collections.defaultdict(collections.Counter)
    first = last = None
    total = 0
    for t, dport, payload in packets(path):
        if payload[:4] != b"RTPS":
            continue
        first = t if first is None else first
        last = t
        total += 1
        lead = None
        for kind, flags, body in submessages(payload):
            name = KINDS.get(kind, "0x%02x" % kind)
            writer = None
            if kind in (0x15, 0x16) and len(body) >= 12:
                writer = body[8:12].hex()
                if kind == 0x15 and body[8:12] in SEDP_WRITERS:
                    announced = sedp_topic(flags, body)
                    if announced:
                        topics[announced[0]][announced[1]] += 1
            elif kind in (0x06, 0x07, 0x08, 0x12, 0x13) and len(body) >= 8:
                writer = body[4:8].hex()
            if writer is None:
                continue
            by_submessage[(name, writer)] += 1
            if lead is None:
                lead = (name, writer)
        key = ("data" if dport & 1 else "disc",) + (lead or ("other", ""))
        by_packet[key] += 1
        bytes_by_packet[key] += len(payload)
    return {"packets": total, "seconds": (last - first) if first is not None else 0.0, "by_packet": by_packet,
            "bytes_by_packet": bytes_by_packet, "by_submessage": by_submessage, "topics": topics}


def writer_name(entity, topics):
    if entity in BUILTIN:
        return BUILTIN[entity]
    seen = topics.get(entity)
    if not seen:
        return ""
    # Ids are per participant: the bridge's or swarmctl's may name another
    # topic than the swarmd's with the same id. The most announced wins.
    return seen.most_common(1)[0][0]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("pcap")
    p.add_argument("--top", type=int, default=30, help="rows per table")
    p.add_argument("--json", action="store_true", help="print the census as JSON")
    a = p.parse_args()
    c = census(a.pcap)
    rows = [{"port": k[0], "lead": k[1], "writer": k[2], "topic": writer_name(k[2], c["topics"]), "packets": n,
             "bytes": c["bytes_by_packet"][k]} for k, n in c["by_packet"].most_common()]
    subs = [{"kind": k[0], "writer": k[1], "topic": writer_name(k[1], c["topics"]), "count": n}
            for k, n in c["by_submessage"].most_common()]
    if a.json:
        print(json.dumps({"packets": c["packets"], "seconds": c["seconds"], "by_packet": rows, "by_submessage": subs},
                         indent=1))
        return
    print("%d RTPS datagrams over %.1f s" % (c["packets"], c["seconds"]))
    print("\nby datagram (its first submessage):")
    print("| port | submessage | writer | topic | datagrams | bytes |\n|---|---|---|---|---:|---:|")
    for r in rows[:a.top]:
        print("| %s | %s | %s | %s | %d | %d |" % (r["port"], r["lead"], r["writer"], r["topic"], r["packets"],
                                                   r["bytes"]))
    print("\nby submessage:")
    print("| submessage | writer | topic | count |\n|---|---|---|---:|")
    for s in subs[:a.top]:
        print("| %s | %s | %s | %d |" % (s["kind"], s["writer"], s["topic"], s["count"]))


if __name__ == "__main__":
    try:
        main()
    except BrokenPipeError:
        sys.exit(0)
