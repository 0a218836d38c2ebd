#!/usr/bin/env bash
# One shard of a swarm-ppl sweep per Slurm array task (docs/CLUSTER.md).
#
#   sbatch --array=0-9 scripts/slurm-sweep.sh              # 10 shards
#   sbatch --array=0-9 scripts/slurm-sweep.sh --robots 4   # extra sweep flags
#   sbatch --export=ALL,SWEEP_SHARD=3,SWEEP_SHARDS=10 scripts/slurm-sweep.sh
#                                                          # shard 3 of 10 again
#
# Every task runs `swarm-ppl sweep … --shard I/N` with I its index in the
# array and N the array's size, all into one --out on a shared file system
# (each run is written into run-XXX.partial/ and renamed when whole; the
# per-algorithm sweep.json is created once and compared), or each into its
# own --out (SWEEP_OUT with {shard}), e.g. on node-local scratch, copied
# back when done (SWEEP_COPY_BACK). A task run again (requeued, or
# re-submitted with SWEEP_SHARD) runs the same command, which skips its
# finished runs and redoes the unfinished ones.
#
# Settings, from the environment: `export` them before sbatch (its default
# --export=ALL passes them on), or `sbatch --export=ALL,NAME=VALUE,…` for
# values without commas (sbatch splits --export at every comma, quotes or
# not):
#   SWARM_PPL        the swarm-ppl binary, a path every node can run
#                    (default: swarm-ppl on the node's PATH)
#   SWEEP_SCENARIO   scenario file                (default: scenarios/maze.toml,
#                    relative to the directory sbatch was run in)
#   SWEEP_OUT        output directory             (default: results/maze); a
#                    {shard} in it is replaced by the shard index: one
#                    directory per shard
#   SWEEP_COPY_BACK  when set: after the sweep succeeds, SWEEP_OUT (which
#                    must then hold {shard}) is copied into this directory,
#                    under its own name, and removed
#   SWEEP_ALGORITHMS algorithms, separated by ':' (or '+', ',', spaces;
#                    only ':' and '+' survive sbatch --export)
#                                                 (default: all five)
#   SWEEP_RUNS       runs per algorithm           (default: 41)
#   SWEEP_QUERIES    expert calls per run         (default: 40)
#   SWEEP_SEED       the sweep's seed             (default: 1)
#   SWEEP_TRANSPORT  local | threads | processes  (default: local, one
#                    thread per run; the numbers are the same in all three)
#   SWEEP_CORES_PER_RUN  cores one run keeps busy (default: 1; with
#                    processes give robots + 1: the agents and the
#                    orchestrator poll in lockstep)
#   SWEEP_JOBS       runs at once in this task    (default: SLURM_CPUS_PER_TASK
#                    / SWEEP_CORES_PER_RUN, at least 1)
#   SWEEP_SHARD, SWEEP_SHARDS  run shard SWEEP_SHARD of SWEEP_SHARDS, in a
#                    job without --array; with SWEEP_SHARDS alone, an array
#                    task runs shard SLURM_ARRAY_TASK_ID of SWEEP_SHARDS
#                    (--array=1,4: shards 1 and 4 again)
#   SWARM_PPL_IPC_DIR  where agent processes meet (iceoryx2), a short
#                    node-local path; default: a directory of this task's
#                    own, /tmp/spp.XXXXXX, removed when the task ends
#
# One core, no memory or time request: the job fits any node and
# partition. Ask for more on the command line (sbatch --cpus-per-task=8
# --mem-per-cpu=1G --time=04:00:00 …), which overrides these lines.
#SBATCH --job-name=swarm-ppl-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-sweep-%A_%a.log
set -euo pipefail

die() {
  echo "slurm-sweep: $*" >&2
  exit 2
}
number() { [[ $2 =~ ^[0-9]+$ ]] || die "$1=$2 is not a number"; }
host=${SLURMD_NODENAME:-$(hostname)}

# Which shard: SWEEP_SHARD(S) when given, else the array task.
task=${SLURM_ARRAY_TASK_ID:-}
tasks=${SLURM_ARRAY_TASK_COUNT:-}
if [ -n "${SWEEP_SHARDS:-}" ]; then
  number SWEEP_SHARDS "$SWEEP_SHARDS"
  count=$SWEEP_SHARDS
  if [ -n "${SWEEP_SHARD:-}" ]; then
    number SWEEP_SHARD "$SWEEP_SHARD"
    if [ -n "$task" ] && ((${tasks:-1} > 1)); then
      die "SWEEP_SHARD=$SWEEP_SHARD names one shard, but this is one of the $tasks" \
        "tasks of an array, which would all run it at once; submit without --array," \
        "or give --array the shard indices (--array=$SWEEP_SHARD) without SWEEP_SHARD"
    fi
    index=$SWEEP_SHARD
  elif [ -n "$task" ]; then
    index=$task
  else
    die "SWEEP_SHARDS=$count needs SWEEP_SHARD=I (or --array=I): which shard to run"
  fi
elif [ -n "${SWEEP_SHARD:-}" ]; then
  die "SWEEP_SHARD=$SWEEP_SHARD needs SWEEP_SHARDS=N, the number of shards of the sweep"
elif [ -n "$task" ]; then
  : "${tasks:?SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not}"
  count=$tasks
  # Array indices need not start at 0 (--array=1-10); the shard index does.
  index=$((task - ${SLURM_ARRAY_TASK_MIN:-0}))
  if ((count == 1)); then
    die "an array of one task (--array=$task) would run the whole sweep as shard 0/1;" \
      "to run shard I of N again: SWEEP_SHARD=I SWEEP_SHARDS=N without --array" \
      "(docs/CLUSTER.md, running one shard again)"
  fi
