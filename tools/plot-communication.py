#!/usr/bin/python3
"""Draws what the reply side of the protocol costs, against the baseline exchange.

Two figures from the summary CSVs of `swarmctl experiment` in the layout of
docs/data (foraging-summary.csv, maze-summary.csv):

  communication.png  per n (foraging) and for the maze, against R_n: the
                     paper's AC at F_t, AC_sent (the proof bytes really sent
                     by F_t) before and after, and AC_ul
  equitability.png   I_e with S = R_n (the paper's written definition) and
                     with S = the robots that performed at least one
                     operation, for foraging and the maze

--after is the current protocol's data (docs/data), --before the same grid
run with `--protocol baseline` (docs/data/baseline-protocol). A missing or
malformed file is reported in one line naming it, and nothing is drawn.

Needs Debian's matplotlib (python3-matplotlib), hence /usr/bin/python3.
"""

import argparse
import csv
import math
import os
import sys

PROG = "plot-communication"
NEEDED = ["kind", "n", "robots", "AC_mean_bytes", "AC_ul_bytes", "AC_sent_mean_bytes", "I_e_mean",
          "I_e_performers_mean"]


class InputError(Exception):
    pass


def read_summary(path):
    """{(kind, n): {robots: row}} with every NEEDED column as a float (NaN if empty)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    if not rows:
        raise InputError(f"{path}: no rows")
    missing = [c for c in NEEDED if c not in rows[0]]
    if missing:
        raise InputError(f"{path}: no column {missing[0]} (made by a swarmctl before AC_sent was counted?)")
    out = {}
    for line, row in enumerate(rows, start=2):
        values = {}
        for c in NEEDED[1:]:
            text = row[c]
            try:
                values[c] = float(text) if text != "" else math.nan
            except ValueError:
                raise InputError(f"{path}: line {line}: column {c}: '{text}' is not a number") from None
        out.setdefault((row["kind"], int(values["n"])), {})[int(values["robots"])] = values
    return out


def load(directory):
    data = {}
    for kind in ("foraging", "maze"):
        data.update(read_summary(os.path.join(directory, f"{kind}-summary.csv")))
    return data


def panels(after, ns):
    keys = [("foraging", n) for n in ns if ("foraging", n) in after]
    keys += [k for k in after if k[0] == "maze"]
    return keys


def plot_communication(after, before, keys, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 4.0), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        rs = sorted(r for r in after[key] if r >= 2)
        kb = lambda series, col: [series[r][col] / 1000 for r in rs]
        ax.plot(rs, kb(after[key], "AC_mean_bytes"), color="tab:blue", marker="o", markersize=3,
                label="AC at $F_t$ (the paper's count)")
        if key in before:
            ax.plot(rs, kb(before[key], "AC_sent_mean_bytes"), color="tab:orange", marker="v", markersize=3,
                    label="$AC_{sent}$ before: full paths")
        ax.plot(rs, kb(after[key], "AC_sent_mean_bytes"), color="tab:green", marker="^", markersize=3,
                label="$AC_{sent}$ after: evidence, overheard")
        ax.plot(rs, kb(after[key], "AC_ul_bytes"), color="black", linestyle="--", linewidth=1, label="$AC_{ul}$")
        ax.set_title(f"{key[0]}, n = {key[1]}")
        ax.set_xlabel("robots $R_n$")
        ax.set_ylabel("KB by $F_t$")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    axes.flat[0].legend(fontsize=7, loc="upper left")
    fig.suptitle("Proof bytes sent by $F_t$ against the paper's AC and $AC_{ul}$ (means of 100 runs, same seeds)")
    fig.tight_layout()
    path = os.path.join(out_dir, "communication.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_equitability(after, keys, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 3.6), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        rs = sorted(r for r in after[key] if r >= 2)
        ax.plot(rs, [after[key][r]["I_e_mean"] for r in rs], color="tab:red", marker="s", markersize=3,
                label="S = $R_n$ (as written)")
        ax.plot(rs, [after[key][r]["I_e_performers_mean"] for r in rs], color="tab:purple", marker="^",
                markersize=3, linestyle=":", label="S = robots that performed")
        ax.axhline(1, color="0.5", linestyle="--", linewidth=1)
        ax.set_ylim(0, 1.08)
        ax.set_title(f"{key[0]}, n = {key[1]}")
        ax.set_xlabel("robots $R_n$")
        ax.set_ylabel("$I_e$, mean")
        ax.grid(alpha=0.3)
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    axes.flat[0].legend(fontsize=7, loc="lower left")
    fig.suptitle("Equitability $I_e$ both ways: over every robot, and over the robots that performed an operation")
    fig.tight_layout()
    path = os.path.join(out_dir, "equitability.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("--after", required=True, help="data of the current protocol, docs/data layout")
    p.add_argument("--before", required=True, help="the same grid with --protocol baseline, docs/data layout")
    p.add_argument("--out", required=True, help="directory for the PNGs (created)")
    p.add_argument("--n", default="2,4,6,8", help="foraging lengths to draw (default 2,4,6,8)")
    a = p.parse_args(argv)
    try:
        ns = [int(x) for x in a.n.split(",")]
    except ValueError:
        print(f"{PROG}: --n wants a list like 2,4,6,8, got '{a.n}'", file=sys.stderr)
        return 2
    try:
        after, before = load(a.after), load(a.before)
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print(f"{PROG}: needs matplotlib (apt-get install python3-matplotlib; run with /usr/bin/python3)",
              file=sys.stderr)
        return 1
    os.makedirs(a.out, exist_ok=True)
    keys = panels(after, ns)
    if not keys:
        print(f"{PROG}: {a.after}: no foraging n in {a.n} and no maze", file=sys.stderr)
        return 1
    print(plot_communication(after, before, keys, a.out))
    print(plot_equitability(after, keys, a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
