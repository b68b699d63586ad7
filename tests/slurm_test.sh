#!/usr/bin/env bash
# A one-node Slurm cluster of this machine (Debian's slurm-wlm and munge), started as
# this test's own processes: munged, slurmctld and slurmd with their state, spool, logs,
# pid files and munge socket under a temporary folder, on two free ports. Through
# scripts/slurm/submit.sh it runs a 4-shard bench of scenes/bench_nipvss_fast.yaml whose
# merged results.json equals one unsharded run's byte for byte; then one in which a
# task fails (its shard folder cannot be made), whose merge job names that shard with its
# exit status and log, and which `submit.sh --retry` completes. The daemons are stopped
# by their pids whatever happens.
set -euo pipefail
twin=$1
src=$2
work=$(mktemp -d /tmp/twin-slurm.XXXXXX)
# munged refuses a socket in a folder others cannot search
chmod 755 "$work"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for _ in $(seq 50); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -9 "$p" 2> /dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$work"/log/*; do echo "--- $f" && tail -n 20 "$f"; done
  exit 1
}
# waits up to $2 seconds for the command $1 to succeed
within() {
  local deadline=$((SECONDS + $2))
  until eval "$1"; do
    [ "$SECONDS" -lt "$deadline" ] || return 1
    sleep 0.5
  done
}

mkdir -p "$work"/{munge,state,spool,log}
mungekey -c -k "$work/munge/munge.key"
munged -F --socket="$work/munge/socket" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --seed-file="$work/munge/seed" --log-file="$work/log/munged.log" > "$work/log/munged.out" 2>&1 &
pids+=($!)
within "[ -S '$work/munge/socket' ]" 10 || fail "munged did not open its socket within 10 s"

read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
memory_mb=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
cat > "$work/slurm.conf" << CONF
ClusterName=twintest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$host CPUs=$(nproc) RealMemory=$memory_mb State=UNKNOWN
PartitionName=twin Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
within "sinfo -h -o %t 2> /dev/null | grep -qx idle" 30 || fail "the node did not come up within 30 s"

submit=$src/scripts/slurm/submit.sh
scene=$src/scenes/bench_nipvss_fast.yaml
opts=(--seeds 2 --no-plots --set 'bench.sweep={axes: [{key: delay_scale, values: [1, 4]}], duration_s: 5}')
# the merge job of DIR's last submission, once it has left the queue
merged() {
  local out=$1 array merge
  read -r array merge < "$out/jobs"
  within "[ -z \"\$(squeue -h -j $merge 2> /dev/null)\" ]" 300 || fail "merge job $merge still queued after 300 s"
  cat "$out"/logs/merge-"$merge".log
}

"$submit" "$scene" --shards 4 --out "$work/run" --twin "$twin" "${opts[@]}" | tee "$work/submit.txt"
grep -Eq '^array=[0-9]+ merge=[0-9]+$' "$work/submit.txt" || fail "submit.sh did not print both job ids"
merged "$work/run"
"$twin" bench "$scene" --out "$work/ref" --jobs 1 "${opts[@]}" > /dev/null
cmp "$work/run/results.json" "$work/ref/results.json" || fail "the 4-shard Slurm bench differs from one run"
for i in 0 1 2 3; do grep -q "shard $i/4 exited 0" "$work/run/logs/shard-$i.log" || fail "no log of shard $i"; done

# a task that fails: a file where its shard's folder goes
mkdir -p "$work/fail/shards"
touch "$work/fail/shards/2"
"$submit" "$scene" --shards 4 --out "$work/fail" --twin "$twin" "${opts[@]}" > /dev/null
merged "$work/fail" > "$work/merge_fail.txt" || true
grep -q "shard 2/4 failed with exit status 2; log: $work/fail/logs/shard-2.log" "$work/merge_fail.txt" ||
  fail "the merge log does not name the failed shard: $(cat "$work/merge_fail.txt")"
[ ! -e "$work/fail/results.json" ] || fail "a bench with a failed shard was merged"
rm "$work/fail/shards/2"
"$submit" --retry "$work/fail" | tee "$work/retry.txt"
grep -q "shards 2 of 4" "$work/retry.txt" || fail "--retry did not resubmit only shard 2"
merged "$work/fail" > /dev/null
cmp "$work/fail/results.json" "$work/ref/results.json" || fail "the retried bench differs from one run"
echo "slurm: a 4-shard bench equals one run; a failed shard is named, retried alone and completes"
