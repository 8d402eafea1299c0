#!/usr/bin/env bash
# scripts/slurm-plan.sh against a real single-node Slurm (Debian's slurm-wlm and munge,
# started here as root, stopped at the end): a plan submitted as a job array must produce
# outputs byte-identical to the serial experiment's (stats.csv's seconds aside), and
# --collect must draw the figure. Label `slurm` (outside the default run:
# `scripts/test.sh --slurm` installs slurm-wlm and runs it).
#   slurm_plan.sh REVMESH WORKDIR
set -uo pipefail
revmesh=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
for tool in sbatch slurmctld slurmd munged; do
  command -v "$tool" >/dev/null || { echo "FAIL $tool not installed (scripts/setup.sh --slurm)"; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "FAIL starting slurmctld and slurmd needs root"; exit 1; }

# A private Slurm: its own config, state and spool directories and ports.
node=$(hostname -s)
conf=$work/slurm.conf
mkdir -p state spool log
cat >"$conf" <<CONF
ClusterName=revmesh-test
SlurmctldHost=$node
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
mkdir -p /run/munge
chown munge:munge /run/munge 2>/dev/null || true
pgrep -x munged >/dev/null || runuser -u munge -- /usr/sbin/munged --force || { echo "FAIL munged did not start"; exit 1; }
/usr/sbin/slurmctld -f "$conf" || { echo "FAIL slurmctld did not start: $(tail -n 3 log/slurmctld.log)"; exit 1; }
/usr/sbin/slurmd -f "$conf" || { echo "FAIL slurmd did not start: $(tail -n 3 log/slurmd.log)"; exit 1; }
stop() {
  scontrol shutdown >/dev/null 2>&1
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null
  done
  for _ in $(seq 20); do
    pgrep -f "slurm(ctld|d) -f $conf" >/dev/null || return 0
    sleep 0.5
  done
  pkill -9 -f "slurm(ctld|d) -f $conf"
}
trap stop EXIT
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -qE '^idle' && break
  sleep 1
done
sinfo -h -o %T | grep -qE '^idle' || { echo "FAIL the node never became idle: $(sinfo 2>&1)"; exit 1; }

failed=0
fail() { echo "FAIL $*"; failed=1; }
strip_seconds() { sed 's/,[^,]*$//' "$1"; }
name=3d-twist-angles
"$revmesh" experiment $name --out serial >serial.txt 2>/dev/null || fail "serial experiment exited $?"
"$revmesh" experiment $name --plan --out "$work/array" >plan.txt || fail "--plan exited $?"
job=$("$here/../../scripts/slurm-plan.sh" plan.txt --wait --output="$work/log/task-%a.out") ||
  fail "the job array failed: $(cat log/task-*.out 2>/dev/null | tail -n 5)"
echo "ok    job array $job: $(grep -c . plan.txt) tasks done"
"$revmesh" experiment $name --collect --out array >array.txt 2>/dev/null || fail "--collect exited $?"
[ -s array/angles.png ] || fail "--collect drew no figure"
for dir in serial/a[0-9]*; do
  sub=$(basename "$dir")
  cmp -s "$dir/final.vtu" "array/$sub/final.vtu" || fail "$sub: final.vtu differs"
  cmp -s <(strip_seconds "$dir/stats.csv") <(strip_seconds "array/$sub/stats.csv") ||
    fail "$sub: stats.csv differs beyond the seconds column"
done
[ "$failed" = 0 ] && echo "slurm_plan: all passed"
exit "$failed"
