#!/usr/bin/env bash
# Runs every shipped scene in a deterministic mode with two builds of twin and checks
# that samples.csv, summary.json (less its wall-clock readings) and bench results.json
# are byte-identical (benches with the controllers both builds know). For refactorings
# that must not change results:
#   git worktree add /tmp/before HEAD~3 && cmake -S /tmp/before -B /tmp/before/build && cmake --build /tmp/before/build
#   bash scripts/compare_outputs.sh /tmp/before/build/twin build/twin
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 TWIN_BEFORE TWIN_AFTER" >&2
  exit 2
fi
before=$(realpath "$1")
after=$(realpath "$2")
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# the vision compute time is the only wall-clock input: replace it by its model
model_compute='vision.compute_time={mode: model, delay: {model: uniform, min_s: 0.015, max_s: 0.016}}'
runs=(
  "nipvss_vision|run scenes/nipvss.yaml --set simulation.duration_s=3|$model_compute"
  "nipvss_vision_lqr|run scenes/nipvss.yaml --set simulation.duration_s=3 --controller lqr|$model_compute"
  "nipvss_truth|run scenes/nipvss.yaml --set sensing.source=ground_truth --controller nonpredictive|"
  "section6|run scenes/paper_section6.yaml --set simulation.duration_s=400|"
  "section6_w|run scenes/paper_section6.yaml --set simulation.duration_s=200|disturbance.w={amplitude: 0.2, frequency_rad_s: 2}"
  "bench_vision_run|run scenes/bench_nipvss.yaml --set simulation.duration_s=2 --set bench.controllers=[predictor,lqr,nonpredictive]|"
  "bench_fast_run|run scenes/bench_nipvss_fast.yaml --set bench.controllers=[predictor,lqr,nonpredictive]|"
  "bench_vision|bench scenes/bench_nipvss.yaml --seeds 1 --jobs 2 --no-plots --set simulation.duration_s=1 --set bench.sweep.duration_s=1 --set bench.controllers=[predictor,lqr,nonpredictive]|"
  "bench_fast|bench scenes/bench_nipvss_fast.yaml --seeds 2 --jobs 2 --no-plots --set simulation.duration_s=5 --set bench.sweep.duration_s=3 --set bench.controllers=[predictor,lqr,nonpredictive]|"
)

strip_wall() {
  python3 - "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("wall_s", "realtime_factor"):
    d.pop(k, None)
# the estimator's steady-clock times are wall-clock readings too
if isinstance(d.get("vision"), dict):
    d["vision"].pop("measured_compute_s", None)
print(json.dumps(d, indent=1, sort_keys=True))
PY
}

failed=0
for entry in "${runs[@]}"; do
  IFS='|' read -r name args extra <<<"$entry"
  for side in before after; do
    bin=$before
    [ "$side" = after ] && bin=$after
    out="$work/$side/$name"
    # shellcheck disable=SC2086
    if [ -n "$extra" ]; then
      "$bin" $args --set "$extra" --out "$out" >/dev/null 2>"$work/$side.$name.err" || { echo "$name: $side failed"; cat "$work/$side.$name.err"; failed=1; }
    else
      "$bin" $args --out "$out" >/dev/null 2>"$work/$side.$name.err" || { echo "$name: $side failed"; cat "$work/$side.$name.err"; failed=1; }
    fi
    if [ -f "$out/summary.json" ]; then strip_wall "$out/summary.json" >"$out/summary.stripped"; fi
  done
  for f in samples.csv summary.stripped results.json; do
    [ -f "$work/before/$name/$f" ] || continue
    if cmp -s "$work/before/$name/$f" "$work/after/$name/$f"; then
      echo "same   $name/$f"
    else
      echo "DIFFER $name/$f"
      diff <(head -c 2000 "$work/before/$name/$f") <(head -c 2000 "$work/after/$name/$f") | head -20 || true
      failed=1
    fi
  done
done
exit $failed
