#!/usr/bin/env bash
# Merges the parts of deploy/slurm/render-array.sbatch into $IMAGE.exr and $IMAGE.png once every
# shard has finished (deploy/slurm/submit.sh queues it with --dependency=afterok on the array).
#SBATCH --job-name=cherenkov-merge
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=cherenkov-merge-%j.out
set -euo pipefail

DEPLOY_DIR="${DEPLOY_DIR:-${SLURM_SUBMIT_DIR:-.}/deploy}"
exec bash "$DEPLOY_DIR/merge.sh"
