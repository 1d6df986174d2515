#!/usr/bin/env bash
# A single-node Slurm cluster on localhost that lives in one folder (no systemd, no system
# service, nothing outside the folder): munged with its own key and socket, slurmctld and slurmd
# on free non-default ports, every pid, spool, state and log file inside the folder.
# Source this file, then:
#   local_slurm_start DIR   # starts munged, slurmctld, slurmd; exports SLURM_CONF; waits for the node
#   local_slurm_stop DIR    # stops every daemon started from DIR, by the pids in its pid files
# A failure to start is an error (return 1, with the daemons' logs on stderr), never a skip.

_local_slurm_log() { echo "local_slurm: $*" >&2; }

# A free TCP port on localhost (bound and released: not reserved, but good enough for a test).
_local_slurm_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

_local_slurm_dump_logs() {
  local dir="$1" f
  for f in "$dir"/munged.log "$dir"/slurmctld.log "$dir"/slurmd.log; do
    [ -f "$f" ] && { echo "----- $f (last 30 lines)" >&2; tail -n 30 "$f" >&2; }
  done
  return 0
}

local_slurm_start() {
  local dir="$1"
  local bin
  for bin in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
    if ! command -v "$bin" >/dev/null 2>&1 && [ ! -x "/usr/sbin/$bin" ]; then
      _local_slurm_log "$bin not found: scripts/setup installs slurm-wlm and munge"
      return 1
    fi
  done
  export PATH="$PATH:/usr/sbin"
  mkdir -p "$dir"/{munge,spool,state,log}
  chmod 700 "$dir" "$dir/munge"

  # munge: a random 1024-byte key readable by its owner only.
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  local sock="$dir/munge/munge.socket"
  munged --key-file="$dir/munge/munge.key" --socket="$sock" --pid-file="$dir/munged.pid" \
    --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed" --force \
    || { _local_slurm_log "munged did not start"; _local_slurm_dump_logs "$dir"; return 1; }

  local host cpus mem ctld_port d_port
  host="$(hostname -s)"
  cpus="$(nproc)"
  mem=$(( $(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo) / 2 ))  # RealMemory below the total
  ctld_port="$(_local_slurm_free_port)"
  d_port="$(_local_slurm_free_port)"
  while [ "$d_port" = "$ctld_port" ]; do d_port="$(_local_slurm_free_port)"; done
  cat > "$dir/slurm.conf" <<CONF
ClusterName=tausynth-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF" || { _local_slurm_log "slurmctld did not start"; _local_slurm_dump_logs "$dir"; return 1; }
  slurmd -f "$SLURM_CONF" || { _local_slurm_log "slurmd did not start"; _local_slurm_dump_logs "$dir"; return 1; }

  # The node is up when sinfo reports it idle (a few seconds).
  local i state=""
  for i in $(seq 1 120); do
    state="$(sinfo -h -N -o '%T' 2>/dev/null | head -n 1 || true)"
    [ "$state" = "idle" ] && { _local_slurm_log "node $host idle after ${i} polls (ports $ctld_port, $d_port)"; return 0; }
    sleep 0.5
  done
  _local_slurm_log "the node did not become idle within 60 s (state '$state')"
  _local_slurm_dump_logs "$dir"
  return 1
}

# Stop the daemons started from DIR (slurmd, slurmctld, munged), by their pid files only.
local_slurm_stop() {
  local dir="$1" name pid i
  for name in slurmd slurmctld munged; do
    [ -f "$dir/$name.pid" ] || continue
    pid="$(cat "$dir/$name.pid" 2>/dev/null || true)"
    [ -n "$pid" ] || continue
    kill -TERM "$pid" 2>/dev/null || continue
    for i in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
  done
  return 0
}
