#!/usr/bin/env bash
# `twin serve` and `twin control` as users run them, on loopback: lockstep with the
# built-in controller as the peer writes twin run's samples.csv byte for byte
# (predictor and LQR, ground truth and the camera with modelled compute time); a peer
# killed mid-run ends the run as controller_lost within the timeout with the samples up
# to its last command; a remote or malformed --listen is refused with exit 2. Every
# process started here is stopped by its pid whatever happens.
set -euo pipefail
twin=$1
scene=$2/nipvss.yaml
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# starts `twin serve` in the background with its log in $work/$1.log; its pid in $served
serve() {
  local name=$1
  shift
  "$twin" serve "$scene" --listen 127.0.0.1:0 "$@" >"$work/$name.log" 2>&1 &
  served=$!
  pids+=("$served")
}

# the port the serve logging into $work/$1.log listens on, once it does
port_of() {
  local name=$1
  for _ in $(seq 100); do
    if grep -q 'listening on' "$work/$name.log"; then
      grep -o 'listening on [0-9.:]*' "$work/$name.log" | sed 's/.*://'
      return
    fi
    sleep 0.1
  done
  cat "$work/$name.log" >&2
  fail "twin serve did not listen within 10 s"
}

# waits at most $2 seconds for the pid $1; its exit code in $code
wait_for() {
  for _ in $(seq $(($2 * 10))); do
    kill -0 "$1" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$1" 2>/dev/null && fail "pid $1 still runs after $2 s"
  code=0
  wait "$1" || code=$?
}

modelled='vision.compute_time={mode: model, delay: {model: uniform, min_s: 0.012, max_s: 0.018}}'
for source in ground_truth vision; do
  for controller in predictor lqr; do
    o=(--set simulation.duration_s=3 --set sensing.source=$source --set "$modelled" --set simulation.controller=$controller)
    "$twin" run "$scene" "${o[@]}" --out "$work/run" --force >/dev/null
    serve served "${o[@]}" --out "$work/served" --force
    port=$(port_of served)
    "$twin" control "$scene" "${o[@]}" --connect "127.0.0.1:$port" >"$work/control.log" 2>&1 ||
      { cat "$work/control.log" "$work/served.log"; fail "twin control failed"; }
    wait_for "$served" 30
    [ "$code" = 0 ] || { cat "$work/served.log"; fail "twin serve exited $code"; }
    cmp "$work/run/samples.csv" "$work/served/samples.csv" || fail "$source $controller: samples.csv differs"
    grep -q '"pace": "lockstep"' "$work/served/summary.json" || fail "no serve section in summary.json"
  done
done

# real time with the camera: the run keeps pace and reports its lateness
serve realtime --pace realtime --set simulation.duration_s=2 --out "$work/realtime"
port=$(port_of realtime)
"$twin" control "$scene" --connect "127.0.0.1:$port" >"$work/control.log" 2>&1 || fail "twin control (real time) failed"
wait_for "$served" 30
[ "$code" = 0 ] || { cat "$work/realtime.log"; fail "twin serve --pace realtime exited $code"; }
grep -q '"pace": "realtime"' "$work/realtime/summary.json" || fail "no real-time serve section"
grep -q '"lateness_s"' "$work/realtime/summary.json" || fail "no lateness in the summary"
grep -q "measurements' path from the twin" "$work/control.log" || fail "twin control does not report the path"
rows=$(($(wc -l <"$work/realtime/samples.csv") - 1))
[ "$rows" = 100 ] || { cat "$work/realtime.log"; fail "a real-time run of 2 s has $rows samples, not 100"; }

# a peer killed mid-run: controller_lost within the timeout, the samples up to its last command
serve lost --set simulation.duration_s=600 --set sensing.source=ground_truth --timeout-s 1 --out "$work/lost"
port=$(port_of lost)
"$twin" control "$scene" --set simulation.duration_s=600 --set sensing.source=ground_truth \
  --connect "127.0.0.1:$port" >/dev/null 2>&1 &
peer=$!
pids+=("$peer")
sleep 1
kill -9 "$peer"
wait "$peer" 2>/dev/null || true
wait_for "$served" 10
[ "$code" = 0 ] || { cat "$work/lost.log"; fail "twin serve exited $code after its peer was killed"; }
grep -q '"status": "controller_lost"' "$work/lost/summary.json" || fail "the status is not controller_lost"
last_k=$(python3 -c "import json; print(json.load(open('$work/lost/summary.json'))['serve']['last_command_k'])")
rows=$(($(wc -l <"$work/lost/samples.csv") - 1))
[ "$last_k" -gt 0 ] && [ "$rows" = $((last_k + 1)) ] || fail "$rows samples for the last command at k = $last_k"
grep -q "last heard at k = $last_k" "$work/lost.log" || fail "twin serve does not say when it last heard the peer"

# refusals: exit 2 and nothing written
code=0
"$twin" serve "$scene" --listen 0.0.0.0:0 --out "$work/remote" >"$work/log" 2>&1 || code=$?
[ "$code" = 2 ] && grep -q -- '--allow-remote' "$work/log" || fail "a remote --listen without --allow-remote: exit $code"
code=0
"$twin" serve "$scene" --listen 127.0.0.1:99999 --out "$work/bad" >"$work/log" 2>&1 || code=$?
[ "$code" = 2 ] && grep -q "is not HOST:PORT" "$work/log" || fail "a malformed --listen: exit $code"
code=0
"$twin" serve "$scene" --listen 127.0.0.1:0 --connect-timeout-s 0.3 --out "$work/alone" >"$work/log" 2>&1 || code=$?
[ "$code" = 1 ] && grep -q "no controller said hello" "$work/log" || fail "no peer: exit $code"
[ ! -e "$work/remote" ] && [ ! -e "$work/bad" ] && [ ! -e "$work/alone" ] || fail "a refused serve left an output folder"
echo "serve: all passed"
