#!/usr/bin/env bash
# Submit a sweep as a Slurm job array, one shard per array task. Task I runs
#   tausynth sweep -c CONFIG --shard I/SHARDS --resume --jobs $SLURM_CPUS_PER_TASK -o OUTDIR/part-I.jsonl
# Every path is made absolute first (a task may start in another folder, e.g. with --chdir), and
# --resume makes a requeued task (preemption, a failed node; the array is submitted --requeue)
# continue its shard where it stopped instead of starting again. Then join and gate:
#   tausynth merge -c CONFIG OUTDIR/part-*.jsonl -o sweep.jsonl && tausynth check -c CONFIG sweep.jsonl
# Usage: scripts/sweep_slurm.sh CONFIG OUTDIR SHARDS [sbatch options, e.g. --cpus-per-task=4 --wait]
# Environment: TAUSYNTH_BIN (default build/cli/tausynth), TAUSYNTH_SWEEP_ARGS (more sweep options,
# the same for every shard, e.g. "--no-validate --seed 2"). Prints the job id on stdout.
set -euo pipefail
usage="usage: sweep_slurm.sh CONFIG OUTDIR SHARDS [sbatch options]"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
config="${1:?$usage}"
outdir="${2:?$usage}"
shards="${3:?$usage}"
shift 3
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "sweep_slurm: SHARDS must be a positive integer, got '$shards'" >&2; exit 2; }
[ -f "$config" ] || { echo "sweep_slurm: $config: no such config" >&2; exit 2; }
bin="${TAUSYNTH_BIN:-$here/build/cli/tausynth}"
[ -x "$bin" ] || { echo "sweep_slurm: $bin is not an executable (build first, or set TAUSYNTH_BIN)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "sweep_slurm: sbatch not found (Slurm is not installed here)" >&2; exit 2; }

# Absolute paths: the tasks run wherever Slurm starts them.
mkdir -p "$outdir"
outdir="$(cd "$outdir" && pwd)"
config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"

read -r -a extra <<< "${TAUSYNTH_SWEEP_ARGS:-}"
# Fail before submitting if the config or an option is bad (exit 2 with file:line:key), not in
# every task.
"$bin" sweep -c "$config" --shard "0/$shards" --dry-run -q "${extra[@]+"${extra[@]}"}"

# The batch script, quoted once here (printf %q), so that no path needs escaping by hand.
script="$outdir/sweep.sbatch"
{
  echo "#!/usr/bin/env bash"
  echo "# Written by scripts/sweep_slurm.sh: one shard of the sweep of $config per array task."
  echo "set -euo pipefail"
  printf 'exec %q sweep -c %q --shard "${SLURM_ARRAY_TASK_ID}/%d" --resume --jobs "${SLURM_CPUS_PER_TASK:-1}" -o %q' \
    "$bin" "$config" "$shards" "$outdir"
  printf '/part-"${SLURM_ARRAY_TASK_ID}".jsonl'
  for a in "${extra[@]+"${extra[@]}"}"; do printf ' %q' "$a"; done
  echo
} > "$script"
chmod +x "$script"

sbatch --parsable --array="0-$((shards - 1))" --job-name=tausynth-sweep --requeue --open-mode=append \
  --output="$outdir/slurm-%A_%a.log" "$@" "$script"
