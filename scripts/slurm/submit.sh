#!/usr/bin/env bash
# Submits a `twin bench` to Slurm as a job array of N shards and a merge job on it.
#
#   submit.sh SCENE --shards N --out DIR [twin options] [sbatch options]
#   submit.sh --retry DIR [sbatch options]
#
# twin options: --twin PATH (default: this checkout's build/twin, an installed copy's bin/twin,
# else twin on PATH), --set KEY=VALUE (repeatable), --seeds N, --no-sweep, --no-margin,
# --no-plots. Every other option goes to sbatch for both jobs (--partition, --time,
# --cpus-per-task, ...; a task runs its shard on --cpus-per-task workers).
#
# DIR gets shards/i (one per task), logs/shard-i.log and logs/merge-JOBID.log, status/i
# (each task's exit status), submit.conf (what --retry resubmits) and, once the merge job
# has run, results.json, report.md and the plots, as one unsharded run writes them. The
# merge job runs when the array has ended (afterany), so that a shard that failed is
# named in its log with its exit status and log; `--retry DIR` then resubmits only the
# tasks that did not exit 0, and a new merge job after them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

usage() {
  sed -n '4,5p' "$0" | sed 's/^# *//' >&2
  exit 2
}
die() {
  echo "submit.sh: $*" >&2
  exit 2
}

# the tasks of DIR that did not exit 0, as a comma-separated list
failed_tasks() {
  local out=$1 shards=$2 list="" i
  for ((i = 0; i < shards; i++)); do
    if [ ! -f "$out/status/$i" ] || [ "$(cat "$out/status/$i")" != 0 ]; then list+="${list:+,}$i"; fi
  done
  echo "$list"
}

# submits the array (tasks $1) and its merge job; prints both ids
submit() {
  local tasks=$1 array merge
  mkdir -p "$out/logs" "$out/status" "$out/shards"
  array=$(sbatch --parsable --job-name=twin-bench --array="$tasks" --output="$out/logs/shard-%a.log" \
    "${sbatch_args[@]}" "$here/bench.sbatch" "$twin" "$scene" "$shards" "$out" "${twin_args[@]}")
  array=${array%%;*}
  merge=$(sbatch --parsable --job-name=twin-merge --dependency="afterany:$array" \
    --output="$out/logs/merge-%j.log" "${sbatch_args[@]}" "$here/merge.sbatch" "$twin" "$shards" "$out" \
    "${merge_args[@]}")
  merge=${merge%%;*}
  echo "$array $merge" > "$out/jobs"
  echo "submitted job array $array (shards $tasks of $shards, $(basename "$scene")) and merge job $merge (afterany:$array)"
  echo "logs: $out/logs/; results, once merged: $out/results.json"
  echo "array=$array merge=$merge"
}

[ $# -ge 1 ] || usage
command -v sbatch > /dev/null || die "sbatch not found: this needs a Slurm cluster's client commands"
twin="" scene="" shards="" out="" retry=""
twin_args=() merge_args=() sbatch_args=() set_args=()
while [ $# -gt 0 ]; do
  case $1 in
    --retry) retry=1; out=${2:?--retry DIR}; shift 2 ;;
    --shards) shards=${2:?--shards N}; shift 2 ;;
    --out) out=${2:?--out DIR}; shift 2 ;;
    --twin) twin=${2:?--twin PATH}; shift 2 ;;
    --set) twin_args+=("$1" "${2:?--set KEY=VALUE}"); set_args+=("$1" "$2"); shift 2 ;;
    --seeds) twin_args+=("$1" "${2:?--seeds N}"); shift 2 ;;
    --no-sweep | --no-margin) twin_args+=("$1"); shift ;;
    --no-plots) merge_args+=("$1"); shift ;;
    -h | --help) usage ;;
    -*) sbatch_args+=("$1"); shift ;;
    *) [ -z "$scene" ] || die "one scene only (got $scene and $1)"; scene=$1; shift ;;
  esac
done

if [ -n "$retry" ]; then
  [ -f "$out/submit.conf" ] || die "$out/submit.conf: not a folder submit.sh wrote"
  extra=("${sbatch_args[@]}")
  # shellcheck source=/dev/null
  source "$out/submit.conf"
  sbatch_args+=("${extra[@]}")
  if [ -f "$out/jobs" ]; then
    read -r old_array old_merge < "$out/jobs"
    if [ -n "$(squeue -h -j "$old_array" 2> /dev/null)" ]; then
      die "job array $old_array of $out is still queued or running: wait for it, or scancel it, then --retry"
    fi
    scancel "$old_merge" 2> /dev/null || true
  fi
  tasks=$(failed_tasks "$out" "$shards")
  [ -n "$tasks" ] || die "every shard of $out exited 0: nothing to retry (merge with: $twin merge $out/shards/* --out $out --force)"
  submit "$tasks"
  exit 0
fi

[ -n "$scene" ] || usage
[ -f "$scene" ] || die "$scene: no such scene file"
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "--shards N: expected a whole number ≥ 1 (got '${shards}')"
[ -n "$out" ] || die "--out DIR is required"
if [ -z "$twin" ]; then
  # a checkout's build, an installed copy's bin/ (share/twin/scripts/slurm), then PATH
  for candidate in "$here/../../build/twin" "$here/../../../../bin/twin" "$(command -v twin || true)"; do
    if [ -x "$candidate" ]; then twin=$candidate && break; fi
  done
fi
[ -n "$twin" ] && [ -x "$twin" ] || die "twin not found: build it, or give --twin PATH"
# absolute paths: the tasks run on other nodes, from other folders
twin=$(cd "$(dirname "$twin")" && pwd)/$(basename "$twin")
scene=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
mkdir -p "$out"
out=$(cd "$out" && pwd)
[ ! -e "$out/submit.conf" ] || die "$out already holds a submitted bench: use another --out, or --retry $out"
# the scene must load before anything is queued
"$twin" validate "$scene" "${set_args[@]}" > /dev/null 2> "$out/.validate" || {
  cat "$out/.validate" >&2
  rm -f "$out/.validate"
  exit 2
}
rm -f "$out/.validate"
{
  declare -p twin scene shards
  declare -p twin_args merge_args sbatch_args
} > "$out/submit.conf"
submit "0-$((shards - 1))"
