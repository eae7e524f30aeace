#!/usr/bin/env bash
# gambench run --executor slurm against a real single-node Slurm that this script
# starts on localhost (munged, slurmctld, slurmd from Debian's munge and slurm-wlm
# packages, with their own slurm.conf, state, spool, socket and ports in a scratch
# folder) and stops by the PIDs it started. The smoke ablation through Slurm must give
# the same table as the local executor, and a second call must submit nothing.
set -euo pipefail
gambench="$1"
experiment="$2"
for program in munged slurmctld slurmd sbatch squeue scontrol flock; do
  command -v "$program" > /dev/null || [ -x "/usr/sbin/$program" ] ||
    { echo "FAIL: $program not found; scripts/setup installs munge, slurmctld, slurmd and slurm-client" >&2; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "FAIL: starting a private Slurm needs root (slurmd runs jobs as their user)" >&2; exit 1; }

work="$(mktemp -d)"
chmod 755 "$work"
pids=()
stop_cluster() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
  done
  rm -rf "$work"
}
trap stop_cluster EXIT

# munged refuses to run as root ("Logfile is insecure"): it runs as munge, with a
# socket of its own so an installed munged (if any) is not disturbed.
mkdir -p "$work/munge" "$work/state" "$work/spool"
chown munge:munge "$work/munge"
[ -f /etc/munge/munge.key ] || mungekey -c
runuser -u munge -- /usr/sbin/munged --socket="$work/munge/munge.socket" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" --key-file=/etc/munge/munge.key
pids+=("$(cat "$work/munge/munged.pid")")

# Two ports nothing listens on.
free_port() {
  local port
  while :; do
    port=$((20000 + RANDOM % 40000))
    (echo > "/dev/tcp/127.0.0.1/$port") 2> /dev/null || { echo "$port"; return; }
  done
}
controller_port="$(free_port)"
node_port="$(free_port)"
while [ "$node_port" = "$controller_port" ]; do node_port="$(free_port)"; done
host="$(hostname -s)"
cat > "$work/slurm.conf" <<EOF
ClusterName=gambench-test
SlurmctldHost=$host
SlurmctldPort=$controller_port
SlurmdPort=$node_port
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=3600
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
/usr/sbin/slurmctld -f "$SLURM_CONF"
for _ in $(seq 1 50); do [ -s "$work/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/slurmctld.pid")")
/usr/sbin/slurmd -f "$SLURM_CONF"
for _ in $(seq 1 50); do [ -s "$work/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 1 100); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T | grep -q idle || { echo "FAIL: the node never became idle"; tail "$work"/*.log; exit 1; }

common=(--smoke)
"$gambench" run "$experiment" "${common[@]}" --executor slurm --cache "$work/slurm-cache" \
  --results "$work/slurm-results" > "$work/slurm.out" 2> "$work/slurm.err" ||
  { echo "FAIL: the Slurm run failed"; cat "$work/slurm.err"; exit 1; }
grep -q "submitted Slurm job" "$work/slurm.err" || { echo "FAIL: nothing was submitted"; cat "$work/slurm.err"; exit 1; }
"$gambench" run "$experiment" "${common[@]}" --jobs 2 --cache "$work/local-cache" \
  --results "$work/local-results" > "$work/local.out" 2> "$work/local.err" ||
  { echo "FAIL: the local run failed"; cat "$work/local.err"; exit 1; }

name="$(basename "$experiment" .toml)-smoke"
if ! diff "$work/local-results/$name/table.csv" "$work/slurm-results/$name/table.csv"; then
  echo "FAIL: the Slurm table differs from the local one"; exit 1
fi
echo "the Slurm and local tables agree: $(($(wc -l < "$work/slurm-results/$name/table.csv") - 1)) rows"

"$gambench" run "$experiment" "${common[@]}" --executor slurm --cache "$work/slurm-cache" \
  --results "$work/slurm-results" > /dev/null 2> "$work/again.err" || { cat "$work/again.err"; exit 1; }
if grep -q "submitted Slurm job" "$work/again.err"; then echo "FAIL: a finished run submitted again"; exit 1; fi
grep -q "cells already finished" "$work/again.err" || { cat "$work/again.err"; exit 1; }
echo "a second call submitted nothing"
