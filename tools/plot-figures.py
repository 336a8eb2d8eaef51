#!/usr/bin/python3
"""Draws the paper's result figures from the CSVs `swarmctl experiment` writes.

Four figures, each after the panels of the paper it reproduces:

  foraging-ft.png     F_t (mean, sd) per n and R_n                  (Fig. 3a)
  foraging-ps.png     P_s(t): every R_n, then per n at a few R_n     (Fig. 3b-e)
  foraging-ac-ie.png  AC at F_t with AC_ul, and I_e, against R_n    (Fig. 4a)
  maze.png            the maze's F_t, AC with AC_ul, and I_e        (Fig. 5d-e)

Input is either the directories `swarmctl experiment foraging|maze --out DIR`
wrote (summary.csv, ps.csv and runs.csv in each), or one directory in the
layout of docs/data (foraging-summary.csv, foraging-ps.csv, foraging-runs.csv,
maze-...). runs.csv is optional: without it the maze's I_e over the robots
that built a wall is left out. A missing or malformed file is reported in one
line naming the file, and nothing is drawn.

Needs Debian's matplotlib (python3-matplotlib), hence /usr/bin/python3.
"""

import argparse
import csv
import math
import os
import sys

PROG = "plot-figures"


class InputError(Exception):
    """A CSV that is missing or cannot be read as `swarmctl experiment` output."""


def fail(message, code=1):
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(code)


# ---------------------------------------------------------------- reading

SUMMARY_COLUMNS = ["kind", "n", "robots", "runs", "finished_fraction", "F_t_mean_s", "F_t_sd_s",
                   "AC_mean_bytes", "AC_sd_bytes", "AC_ul_bytes", "I_e_mean", "I_e_sd"]
PS_COLUMNS = ["kind", "n", "robots", "t_s", "P_s"]
RUNS_COLUMNS = ["kind", "n", "robots", "run", "finished", "F_t_s", "ops_per_robot"]


def number(path, line, column, text, empty_ok):
    if text == "":
        if empty_ok:
            return math.nan
        raise InputError(f"{path}: line {line}: column {column} is empty")
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{path}: line {line}: column {column}: '{text}' is not a number") from None
    if math.isinf(value):
        raise InputError(f"{path}: line {line}: column {column}: '{text}' is not finite")
    return value


def read_csv(path, kind, columns, numeric, empty_ok=()):
    """Rows of `path` as dicts; `numeric` columns as floats (NaN where empty and allowed)."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise InputError(f"{path}: empty file (expected a header line)") from None
            missing = [c for c in columns if c not in header]
            if missing:
                raise InputError(f"{path}: not a swarmctl experiment CSV: missing column(s) {', '.join(missing)}")
            index = {c: header.index(c) for c in columns}
            rows = []
            for line, fields in enumerate(reader, start=2):
                if not fields:
                    continue
                if len(fields) != len(header):
                    raise InputError(f"{path}: line {line}: {len(fields)} fields, the header has {len(header)}")
                row = {}
                for c in columns:
                    text = fields[index[c]].strip()
                    row[c] = number(path, line, c, text, c in empty_ok) if c in numeric else text
                if row["kind"] != kind:
                    raise InputError(f"{path}: line {line}: kind is '{row['kind']}', expected '{kind}'")
                rows.append(row)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: {e}") from None
    if not rows:
        raise InputError(f"{path}: no data rows")
    return rows


def read_summary(path, kind):
    numeric = set(SUMMARY_COLUMNS) - {"kind"}
    rows = read_csv(path, kind, SUMMARY_COLUMNS, numeric,
                    empty_ok={"F_t_mean_s", "F_t_sd_s", "AC_sd_bytes", "I_e_mean", "I_e_sd"})
    for r in rows:
        r["n"], r["robots"] = int(r["n"]), int(r["robots"])
    return rows


def read_ps(path, kind):
    curves = {}
    for r in read_csv(path, kind, PS_COLUMNS, {"n", "robots", "t_s", "P_s"}):
        if not 0 <= r["P_s"] <= 1:
            raise InputError(f"{path}: P_s {r['P_s']:g} (n {r['n']:g}, R_n {r['robots']:g}, t {r['t_s']:g} s) "
                             "is outside [0, 1]")
        curves.setdefault((int(r["n"]), int(r["robots"])), []).append((r["t_s"], r["P_s"]))
    return {key: sorted(points) for key, points in curves.items()}


def read_runs(path, kind):
    rows = read_csv(path, kind, RUNS_COLUMNS, {"n", "robots", "run", "finished", "F_t_s"}, empty_ok={"F_t_s"})
    for r in rows:
        try:
            r["ops"] = [int(k) for k in r["ops_per_robot"].split(";")] if r["ops_per_robot"] else []
        except ValueError:
            raise InputError(f"{path}: ops_per_robot '{r['ops_per_robot']}' is not a list like 1;0;2") from None
        r["n"], r["robots"] = int(r["n"]), int(r["robots"])
    return rows


def equitability(counts):
    """Shannon's equitability over `counts` (lib/metrics/equitability.h); NaN below two robots."""
    total = sum(counts)
    if len(counts) < 2 or total == 0:
        return math.nan
    h = -sum(k / total * math.log(k / total) for k in counts if k > 0)
    return h / math.log(len(counts))


