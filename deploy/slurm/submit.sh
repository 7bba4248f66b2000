#!/usr/bin/env bash
# Queues a sharded cherenkov render on Slurm: an array job of SHARDS tasks, then a merge that runs
# when all of them have succeeded. Run from the repository root (or set DEPLOY_DIR):
#   SCENE=/shared/scene.pbrt SHARDS=16 OUT_DIR=/shared/parts RENDER_ARGS="--iterations 1024" \
#       deploy/slurm/submit.sh
set -euo pipefail

: "${SCENE:?set SCENE to the scene file (on a file system every node sees)}"
SHARDS="${SHARDS:-8}"
export SCENE SHARDS
export OUT_DIR="${OUT_DIR:-$PWD/parts}"
DEPLOY_DIR="${DEPLOY_DIR:-$PWD/deploy}"
export DEPLOY_DIR

array=$(sbatch --parsable --array="0-$((SHARDS - 1))" --export=ALL "$DEPLOY_DIR/slurm/render-array.sbatch")
array="${array%%;*}"
merge=$(sbatch --parsable --dependency="afterok:$array" --export=ALL "$DEPLOY_DIR/slurm/merge.sbatch")
echo "shards: job $array (tasks 0-$((SHARDS - 1))), merge: job ${merge%%;*}; parts and image in $OUT_DIR"
