#!/usr/bin/env python3
"""One Markdown row per (cell, algorithm) of published sweeps, both readings.

Usage: scripts/study-table.py [--level L] [--at K,K,...] [--runs N] [--calls C] [--algorithms A,B] DIR [DIR ...]

Each DIR is a sweep directory (ALG/run-XXX/calls.csv + summary.json, as
`scripts/export-results.sh` publishes them). Per algorithm it prints:

- runs × calls as run, and the total wall time and robot-steps/s of its runs;
- the *per-run* reading: runs whose best true return reached LEVEL (maze:
  0, the green zone) and their mean calls to get there;
- the *mean-curve* reading (paper Fig. 3 plots the mean best-so-far curve
  of 41 runs): the first call at which the mean over runs of the best true
  return so far reaches LEVEL ("—" if never within the budget);
- the mean ± sd best true return after each K of --at.

--runs N keeps each algorithm's first N runs (run-000 …) and --calls C its
first C calls: a smaller cell (the first N seeds of a sweep, C calls) is
then compared with the same seeds and budget of a larger one (the wall
time and robot-steps/s stay those of the whole runs). --algorithms keeps
only the algorithms named (a table about one question need not list every
algorithm of a full-budget directory).

Only runs with every call up to the budget count in the mean curve at a
call (a run stopped early keeps its last best-so-far, as `plot` does).
"""

import argparse
import glob
import math
import os

from published import at, first_reaching, mean_curve, runs as runs_of


def mean_sd(xs):
    if not xs:
        return None
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def row(cell, alg, runs, level, ks):
    budget = max(len(b) for _, b in runs)
    wall = sum(s["wall_seconds"] for s, _ in runs)
    steps = sum(s["robot_steps"] for s, _ in runs)
    reached = [first_reaching(b, level) for _, b in runs if b[-1] >= level]
    per_run = f"{len(reached)}/{len(runs)}"
    if reached:
        m, sd = mean_sd(reached)
        per_run += f", call {m:.0f} ± {sd:.0f}"
    curve = first_reaching(mean_curve([b for _, b in runs]), level) or "—"
    cols = []
    for k in ks:
        if k > budget:
            cols.append("")
            continue
        m, sd = mean_sd([at(b, k) for _, b in runs])
        cols.append(f"{m:.1f} ± {sd:.1f}")
    return (
        f"| {cell} | {alg} | {len(runs)} × {budget} | {per_run} | {curve} | "
        + " | ".join(cols)
        + f" | {wall / 60:.0f} min, {steps / wall / 1e3:.0f} k/s |"
    )


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--level", type=float, default=0.0)
    p.add_argument("--at", default="10,50,100", help="comma-separated calls")
    p.add_argument("--runs", type=int, dest="max_runs")
    p.add_argument("--calls", type=int, dest="max_calls")
    p.add_argument("--algorithms", help="comma-separated; default: every algorithm")
    p.add_argument("dirs", nargs="+")
    a = p.parse_args()
    ks = [int(k) for k in a.at.split(",")]
    keep = set(a.algorithms.split(",")) if a.algorithms else None
    print(
        "| cell | algorithm | runs × calls | reached (per run: runs, mean call) | mean curve reaches it at call | "
        + " | ".join(f"best after {k}" for k in ks)
        + " | wall, robot-steps/s |"
    )
    print("|---" * (6 + len(ks)) + "|")
    for d in a.dirs:
        for alg_dir in sorted(glob.glob(os.path.join(d, "*/"))):
            runs = runs_of(alg_dir, a.max_runs, a.max_calls)
            if runs:
                cell = os.path.basename(os.path.normpath(d))
                alg = os.path.basename(os.path.normpath(alg_dir))
                if keep is None or alg in keep:
                    print(row(cell, alg, runs, a.level, ks))


if __name__ == "__main__":
    main()