class Experiment:
    """One half of the grid: its summary rows, P_s curves and (optionally) its runs."""

    def __init__(self, kind, summary, ps, runs):
        self.kind = kind
        self.summary = read_summary(summary, kind)
        self.ps = read_ps(ps, kind)
        self.runs = read_runs(runs, kind) if runs and os.path.exists(runs) else None
        self.by_config = {(r["n"], r["robots"]): r for r in self.summary}
        self.ns = sorted({r["n"] for r in self.summary})
        self.robots = sorted({r["robots"] for r in self.summary})

    def series(self, n, column):
        rows = sorted((r for r in self.summary if r["n"] == n), key=lambda r: r["robots"])
        return [r["robots"] for r in rows], [r[column] for r in rows]


def load(args):
    def paths(kind):
        if args.data:
            return [os.path.join(args.data, f"{kind}-{name}.csv") for name in ("summary", "ps", "runs")]
        d = getattr(args, kind)
        return [os.path.join(d, f"{name}.csv") for name in ("summary", "ps", "runs")] if d else None

    out = {}
    for kind in ("foraging", "maze"):
        p = paths(kind)
        if p is None:
            continue
        if args.data and not os.path.exists(p[0]) and not os.path.exists(p[1]):
            continue  # this half is not in the data directory
        out[kind] = Experiment(kind, *p)
    if not out:
        raise InputError(f"{args.data}: neither foraging-summary.csv nor maze-summary.csv")
    return out


# ---------------------------------------------------------------- drawing

def n_colours(ns):
    import matplotlib
    cmap = matplotlib.colormaps["tab10"]
    return {n: cmap(i % 10) for i, n in enumerate(ns)}


# Set from --prefix and --label: every figure's file name starts with PREFIX,
# and a figure says which world profile its runs used.
PREFIX = ""
LABEL = ""


def save(fig, out_dir, name, svg):
    written = []
    if LABEL:
        fig.text(0.005, 0.005, f"world profile: {LABEL}", ha="left", va="bottom", fontsize=8, color="0.3")
    for ext in ("png", "svg") if svg else ("png",):
        path = os.path.join(out_dir, f"{PREFIX}{name}.{ext}")
        fig.savefig(path, dpi=120)
        written.append(path)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return written


def unfinished_note(exp):
    short = [f"n={r['n']}, R_n={r['robots']} ({r['finished_fraction']:.0%})"
             for r in exp.summary if r["finished_fraction"] < 1]
    return ("not every run finished before TC (F_t over finished runs): " + "; ".join(short[:4]) +
            (" ..." if len(short) > 4 else "")) if short else ""


def finish_quartiles(exp, n):
    """(R_n, 25th, 75th percentile of F_t over finished runs) for mission length n, from runs.csv."""
    if not exp.runs:
        return []
    import numpy as np
    by_r = {}
    for run in exp.runs:
        if run["n"] == n and run["finished"] == 1 and not math.isnan(run["F_t_s"]):
            by_r.setdefault(run["robots"], []).append(run["F_t_s"])
    return [(r, *np.percentile(v, [25, 75])) for r, v in sorted(by_r.items())]


