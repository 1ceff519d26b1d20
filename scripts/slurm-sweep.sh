#!/usr/bin/env bash
# The sweep grid on a Slurm cluster: one array task per seed, each running the grid's entries
# one after another with the same grl-train command lines as scripts/sweep (both take them
# from scripts/grid.py). libsumo runs one simulation per process and grl-train uses one core,
# so each task asks for one CPU.
#
# Submit from the repository (the job's working directory is the submit directory; the
# settings below travel in the environment, which sbatch exports by default):
#   sbatch --array=1-3 scripts/slurm-sweep.sh                # the default grid per seed
#   for a in $(python3 scripts/grid.py); do                  # or one job per grid entry
#     ALGOS=$a sbatch --array=1-3 scripts/slurm-sweep.sh
#   done
#   SWEEP=runs/tuned EXTRA='--preset tuned --set "scenario.hv_inflow=0.2"' \
#     sbatch --array=1-5 scripts/slurm-sweep.sh
#   SCENARIO=merge SWEEP=runs/merge sbatch --array=1-3 scripts/slurm-sweep.sh   # the merge
# Outputs: SWEEP (default sweep/) and slurm-grl-<job>_<task>.out in the submit directory;
# .gitignore ignores both in the repository's root.
#
# Environment:
#   SWEEP      output directory, default sweep; run directories are SWEEP/<entry>/seed<N>/
#   SCENARIO   grl-train's --scenario of fresh runs, ramp or merge; default empty:
#              grl-train's, the ramp. It picks the default ALGOS and the entries allowed
#   ALGOS      grid entries, space-separated; default `python3 scripts/grid.py --scenario
#              SCENARIO`: the four agents and the scenario's baselines (ramp: always_right
#              random rule rule_reference; merge: rule passive random; ablations such as
#              d3qn_self_loops and the ramp's passive on request)
#   EXTRA      more grl-train options, one string in shell syntax: quotes group words
#              (split by Python's shlex, never evaluated)
#   GRL_TRAIN  the grl-train executable; default grl-train on PATH, else
#              build/default/apps/grl-train under the submit directory (scripts/sweep's
#              order). A wrapper must `exec` grl-train, so that signals reach it.
#   GRID       scripts/grid.py, default under $SLURM_SUBMIT_DIR (sbatch runs a copy of this
#              script, so its own path does not lead back to the repository); run_config.py
#              is taken from beside it
#   RERUN_STALE  1: start stale runs (see below) afresh instead of refusing; default empty
# sbatch --export=NONE hands the job none of these, and the defaults would start the whole
# grid at full length unasked: the task refuses (exit 2). Submit with sbatch's default
# --export=ALL, or name the settings: --export=ALL,SWEEP=... (sbatch splits --export at
# commas, so an EXTRA with a comma goes in the environment instead).
#
# Before the first run the task checks its setup and stops with one message and exit 2 when
# grl-train, grid.py or python3 is missing, the scenario or an entry is unknown (or not the
# scenario's) or EXTRA does not parse.
#
# Runs: a run directory holding `done` is skipped; one with checkpoint.grl is resumed from
# it, and then EXTRA loses --config, --preset, --algo, --seed, --set and --scenario with their
# values
# (grl-train refuses them with --resume: the run keeps its config.json); any other run starts
# afresh with all of EXTRA (so does a stale one, see below, with RERUN_STALE=1).
# Resubmitting the same array therefore completes an interrupted sweep; then:
# scripts/report "$SWEEP". A run directory is locked while a task runs it (flock on
# SWEEP/<entry>/seed<N>.lock, beside the run directory, which works on local disks and NFSv4;
# scripts/sweep takes the same lock, so the two never run one run twice at once); a second
# task on the same directory, e.g. from a second submission, leaves it to the first and says
# so.
# log.txt holds the latest attempt (its command line first); the attempt before it is kept as
# log.previous.txt.
#
# Stale runs: before the first run, the config.json of each finished or interrupted run of the
# task is compared with the configuration the task asks for now (grl-train's --print-config of
# the fresh run's command line; scripts/run_config.py, the rule scripts/sweep applies: the
# run's own scenario.work_dir and scenario.netconvert aside, and for a resume the episode
# counts EXTRA gives; the scenario counts, config.json's scenario_name). A run whose config.json differs, or that has none, stops the task:
# one line per such run names the first differing key and both values, exit 2, nothing run.
# So a resubmission with another EXTRA does not pass finished runs of the old one off as
# its own. RERUN_STALE=1 starts those runs afresh (--force) instead.
#
# Signals: grl-train finishes its episode, writes a checkpoint and exits on SIGTERM or SIGINT
# (exit 128 + signal); a second signal of the same kind ends it at once. scancel and the time
# limit send SIGTERM to every process of the job, this shell and grl-train alike, and SIGKILL
# after KillWait (30 s by default; an episode takes well under a second here). A shell that
# died of that SIGTERM would take grl-train down with it under proctrack/cgroup (Slurm kills
# what is left of a job whose batch shell ended), or leave it running under
# proctrack/linuxproc. So grl-train runs in the background, and this shell traps TERM, INT
# and USR1, sends grl-train once the one of INT and TERM it did not get itself (INT for TERM
# and USR1, TERM for INT), waits for grl-train to exit, starts no further run and exits
# 128 + the signal's number: the task ends CANCELLED (scancel) or FAILED, and a resubmission
# resumes from the checkpoint. --signal=B:USR1@120 asks Slurm for USR1 to this shell alone
# (B:, since USR1 would kill grl-train) about two minutes before the time limit (Slurm may
# send it up to a minute early), so grl-train checkpoints before the limit's SIGTERM. A run
# stopped by --stop-after in EXTRA leaves a checkpoint and counts as a success.
#
# Requests, sized from runs measured with /usr/bin/time -v on a 2-core AMD EPYC (Debian 12,
# other builds loading both cores): a paper-preset d3qn run took 26 s wall and 358 MiB maximum
# RSS, reference_code 45 s and 497 MiB, tuned 41 s and 361 MiB, the rule baseline 17 s and
# 76 MiB. A task runs its 8 default entries in sequence: about 3 min (paper) to 6 min
# (reference_code) on that machine; the 30 min limit leaves a factor of 5 for a slower node,
# 1G twice the largest RSS. More entries in ALGOS or longer runs in EXTRA: raise --time.
#
# Exit status: 0 every run complete (or stopped by --stop-after with a checkpoint); 1 a run
# failed or was left to another task; 2 a bad setup, an argument (it takes none but
# -h/--help) or stale runs, nothing run; 128 + N stopped by signal N.
#
#SBATCH --job-name=grl-sweep
#SBATCH --array=1-3
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=00:30:00
#SBATCH --signal=B:USR1@120
#SBATCH --output=slurm-grl-%A_%a.out
set -euo pipefail

