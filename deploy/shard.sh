#!/usr/bin/env bash
# Renders one shard of a cherenkov SPPM render into $OUT_DIR/part-$K.partial, keeping a checkpoint
# so that a preempted, timed-out or killed shard continues where it stopped when it runs again.
#
# Used by the Slurm job array (deploy/slurm/render-array.sbatch) and the Kubernetes Indexed Job
# (deploy/kubernetes/render-job.yaml); it can be run by hand the same way.
#
# Environment:
#   SCENE             scene file (required)
#   SHARDS            number of shards N (default: $SLURM_ARRAY_TASK_COUNT)
#   SHARD_INDEX       this shard, 0 <= K < N (default: $SLURM_ARRAY_TASK_ID, then $JOB_COMPLETION_INDEX)
#   OUT_DIR           where parts and checkpoints go (default: ./parts); shared by all shards
#   CHECKPOINT_EVERY  checkpoint cadence, iterations or a time like 10m (default: 10m)
#   RENDER_ARGS       further flags for `cherenkov render`, the same for every shard (e.g. --iterations 512)
#   CHERENKOV         the cherenkov binary (default: cherenkov on PATH)
#
# Exit status: 0 when the part is complete (also when it already was), 75 when a signal stopped the
# render after writing its checkpoint (run the shard again to continue), anything else on error.
set -euo pipefail

: "${SCENE:?set SCENE to the scene file}"
SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}"
SHARD_INDEX="${SHARD_INDEX:-${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-}}}"
: "${SHARDS:?set SHARDS (or run as a Slurm array job)}"
: "${SHARD_INDEX:?set SHARD_INDEX (or run as a Slurm array task or Kubernetes Indexed Job)}"
OUT_DIR="${OUT_DIR:-parts}"
CHECKPOINT_EVERY="${CHECKPOINT_EVERY:-10m}"
CHERENKOV="${CHERENKOV:-cherenkov}"

mkdir -p "$OUT_DIR"
part="$OUT_DIR/part-$SHARD_INDEX.partial"
checkpoint="$OUT_DIR/part-$SHARD_INDEX.checkpoint.partial"
if [ -f "$part" ]; then
    echo "shard $SHARD_INDEX/$SHARDS: $part is already complete"
    exit 0
fi
resume=()
if [ -f "$checkpoint" ]; then
    resume=(--resume "$checkpoint")
fi
# shellcheck disable=SC2206 # RENDER_ARGS is a list of flags, split on purpose.
extra=(${RENDER_ARGS:-})

# The render runs in the background so that this shell can pass SIGTERM (Slurm's time limit or
# preemption, Kubernetes' pod termination) and Ctrl-C on to it: it finishes its iteration, writes the
# checkpoint and exits 0.
"$CHERENKOV" render "$SCENE" --shard "$SHARD_INDEX/$SHARDS" -o "$part" \
    --checkpoint "$checkpoint" --checkpoint-every "$CHECKPOINT_EVERY" \
    ${resume[@]+"${resume[@]}"} ${extra[@]+"${extra[@]}"} &
pid=$!
trap 'kill -TERM "$pid" 2>/dev/null || true' TERM INT
status=0
wait "$pid" || status=$?
# A trapped signal interrupts the first wait (status > 128); wait again for the render's own status,
# after it has written its checkpoint.
if [ "$status" -gt 128 ]; then
    status=0
    wait "$pid" || status=$?
fi
trap - TERM INT
if [ "$status" -ne 0 ]; then
    exit "$status"
fi
if [ -f "$part" ]; then
    rm -f "$checkpoint"
    echo "shard $SHARD_INDEX/$SHARDS: wrote $part"
    exit 0
fi
echo "shard $SHARD_INDEX/$SHARDS: interrupted, checkpoint $checkpoint kept; run the shard again to continue" >&2
exit 75
