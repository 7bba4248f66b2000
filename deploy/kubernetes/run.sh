#!/usr/bin/env bash
# Runs a sharded render on Kubernetes: the Indexed Job of shards, then the merge Job.
# Assumes the image `cherenkov:latest` (deploy/Dockerfile) is pullable by the cluster and the scene
# is in the volume at /data/scene/scene.pbrt (see the README, "Rendering on a cluster").
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
kubectl apply -f "$here/pvc.yaml"
kubectl delete job cherenkov-render cherenkov-merge --ignore-not-found
kubectl apply -f "$here/render-job.yaml"
kubectl wait --for=condition=complete --timeout=48h job/cherenkov-render
kubectl apply -f "$here/merge-job.yaml"
kubectl wait --for=condition=complete --timeout=1h job/cherenkov-merge
kubectl logs job/cherenkov-merge
