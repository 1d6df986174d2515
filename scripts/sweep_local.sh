#!/usr/bin/env bash
# Run a sweep on this machine: one process, its points on N threads (tausynth sweep --jobs), the
# lines streamed into OUT.jsonl. Run it again after an interruption: it resumes (--resume).
# Usage: scripts/sweep_local.sh CONFIG OUT.jsonl [N (default: all cores)] [more sweep options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${TAUSYNTH_BIN:-$here/build/cli/tausynth}"
usage="usage: sweep_local.sh CONFIG OUT.jsonl [N] [sweep options]"
config="${1:?$usage}"
out="${2:?$usage}"
shift 2
jobs=()
if [ $# -gt 0 ]; then jobs=(--jobs "$1"); shift; fi
"$bin" sweep -c "$config" -o "$out" --resume "${jobs[@]+"${jobs[@]}"}" "$@"
echo "sweep_local: $(wc -l < "$out") points in $out"