def plot_foraging_ft(exp, out_dir, svg):
    import matplotlib
    import matplotlib.pyplot as plt
    import numpy as np
    colours = n_colours(exp.ns)
    fig, (bars, lines) = plt.subplots(2, 1, figsize=(13, 8.5), gridspec_kw={"height_ratios": [3, 2]})
    width = 0.8 / len(exp.ns)
    x = np.arange(len(exp.robots))
    for i, n in enumerate(exp.ns):
        mean = [exp.by_config.get((n, r), {}).get("F_t_mean_s", math.nan) for r in exp.robots]
        sd = [exp.by_config.get((n, r), {}).get("F_t_sd_s", math.nan) for r in exp.robots]
        sd = [0 if math.isnan(s) else s for s in sd]
        bars.bar(x + (i - (len(exp.ns) - 1) / 2) * width, mean, width, yerr=sd, color=colours[n],
                 label=f"n = {n}", error_kw={"elinewidth": 0.7, "capsize": 1.5, "ecolor": "0.25"})
        rs, m = exp.series(n, "F_t_mean_s")
        lines.plot(rs, m, color=colours[n], marker="o", markersize=3, linewidth=1.2, label=f"n = {n}")
        quartiles = finish_quartiles(exp, n)
        if quartiles:
            lines.fill_between([q[0] for q in quartiles], [q[1] for q in quartiles], [q[2] for q in quartiles],
                               color=colours[n], alpha=0.12, linewidth=0)
    bars.set_xticks(x, [str(r) for r in exp.robots])
    bars.set_xlim(-0.6, len(exp.robots) - 0.4)
    bars.set_ylim(bottom=0)
    bars.set_xlabel("robots $R_n$")
    bars.set_ylabel("$F_t$ (s), mean and sd")
    bars.set_title("(a) Foraging: finishing time $F_t$ by mission length $n$ and swarm size $R_n$")
    bars.legend(ncol=len(exp.ns), loc="upper right", fontsize=9)
    bars.grid(axis="y", alpha=0.3)
    lines.set_xscale("log", base=2)
    lines.set_yscale("log")
    lines.set_xticks(exp.robots, [str(r) for r in exp.robots])
    lines.set_xlabel("robots $R_n$ (log scale)")
    lines.set_ylabel("$F_t$ (s), log scale")
    lines.yaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1, 2, 5)))
    lines.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    lines.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    lines.set_title("(a') the same means on log-log axes" +
                    (", with the interquartile range of the runs (shaded)" if exp.runs else ""))
    lines.grid(which="both", alpha=0.3)
    lines.legend(ncol=len(exp.ns), fontsize=8, loc="upper right")
    note = unfinished_note(exp)
    if note:
        fig.text(0.01, 0.005, note, fontsize=8)
    fig.tight_layout()
    return save(fig, out_dir, "foraging-ft", svg)


def ps_curve(exp, n, r):
    points = exp.ps.get((n, r))
    if not points:
        return None, None
    return [t for t, _ in points], [p for _, p in points]


def first_time_all_done(exp, keys):
    """The earliest t at which every curve in keys has reached its final value."""
    last = 0
    for key in keys:
        t, p = ps_curve(exp, *key)
        if t is None:
            continue
        final = p[-1]
        last = max(last, next(tt for tt, pp in zip(t, p) if pp >= final))
    return last


