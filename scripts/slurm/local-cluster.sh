#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, everything in one folder (docs/scaling.md):
#   scripts/slurm/local-cluster.sh start DIR   munged, slurmctld and slurmd with DIR/slurm.conf; waits until the
#                                               node is idle; prints `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm/local-cluster.sh stop DIR    stops the daemons whose pid files are in DIR
# The cluster has its own munge key and socket, its own ports, state and logs in DIR, so it touches neither
# /etc/slurm nor /etc/munge nor a cluster already running here. It needs root (slurmd starts the jobs) and
# Debian's slurmctld, slurmd, slurm-client and munge (scripts/install-deps.sh). Keep DIR short: the munge
# socket's path must fit in 107 bytes.
# Exit codes: 0 done; 3 this machine lacks what the cluster needs (not root, packages missing; the reason is
# printed); 4 a daemon did not start (its log's tail is printed); 2 bad arguments.
set -euo pipefail

usage() { echo "usage: local-cluster.sh start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
dir=$2
cannot() { echo "local-cluster.sh: cannot start a Slurm cluster here: $*" >&2; exit 3; }
failed() { echo "local-cluster.sh: $*" >&2; exit 4; }

# Kills the process of a pid file when it still runs the program named (a reused pid is left alone).
stop_pidfile() {
  local file=$1 name=$2 pid
  [ -f "$file" ] || return 0
  pid=$(cat "$file" 2>/dev/null || true)
  if [[ "$pid" =~ ^[0-9]+$ ]] && [ "$(cat /proc/"$pid"/comm 2>/dev/null)" = "$name" ]; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do [ -d /proc/"$pid" ] && [ "$(cat /proc/"$pid"/stat 2>/dev/null | cut -d' ' -f3)" != Z ] || break; sleep 0.1; done
    if [ -d /proc/"$pid" ] && [ "$(cat /proc/"$pid"/stat 2>/dev/null | cut -d' ' -f3)" != Z ]; then kill -9 "$pid" 2>/dev/null || true; fi
  fi
  rm -f "$file"
}

stop_cluster() {
  [ -d "$dir" ] || return 0
  stop_pidfile "$dir/slurmd.pid" slurmd
  stop_pidfile "$dir/slurmctld.pid" slurmctld
  stop_pidfile "$dir/munge/munged.pid" munged
}

if [ "$cmd" = stop ]; then
  stop_cluster
  exit 0
fi
[ "$cmd" = start ] || usage

[ "$(id -u)" -eq 0 ] || cannot "not root (slurmd must run as root to start jobs)"
for p in munged munge slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null || cannot "$p not installed (scripts/install-deps.sh installs slurmctld slurmd slurm-client munge)"
done
getent passwd munge >/dev/null || cannot "no munge user (the munge package creates it)"
mkdir -p "$dir"
dir=$(realpath "$dir")
[ ${#dir} -le 80 ] || cannot "DIR $dir is too long for munge's socket path; use a shorter one"
[ ! -e "$dir/slurmctld.pid" ] || failed "$dir/slurmctld.pid exists: a cluster may be running there (stop it first)"
# munged runs as the munge user, which must be able to reach DIR (mktemp -d makes folders only root can enter).
su -s /bin/sh munge -c "test -x '$dir'" || failed "the munge user cannot enter $dir: make it and its parents searchable (chmod o+x)"

# munge: its own key and socket, run as the munge user, which must own its folder (munged checks that).
mkdir -p "$dir/munge" "$dir/ctld" "$dir/slurmd"
chmod 755 "$dir" "$dir/munge"
dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chown -R munge: "$dir/munge"
chmod 400 "$dir/munge/munge.key"
sock="$dir/munge/munge.socket"
su -s /bin/sh munge -c "munged --socket='$sock' --key-file='$dir/munge/munge.key' --log-file='$dir/munge/munged.log' \
  --pid-file='$dir/munge/munged.pid' --seed-file='$dir/munge/munged.seed'" ||
  failed "munged did not start: $(tail -n 3 "$dir/munge/munged.log" 2>/dev/null)"
munge -S "$sock" -n | unmunge -S "$sock" >/dev/null || { stop_cluster; failed "munge -n | unmunge failed"; }

# Two free TCP ports next to each other (bash's /dev/tcp: a refused connection means nobody listens).
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
port=0
for _ in $(seq 50); do
  p=$((20000 + RANDOM % 20000))
  if port_free "$p" && port_free $((p + 1)); then port=$p; break; fi
done
[ "$port" -ne 0 ] || { stop_cluster; failed "no free TCP ports found"; }

host=$(hostname -s)
cat > "$dir/slurm.conf" <<CONF
# Written by scripts/slurm/local-cluster.sh: a one-node cluster in $dir
ClusterName=graspbench
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
# cgroup process tracking does not work in every container; these need nothing from the kernel.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/slurmd
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
# Stop what started when the rest fails.
trap 'echo "local-cluster.sh: start failed; stopping" >&2; stop_cluster' ERR
slurmctld -f "$SLURM_CONF" || { trap - ERR; stop_cluster; failed "slurmctld did not start: $(tail -n 3 "$dir/slurmctld.log" 2>/dev/null)"; }
slurmd -f "$SLURM_CONF" || { trap - ERR; stop_cluster; failed "slurmd did not start: $(tail -n 3 "$dir/slurmd.log" 2>/dev/null)"; }
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
trap - ERR
if [ "$state" != idle ]; then
  stop_cluster
  failed "the node did not become idle in 30 s (state '$state'): $(tail -n 3 "$dir/slurmd.log" "$dir/slurmctld.log" 2>/dev/null)"
fi
echo "export SLURM_CONF=$SLURM_CONF"
