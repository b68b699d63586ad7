#!/usr/bin/env bash
# The merge job of submit.sh, run once the bench's job array has ended (afterany): it
# names each shard that failed or did not finish, with its exit status and log, and
# exits 1; once every shard exited 0 it merges them into OUT (results.json, report.md,
# plots), as one unsharded `twin bench` writes them.
# Arguments: TWIN SHARDS OUT [twin merge options...]
#SBATCH --job-name=twin-merge
set -uo pipefail
twin=$1 shards=$2 out=$3
shift 3
failed=0
for ((i = 0; i < shards; i++)); do
  log="$out/logs/shard-$i.log"
  if [ ! -f "$out/status/$i" ]; then
    echo "shard $i/$shards did not finish (no exit status recorded: cancelled, timed out or its node failed); log: $log"
    failed=$((failed + 1))
  elif [ "$(cat "$out/status/$i")" != 0 ]; then
    echo "shard $i/$shards failed with exit status $(cat "$out/status/$i"); log: $log"
    failed=$((failed + 1))
  fi
done
if [ "$failed" -gt 0 ]; then
  echo "merge: $failed of $shards shards did not succeed; resubmit them with: scripts/slurm/submit.sh --retry $out"
  exit 1
fi
dirs=()
for ((i = 0; i < shards; i++)); do dirs+=("$out/shards/$i"); done
exec "$twin" merge "${dirs[@]}" --out "$out" --force "$@"
