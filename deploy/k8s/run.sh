#!/bin/bash
# Runs the indexed Job, waits for it, then the merge Job (Kubernetes has no
# job dependencies). Needs the PVC ascent-mc-data (ReadWriteMany) and the
# ConfigMap ascent-scenario (key scenario.toml) in the current namespace.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
kubectl apply -f "$here/montecarlo-job.yaml"
kubectl wait --for=condition=complete --timeout=24h job/ascent-mc
kubectl apply -f "$here/merge-job.yaml"
kubectl wait --for=condition=complete --timeout=1h job/ascent-merge
kubectl logs job/ascent-merge
