#!/usr/bin/env bash
# Submit a sweep as a Slurm job array, one shard per array task; then merge with
#   cat OUTDIR/part-*.jsonl > sweep.jsonl && tausynth check sweep.jsonl
# Usage: scripts/sweep_slurm.sh CONFIG OUTDIR SHARDS [extra sbatch options...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${TAUSYNTH_BIN:-$here/build/cli/tausynth}"
config="${1:?usage: sweep_slurm.sh CONFIG OUTDIR SHARDS [sbatch options]}"
outdir="${2:?usage: sweep_slurm.sh CONFIG OUTDIR SHARDS [sbatch options]}"
shards="${3:?usage: sweep_slurm.sh CONFIG OUTDIR SHARDS [sbatch options]}"
shift 3
mkdir -p "$outdir"
sbatch --array="0-$((shards - 1))" --job-name=tausynth-sweep --output="$outdir/slurm-%A_%a.log" "$@" \
  --wrap="\"$bin\" sweep -c \"$config\" --shard \${SLURM_ARRAY_TASK_ID}/$shards -q -o \"$outdir/part-\${SLURM_ARRAY_TASK_ID}.jsonl\""
