#!/usr/bin/env bash
# Copy the small files of finished sweeps (results/NAME/) into docs/results/NAME/:
# per run calls.csv + summary.json (robot runs) or run-XXX.csv (2-D RiverSwim),
# per algorithm sweep.json / summary.json, and the sweep's summary.csv and plots.
# archive.jsonl (θ and μ of every call, ~0.5 MB a run) and run.json stay behind.
# `swarm-ppl plot docs/results/NAME -o x.svg` re-plots from the copy.
set -euo pipefail
cd "$(dirname "$0")/.."
for name in "$@"; do
  src=results/$name dst=docs/results/$name
  [ -d "$src" ] || { echo "export: $src does not exist" >&2; exit 1; }
  rm -rf "$dst"; mkdir -p "$dst"
  for alg in "$src"/*/; do
    a=$(basename "$alg"); mkdir -p "$dst/$a"
    for f in sweep.json summary.json; do if [ -f "$alg$f" ]; then cp "$alg$f" "$dst/$a/"; fi; done
    for run in "$alg"run-*; do
      r=$(basename "$run")
      case "$r" in
        *.partial) ;;
        *.csv) cp "$run" "$dst/$a/" ;;
        *) if [ -f "$run/summary.json" ]; then
             mkdir -p "$dst/$a/$r" && cp "$run/calls.csv" "$run/summary.json" "$dst/$a/$r/"
           fi ;;
      esac
    done
  done
  for f in summary.csv curves.png curves.svg; do if [ -f "$src/$f" ]; then cp "$src/$f" "$dst/"; fi; done
done
