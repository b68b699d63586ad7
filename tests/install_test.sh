#!/usr/bin/env bash
# `cmake --install` gives a relocatable copy: run from another folder, it finds its
# scenes and its plot script beside itself. And an output path with shell
# metacharacters is only a path: nothing it spells is run.
set -euo pipefail
build=$1
python=${2:-}  # "python": the build has the Python package, which the copy must hold
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
mkdir "$work/elsewhere"
cd "$work/elsewhere"
twin="$work/prefix/bin/twin"
scenes="$work/prefix/share/twin/scenes"
"$twin" validate "$scenes/nipvss.yaml" >/dev/null 2>&1
out="$work/out'; touch $work/injected; echo '"
"$twin" bench "$scenes/bench_nipvss_fast.yaml" --seeds 1 --jobs 1 --set simulation.duration_s=1 \
  --set bench.sweep.duration_s=0.5 --out "$out" >/dev/null 2>"$work/stderr" || { cat "$work/stderr"; exit 1; }
for f in results.json report.md fig7_timeseries.png fig8_normalized.png delay_margin.png; do
  [ -f "$out/$f" ] || { echo "missing $f in the installed copy's bench output"; cat "$work/stderr"; exit 1; }
done
if grep -q "plots were not drawn" "$work/stderr"; then cat "$work/stderr"; exit 1; fi
[ ! -e "$work/injected" ] || { echo "the output path was run by a shell"; exit 1; }
if [ "$python" != python ]; then
  echo "installed copy: bench with plots from another folder, output path not interpreted"
  exit 0
fi
# the Python package in the prefix: it finds its renderer there and draws a frame
PYTHONPATH="$work/prefix/lib/python3/dist-packages" "${PYTHON:-/usr/bin/python3}" - "$scenes/nipvss.yaml" "$work/prefix" <<'PY'
import os
import sys
import twin
env = twin.Env(twin.load_scene(sys.argv[1], set={"simulation.duration_s": 0.1}), observe="image")
image, info = env.reset()
for _ in range(3):
    image, *_ = env.step(0.0)
assert twin.__file__.startswith(sys.argv[2]), twin.__file__
assert os.environ["TWIN_MODULE_DIR"] == os.path.join(sys.argv[2], "lib", "twin"), os.environ["TWIN_MODULE_DIR"]
assert image.shape == (494, 659) and image.max() > image.min(), "no frame from the installed renderer"
PY
echo "installed copy: bench with plots from another folder, output path not interpreted, the Python package renders"
