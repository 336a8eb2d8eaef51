#!/usr/bin/env python3
"""profile-claims.py: the figures behind each of the paper's qualitative
claims (docs/results.md), from directories laid out like docs/data, one per
world profile, printed as a Markdown table with a column per profile. The
verdicts are the reader's (docs/results.md gives them); this prints figures.

Usage: profile-claims.py NAME=DIR [NAME=DIR ...]
  e.g. profile-claims.py paper-text=docs/data authors-code=docs/data/authors-code
"""
import csv
import math
import os
import sys


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x not in ("", None) else math.nan


def evenness(counts):
    total = sum(counts)
    s = len(counts)
    if s < 2 or total == 0:
        return math.nan
    h = -sum(c / total * math.log(c / total) for c in counts if c > 0)
    return h / math.log(s)


class Data:
    def __init__(self, d):
        self.fs = {(int(r["n"]), int(r["robots"])): r for r in read(os.path.join(d, "foraging-summary.csv"))}
        maze = os.path.join(d, "maze-summary.csv")
        self.ms = {int(r["robots"]): r for r in read(maze)} if os.path.exists(maze) else None
        self.fr = read(os.path.join(d, "foraging-runs.csv"))
        self.mr = read(os.path.join(d, "maze-runs.csv")) if self.ms else []

    def ft(self, n, r):
        return num(self.fs[(n, r)]["F_t_mean_s"])

    def fin(self, n, r):
        return num(self.fs[(n, r)]["finished_fraction"])


def ft_text(d, n, r):
    f = d.fin(n, r)
    return "%.0f s" % d.ft(n, r) + ("" if f == 1 else " (%.0f%% finished)" % (100 * f))


def claims(d):
    out = []
    out.append("n = 8: %s with 1 robot, %s with 4, %s with 16" % (ft_text(d, 8, 1), ft_text(d, 8, 4), ft_text(d, 8, 16)))
    out.append("R_n = 16: %s for n = 2, %s for n = 8 (x %.1f); R_n = 8: %s, %s (x %.1f)" % (
        ft_text(d, 2, 16), ft_text(d, 8, 16), d.ft(8, 16) / d.ft(2, 16),
        ft_text(d, 2, 8), ft_text(d, 8, 8), d.ft(8, 8) / d.ft(2, 8)))
    runs = d.fr
    done = [r for r in runs if r["finished"] == "1"]
    slowest = max(num(r["F_t_s"]) for r in done) if done else math.nan
    worst = min(d.fs.values(), key=lambda r: num(r["finished_fraction"]))
    out.append("%d of %d foraging runs finished, the slowest at %.0f s; lowest P_s at TC: %.2f (n = %s, R_n = %s)" % (
        len(done), len(runs), slowest, num(worst["finished_fraction"]), worst["n"], worst["robots"]))
    # AC at F_t over the finished runs (summary.csv's mean counts an unfinished run's AC as 0).
    def ac(n, robots):
        v = [num(r["AC_bytes"]) for r in runs if r["finished"] == "1" and int(r["n"]) == n and int(r["robots"]) == robots]
        return sum(v) / len(v) if v else math.nan
    out.append("AC at F_t over finished runs, n = 8: %.0f B (R_n = 2), %.0f B (4), %.0f B (8), %.0f B (16); "
               "n = 2, R_n = 16: %.0f B" % (ac(8, 2), ac(8, 4), ac(8, 8), ac(8, 16), ac(2, 16)))
    def ie(n, robots):
        v = [num(r["I_e"]) for r in runs if r["finished"] == "1" and int(r["n"]) == n and int(r["robots"]) == robots]
        v = [x for x in v if not math.isnan(x)]
        return sum(v) / len(v) if v else math.nan
    out.append("n = 8: I_e %.2f (R_n = 2), %.2f (4), %.2f (16); n = 2: %.2f (2), %.2f (16); over finished runs only, "
               "n = 8: %.2f (2), %.2f (4), %.2f (16)" % (
                   num(d.fs[(8, 2)]["I_e_mean"]), num(d.fs[(8, 4)]["I_e_mean"]), num(d.fs[(8, 16)]["I_e_mean"]),
                   num(d.fs[(2, 2)]["I_e_mean"]), num(d.fs[(2, 16)]["I_e_mean"]), ie(8, 2), ie(8, 4), ie(8, 16)))
    if d.ms is None:
        return out + ["(the maze half has not been run)"] * 3
    builders = {}
    for r in d.mr:
        counts = [int(c) for c in r["ops_per_robot"].split(";") if c]
        e = evenness([c for c in counts if c > 0])
        if not math.isnan(e):
            builders.setdefault(int(r["robots"]), []).append(e)
    b = {k: sum(v) / len(v) for k, v in builders.items()}
    out.append("S = builders: %s at R_n = 16, %s at 28; S = R_n: %.3f at 16, %.3f at 28" % (
        "%.3f" % b[16] if 16 in b else "n/a", "%.3f" % b[28] if 28 in b else "n/a",
        num(d.ms[16]["I_e_mean"]), num(d.ms[28]["I_e_mean"])))
    under = all(num(r["AC_mean_bytes"]) <= num(r["AC_ul_bytes"]) for r in d.ms.values())
    out.append("%.1f KB at F_t for 28 robots, AC_ul = %.1f KB; under AC_ul for %s R_n" % (
        num(d.ms[28]["AC_mean_bytes"]) / 1000, num(d.ms[28]["AC_ul_bytes"]) / 1000, "every" if under else "not every"))
    mfin = min(num(r["finished_fraction"]) for r in d.ms.values())
    out.append("%.0f s (16), %.0f s (20), %.0f s (24), %.0f s (28)%s" % (
        num(d.ms[16]["F_t_mean_s"]), num(d.ms[20]["F_t_mean_s"]), num(d.ms[24]["F_t_mean_s"]),
        num(d.ms[28]["F_t_mean_s"]), "" if mfin == 1 else "; lowest finished fraction %.2f" % mfin))
    return out


CLAIMS = [
    "F_t falls as R_n grows (Fig. 3a)",
    "for R_n >= 8 the length n matters little (Fig. 3a)",
    "P_s reaches 1 before TC in every configuration (Fig. 3b)",
    "AC grows linearly in R_n, and with n (Fig. 4)",
    "I_e grows with R_n in foraging (Fig. 4)",
    "I_e = 1 in the maze (Fig. 5e)",
    "the maze's AC stays under AC_ul, about 72 KB for 28 robots (Fig. 5e)",
    "F_t falls with R_n in the maze, little beyond R_n >= 24 (Fig. 5d)",
]


def main(argv):
    if not argv or any("=" not in a for a in argv):
        print(__doc__, file=sys.stderr)
        return 2
    cols = [(a.split("=", 1)[0], claims(Data(a.split("=", 1)[1]))) for a in argv]
    print("| claim | " + " | ".join(name for name, _ in cols) + " |")
    print("|---" * (len(cols) + 1) + "|")
    for i, claim in enumerate(CLAIMS):
        print("| %s | %s |" % (claim, " | ".join(c[i] for _, c in cols)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
