#!/usr/bin/env bash
# One shard of a swarm-ppl sweep per Slurm array task (docs/CLUSTER.md).
#
#   sbatch --array=0-9 scripts/slurm-sweep.sh          # 10 shards
#   sbatch --array=0-9 scripts/slurm-sweep.sh --robots 4   # extra sweep flags
#
# Every task runs `swarm-ppl sweep … --shard I/N` with I its index in the
# array and N the array's size, all into one --out on a shared file system
# (each run is written into run-XXX.partial/ and renamed when whole; the
# per-algorithm sweep.json is created once and compared). A task that is
# preempted and requeued runs the same command again, which skips its
# finished runs and redoes the unfinished one. When every task is done the
# directory is the whole sweep: `swarm-ppl plot "$SWEEP_OUT" -o curves.svg`.
#
# Settings (environment, e.g. `sbatch --export=ALL,SWEEP_RUNS=41 …`):
#   SWARM_PPL        the swarm-ppl binary (default: swarm-ppl on PATH)
#   SWEEP_SCENARIO   scenario file                (default: scenarios/maze.toml)
#   SWEEP_OUT        output directory, shared     (default: results/maze)
#   SWEEP_ALGORITHMS comma-separated algorithms   (default: all five)
#   SWEEP_RUNS       runs per algorithm           (default: 41)
#   SWEEP_QUERIES    expert calls per run         (default: 40)
#   SWEEP_SEED       the sweep's seed             (default: 1)
#   SWEEP_TRANSPORT  local | threads | processes  (default: local, one
#                    thread per run; the numbers are the same in all three)
#   SWEEP_CORES_PER_RUN  cores one run keeps busy (default: 1 for local,
#                    robots + 1 for processes: the agents and the orchestrator
#                    poll in lockstep)
#   SWEEP_JOBS       runs at once in this task    (default: SLURM_CPUS_PER_TASK
#                    / SWEEP_CORES_PER_RUN, at least 1)
#
#SBATCH --job-name=swarm-ppl-sweep
#SBATCH --array=0-9
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=1G
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-sweep-%A_%a.log
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?not set: submit with sbatch --array=0-N-1 (or set it by hand)}"
: "${SLURM_ARRAY_TASK_COUNT:?not set: submit with sbatch --array=0-N-1 (or set it by hand)}"
# Array indices need not start at 0 (--array=1-10); the shard index does.
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
count=$SLURM_ARRAY_TASK_COUNT
if ((index < 0 || index >= count)); then
  echo "slurm-sweep: task ${SLURM_ARRAY_TASK_ID} is not in 0..$((count - 1)) after" \
    "subtracting SLURM_ARRAY_TASK_MIN; use a contiguous --array without a step" >&2
  exit 2
fi

swarm_ppl=${SWARM_PPL:-swarm-ppl}
scenario=${SWEEP_SCENARIO:-scenarios/maze.toml}
out=${SWEEP_OUT:-results/maze}
algorithms=${SWEEP_ALGORITHMS:-ppl-bvr,ppl-param,expert-only,novelty,ppl-noinit}
runs=${SWEEP_RUNS:-41}
queries=${SWEEP_QUERIES:-40}
seed=${SWEEP_SEED:-1}
transport=${SWEEP_TRANSPORT:-local}
# Give --jobs explicitly: swarm-ppl's default counts the node's online
# cores, not the task's allocation (docs/CLUSTER.md, sizing).
cores=${SLURM_CPUS_PER_TASK:-1}
per_run=${SWEEP_CORES_PER_RUN:-1}
jobs=${SWEEP_JOBS:-$((cores / per_run > 0 ? cores / per_run : 1))}

echo "slurm-sweep: shard ${index}/${count} of ${algorithms} x ${runs} runs into ${out}," \
  "${jobs} at once on ${HOSTNAME:-this host}" >&2
exec "$swarm_ppl" sweep "$scenario" \
  --algorithms "$algorithms" --runs "$runs" --queries "$queries" --seed "$seed" \
  --transport "$transport" --out "$out" --jobs "$jobs" --shard "${index}/${count}" "$@"