else
  die "not an array task: submit with sbatch --array=0-N-1 (N shards), or set" \
    "SWEEP_SHARD=I and SWEEP_SHARDS=N to run one shard (docs/CLUSTER.md)"
fi
if ((index < 0 || index >= count)); then
  die "task ${task:-$index} is shard $index, not in 0..$((count - 1)): use a" \
    "contiguous --array without a step, or --array within 0..$((count - 1)) with SWEEP_SHARDS"
fi

swarm_ppl=${SWARM_PPL:-swarm-ppl}
if ! command -v -- "$swarm_ppl" >/dev/null; then
  if [ -n "${SWARM_PPL:-}" ]; then
    why="SWARM_PPL=$SWARM_PPL is not an executable file on $host (from $PWD)"
  else
    why="swarm-ppl is not on the PATH of $host"
  fi
  die "$why; set SWARM_PPL to the absolute path of a swarm-ppl that every node" \
    "can run, e.g. export SWARM_PPL=/shared/swarm-ppl/target/release/swarm-ppl" \
    "(cargo build --release in a checkout on the shared file system)"
fi
scenario=${SWEEP_SCENARIO:-scenarios/maze.toml}
[ -f "$scenario" ] || die "the scenario $scenario is not a file on $host (from $PWD);" \
  "submit from the checkout or set SWEEP_SCENARIO to an absolute path"
out=${SWEEP_OUT:-results/maze}
out=${out//\{shard\}/$index}
copy_back=${SWEEP_COPY_BACK:-}
if [ -n "$copy_back" ] && [[ ${SWEEP_OUT:-} != *"{shard}"* ]]; then
  die "SWEEP_COPY_BACK needs a SWEEP_OUT of its own per shard, with {shard} in it" \
    "(SWEEP_OUT=${SWEEP_OUT:-results/maze})"
fi
algorithms=${SWEEP_ALGORITHMS:-ppl-bvr:ppl-param:expert-only:novelty:ppl-noinit}
[[ $algorithms != *[\"\']* ]] || die "SWEEP_ALGORITHMS=$algorithms holds quotes (sbatch" \
  "--export passes them through); separate the algorithms with ':' instead"
algorithms=$(echo "$algorithms" | tr ': +' ',,,' | tr -s ,)
algorithms=${algorithms#,}
algorithms=${algorithms%,}
runs=${SWEEP_RUNS:-41}
queries=${SWEEP_QUERIES:-40}
seed=${SWEEP_SEED:-1}
transport=${SWEEP_TRANSPORT:-local}
# Give --jobs explicitly: swarm-ppl's default counts the node's online
# cores, not the task's allocation (docs/CLUSTER.md, sizing).
cores=${SLURM_CPUS_PER_TASK:-1}
per_run=${SWEEP_CORES_PER_RUN:-1}
jobs=${SWEEP_JOBS:-$((cores / per_run > 0 ? cores / per_run : 1))}

# Agent processes meet in iceoryx2 files under SWARM_PPL_IPC_DIR, else
# under $XDG_RUNTIME_DIR — which sbatch --export=ALL brings from the
# submitting session, where it names a directory of that session, not
# one this task may use on this node. So: a directory of this task's own
# on node-local storage, removed at the end. Short: iceoryx2 makes Unix
# sockets under it, whose paths have at most 107 bytes (docs/CLUSTER.md).
if [ -z "${SWARM_PPL_IPC_DIR:-}" ]; then
  ipc=$(mktemp -d /tmp/spp.XXXXXX)
  # shellcheck disable=SC2064 # the path is fixed now
  trap "rm -rf '$ipc'" EXIT
  export SWARM_PPL_IPC_DIR=$ipc
fi
if [ -n "$copy_back" ]; then
  keep=$copy_back/$(basename "$out")
  # Run again (another node, or a re-submitted shard): start from the
  # copy, so that finished runs are skipped.
  if [ -d "$keep" ] && [ ! -e "$out" ]; then
    mkdir -p "$(dirname "$out")"
    cp -a "$keep" "$out"
  fi
fi

# Slurm signals every process of the task (scancel, preemption, time
# limit): swarm-ppl stops at its next expert call. Wait for it; the IPC
# directory goes at exit.
trap 'signalled=1' TERM INT
signalled=0
echo "slurm-sweep: shard ${index}/${count} of ${algorithms} x ${runs} runs into ${out}," \
  "${jobs} at once on ${host} (job ${SLURM_JOB_ID:-none}, IPC in ${SWARM_PPL_IPC_DIR})" >&2
status=0
"$swarm_ppl" sweep "$scenario" \
  --algorithms "$algorithms" --runs "$runs" --queries "$queries" --seed "$seed" \
  --transport "$transport" --out "$out" --jobs "$jobs" --shard "${index}/${count}" "$@" ||
  status=$?
if ((status == 0 && signalled == 0)) && [ -n "$copy_back" ]; then
  # Copy aside, then rename into place: the copy is whole or absent.
  mkdir -p "$copy_back"
  aside=$copy_back/.$(basename "$out").copying
  rm -rf "$aside"
  cp -a "$out" "$aside"
  rm -rf "$keep"
  mv "$aside" "$keep"
  rm -rf "$out"
  echo "slurm-sweep: copied ${out} to ${keep}" >&2
fi
exit "$status"
