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

import argparse
import math
from math import comb

from published import at, first_reaching, mean_curve, runs_or_exit


def bests(alg_dir, k, max_runs):
    return [at(b, k) for _, b in runs_or_exit(alg_dir, max_runs)]


def speedup(k, a_dir, b_dir, max_runs):
    a_runs, b_runs = runs_or_exit(a_dir, max_runs), runs_or_exit(b_dir, max_runs)
    a = mean_curve([b for _, b in a_runs])
    b = mean_curve([b for _, b in b_runs])
    level = a[k - 1]
    first = first_reaching(b, level)
    ratio = f"{first / k:.1f}" if first else f"> {len(b) / k:.1f}"
    print(
        f"A {a_dir} ({len(a_runs)} runs): mean curve {level:.2f} at call {k}; "
        f"B {b_dir} ({len(b_runs)} runs) reaches it at call {first or '—'} of {len(b)}; speed-up {ratio}"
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


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--level", type=float, default=0.0)
    p.add_argument("--runs", type=int, dest="max_runs")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--at", type=int, metavar="K")
    what.add_argument("--speedup", type=int, metavar="K")
    p.add_argument("a_dir")
    p.add_argument("b_dir")
    a = p.parse_args()
    if a.speedup is not None:
        return speedup(a.speedup, a.a_dir, a.b_dir, a.max_runs)
    x, y = bests(a.a_dir, a.at, a.max_runs), bests(a.b_dir, a.at, a.max_runs)
    effect, p_u = mann_whitney(x, y)
    ra, rb = sum(v >= a.level for v in x), sum(v >= a.level for v in y)
    k = a.at
    print(f"A {a.a_dir}: {len(x)} runs, mean best at call {k} {sum(x) / len(x):.1f}, {ra} at level {a.level:g}")
    print(f"B {a.b_dir}: {len(y)} runs, mean best at call {k} {sum(y) / len(y):.1f}, {rb} at level {a.level:g}")
    print(
        f"Mann-Whitney: P(A > B) = {effect:.2f}, p = {p_u:.3f}; "
        f"Fisher on runs at the level: p = {fisher(ra, len(x), rb, len(y)):.3f}"
    )


if __name__ == "__main__":
    main()