def plot_foraging_ps(exp, out_dir, svg, detail_robots):
    import matplotlib
    import matplotlib.pyplot as plt
    import numpy as np
    fig = plt.figure(figsize=(13, 9), layout="constrained")
    grid = fig.add_gridspec(2, 3)
    # viridis without its palest yellow, which vanishes on white
    cmap = matplotlib.colors.ListedColormap(matplotlib.colormaps["viridis"](np.linspace(0, 0.9, 256)))
    norm = matplotlib.colors.Normalize(vmin=min(exp.robots), vmax=max(exp.robots))
    lo, hi = min(exp.ns), max(exp.ns)
    t_end = first_time_all_done(exp, exp.ps.keys())
    # The paper's (b) puts n = lo, the mean over n and n = hi of every R_n in
    # one panel; here they are three panels, one curve per R_n in each.
    if len(exp.ns) > 1:
        views = [(f"n = {lo} (lower bound)", [lo], "-"),
                 ("mean over n = " + ", ".join(map(str, exp.ns)), exp.ns, "-."),
                 (f"n = {hi} (upper bound)", [hi], (0, (5, 2)))]
    else:
        views = [(f"n = {lo}", [lo], "-")]
    overview = []
    for k, (title, ns, style) in enumerate(views):
        ax = fig.add_subplot(grid[0, k])
        overview.append(ax)
        for r in exp.robots:
            curves = [ps_curve(exp, n, r) for n in ns]
            curves = [c for c in curves if c[0] is not None]
            if not curves or any(len(c[0]) != len(curves[0][0]) for c in curves):
                continue
            ax.plot(curves[0][0], np.mean([c[1] for c in curves], axis=0), color=cmap(norm(r)),
                    linestyle=style, linewidth=1.2, drawstyle="steps-post")
        ax.set_xscale("log")
        ax.set_xlim(10, max(20, t_end * 1.3))
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("time t (s, log scale)")
        if k == 0:
            ax.set_ylabel("$P_s(\\tau \\leq t)$")
        ax.set_title(f"(b) {title}", fontsize=10)
        ax.grid(which="both", alpha=0.3)
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=overview, pad=0.01,
                       fraction=0.025, aspect=30)
    bar.set_label("robots $R_n$")
    bar.ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))

    colours = n_colours(exp.ns)
    shown = [r for r in detail_robots if r in exp.robots][:3]
    if not shown:  # none of the asked-for sizes was run: the largest, a middle and the smallest
        rs = exp.robots
        shown = sorted({rs[-1], rs[len(rs) // 2], rs[0]}, reverse=True)
    for k, r in enumerate(shown):
        ax = fig.add_subplot(grid[1, k])
        for n in exp.ns:
            t, p = ps_curve(exp, n, r)
            if t is not None:
                ax.plot(t, p, color=colours[n], linewidth=1.4, label=f"n = {n}", drawstyle="steps-post")
        ax.set_xlim(0, max(20, first_time_all_done(exp, [(n, r) for n in exp.ns]) * 1.08))
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("time t (s)")
        if k == 0:
            ax.set_ylabel("$P_s(\\tau \\leq t)$")
        ax.set_title(f"({'cde'[k]}) $R_n$ = {r}, every n", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Foraging: probability of success $P_s(\\tau \\leq t)$ over the runs; "
                 "top: every swarm size $R_n$ (colour), bottom: every mission length n at a few $R_n$")
    return save(fig, out_dir, "foraging-ps", svg)


def plot_foraging_ac_ie(exp, out_dir, svg, ns):
    import matplotlib
    import matplotlib.pyplot as plt
    ns = [n for n in ns if n in exp.ns] or exp.ns
    cols = 2 if len(ns) <= 4 else 3
    rows = math.ceil(len(ns) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.2 * cols, 3.9 * rows), squeeze=False)
    for ax in axes.flat[len(ns):]:
        ax.set_visible(False)
    for ax, n in zip(axes.flat, ns):
        rs, ac = exp.series(n, "AC_mean_bytes")
        _, ac_sd = exp.series(n, "AC_sd_bytes")
        _, ul = exp.series(n, "AC_ul_bytes")
        ax.errorbar(rs, [v / 1000 for v in ac], yerr=[0 if math.isnan(v) else v / 1000 for v in ac_sd],
                    color="tab:blue", marker="o", markersize=3.5, capsize=2, linewidth=1.3, label="AC at $F_t$")
        ax.plot(rs, [v / 1000 for v in ul], color="tab:blue", linestyle="--", linewidth=1, alpha=0.7,
                label="$AC_{ul}$")
        ax.set_xlabel("robots $R_n$")
        ax.set_ylabel("AC (KB)", color="tab:blue")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.tick_params(axis="y", colors="tab:blue")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ie_ax = ax.twinx()
        _, ie = exp.series(n, "I_e_mean")
        _, ie_sd = exp.series(n, "I_e_sd")
        ie_ax.errorbar(rs, ie, yerr=[0 if math.isnan(v) else v for v in ie_sd], color="tab:red", marker="s",
                       markersize=3.5, capsize=2, linewidth=1.3, label="$I_e$ (S = $R_n$)")
        ie_ax.axhline(1, color="0.55", linestyle="--", linewidth=1, label="$I_e$ upper bound")
        ie_ax.set_ylim(0, 1.5)
        ie_ax.set_yticks([0, 0.25, 0.5, 0.75, 1])
        ie_ax.set_ylabel("$I_e$", color="tab:red")
        ie_ax.tick_params(axis="y", colors="tab:red")
        ax.set_title(f"n = {n}")
        handles = ax.get_legend_handles_labels()
        more = ie_ax.get_legend_handles_labels()
        ax.legend(handles[0] + more[0], handles[1] + more[1], fontsize=8, loc="upper left", ncol=2)
    fig.suptitle("Foraging: amount of communication AC (blue, mean and sd) and equitability $I_e$ "
                 "(red, mean and sd) against $R_n$")
    fig.tight_layout()
    return save(fig, out_dir, "foraging-ac-ie", svg)


def plot_maze(exp, out_dir, svg):
    import matplotlib.pyplot as plt
    n = exp.ns[0]
    rs, ft = exp.series(n, "F_t_mean_s")
    _, ft_sd = exp.series(n, "F_t_sd_s")
    _, ac = exp.series(n, "AC_mean_bytes")
    _, ac_sd = exp.series(n, "AC_sd_bytes")
    _, ul = exp.series(n, "AC_ul_bytes")
    _, ie = exp.series(n, "I_e_mean")
    _, ie_sd = exp.series(n, "I_e_sd")
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.6))
    a.bar(rs, ft, 0.7, yerr=[0 if math.isnan(v) else v for v in ft_sd], color="tab:blue",
          error_kw={"capsize": 2.5, "elinewidth": 0.8})
    a.set_xticks(rs)
    a.set_xlabel("robots $R_n$")
    a.set_ylabel("$F_t$ (s), mean and sd")
    a.set_title(f"(d) Maze (n = {n}): finishing time")
    a.grid(axis="y", alpha=0.3)

    b.errorbar(rs, [v / 1000 for v in ac], yerr=[0 if math.isnan(v) else v / 1000 for v in ac_sd],
               color="tab:blue", marker="o", markersize=4, capsize=2, linewidth=1.3, label="AC at $F_t$")
    b.plot(rs, [v / 1000 for v in ul], color="black", linestyle="--", marker="*", markersize=8,
           linewidth=1, label="$AC_{ul}$")
    b.set_xticks(rs)
    b.set_xlabel("robots $R_n$")
    b.set_ylabel("AC (KB)")
    b.set_title("(e) amount of communication")
    b.grid(alpha=0.3)
    b.legend(fontsize=9, loc="upper left")

    c.errorbar(rs, ie, yerr=[0 if math.isnan(v) else v for v in ie_sd], color="tab:red", marker="s",
               markersize=4, capsize=2, linewidth=1.3, label="S = $R_n$ (every robot)")
    if exp.runs:
        by_r = {}
        for run in exp.runs:
            if run["n"] == n:
                by_r.setdefault(run["robots"], []).append(equitability([k for k in run["ops"] if k > 0]))
        pts = sorted((r, [v for v in vs if not math.isnan(v)]) for r, vs in by_r.items())
        pts = [(r, sum(vs) / len(vs)) for r, vs in pts if vs]
        if pts:
            c.plot([r for r, _ in pts], [v for _, v in pts], color="tab:purple", marker="^", markersize=5,
                   linestyle=":", linewidth=1.3, label="S = robots that built a wall")
    c.axhline(1, color="0.45", linestyle="--", linewidth=1, zorder=1, label="upper bound")
    c.set_ylim(0.5, 1.08)
    c.set_xticks(rs)
    c.set_xlabel("robots $R_n$")
    c.set_ylabel("$I_e$")
    c.set_title("(e) equitability $I_e$, mean and sd")
    c.grid(alpha=0.3)
    c.legend(fontsize=9, loc="lower left")
    note = unfinished_note(exp)
    if note:
        fig.text(0.01, 0.005, note, fontsize=8)
    fig.tight_layout()
    return save(fig, out_dir, "maze", svg)


