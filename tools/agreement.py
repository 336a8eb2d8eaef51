#!/usr/bin/env python3
"""Does the DDS swarm agree with the in-process runner?

Runs one foraging configuration, seed by seed, through `swarmctl run`
(one swarmd per robot and the sim-bridge over DDS on loopback, lockstep)
and through `swarmctl experiment foraging` (the in-process runner, same
seeds), then compares the distributions of F_t and of AC at F_t: mean and
95% interval of the mean for each, Welch's t-test, the Mann-Whitney U test
(normal approximation) and the two-sample Kolmogorov-Smirnov test, plus the
per-seed differences and completion rates. The verdict for a metric is
"agree" when neither Welch's test nor the Mann-Whitney test rejects equality
at --alpha.

  /usr/bin/python3 tools/agreement.py [--seeds 30] [--robots 8] [--mission missions/foraging-4.json]
                             [--modes lockstep,sequential] [--json] [--out DIR]

Modes: `lockstep` is `swarmctl run --lockstep` (robots act in parallel within
a tick); `sequential` is `swarmctl run --sequential` (the bridge serves robots
one by one within a tick, as the runner steps them). DDS domains --domain-base
.. + --domains - 1 (211..230, outside the test suite's 1..199 and the
round-trip benchmark's 200..210) are used in turn, one run at a time.

Statistics come from Debian's python3-scipy, so run it with /usr/bin/python3
(tests/tools/agreement_stats_test.py checks them against values worked out by
hand).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

try:
    from scipy import stats
except ImportError:  # Debian's python3-scipy, for /usr/bin/python3 (tools/install-deps.sh)
    sys.exit("agreement.py: needs Debian's python3-scipy; run it with /usr/bin/python3")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# `swarmctl experiment foraging --n k` builds its mission from the first k of
# these (lib/world/world.cc), with the action "carry to target".
PAPER_COLOURS = ["green", "magenta", "blue", "yellow", "red", "cyan", "lime", "orange"]
FORAGING_ACTION = "carry to target"


# ---------------------------------------------------------------- statistics

def mean(xs):
    return sum(xs) / len(xs)


def sample_sd(xs):
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


def t_two_sided_p(t, df):
    """P(|T| >= |t|) for Student's t with df degrees of freedom (df > 0, real)."""
    if math.isinf(t):
        return 0.0
    return float(2.0 * stats.t.sf(abs(t), df))


def t_cdf(t, df):
    return float(stats.t.cdf(t, df))


def t_quantile(p, df):
    """The t with t_cdf(t, df) = p (p in (0, 1))."""
    if not 0 < p < 1:
        raise ValueError("quantile needs 0 < p < 1")
    return float(stats.t.ppf(p, df))


def summary(xs, confidence=0.95):
    """n, mean, sd and the t interval of the mean."""
    out = {"n": len(xs), "mean": None, "sd": None, "ci_low": None, "ci_high": None}
    if not xs:
        return out
    out["mean"] = mean(xs)
    if len(xs) >= 2:
        sd = sample_sd(xs)
        half = t_quantile(0.5 + confidence / 2.0, len(xs) - 1) * sd / math.sqrt(len(xs))
        out.update(sd=sd, ci_low=out["mean"] - half, ci_high=out["mean"] + half)
    return out


def welch_t_test(xs, ys):
    """Welch's unequal-variance t-test (scipy): t, Welch-Satterthwaite df, two-sided p."""
    if len(xs) < 2 or len(ys) < 2:
        return None
    vx, vy = sample_sd(xs) ** 2 / len(xs), sample_sd(ys) ** 2 / len(ys)
    diff = mean(xs) - mean(ys)
    if vx + vy == 0:
        # Two constant samples: equal or certainly different (scipy says nan).
        return {"t": 0.0 if diff == 0 else math.copysign(math.inf, diff), "df": None, "p": 1.0 if diff == 0 else 0.0}
    r = stats.ttest_ind(xs, ys, equal_var=False)
    df = (vx + vy) ** 2 / (vx ** 2 / (len(xs) - 1) + vy ** 2 / (len(ys) - 1))
    return {"t": float(r.statistic), "df": df, "p": float(r.pvalue)}


