#!/usr/bin/env bash
# Run a sweep on this machine in N parallel shards, then concatenate the shards.
# Usage: scripts/sweep_local.sh CONFIG OUT.jsonl [N (default: nproc)]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${TAUSYNTH_BIN:-$here/build/cli/tausynth}"
config="${1:?usage: sweep_local.sh CONFIG OUT.jsonl [N]}"
out="${2:?usage: sweep_local.sh CONFIG OUT.jsonl [N]}"
n="${3:-$(nproc)}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for ((i = 0; i < n; i++)); do
  "$bin" sweep -c "$config" --shard "$i/$n" -q -o "$tmp/part-$i.jsonl" &
done
fail=0
for job in $(jobs -p); do wait "$job" || fail=1; done
[ "$fail" -eq 0 ] || { echo "sweep_local: a shard failed" >&2; exit 3; }
cat "$tmp"/part-*.jsonl > "$out.tmp.$$" && mv "$out.tmp.$$" "$out"
echo "sweep_local: $(wc -l < "$out") points in $out"
