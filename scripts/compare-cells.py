#!/usr/bin/env python3
"""Is one published algorithm cell better than another? Two tests, no tuning.

Usage: scripts/compare-cells.py [--level L] [--runs N] --at K A_DIR B_DIR
       scripts/compare-cells.py [--runs N] --speedup K A_DIR B_DIR

A_DIR and B_DIR are algorithm directories of published sweeps
(ALG/run-XXX/calls.csv, as `scripts/export-results.sh` publishes them).
With --runs N only their first N runs (run-000 …) count, so a 21-run cell
is compared with the same seeds of a 41-run one. It prints:

- the best true return so far at call K: mean of each, and the two-sided
  Mann–Whitney U test (normal approximation with tie correction left out:
  the returns are continuous or, for tiles, coarse; read p as approximate)
  with the common-language effect size P(A > B) + ½ P(A = B);
- runs whose best reached LEVEL by call K (default 0: the maze's green
  zone), and the two-sided Fisher exact test on those counts.

With --speedup K it prints the paper's speed-up instead: the level of A's
mean best-so-far curve at call K, the first call at which B's mean curve
reaches that level (— if never within B's budget), and their ratio.

Standard library only (the same as scripts/study-table.py).
"""

import csv
import glob
import math
import os
import sys
from math import comb


def bests(alg_dir, k, max_runs):
    out = []
    for path in sorted(glob.glob(os.path.join(alg_dir, "run-[0-9][0-9][0-9]", "calls.csv"))):
        if max_runs is not None and int(os.path.basename(os.path.dirname(path))[4:]) >= max_runs:
            continue
        with open(path) as f:
            best = [float(r["best_so_far"]) for r in csv.DictReader(f)]
        out.append(best[min(k, len(best)) - 1])
    if not out:
        sys.exit(f"{alg_dir}: no run-XXX/calls.csv (an algorithm directory of a published sweep?)")
    return out


def mean_curve(alg_dir, max_runs):
    runs = []
    for path in sorted(glob.glob(os.path.join(alg_dir, "run-[0-9][0-9][0-9]", "calls.csv"))):
        if max_runs is not None and int(os.path.basename(os.path.dirname(path))[4:]) >= max_runs:
            continue
        with open(path) as f:
            runs.append([float(r["best_so_far"]) for r in csv.DictReader(f)])
    if not runs:
        sys.exit(f"{alg_dir}: no run-XXX/calls.csv (an algorithm directory of a published sweep?)")
    budget = max(len(b) for b in runs)
    return [sum(b[min(k, len(b)) - 1] for b in runs) / len(runs) for k in range(1, budget + 1)], len(runs)


def speedup(k, a_dir, b_dir, max_runs):
    a, na = mean_curve(a_dir, max_runs)
    b, nb = mean_curve(b_dir, max_runs)
    level = a[k - 1]
    first = next((i + 1 for i, v in enumerate(b) if v >= level), None)
    ratio = f"{first / k:.1f}" if first else f"> {len(b) / k:.1f}"
    print(
        f"A {a_dir} ({na} runs): mean curve {level:.2f} at call {k}; "
        f"B {b_dir} ({nb} runs) reaches it at call {first or '—'} of {len(b)}; speed-up {ratio}"
    )


def mann_whitney(x, y):
    pooled = sorted([(v, 0) for v in x] + [(v, 1) for v in y])
    ranks = [0.0] * len(pooled)
    i = 0
    while i < len(pooled):
        j = i
        while j + 1 < len(pooled) and pooled[j + 1][0] == pooled[i][0]:
            j += 1
        for t in range(i, j + 1):
            ranks[t] = (i + j) / 2 + 1
        i = j + 1
    n1, n2 = len(x), len(y)
    u = sum(r for r, (_, side) in zip(ranks, pooled) if side == 0) - n1 * (n1 + 1) / 2
    z = (u - n1 * n2 / 2) / math.sqrt(n1 * n2 * (n1 + n2 + 1) / 12)
    return u / (n1 * n2), math.erfc(abs(z) / math.sqrt(2))


def fisher(a, n1, b, n2):
    k, n = a + b, n1 + n2

    def p(x):
        return comb(n1, x) * comb(n2, k - x) / comb(n, k)

    p0 = p(a)
    return sum(p(x) for x in range(max(0, k - n2), min(k, n1) + 1) if p(x) <= p0 * (1 + 1e-9))


def main(argv):
    level, k, max_runs, dirs, speed_at = 0.0, None, None, [], None
    it = iter(argv)
    for a in it:
        if a == "--level":
            level = float(next(it))
        elif a == "--at":
            k = int(next(it))
        elif a == "--speedup":
            speed_at = int(next(it))
        elif a == "--runs":
            max_runs = int(next(it))
        else:
            dirs.append(a)
    if len(dirs) == 2 and speed_at is not None:
        return speedup(speed_at, dirs[0], dirs[1], max_runs)
    if k is None or len(dirs) != 2:
        sys.exit(__doc__)
    x, y = (bests(d, k, max_runs) for d in dirs)
    effect, p_u = mann_whitney(x, y)
    ra, rb = sum(v >= level for v in x), sum(v >= level for v in y)
    print(f"A {dirs[0]}: {len(x)} runs, mean best at call {k} {sum(x) / len(x):.1f}, {ra} at level {level:g}")
    print(f"B {dirs[1]}: {len(y)} runs, mean best at call {k} {sum(y) / len(y):.1f}, {rb} at level {level:g}")
    print(f"Mann-Whitney: P(A > B) = {effect:.2f}, p = {p_u:.3f}; Fisher on runs at the level: p = {fisher(ra, len(x), rb, len(y)):.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
