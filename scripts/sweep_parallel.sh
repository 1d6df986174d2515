#!/usr/bin/env bash
# Run a sweep over a few machines with GNU parallel (Debian's `parallel`), one shard per job, then
# merge the shards. The machines must see the same folders (e.g. an NFS home) and the same build.
#   scripts/sweep_parallel.sh CONFIG OUTDIR SHARDS [parallel options, e.g. -S 2/host1,2/host2]
# Without -S the shards run here, as many at once as there are cores. Each job resumes its shard
# (--resume), so running the same command again after an interruption continues the sweep.
# The result is OUTDIR/sweep.jsonl (tausynth merge: every point once, or exit 1 with the list).
# Environment: TAUSYNTH_BIN, TAUSYNTH_SWEEP_ARGS (as for sweep_slurm.sh).
set -euo pipefail
usage="usage: sweep_parallel.sh CONFIG OUTDIR SHARDS [parallel options]"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
config="${1:?$usage}"
outdir="${2:?$usage}"
shards="${3:?$usage}"
shift 3
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "sweep_parallel: SHARDS must be a positive integer" >&2; exit 2; }
command -v parallel >/dev/null || { echo "sweep_parallel: GNU parallel not found (apt-get install parallel)" >&2; exit 2; }
bin="${TAUSYNTH_BIN:-$here/build/cli/tausynth}"
mkdir -p "$outdir"
outdir="$(cd "$outdir" && pwd)"
config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"
read -r -a extra <<< "${TAUSYNTH_SWEEP_ARGS:-}"
# Each job is one shard on one thread; parallel runs one job per core of each machine.
parallel --will-cite --halt now,fail=1 --joblog "$outdir/parallel.log" "$@" \
  "$bin" sweep -c "$config" --shard "{}/$shards" --resume --jobs 1 -q -o "$outdir/part-{}.jsonl" \
  "${extra[@]+"${extra[@]}"}" ::: $(seq 0 $((shards - 1)))
"$bin" merge -c "$config" "$outdir"/part-*.jsonl -o "$outdir/sweep.jsonl"