def mann_whitney_u(xs, ys):
    """Mann-Whitney U of xs against ys (scipy), two-sided p by the normal
    approximation with the tie correction and a continuity correction of 1/2."""
    if len(xs) == 0 or len(ys) == 0:
        return None
    if len(set(xs) | set(ys)) == 1:
        return {"U": len(xs) * len(ys) / 2.0, "p": 1.0}  # one shared value: nothing to tell apart
    r = stats.mannwhitneyu(xs, ys, alternative="two-sided", use_continuity=True, method="asymptotic")
    return {"U": float(r.statistic), "p": float(r.pvalue)}


def ks_two_sample(xs, ys):
    """The two-sample Kolmogorov-Smirnov D and its two-sided p (scipy: exact
    for samples of this size)."""
    if not xs or not ys:
        return None
    r = stats.ks_2samp(xs, ys)
    return {"D": float(r.statistic), "p": float(r.pvalue)}


def pearson(xs, ys):
    if len(xs) < 3:
        return None
    mx, my = mean(xs), mean(ys)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return None if sxx == 0 or syy == 0 else sxy / math.sqrt(sxx * syy)


def compare(dds, inproc, alpha):
    """Two samples of one metric: summaries, the three tests, the verdict."""
    sd, si = summary(dds), summary(inproc)
    welch, mwu, ks = welch_t_test(dds, inproc), mann_whitney_u(dds, inproc), ks_two_sample(dds, inproc)
    overlap = None
    if sd["ci_low"] is not None and si["ci_low"] is not None:
        overlap = sd["ci_low"] <= si["ci_high"] and si["ci_low"] <= sd["ci_high"]
    verdict = None
    if welch is not None and mwu is not None:
        verdict = "agree" if welch["p"] >= alpha and mwu["p"] >= alpha else "disagree"
    return {"dds": sd, "inprocess": si, "welch": welch, "mann_whitney": mwu, "ks": ks,
            "ci_overlap": overlap, "verdict": verdict}


def paired(dds_by_seed, inproc_by_seed):
    """Per-seed differences DDS - in-process over the seeds both finished."""
    seeds = sorted(set(dds_by_seed) & set(inproc_by_seed))
    diffs = [dds_by_seed[s] - inproc_by_seed[s] for s in seeds]
    if not diffs:
        return {"seeds": 0}
    return {"seeds": len(seeds), "identical": sum(1 for d in diffs if abs(d) < 1e-9),
            "mean_diff": summary(diffs), "median_abs_diff": sorted(abs(d) for d in diffs)[len(diffs) // 2],
            "correlation": pearson([dds_by_seed[s] for s in seeds], [inproc_by_seed[s] for s in seeds]),
            "per_seed": {str(s): d for s, d in zip(seeds, diffs)}}


# ---------------------------------------------------------------- the runs

def fail(message):
    print("agreement: " + message, file=sys.stderr)
    sys.exit(2)


def foraging_n(mission_path):
    """n of a foraging mission the in-process runner can build identically."""
    try:
        with open(mission_path) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (mission_path, e))
    forage = m.get("foraging")
    if not isinstance(forage, dict):
        fail("%s: not a foraging mission (the comparison uses swarmctl experiment foraging)" % mission_path)
    colours = forage.get("colours")
    same = (isinstance(colours, list) and 0 < len(colours) <= len(PAPER_COLOURS)
            and colours == PAPER_COLOURS[:len(colours)] and forage.get("action", FORAGING_ACTION) == FORAGING_ACTION
            and m.get("scheme", "rfc9162") == "rfc9162" and m.get("hash", "sha256") == "sha256")
    if not same:
        fail("%s: swarmctl experiment foraging --n k builds its mission from the paper's first k colours "
             "(%s), rfc9162, sha256, \"%s\"; this file differs" % (mission_path, ", ".join(PAPER_COLOURS),
                                                                 FORAGING_ACTION))
    return len(colours)


