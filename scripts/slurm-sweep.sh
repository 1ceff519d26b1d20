#!/usr/bin/env bash
# The sweep grid on a Slurm cluster: one array task per seed, the same grl-train command line
# as scripts/sweep. libsumo runs one simulation per process and grl-train uses one core, so
# each task asks for one CPU.
#
# Submit (from the repository, grl-train on PATH or GRL_TRAIN set):
#   sbatch --array=1-3 scripts/slurm-sweep.sh                # the default grid per seed
#   for a in $(python3 scripts/grid.py); do                  # or one job per grid entry
#     sbatch --array=1-3 --export=ALL,ALGOS=$a scripts/slurm-sweep.sh
#   done
# Environment: SWEEP (output directory, default sweep), ALGOS (space-separated grid entries,
# default `python3 scripts/grid.py`: the four agents and the four baselines; ablations such
# as d3qn_self_loops on request), GRL_TRAIN (the executable, default grl-train), EXTRA (more
# grl-train options), GRID (scripts/grid.py, default under $SLURM_SUBMIT_DIR: sbatch runs a
# copy of this script, so its own path does not lead back to the repository).
# A task that finds `done` in a run directory skips it and resumes one with a checkpoint, so
# resubmitting the same array completes an interrupted sweep. Then: scripts/report "$SWEEP".
#
#SBATCH --job-name=grl-sweep
#SBATCH --array=1-3
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=slurm-grl-%A_%a.out
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run this through sbatch --array (the task id is the seed)}"
SWEEP=${SWEEP:-sweep}
GRID=${GRID:-${SLURM_SUBMIT_DIR:-$PWD}/scripts/grid.py}
if [ ! -f "$GRID" ]; then
  echo "slurm-sweep: $GRID not found; submit from the repository or set GRID" >&2
  exit 2
fi
ALGOS=${ALGOS:-$(python3 "$GRID")}
# Every entry is checked before the first run starts (grid.py names a bad one, exit 2).
for algo in $ALGOS; do python3 "$GRID" --args "$algo" >/dev/null || exit 2; done
GRL_TRAIN=${GRL_TRAIN:-grl-train}
seed=$SLURM_ARRAY_TASK_ID

status=0
for algo in $ALGOS; do
  out="$SWEEP/$algo/seed$seed"
  if [ -e "$out/done" ]; then
    echo "slurm-sweep: $algo seed $seed already complete"
    continue
  fi
  mkdir -p "$out"
  if [ -e "$out/checkpoint.grl" ]; then
    cmd=("$GRL_TRAIN" --quiet --out "$out" --resume "$out/checkpoint.grl")
  else
    read -r -a entry_args <<<"$(python3 "$GRID" --args "$algo")"  # e.g. --algo d3qn
    cmd=("$GRL_TRAIN" --quiet --out "$out" "${entry_args[@]}" --seed "$seed" --force)
  fi
  # shellcheck disable=SC2206  # EXTRA is a list of options on purpose
  cmd+=(${EXTRA:-})
  echo "slurm-sweep: ${cmd[*]}"
  if ! "${cmd[@]}" >>"$out/log.txt" 2>&1; then
    echo "slurm-sweep: $algo seed $seed FAILED, see $out/log.txt" >&2
    status=1
  fi
done
exit $status
