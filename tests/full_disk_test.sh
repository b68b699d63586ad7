#!/usr/bin/env bash
# A full disk loses nothing and says why: `twin run` into a 1 MB tmpfs (in a mount
# namespace of the test's own, so that no root is needed) with less and less room left.
# Every run either writes all of its files or exits 2 naming "No space left on device"
# and leaves nothing in --out; the fullest disk fails, the emptiest succeeds.
set -euo pipefail
twin=$1
scenes=$2
exec unshare --user --map-root-user --mount bash -s "$twin" "$scenes" <<'INNER'
set -euo pipefail
twin=$1
scenes=$2
disk=$(mktemp -d)
log=$(mktemp)
trap 'umount "$disk" 2>/dev/null || true; rm -rf "$disk" "$log"' EXIT
mount -t tmpfs -o size=1m tmpfs "$disk"
failed=0 written=0
# free space from none up to 64 KiB, in 4 KiB steps
for free_kib in $(seq 0 4 64); do
  rm -rf "$disk"/*
  filler_kib=$(( $(df -k --output=avail "$disk" | tail -1) - free_kib ))
  [ "$filler_kib" -le 0 ] || head -c "$((filler_kib * 1024))" /dev/zero > "$disk/filler" 2>/dev/null || true
  set +e
  "$twin" run "$scenes/paper_section6.yaml" --out "$disk/out" > "$log" 2>&1
  code=$?
  set -e
  if [ "$code" -eq 0 ]; then
    for f in samples.csv summary.json; do
      [ -s "$disk/out/$f" ] || { echo "free $free_kib KiB: exit 0 without $f"; exit 1; }
    done
    written=$((written + 1))
  else
    [ "$code" -eq 2 ] || { echo "free $free_kib KiB: exit $code: $(cat "$log")"; exit 1; }
    grep -q "No space left on device" "$log" || { echo "free $free_kib KiB: no reason given: $(cat "$log")"; exit 1; }
    if [ -e "$disk/out" ] && [ -n "$(ls -A "$disk/out")" ]; then
      echo "free $free_kib KiB: left behind: $(ls -A "$disk/out")"; exit 1
    fi
    failed=$((failed + 1))
  fi
done
[ "$failed" -gt 0 ] || { echo "no run failed: the disk was never full"; exit 1; }
[ "$written" -gt 0 ] || { echo "no run succeeded: the disk was never roomy enough"; exit 1; }
echo "full disk: $failed runs refused with ENOSPC and nothing left, $written written whole"
INNER