def ensure_binaries(bin_dir):
    """On a fresh checkout (no build/ yet) builds with tools/build.sh; a build
    tree that lacks a binary is left alone (it may be mid-build) and named."""
    needed = ["swarmctl", "swarmd", "sim-bridge"]
    missing = [b for b in needed if not os.access(os.path.join(bin_dir, b), os.X_OK)]
    if not missing:
        return
    fresh = not os.path.exists(os.path.join(ROOT, "build", "CMakeCache.txt"))
    if os.path.abspath(bin_dir) != os.path.join(ROOT, "build", "bin") or not fresh:
        fail("%s lacks %s; build them (cmake --build build --target swarmctl swarmd sim-bridge) or pass --bin"
             % (bin_dir, ", ".join(missing)))
    print("agreement: no build yet; building with tools/build.sh", file=sys.stderr)
    subprocess.run(["bash", os.path.join(ROOT, "tools", "build.sh")], check=True)


def run_inprocess(swarmctl, n, robots, seeds, first_seed, out):
    cmd = [swarmctl, "experiment", "foraging", "--n", str(n), "--robots", str(robots), "--runs", str(seeds),
           "--seed", str(first_seed), "--out", out, "--quiet"]
    print("agreement: in-process runner: " + " ".join(cmd[1:]), file=sys.stderr)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail("swarmctl experiment failed (exit %d): %s" % (r.returncode, r.stderr.strip()))
    runs = {}
    with open(os.path.join(out, "runs.csv")) as f:
        for row in csv.DictReader(f):
            finished = row["finished"] == "1"
            runs[int(row["seed"])] = {
                "finished": finished, "synced": row["synced"] == "1",
                "F_t_s": float(row["F_t_s"]) if finished else None,
                "AC_bytes": int(row["AC_bytes"]) if finished else None,
                "AC_end_bytes": int(row["AC_end_bytes"]),
                "operations_per_robot": [int(v) for v in row["ops_per_robot"].split(";") if v]}
    return runs


def run_dds(swarmctl, mission, robots, seeds, first_seed, mode, domains, timeout_s, out):
    runs = {}
    start = time.time()
    for k in range(seeds):
        seed = first_seed + k
        domain = domains[k % len(domains)]
        cmd = [swarmctl, "run", "--mission", mission, "--robots", str(robots), "--seed", str(seed),
               "--domain", str(domain), "--out", os.path.join(out, "seed-%d" % seed), "--json", "--quiet",
               "--timeout-s", str(timeout_s), "--sequential" if mode == "sequential" else "--lockstep"]
        t0 = time.time()
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s + 120)
        try:
            rec = json.loads(r.stdout)
        except ValueError:
            fail("swarmctl run seed %d printed no record (exit %d): %s" % (seed, r.returncode, r.stderr.strip()))
        finished = bool(rec["finished"])
        if finished and rec.get("AC_counted_at") != "F_t":
            fail("seed %d: swarmctl run could not count AC at F_t (it says %r); see %s"
                 % (seed, rec.get("AC_counted_at"), os.path.join(out, "seed-%d" % seed)))
        runs[seed] = {"finished": finished, "synced": bool(rec["every_robot_holds_all"]),
                      "F_t_s": rec["F_t_s"] if finished else None,
                      "AC_bytes": rec["AC_bytes"] if finished else None,
                      "AC_end_bytes": rec["AC_end_bytes"], "wall_s": time.time() - t0,
                      "operations_per_robot": [r["operations_performed"]
                                               for r in sorted(rec["per_robot"], key=lambda r: r["robot"])]}
        ft = "%.1f s" % rec["F_t_s"] if finished else "not finished"
        print("agreement: [%s] seed %d (%d/%d, domain %d): F_t %s, AC %s B, %.1f s wall, %.0f s so far"
              % (mode, seed, k + 1, seeds, domain, ft, rec["AC_bytes"], time.time() - t0, time.time() - start),
              file=sys.stderr, flush=True)
    return runs