me=slurm-sweep
fail() {
  echo "$me: $*" >&2
  exit 2
}

# The settings are environment variables; -h/--help prints this file's header.
if [ $# -gt 0 ]; then
  case $1 in
    -h | --help)
      sed -n '2,/^#SBATCH/{/^#SBATCH/d;s/^# \{0,1\}//;p;}' "$0" || true  # | head: SIGPIPE
      exit 0
      ;;
    *) fail "unexpected argument '$1': the settings are environment variables (see --help)" ;;
  esac
fi

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] ||
  fail "SLURM_ARRAY_TASK_ID is not set: submit with sbatch --array (the task id is the seed)"
if [ "${SLURM_EXPORT_ENV:-}" = NONE ]; then
  fail "submitted with --export=NONE: SWEEP, SCENARIO, ALGOS, EXTRA and GRL_TRAIN cannot reach the job," \
    "and the defaults would run the whole grid at full length; submit with sbatch's default" \
    "--export=ALL (e.g. SWEEP=dir sbatch ...) or name the settings: --export=ALL,SWEEP=dir"
fi
seed=$SLURM_ARRAY_TASK_ID
submit=${SLURM_SUBMIT_DIR:-$PWD}
SWEEP=${SWEEP:-sweep}
EXTRA=${EXTRA:-}
GRID=${GRID:-$submit/scripts/grid.py}
[ -f "$GRID" ] || fail "$GRID not found; submit from the repository or set GRID"
command -v python3 >/dev/null || fail "python3 not found on PATH (scripts/grid.py needs it)"
for tool in flock env; do command -v "$tool" >/dev/null || fail "$tool not found on PATH"; done

if [ -n "${GRL_TRAIN:-}" ]; then
  exe=$(command -v -- "$GRL_TRAIN") || fail "grl-train not found: GRL_TRAIN=$GRL_TRAIN is no executable"
elif ! exe=$(command -v grl-train); then
  exe=$submit/build/default/apps/grl-train
  if [ ! -f "$exe" ] || [ ! -x "$exe" ]; then
    fail "grl-train not found on PATH nor as $exe; build it" \
      "(cmake --build --preset default --target grl-train) or set GRL_TRAIN"
  fi
fi

SCENARIO=${SCENARIO:-}
scenario=()  # grid.py's and run_config.py's --scenario, when one is set
[ -z "$SCENARIO" ] || scenario=(--scenario "$SCENARIO")
python3 "$GRID" "${scenario[@]}" >/dev/null || exit 2  # an unknown scenario: grid.py names it
ALGOS=${ALGOS:-$(python3 "$GRID" "${scenario[@]}")} || fail "$GRID failed to list the grid"
read -r -d '' -a algos <<<"$ALGOS" || true
[ ${#algos[@]} -gt 0 ] || fail "ALGOS is empty"
case ${RERUN_STALE:-} in
  "" | 1) ;;
  *) fail "RERUN_STALE=$RERUN_STALE: expected 1 (rerun stale runs afresh) or empty" ;;
