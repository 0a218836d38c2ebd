#!/usr/bin/env python3
"""Run time per algorithm of published cells: runs, the sum of the runs'
wall time, each algorithm's median and slowest run, from every
`DIR/ALG/run-XXX/summary.json` (`wall_seconds`).

    python3 scripts/run-times.py docs/results/full-maze docs/results/full-two-robot

A run with `--transport local` is one thread, so its wall time bounds its
CPU time from above (equal on an idle core; more on a shared machine):
the sum is the CPU time the cell would take on one idle core, at most.
Prints a Markdown table, one row per (cell, algorithm), and the total.
"""
import json
import statistics
import sys
from pathlib import Path


def runs_of(algorithm_dir: Path):
    """The finished runs of one algorithm directory (unfinished `.partial`
    and `.broken-N` directories have no `summary.json` and are not runs)."""
    for run in sorted(algorithm_dir.glob("run-[0-9][0-9][0-9]")):
        summary = run / "summary.json"
        if not summary.is_file():
            sys.exit(f"{run}: no summary.json: an unfinished or damaged run")
        yield json.loads(summary.read_text())


def main(dirs):
    if not dirs:
        sys.exit(__doc__)
    print("| cell | algorithm | runs | Σ run wall (h) | median run (s) | slowest run (s) | fits at the pass limit |")
    print("|---|---|---|---|---|---|---|")
    total = 0.0
    count = 0
    for cell in map(Path, dirs):
        for algorithm_dir in sorted(p for p in cell.iterdir() if p.is_dir()):
            walls, limit = [], 0
            for s in runs_of(algorithm_dir):
                walls.append(s["wall_seconds"])
                limit += s.get("rank_fits_at_pass_limit") or 0
            if not walls:
                continue
            total += sum(walls)
            count += len(walls)
            print(
                f"| {cell.name} | {algorithm_dir.name} | {len(walls)} | {sum(walls) / 3600:.2f} "
                f"| {statistics.median(walls):.1f} | {max(walls):.1f} | {limit} |"
            )
    print(f"\n{count} runs, {total / 3600:.2f} h of run wall time in all.")


if __name__ == "__main__":
    main(sys.argv[1:])
