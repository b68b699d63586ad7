#!/usr/bin/env bash
# The sanitizer job: ASan + UBSan (RelWithDebInfo) over the whole test suite and short
# runs of every shipped scene. Leaks inside Mesa's own OSMesa set-up and inside Assimp's
# importer on a malformed file are suppressed by tests/sanitizers/lsan.supp, which names
# those libraries and nothing of ours.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TWIN_SANITIZER_BUILD:-build-sanitizers}
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# no -Werror: GCC 12 warns of maybe-uninitialized members in <regex> under the sanitizers;
# -g1 keeps file:line in the reports and compiles in about 60 % of -g's time
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# the mutation corpus is the same driver with fewer mutants under the sanitizers
export TWIN_FUZZ_MUTANTS=${TWIN_FUZZ_MUTANTS:-300}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# LeakSanitizer's own stop-the-world tracer now and then crashes at a process's exit
# ("Tracer caught signal 11", google/sanitizers#1353): not a leak and not our code. A
# failure that printed it is run once more; any other failure stands.
tracer_crash="LeakSanitizer has encountered a fatal error"
if ! ctest --test-dir "$build" --output-on-failure -j"$(nproc)" 2>&1 | tee "$out/ctest.log"; then
  grep -q "$tracer_crash" "$out/ctest.log" || exit 1
  echo "sanitizers: LeakSanitizer's tracer crashed; the failed tests once more"
  ctest --test-dir "$build" --output-on-failure --rerun-failed
fi
run() {  # twin run ARGS, once more if the tracer crashed
  "$build/twin" run "$@" >/dev/null 2>"$out/run.log" && return 0
  cat "$out/run.log" >&2
  grep -q "$tracer_crash" "$out/run.log" || return 1
  "$build/twin" run "$@" >/dev/null
}
for scene in scenes/*.yaml scenes/faults/*.yaml scenes/studies/*.yaml; do
  name=$(basename "$scene" .yaml)
  run "$scene" --out "$out/$name" --force --set simulation.duration_s=0.5
done
# the bench with meshes: the mesh module and the meshes' drawing in a run
run scenes/nipvss.yaml --out "$out/cluttered" --force --set simulation.duration_s=0.5 \
  --set 'plant.bodies={file: ../assets/bench/nipvss_cluttered.yaml}'
echo "sanitizers: tests and short runs of every shipped scene clean"
