#!/usr/bin/env bash
# One task of a `twin bench` job array: shard SLURM_ARRAY_TASK_ID of SHARDS, written to
# OUT/shards/i, its log to OUT/logs/shard-i.log (submit.sh sets --output), and its exit
# status to OUT/status/i once it ends, for the merge job (merge.sbatch) to read.
# Arguments (submit.sh passes them): TWIN SCENE SHARDS OUT [twin bench options...]
#SBATCH --job-name=twin-bench
set -uo pipefail
twin=$1 scene=$2 shards=$3 out=$4
shift 4
i=${SLURM_ARRAY_TASK_ID:?bench.sbatch runs as a task of a job array (submit.sh)}
mkdir -p "$out/status" "$out/shards"
rm -f "$out/status/$i"
echo "twin bench: shard $i/$shards of $scene on $(hostname), $(date -u +%FT%TZ)"
"$twin" bench "$scene" --shard "$i/$shards" --out "$out/shards/$i" --force --no-plots \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
status=$?
echo "$status" > "$out/status/$i.part" && mv "$out/status/$i.part" "$out/status/$i"
echo "twin bench: shard $i/$shards exited $status, $(date -u +%FT%TZ)"
exit "$status"
