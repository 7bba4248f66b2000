#!/usr/bin/env bash
# One cherenkov shard per Slurm array task. Submit with deploy/slurm/submit.sh, which also queues the
# merge; or by hand:
#   sbatch --array=0-7 --export=ALL,SCENE=/shared/scene.pbrt,SHARDS=8,OUT_DIR=/shared/parts \
#       deploy/slurm/render-array.sbatch
# The array index is the shard index; SHARDS defaults to the array's task count. A task that is
# preempted or reaches its time limit gets SIGTERM 5 minutes early (--signal), writes its checkpoint
# and can simply be submitted again: finished shards return at once, the others resume.
#SBATCH --job-name=cherenkov-shard
#SBATCH --array=0-7
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --signal=B:TERM@300
#SBATCH --requeue
#SBATCH --output=cherenkov-shard-%A_%a.out
set -euo pipefail

# sbatch runs a copy of this script, so find deploy/ from where the job was submitted.
DEPLOY_DIR="${DEPLOY_DIR:-${SLURM_SUBMIT_DIR:-.}/deploy}"
export SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?not an array job: set SHARDS}}"
export SHARD_INDEX="${SLURM_ARRAY_TASK_ID:?not an array task: set SLURM_ARRAY_TASK_ID}"
# Use the CPUs Slurm gave this task, unless RENDER_ARGS says otherwise.
RENDER_ARGS="${RENDER_ARGS:-}"
case " $RENDER_ARGS " in
    *" --threads "*) ;;
    *) RENDER_ARGS="$RENDER_ARGS --threads ${SLURM_CPUS_PER_TASK:-1}" ;;
esac
export RENDER_ARGS
# exec: the batch shell's signals (--signal=B:TERM) go straight to shard.sh, which passes them on.
exec bash "$DEPLOY_DIR/shard.sh"
