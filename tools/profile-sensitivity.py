#!/usr/bin/env python3
"""profile-sensitivity.py: which setting of a second world profile moves which
result. Starting from a base profile (paper-text), it switches on one setting
group of another (authors-code) at a time, runs the same foraging grid cells
under each (the grid's seeds and runs), and prints F_t (mean, sd, finished
fraction) as a Markdown table, one row per setting group.

Setting groups (the profile's fields each takes from the other profile):
  start circle   start (the whole section)
  range          communication.range_m
  beacon period  communication.beacon_period_ms (no loss)
  loss           communication.loss, .loss_applies_to and .beacon_period_ms
                 (their loss is on a beacon sent every step)
  speeds         controller (the whole section: wander, avoidance, speeds)
  time cap       time.time_cap_s
  all            the other profile whole

--show ie prints I_e instead, for every (n, R_n) run (e.g. --n 8 --robots 2,16:
which setting turns the I_e trend).

Usage: profile-sensitivity.py --swarmctl BIN --out DIR [--base FILE]
         [--other FILE] [--n 2,8] [--robots 16] [--runs 100] [--threads 1]
The profiles it makes and every run's CSVs are kept under --out. Runs end at
F_t (--stop-at-finish): F_t does not depend on what happens after it.
"""
import argparse
import copy
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PROFILES = os.path.join(HERE, "..", "missions", "profiles")

GROUPS = [
    ("start circle", [("start",)]),
    ("range", [("communication", "range_m")]),
    ("beacon period", [("communication", "beacon_period_ms")]),
    ("loss", [("communication", "loss"), ("communication", "loss_applies_to"),
              ("communication", "beacon_period_ms")]),
    ("speeds", [("controller",)]),
    ("time cap", [("time", "time_cap_s")]),
]


def switched(base, other, paths, name):
    p = copy.deepcopy(base)
    p["profile"] = name
    p["comment"] = "%s with %s from %s" % (base["profile"], name, other["profile"])
    for path in paths:
        src, dst = other, p
        for key in path[:-1]:
            src, dst = src[key], dst[key]
        dst[path[-1]] = copy.deepcopy(src[path[-1]])
    return p


def summary(out):
    rows = {}
    with open(os.path.join(out, "summary.csv")) as f:
        for r in csv.DictReader(f):
            rows[(int(r["n"]), int(r["robots"]))] = r
    return rows


def ie_table(results, keys):
    """I_e (S = R_n, mean over the runs) per (n, R_n), one row per setting group."""
    print("| switched on | " + " | ".join("I_e n = %d, R_n = %d" % k for k in keys) + " |")
    print("|---" * (len(keys) + 1) + "|")
    for name, rows in results:
        print("| %s | %s |" % (name, " | ".join("%.2f" % float(rows[k]["I_e_mean"]) for k in keys)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--swarmctl", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--base", default=os.path.join(PROFILES, "paper-text.json"))
    ap.add_argument("--other", default=os.path.join(PROFILES, "authors-code.json"))
    ap.add_argument("--n", default="2,8")
    ap.add_argument("--robots", default="16")
    ap.add_argument("--runs", default="100")
    ap.add_argument("--threads", default="1")
    ap.add_argument("--show", choices=["ft", "ie"], default="ft",
                    help="the table: F_t (default, for one R_n) or I_e (every n and R_n asked for)")
    a = ap.parse_args()
    with open(a.base) as f:
        base = json.load(f)
    with open(a.other) as f:
        other = json.load(f)
    os.makedirs(a.out, exist_ok=True)
    variants = [(base["profile"], a.base)]
    for name, paths in GROUPS:
        path = os.path.join(a.out, name.replace(" ", "-") + ".json")
        with open(path, "w") as f:
            json.dump(switched(base, other, paths, name), f, indent=2)
            f.write("\n")
        variants.append((name, path))
    variants.append(("all (%s)" % other["profile"], a.other))
    results = []
    for name, path in variants:
        out = os.path.join(a.out, "runs-" + name.split(" (")[0].replace(" ", "-"))
        cmd = [a.swarmctl, "experiment", "foraging", "--n", a.n, "--robots", a.robots, "--runs", a.runs,
               "--threads", a.threads, "--quiet", "--stop-at-finish", "--profile", path, "--out", out]
        print("+ " + " ".join(cmd), file=sys.stderr)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        results.append((name, summary(out)))
    ns = [int(x) for x in a.n.split(",")]
    if a.show == "ie":
        ie_table(results, sorted(results[0][1].keys()))
        return
    robots = int(a.robots)
    head = "| switched on | " + " | ".join("F_t n = %d (s), mean (sd) [finished]" % n for n in ns)
    if len(ns) == 2:
        head += " | n = %d / n = %d" % (ns[1], ns[0])
    print(head + " |")
    print("|---" * (len(ns) + 1 + (len(ns) == 2)) + "|")
    for name, rows in results:
        cells = []
        for n in ns:
            r = rows[(n, robots)]
            cells.append("%.0f (%.0f) [%.2f]" % (float(r["F_t_mean_s"]), float(r["F_t_sd_s"]),
                                                float(r["finished_fraction"])))
        line = "| %s | %s" % (name, " | ".join(cells))
        if len(ns) == 2:
            line += " | %.1f" % (float(rows[(ns[1], robots)]["F_t_mean_s"]) / float(rows[(ns[0], robots)]["F_t_mean_s"]))
        print(line + " |")


if __name__ == "__main__":
    main()
