#!/usr/bin/env bash
# A throwaway single-node Slurm on this machine, for tests: munged with a generated key, slurmctld
# and slurmd as the current user, every file under DIR (no systemd, no /etc changes).
#   slurm_single_node.sh start DIR   # writes DIR/slurm.conf, starts the daemons, waits for an idle node
#   slurm_single_node.sh stop DIR    # stops the daemons it started (by their pid files)
# Clients find the cluster through SLURM_CONF=DIR/slurm.conf. Needs Debian's slurm-wlm and munge.
set -euo pipefail
action=${1:?usage: slurm_single_node.sh start|stop DIR}
dir=${2:?usage: slurm_single_node.sh start|stop DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
node=texgrid-node

stop_pid_file() {
  local file=$1
  [ -f "$file" ] || return 0
  local pid
  pid=$(cat "$file")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

if [ "$action" = stop ]; then
  [ -f "$dir/slurm.conf" ] && SLURM_CONF="$dir/slurm.conf" scancel --me >/dev/null 2>&1 || true
  stop_pid_file "$dir/run/slurmd.pid"
  stop_pid_file "$dir/run/slurmctld.pid"
  stop_pid_file "$dir/run/munged.pid"
  exit 0
fi
[ "$action" = start ] || { echo "slurm_single_node.sh: unknown action '$action' (start|stop)" >&2; exit 2; }

for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null 2>&1 || [ -x "/usr/sbin/$tool" ] ||
    { echo "slurm_single_node.sh: $tool not found (apt-get install slurm-wlm munge)" >&2; exit 3; }
done
PATH="$PATH:/usr/sbin"
mkdir -p "$dir/munge" "$dir/spool/ctld" "$dir/spool/d" "$dir/log" "$dir/run"
chmod 700 "$dir/munge"

# munge: a fresh key, its own socket
key="$dir/munge/munge.key"
[ -f "$key" ] || { dd if=/dev/urandom of="$key" bs=1024 count=1 status=none; chmod 400 "$key"; }
socket="$dir/munge/munge.socket"
munged --force --key-file="$key" --socket="$socket" --pid-file="$dir/run/munged.pid" \
  --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"

# free ports near a pid-derived base, so that two clusters on one machine do not collide
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
base=$(( 20000 + ($$ % 4000) * 2 ))
while ! port_free "$base" || ! port_free $((base + 1)); do base=$((base + 2)); done

user=$(id -un)
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
cat > "$dir/slurm.conf" <<CONF
ClusterName=texgrid-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
MinJobAge=600
DefMemPerCPU=$(( mem_mb / cpus ))
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$(hostname -s) CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=texgrid Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"

slurmctld -c -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$node"
for _ in $(seq 120); do
  state=$(sinfo --noheader --nodes="$node" --format=%T 2>/dev/null || true)
  if [ "$state" = idle ]; then
    echo "slurm_single_node.sh: $node idle; SLURM_CONF=$SLURM_CONF" >&2
    exit 0
  fi
  sleep 0.5
done
echo "slurm_single_node.sh: $node not idle after 60 s (state '${state:-none}'); logs in $dir/log" >&2
tail -n 20 "$dir/log/"*.log >&2 || true
"$0" stop "$dir"
exit 1
