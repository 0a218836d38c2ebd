#!/usr/bin/env python3
"""The success-rate reading of published sweeps, one Markdown row per (cell, algorithm).

Usage: scripts/success-table.py [--level L] [--at K,K,...] [--baseline ALG] [--runs N] DIR [DIR ...]

The paper reads the mean best-so-far curve; on the maze that mixes scales
(an arrival scores +500…+1100 steps to spare, the others −cm), so the mean
crosses 0 once about one run in eight arrives. This reading does not mix
them. Per algorithm and each K of --at:

- the success rate: runs whose best true return reached LEVEL (maze: 0,
  the green zone; two robots: e.g. 22.5 tiles) by call K, as "s/n (lo–hi %)"
  with a 95 % Wilson interval;
- the shortfall of the runs that have not: mean ± sd of LEVEL − best so
  far (maze: the distance to the goal in cm).

Then the speed-up by success rate: the success rate BASELINE (default
expert-only) has at the end of its budget, and the first call at which the
algorithm's success rate reaches it ("—" if never), with the ratio of the
two budgets. A run stopped early keeps its last best-so-far and counts in
every call after it (a run that stopped has not gone on to succeed).
"""

import argparse
import glob
import math
import os

from published import at, runs as runs_of


def wilson(successes, n, z=1.96):
    """The 95 % Wilson score interval of a binomial proportion, in %."""
    if n == 0:
        return (0.0, 0.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (100 * max(0.0, centre - half), 100 * min(1.0, centre + half))


def success_rate(bests, level, k):
    return sum(1 for b in bests if at(b, k) >= level)


def first_call_reaching_rate(bests, level, target):
    budget = max(len(b) for b in bests)
    for k in range(1, budget + 1):
        if success_rate(bests, level, k) >= target:
            return k
    return None


def cell_row(cell, alg, bests, level, ks, baseline):
    n = len(bests)
    budget = max(len(b) for b in bests)
    cols = []
    for k in ks:
        if k > budget:
            cols.append("")
            continue
        s = success_rate(bests, level, k)
        lo, hi = wilson(s, n)
        short = [level - at(b, k) for b in bests if at(b, k) < level]
        if short:
            m = sum(short) / len(short)
            sd = math.sqrt(sum((x - m) ** 2 for x in short) / (len(short) - 1)) if len(short) > 1 else 0.0
            gap = f"{m:.1f} ± {sd:.1f}"
        else:
            gap = "—"
        cols.append(f"{s}/{n} ({lo:.0f}–{hi:.0f} %); {gap}")
    speed = ""
    if baseline is not None:
        base_bests, base_budget = baseline
        target = success_rate(base_bests, level, base_budget)
        share = target / len(base_bests)
        needed = math.ceil(share * n - 1e-9)
        k = first_call_reaching_rate(bests, level, needed) if needed > 0 else None
        if needed == 0:
            speed = f"baseline {target}/{len(base_bests)} at {base_budget}: nothing to reach"
        elif k is None:
            speed = f"baseline {target}/{len(base_bests)} at {base_budget}: not reached in {budget}"
        else:
            speed = f"baseline {target}/{len(base_bests)} at {base_budget}: call {k} ({base_budget / k:.1f}×)"
    return f"| {cell} | {alg} | {n} × {budget} | " + " | ".join(cols) + f" | {speed} |"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--level", type=float, default=0.0)
    p.add_argument("--at", default="20,40,100", help="comma-separated calls")
    p.add_argument("--baseline", default="expert-only", help="the algorithm the speed-up is read against")
    p.add_argument("--runs", type=int, dest="max_runs")
    p.add_argument("dirs", nargs="+")
    a = p.parse_args()
    ks = [int(k) for k in a.at.split(",")]
    print(
        "| cell | algorithm | runs × calls | "
        + " | ".join(f"at goal by {k}; shortfall of the others" for k in ks)
        + f" | speed-up by success rate (vs {a.baseline}'s at its budget) |"
    )
    print("|---" * (4 + len(ks)) + "|")
    for d in a.dirs:
        cell = os.path.basename(os.path.normpath(d))
        algs = {}
        for alg_dir in sorted(glob.glob(os.path.join(d, "*/"))):
            found = runs_of(alg_dir, a.max_runs)
            if found:
                algs[os.path.basename(os.path.normpath(alg_dir))] = [b for _, b in found]
        base = algs.get(a.baseline)
        baseline = (base, max(len(b) for b in base)) if base else None
        for alg, bests in algs.items():
            print(cell_row(cell, alg, bests, a.level, ks, None if alg == a.baseline else baseline))


if __name__ == "__main__":
    main()
