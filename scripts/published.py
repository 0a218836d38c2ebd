"""Reading published sweeps (docs/results/…/ALG/run-XXX/{calls.csv,summary.json},
as scripts/export-results.sh writes them): one home for study-table.py and
compare-cells.py. Standard library only."""

import csv
import glob
import json
import os
import sys


def runs(alg_dir, max_runs=None, max_calls=None):
    """[(summary, best_so_far per call)] of ALG_DIR's finished runs, in run
    order; only run-000 … run-(N−1) with max_runs, the first C calls with
    max_calls."""
    out = []
    for summary in sorted(glob.glob(os.path.join(alg_dir, "run-[0-9][0-9][0-9]", "summary.json"))):
        run = os.path.dirname(summary)
        if max_runs is not None and int(os.path.basename(run)[4:]) >= max_runs:
            continue
        with open(summary) as f:
            s = json.load(f)
        with open(os.path.join(run, "calls.csv")) as f:
            best = [float(r["best_so_far"]) for r in csv.DictReader(f)]
        out.append((s, best[:max_calls]))
    return out


def runs_or_exit(alg_dir, max_runs=None, max_calls=None):
    """runs(), or exit naming the directory when it holds none."""
    found = runs(alg_dir, max_runs, max_calls)
    if not found:
        sys.exit(f"{alg_dir}: no run-XXX/summary.json (an algorithm directory of a published sweep?)")
    return found


def at(best, k):
    """The best so far after call k (a run stopped early keeps its last)."""
    return best[min(k, len(best)) - 1]


def first_reaching(curve, level):
    """The first call (from 1) at which `curve` reaches `level`, or None."""
    return next((k for k, v in enumerate(curve, start=1) if v >= level), None)


def mean_curve(bests):
    """Mean over runs of the best so far, call by call, to the longest run."""
    budget = max(len(b) for b in bests)
    return [sum(at(b, k) for b in bests) / len(bests) for k in range(1, budget + 1)]
