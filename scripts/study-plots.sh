#!/usr/bin/env bash
# Draw the sensitivity study's overlay plots (docs/RESULTS.md, issue 12) from the
# cells published in docs/results/: each picture overlays the algorithm
# directories named, each in its own dash, with its summary.csv beside it.
# SWARM_PPL names the binary (default: swarm-ppl on the PATH).
set -euo pipefail
cd "$(dirname "$0")/../docs/results"
swarm_ppl=${SWARM_PPL:-swarm-ppl}
both() { for cell in "$@"; do echo "$cell/expert-only" "$cell/ppl-bvr"; done; }
# shellcheck disable=SC2046 # word splitting of `both` is wanted
"$swarm_ppl" plot $(both full-maze study/maze-tie15 study/maze-tie0) -o study/maze-ties.png
"$swarm_ppl" plot full-maze/expert-only full-maze/ppl-bvr \
  study/maze-no-exploration/ppl-bvr-no-exploration study/maze-no-exploration/ppl-param-no-exploration \
  -o study/maze-no-exploration.png
# shellcheck disable=SC2046
"$swarm_ppl" plot $(both full-two-robot study/two-robot-fixed study/two-robot-per-run) -o study/two-robot-starts.png
# shellcheck disable=SC2046
"$swarm_ppl" plot $(both full-two-robot study/two-robot-mistake0.1 study/two-robot-mistake0.3) -o study/two-robot-noise.png
