#!/usr/bin/env python3
"""Questions asked and wall time per expert call of published cells
(issue 28), from every `DIR/ALG/run-XXX/summary.json`
(`questions_per_call`, `wall_seconds`, `expert_calls`).

    python3 scripts/questions-per-call.py docs/results/select/maze-*

Prints a Markdown table, one row per (cell, algorithm): runs, the mean
questions per call (over every call of every run), the mean questions
asked by call 20 and by the last call, and the mean wall time per call.
A run made before `questions_per_call` was recorded is refused, named.
"""
import glob
import os
import statistics
import sys
from pathlib import Path

from published import runs as published_runs


def main(dirs):
    if not dirs:
        sys.exit(__doc__)
    print("| cell | algorithm | runs | questions per call | asked by call 20 | asked in all | wall per call (s) |")
    print("|---|---|---|---|---|---|---|")
    for cell in map(Path, dirs):
        # As the other tables: a cell's algorithm directories, so that a
        # glob that also names the pictures beside the cells reads the cells.
        for alg in sorted(Path(a) for a in glob.glob(os.path.join(cell, "*/"))):
            runs = [s for s, _ in published_runs(str(alg))]
            for s in runs:
                if s.get("questions_per_call") is None:
                    sys.exit(f"{alg}: run seed {s['seed']}: no questions_per_call (made before it was recorded)")
            if not runs:
                continue
            per_call = [q for s in runs for q in s["questions_per_call"]]
            by20 = statistics.mean(sum(s["questions_per_call"][:20]) for s in runs)
            total = statistics.mean(sum(s["questions_per_call"]) for s in runs)
            wall = statistics.mean(s["wall_seconds"] / s["expert_calls"] for s in runs)
            print(
                f"| {cell.name} | {alg.name} | {len(runs)} | {statistics.mean(per_call):.2f} "
                f"| {by20:.1f} | {total:.1f} | {wall:.3f} |"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