# ---------------------------------------------------------------- main

def plot_profiles(base, other, labels, out_dir, svg):
    """F_t against R_n under two world profiles, every n (foraging) and the maze, side by side."""
    import matplotlib.pyplot as plt
    kinds = [k for k in ("foraging", "maze") if k in base and k in other]
    fig, axes = plt.subplots(1, len(kinds), figsize=(6.5 * len(kinds), 4.8), squeeze=False)
    for ax, kind in zip(axes[0], kinds):
        colours = n_colours(sorted(set(base[kind].ns) | set(other[kind].ns)))
        for exp, style, label in ((base[kind], "-", labels[0]), (other[kind], "--", labels[1])):
            for n in exp.ns:
                x, y = exp.series(n, "F_t_mean_s")
                ax.plot(x, y, style, marker="o", ms=3, color=colours[n],
                        label=f"n = {n}, {label}" if kind == "foraging" else label)
        ax.set_yscale("log")
        ax.set_xlabel("$R_n$")
        ax.set_ylabel("$F_t$ (s), mean over finished runs")
        ax.set_title(f"{kind}: {labels[0]} (solid) against {labels[1]} (dashed)", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return save(fig, out_dir, "profiles-ft", svg)


def int_list(text):
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a list like 2,4,16") from None
    if not values:
        raise argparse.ArgumentTypeError("empty list")
    return values


def main(argv):
    parser = argparse.ArgumentParser(
        prog=PROG, description=__doc__.split("\n\n")[0],
        epilog="examples:\n"
               "  plot-figures.py --data docs/data --out docs/figures\n"
               "  plot-figures.py --foraging experiments/foraging --maze experiments/maze --out figs --svg",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", metavar="DIR", help="a directory laid out like docs/data: "
                        "{foraging,maze}-{summary,ps,runs}.csv")
    parser.add_argument("--foraging", metavar="DIR", help="the --out directory of `swarmctl experiment foraging`")
    parser.add_argument("--maze", metavar="DIR", help="the --out directory of `swarmctl experiment maze`")
    parser.add_argument("--out", metavar="DIR", required=True, help="where the figures go (created if need be)")
    parser.add_argument("--svg", action="store_true", help="write an SVG beside every PNG")
    parser.add_argument("--ps-robots", type=int_list, default=[16, 4, 2], metavar="LIST",
                        help="the R_n of the detailed P_s panels, up to three (default 16,4,2, as the paper)")
    parser.add_argument("--ac-n", type=int_list, default=[2, 4, 6, 8], metavar="LIST",
                        help="the n of the AC / I_e panels (default 2,4,6,8, as the paper)")
    parser.add_argument("--prefix", default="", metavar="TEXT",
                        help="start every figure's file name with this (e.g. authors-code-)")
    parser.add_argument("--label", default="", metavar="NAME",
                        help="the world profile the runs used, written on every figure")
    parser.add_argument("--versus", metavar="DIR",
                        help="a second directory laid out like docs/data (another world profile's runs): "
                             "adds profiles-ft.png, F_t under both, beside each other")
    parser.add_argument("--labels", default="paper-text,authors-code", metavar="A,B",
                        help="the two profiles' names for --versus (default paper-text,authors-code)")
    args = parser.parse_args(argv)
    global PREFIX, LABEL
    PREFIX, LABEL = args.prefix, args.label
    if args.versus and not args.data:
        parser.error("--versus needs --data (both in docs/data's layout)")
    labels = args.labels.split(",")
    if len(labels) != 2 or not all(labels):
        parser.error("--labels wants two names, like paper-text,authors-code")
    if args.data and (args.foraging or args.maze):
        parser.error("give either --data or --foraging/--maze, not both")
    if not (args.data or args.foraging or args.maze):
        parser.error("nothing to plot: give --data DIR, or --foraging DIR and/or --maze DIR")

    try:
        experiments = load(args)
        versus = load(argparse.Namespace(data=args.versus)) if args.versus else None
    except InputError as e:
        fail(str(e))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401  (fails here, not half-way through)
    except ImportError as e:
        fail(f"needs matplotlib ({e}); on Debian: apt-get install python3-matplotlib, and run "
             f"with /usr/bin/python3", code=3)
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        fail(f"{args.out}: {e.strerror}")

    written = []
    try:
        if "foraging" in experiments:
            f = experiments["foraging"]
            written += plot_foraging_ft(f, args.out, args.svg)
            written += plot_foraging_ps(f, args.out, args.svg, args.ps_robots)
            written += plot_foraging_ac_ie(f, args.out, args.svg, args.ac_n)
        if "maze" in experiments:
            written += plot_maze(experiments["maze"], args.out, args.svg)
        if versus:
            PREFIX, LABEL = "", ""
            written += plot_profiles(experiments, versus, labels, args.out, args.svg)
    except OSError as e:
        fail(f"{e.filename or args.out}: {e.strerror}")
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