def analyse(dds, inproc, alpha):
    out = {"completion": {}}
    for name, runs in (("dds", dds), ("inprocess", inproc)):
        out["completion"][name] = {"runs": len(runs), "finished": sum(r["finished"] for r in runs.values()),
                                   "synced": sum(r["synced"] for r in runs.values())}
    for metric in ("F_t_s", "AC_bytes"):
        d = {s: r[metric] for s, r in dds.items() if r["finished"]}
        i = {s: r[metric] for s, r in inproc.items() if r["finished"]}
        entry = compare(list(d.values()), list(i.values()), alpha)
        entry["paired"] = paired(d, i)
        out[metric] = entry
    # The same history, coarsely: every robot performed as many operations in both.
    seeds = sorted(set(dds) & set(inproc))
    out["same_operations_per_robot"] = sum(
        1 for s in seeds if dds[s]["operations_per_robot"] == inproc[s]["operations_per_robot"])
    out["seeds_compared"] = len(seeds)
    return out


# ---------------------------------------------------------------- report

def fmt(x, digits=1):
    return "-" if x is None else ("%.*f" % (digits, x))


def fmt_p(p):
    return "-" if p is None else ("%.3g" % p if p >= 1e-4 else "%.1e" % p)


def print_report(result):
    cfg = result["config"]
    print("Agreement of swarmctl run (DDS) with swarmctl experiment (in process)")
    print("mission %s (foraging, n = %d), %d robots, seeds %d..%d, alpha = %g"
          % (cfg["mission"], cfg["n"], cfg["robots"], cfg["first_seed"], cfg["first_seed"] + cfg["seeds"] - 1,
             cfg["alpha"]))
    for mode, res in result["modes"].items():
        c = res["completion"]
        print("\n== DDS %s (swarmctl run --%s) against the in-process runner" % (mode, mode))
        print("completion: DDS %d/%d finished, %d/%d all synced; in process %d/%d finished, %d/%d all synced"
              % (c["dds"]["finished"], c["dds"]["runs"], c["dds"]["synced"], c["dds"]["runs"],
                 c["inprocess"]["finished"], c["inprocess"]["runs"], c["inprocess"]["synced"],
                 c["inprocess"]["runs"]))
        print("%-9s %-10s %4s %9s %9s %21s" % ("metric", "runner", "n", "mean", "sd", "95% CI of the mean"))
        for metric, label, digits in (("F_t_s", "F_t (s)", 1), ("AC_bytes", "AC (B)", 0)):
            m = res[metric]
            for who, key in (("DDS", "dds"), ("in-proc", "inprocess")):
                s = m[key]
                print("%-9s %-10s %4d %9s %9s %10s .. %-9s" % (label if key == "dds" else "", who, s["n"],
                      fmt(s["mean"], digits), fmt(s["sd"], digits), fmt(s["ci_low"], digits),
                      fmt(s["ci_high"], digits)))
        print("%-9s %10s %10s %14s %12s %10s %s" % ("metric", "Welch p", "M-W U p", "KS D (p)", "CIs overlap",
                                                    "verdict", ""))
        for metric, label in (("F_t_s", "F_t"), ("AC_bytes", "AC")):
            m = res[metric]
            ks = m["ks"]
            print("%-9s %10s %10s %14s %12s %10s" % (
                label, fmt_p(m["welch"]["p"] if m["welch"] else None),
                fmt_p(m["mann_whitney"]["p"] if m["mann_whitney"] else None),
                "-" if ks is None else "%.2f (%s)" % (ks["D"], fmt_p(ks["p"])),
                {True: "yes", False: "no", None: "-"}[m["ci_overlap"]], m["verdict"] or "-"))
        for metric, label, unit, digits in (("F_t_s", "F_t", "s", 1), ("AC_bytes", "AC", "B", 0)):
            p = res[metric]["paired"]
            if p["seeds"] == 0:
                continue
            md = p["mean_diff"]
            print("per seed %s (DDS - in process, %d seeds): identical %d, mean diff %s %s [%s, %s], "
                  "median |diff| %s %s, correlation %s"
                  % (label, p["seeds"], p["identical"], fmt(md["mean"], digits), unit, fmt(md["ci_low"], digits),
                     fmt(md["ci_high"], digits), fmt(p["median_abs_diff"], digits), unit,
                     fmt(p["correlation"], 2)))
        print("per seed, robots that performed the same number of operations in both: %d of %d seeds"
              % (res["same_operations_per_robot"], res["seeds_compared"]))
    for mode, res in result["modes"].items():
        print("\nverdict (%s): F_t %s, AC %s (at alpha = %g: Welch and Mann-Whitney both p >= alpha)"
              % (mode, res["F_t_s"]["verdict"], res["AC_bytes"]["verdict"], cfg["alpha"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=30, help="runs per side (seeds first-seed ..), at least 2")
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--robots", type=int, default=8)
    ap.add_argument("--mission", default=os.path.join(ROOT, "missions", "foraging-4.json"))
    ap.add_argument("--modes", default="lockstep,sequential", help="DDS modes: lockstep, sequential or both")
    ap.add_argument("--alpha", type=float, default=0.05)
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"), help="where swarmctl, swarmd, sim-bridge are")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "agreement"), help="run records and agreement.json")
    ap.add_argument("--domain-base", type=int, default=211)
    ap.add_argument("--domains", type=int, default=20, help="DDS domains domain-base .. + domains - 1, in turn")
    ap.add_argument("--timeout-s", type=int, default=900, help="wall-time limit of one DDS run")
    ap.add_argument("--json", action="store_true", help="print the result as JSON instead of the table")
    a = ap.parse_args()
    modes = [m for m in a.modes.split(",") if m]
    if not modes or any(m not in ("lockstep", "sequential") for m in modes):
        fail("--modes takes lockstep, sequential or lockstep,sequential")
    if a.seeds < 2 or a.robots < 1 or a.first_seed < 0:
        fail("--seeds must be at least 2, --robots at least 1, --first-seed not negative")
    if not 0 < a.alpha < 1:
        fail("--alpha must be in (0, 1)")
    if a.domains < 1 or a.domain_base < 0 or a.domain_base + a.domains - 1 > 232:
        fail("DDS domains must lie in 0..232")
    mission = os.path.abspath(a.mission)
    n = foraging_n(mission)
    ensure_binaries(a.bin)
    swarmctl = os.path.join(a.bin, "swarmctl")
    os.makedirs(a.out, exist_ok=True)
    domains = list(range(a.domain_base, a.domain_base + a.domains))

    t0 = time.time()
    inproc = run_inprocess(swarmctl, n, a.robots, a.seeds, a.first_seed, os.path.join(a.out, "inprocess"))
    result = {"config": {"mission": os.path.relpath(mission, ROOT), "n": n, "robots": a.robots, "seeds": a.seeds,
                         "first_seed": a.first_seed, "alpha": a.alpha, "modes": modes},
              "modes": {}, "runs": {"inprocess": inproc}}
    for mode in modes:
        dds = run_dds(swarmctl, mission, a.robots, a.seeds, a.first_seed, mode, domains, a.timeout_s,
                      os.path.join(a.out, "dds-" + mode))
        result["runs"]["dds-" + mode] = dds
        result["modes"][mode] = analyse(dds, inproc, a.alpha)
    result["wall_s"] = time.time() - t0
    with open(os.path.join(a.out, "agreement.json"), "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    if a.json:
        print(json.dumps(result, indent=1, sort_keys=True))
    else:
        print_report(result)
        print("\nrecords in %s (agreement.json, inprocess/, dds-*/seed-*/); %.0f s wall"
              % (a.out, result["wall_s"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
