#!/usr/bin/env bash
# Re-make the committed pictures the README and docs/ show, from the
# current code: the arenas (docs/SCENARIOS.md), the maze run that reaches
# the goal, still and in motion (README, docs/RESULTS.md), and every
# published sweep's curves.png plus the study's overlays, drawn again from
# docs/results/ (no sweep is run). The maze run is made again by its seed
# (docs/results/ keeps no archives) with the README's command, under
# results/maze-run6, and checked against the published calls.csv before
# it is drawn.
#
# SWARM_PPL names the binary (default: target/release/swarm-ppl, built if
# missing). Not re-made: docs/teach.png (a browser screenshot) and
# docs/maze-ppl-run.png (its run's archive was never kept).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
swarm_ppl=${SWARM_PPL:-$root/target/release/swarm-ppl}
if [[ -z ${SWARM_PPL:-} && ! -x $swarm_ppl ]]; then
  cargo build --release -p orchestrator -p robot-agent
fi
run() { echo "+ swarm-ppl $*" >&2; "$swarm_ppl" "$@" >/dev/null; }

# The arenas.
run render scenarios/maze.toml --oracle -o docs/maze.png
run render scenarios/maze.toml --wall-follower -o docs/maze-wall-follower.png
run render scenarios/medium-maze.toml --oracle -o docs/medium-maze.png
run render scenarios/medium-maze.toml --wall-follower -o docs/medium-maze-wall-follower.png
run render scenarios/two-robot.toml -o docs/two-robot.png

# Run 6 of the published maze sweep, made again by its seed. Its calls
# must be the published ones but for `fit_objective` (column 8), whose
# last digits the exact solver's later changes moved (2026-12: every
# return, α, σ and BvR count the same).
maze_run=results/maze-run6
published=docs/results/maze/ppl-bvr/run-006/calls.csv
same_run() {
  [[ -f $maze_run/ppl-bvr/run-000/calls.csv ]] &&
    cmp -s <(cut -d, -f1-7,9- "$maze_run/ppl-bvr/run-000/calls.csv") <(cut -d, -f1-7,9- "$published")
}
if ! same_run; then
  rm -rf "$maze_run"
  run run maze --seed 11211243319155475948 --queries 100 --transport local \
    --no-telemetry --out "$maze_run"
fi
if ! same_run; then
  echo "make-pictures: $maze_run differs from $published: the code no longer makes run 6" >&2
  exit 1
fi
run render --run "$maze_run/ppl-bvr/run-000" -o docs/maze-ppl-goal.png
run render --run "$maze_run/ppl-bvr/run-000" --final --gif -o docs/maze-run.gif

# The published sweeps' curves (their summary.csv is written again beside
# them, from the same files), then the study's overlays.
for dir in docs/results/*/; do
  dir=${dir%/}
  [[ -f $dir/curves.png ]] || continue
  run plot "$dir" -o "$dir/curves.png"
done
SWARM_PPL="$swarm_ppl" bash scripts/study-plots.sh >/dev/null
echo "make-pictures: done; see git status" >&2
