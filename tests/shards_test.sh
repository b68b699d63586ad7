#!/usr/bin/env bash
# Shards identify their scene by content and carry what the merge needs: two shards run
# from two copies of the project at different paths, merged from a third folder after
# both copies are gone, give the unsharded run's results.json byte for byte; a set that
# is incomplete, repeated, of another split, or of a scene whose content differs (a key,
# or a file the scene names) is refused with exit 2 and a message saying what differs.
set -euo pipefail
twin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
scene=scenes/bench_nipvss_fast.yaml
opts=(--seeds 2 --no-plots --jobs 1 --set 'bench.sweep={axes: [{key: delay_scale, values: [1, 4]}], duration_s: 5}')

for copy in a b; do
  mkdir -p "$work/$copy"
  cp -r "$src/scenes" "$src/assets" "$work/$copy/"
done
(cd "$work/a" && "$twin" bench "$scene" --shard 0/2 --out "$work/s0" "${opts[@]}" > /dev/null)
(cd "$work/b" && "$twin" bench "$work/b/$scene" --shard 1/2 --out "$work/s1" "${opts[@]}" > /dev/null)
# the same content under another name and path is the same scene
mkdir -p "$work/d"
cp -r "$src/assets" "$work/d/"
mkdir "$work/d/benches" && cp "$src/$scene" "$work/d/benches/fast.yaml"
"$twin" bench "$work/d/benches/fast.yaml" --shard 1/2 --out "$work/s1_renamed" "${opts[@]}" > /dev/null
# a copy whose rig file differs in one value
cp -r "$work/b" "$work/e"
sed -i 's|^  mass_kg: 1.0 |  mass_kg: 1.5 |' "$work/e/assets/rig/nipvss.yaml"
grep -q 'mass_kg: 1.5' "$work/e/assets/rig/nipvss.yaml" || fail "the test's rig edit did not apply"
(cd "$work/e" && "$twin" bench "$scene" --shard 1/2 --out "$work/s1_rig" "${opts[@]}" > /dev/null)
(cd "$work/b" && "$twin" bench "$scene" --shard 1/2 --out "$work/s1_seeds" --seeds 3 "${opts[@]:2}" > /dev/null)
(cd "$work/b" && "$twin" bench "$scene" --shard 1/3 --out "$work/s1_of3" "${opts[@]}" > /dev/null)
rm -rf "$work/a" "$work/b" "$work/e"

mkdir "$work/c"
cd "$work/c"
"$twin" merge ../s0 ../s1 --out merged --no-plots > /dev/null
(cd "$src" && "$twin" bench "$scene" --out "$work/ref" "${opts[@]}" > /dev/null)
cmp merged/results.json "$work/ref/results.json" || fail "the merge of two copies differs from one run"
"$twin" merge ../s1_renamed ../s0 --out renamed --no-plots > /dev/null || fail "a renamed copy was refused"

# refused: exit 2, no results, and the message names what is wrong
refused() {
  local want=$1
  shift
  local code=0
  "$twin" merge "$@" --out refused --no-plots > out.txt 2>&1 || code=$?
  [ "$code" -eq 2 ] || { cat out.txt; fail "merge $* exited $code, not 2"; }
  grep -qF -- "$want" out.txt || { cat out.txt; fail "merge $*: no '$want' in the message"; }
  [ ! -e refused/results.json ] || fail "merge $* left a results.json"
}
refused "the shards are incomplete: 1/2 missing (1 of 2 given)" ../s0
refused "are both shard 0/2" ../s0 ../s0 ../s1
refused "shard 1/3 of another split" ../s0 ../s1_of3
refused "bench.seeds: 3 here, 2 there" ../s0 ../s1_seeds
refused "rig.cart.mass_kg: 1.5 here, 1.0 there" ../s0 ../s1_rig
refused "plant.bodies.file: another file's content" ../s0 ../s1_rig
echo "shards: merged from two copies as one run; 6 bad sets refused"