esac
run_config=$(dirname -- "$GRID")/run_config.py
[ -f "$run_config" ] || fail "$run_config not found (it belongs beside $GRID)"
# Every entry, the seed and EXTRA are checked before the first run starts (grid.py names
# what is wrong), then every run left by an earlier task (run_config.py prints why it is
# stale, nothing when it is not).
for algo in "${algos[@]}"; do
  python3 "$GRID" "${scenario[@]}" --command "$algo" "$seed" "$SWEEP/$algo/seed$seed" "$EXTRA" >/dev/null ||
    exit 2
done
declare -A afresh=()  # entry -> 1: its stale run starts afresh (RERUN_STALE=1)
stale=0
for algo in "${algos[@]}"; do
  out=$SWEEP/$algo/seed$seed
  why=$(python3 "$run_config" "${scenario[@]}" "$exe" "$algo" "$seed" "$out" "$EXTRA") || exit 2
  if [ -z "$why" ]; then
    continue
  elif [ "${RERUN_STALE:-}" = 1 ]; then
    echo "$me: $out: stale ($why): started afresh (RERUN_STALE=1)"
    afresh[$algo]=1
  else
    echo "$me: $out: stale: $why" >&2
    stale=$((stale + 1))
  fi
done
[ "$stale" -eq 0 ] || fail "$stale runs were made with another configuration;" \
  "RERUN_STALE=1 starts them afresh, or set another SWEEP"

# The first signal this shell got (TERM, INT or USR1), and the one grl-train was sent.
caught="" forwarded="" child=""
forward() {
  [ -n "$child" ] && [ -z "$forwarded" ] || return 0
  forwarded=INT
  [ "$caught" != INT ] || forwarded=TERM
  kill -s "$forwarded" "$child" 2>/dev/null || true
  echo "$me: SIG$caught: sent SIG$forwarded to grl-train (pid $child), waiting for its checkpoint" >&2
}
# shellcheck disable=SC2317  # called by the traps below
on_signal() {
  [ -n "$caught" ] || caught=$1
  forward
}
for sig in TERM INT USR1; do
  # shellcheck disable=SC2064  # the signal's name is fixed now, on purpose
  trap "on_signal $sig" "$sig"
done

status=0
for algo in "${algos[@]}"; do
  [ -z "$caught" ] || break
  out=$SWEEP/$algo/seed$seed
  how=--command
  [ -z "${afresh[$algo]:-}" ] || how=--fresh
  if [ "$how" = --command ] && [ -e "$out/done" ]; then
    echo "$me: $algo seed $seed: already complete"
    continue
  fi
  mkdir -p "$out"
  exec {lock}>"$out.lock"  # beside the run directory: no file of grl-train's --out
  if ! flock -n "$lock"; then
    echo "$me: $algo seed $seed: $out is being run by another task (its lock $out.lock is" \
      "held); left to it" >&2
    exec {lock}>&-
    status=1
    continue
  fi
  # Completed by another task since the first look?
  if [ "$how" = --command ] && [ -e "$out/done" ]; then
    echo "$me: $algo seed $seed: already complete"
    exec {lock}>&-
    continue
  fi
  line=$(python3 "$GRID" "${scenario[@]}" "$how" "$algo" "$seed" "$out" "$EXTRA") || exit 2
  [ -z "$caught" ] || break
  eval "args=($line)"  # shell-quoted by grid.py (shlex.join)
  cmd=("$exe" "${args[@]}")
  [ ! -e "$out/log.txt" ] || mv -f "$out/log.txt" "$out/log.previous.txt"
  printf -v shown '%q ' "${cmd[@]}"
  echo "\$ ${shown% }" >"$out/log.txt"
  echo "$me: $algo seed $seed: ${shown% }"
  start=$SECONDS
  # In the background so that this shell can take signals meanwhile; the lock's descriptor
  # goes with it, so the directory stays locked as long as grl-train runs. env gives back
  # SIGINT, which bash ignores in background commands.
  env --default-signal=INT "${cmd[@]}" >>"$out/log.txt" 2>&1 &
  child=$!
  [ -z "$caught" ] || forward  # a signal between the start and `child=`
  # wait returns early when a trapped signal arrives; the last wait gives grl-train's status.
  while kill -0 "$child" 2>/dev/null; do wait "$child" || true; done
  rc=0
  wait "$child" || rc=$?
  child="" forwarded=""
  exec {lock}>&-
  echo "# exit $rc after $((SECONDS - start)) s" >>"$out/log.txt"
  if [ "$rc" -eq 0 ] && [ -e "$out/done" ]; then
    echo "$me: $algo seed $seed: ok in $((SECONDS - start)) s"
  elif [ -n "$caught" ]; then
    echo "$me: $algo seed $seed: stopped by SIG$caught (grl-train exit $rc);" \
      "resubmit to resume from $out/checkpoint.grl" >&2
  elif [ "$rc" -ne 0 ]; then
    echo "$me: $algo seed $seed: FAILED (exit $rc, see $out/log.txt)" >&2
    status=1
  else
    echo "$me: $algo seed $seed: stopped with a checkpoint after $((SECONDS - start)) s" \
      "(--stop-after); resubmit to resume"
  fi
done
if [ -n "$caught" ]; then
  code=$(kill -l "$caught")
  exit $((128 + code))
fi
exit $status
