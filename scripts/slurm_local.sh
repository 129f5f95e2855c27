#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, from Debian's packages (slurmctld, slurmd,
# munge), for the tests of `oqtools sweep --backend slurm` and for trying a sweep before a lab cluster.
#
#   scripts/slurm_local.sh up [--dir DIR] [--gpus N]   start munged, slurmctld and slurmd
#   scripts/slurm_local.sh env [--dir DIR]             print the export line for the client tools
#   scripts/slurm_local.sh status [--dir DIR]          which of its daemons are alive
#   scripts/slurm_local.sh down [--dir DIR]            stop them (only the processes it started)
#
# Everything lives in DIR (default $OQBENCH_SLURM_DIR, else /tmp/oqbench-slurm): slurm.conf, the
# munge key and socket, state, logs and one pid file per daemon. The cluster's own munge socket
# and ports (6917/6918 unless $OQBENCH_SLURM_PORT is set) keep it apart from a munged or Slurm the
# machine may already run. Client tools find it through SLURM_CONF:
#
#   eval "$(scripts/slurm_local.sh up)"      # or: export SLURM_CONF=DIR/slurm.conf
#
# `down` kills only the pids in DIR's pid files, and only while /proc says they are still the
# daemon it started. Needs root (slurmd runs jobs as their user; munged runs as the munge user).
# --gpus N adds GresTypes=gpu, Gres=gpu:N on the node and gres.conf File=/dev/nvidia0..N-1
# (Debian's Slurm has no NVML autodetect), so that `sbatch --gres=gpu:1` works.
set -euo pipefail

die() { echo "slurm_local.sh: error: $*" >&2; exit 2; }

cmd="${1:-}"
[[ -n "$cmd" ]] || die "usage: slurm_local.sh up|env|status|down [--dir DIR] [--gpus N]"
shift
dir="${OQBENCH_SLURM_DIR:-/tmp/oqbench-slurm}"
gpus=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --dir) dir="${2:?--dir needs a value}"; shift 2 ;;
    --gpus) gpus="${2:?--gpus needs a value}"; shift 2 ;;
    *) die "unknown option $1" ;;
  esac
done
[[ "$gpus" =~ ^[0-9]+$ ]] || die "--gpus $gpus: expected a number"
port="${OQBENCH_SLURM_PORT:-6917}"
conf="$dir/slurm.conf"
daemons=(munged slurmctld slurmd)

# The pid in DIR/<daemon>.pid if that process is alive and still runs <daemon>.
alive_pid() {
  local name="$1" pid
  pid="$(cat "$dir/$name.pid" 2>/dev/null || true)"
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  [[ -r "/proc/$pid/cmdline" ]] || return 1
  tr '\0' ' ' < "/proc/$pid/cmdline" | grep -q "$name" || return 1
  echo "$pid"
}

write_conf() {
  local host cpus mem
  host="$(hostname -s)"
  cpus="$(nproc)"
  mem="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
  local gres_node=""
  if [[ "$gpus" -gt 0 ]]; then
    gres_node=" Gres=gpu:$gpus"
    : > "$dir/gres.conf"
    for ((i = 0; i < gpus; i++)); do echo "NodeName=$host Name=gpu File=/dev/nvidia$i" >> "$dir/gres.conf"; done
  fi
  cat > "$conf" <<EOF
# Written by scripts/slurm_local.sh: a single-node cluster for oqbench's sweeps and tests.
ClusterName=oqbench-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,sched_interval=2
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
KillWait=30
$( [[ "$gpus" -gt 0 ]] && echo "GresTypes=gpu" )
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem$gres_node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munged() {
  mkdir -p "$dir/munge"
  if [[ ! -s "$dir/munge/munge.key" ]]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  fi
  setpriv --reuid munge --regid munge --init-groups test -x "$dir" \
    || die "$dir: the munge user cannot reach it (a parent folder is not world-executable); use --dir under /tmp"
  chown -R munge:munge "$dir/munge"
  chmod 755 "$dir/munge"  # the socket's folder: every client needs to reach it
  chmod 400 "$dir/munge/munge.key"
  # munged refuses a munge-owned key when run as root: run it as munge. setpriv execs, so the pid
  # of the background job is munged's own.
  setpriv --reuid munge --regid munge --init-groups \
    munged --foreground --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
    > /dev/null 2>&1 &
  echo $! > "$dir/munged.pid"
  for _ in $(seq 50); do [[ -S "$dir/munge/munge.socket" ]] && return 0; sleep 0.1; done
  die "munged did not start (see $dir/munge/munged.log)"
}

up() {
  [[ "$(id -u)" -eq 0 ]] || die "needs root (slurmd runs jobs as their user, munged as munge)"
  for tool in munged slurmctld slurmd sbatch squeue setpriv; do
    command -v "$tool" > /dev/null || die "$tool not found (apt-get install slurmctld slurmd slurm-client munge)"
  done
  for d in "${daemons[@]}"; do
    if alive_pid "$d" > /dev/null; then die "$d of $dir is already running; run down first"; fi
  done
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  chmod 755 "$dir" "$dir/log"
  write_conf
  export SLURM_CONF="$conf"
  start_munged
  slurmctld -D -f "$conf" > "$dir/log/slurmctld.out" 2>&1 &
  echo $! > "$dir/slurmctld.pid"
  slurmd -D -f "$conf" > "$dir/log/slurmd.out" 2>&1 &
  echo $! > "$dir/slurmd.pid"
  for _ in $(seq 100); do
    if sinfo -h -o "%t" 2> /dev/null | grep -qE "^(idle|mix|alloc)"; then
      echo "export SLURM_CONF=$conf"
      return 0
    fi
    sleep 0.2
  done
  down > /dev/null 2>&1 || true
  die "the node did not come up in 20 s (see $dir/log/)"
}

down() {
  local stopped=0
  for d in slurmd slurmctld munged; do
    if pid="$(alive_pid "$d")"; then
      kill "$pid" 2> /dev/null || true
      for _ in $(seq 50); do [[ -d "/proc/$pid" ]] || break; sleep 0.1; done
      [[ -d "/proc/$pid" ]] && kill -9 "$pid" 2> /dev/null || true
      echo "stopped $d ($pid)"
      stopped=$((stopped + 1))
    fi
    rm -f "$dir/$d.pid"
  done
  [[ "$stopped" -gt 0 ]] || echo "nothing of $dir was running"
}

status() {
  local rc=0
  for d in "${daemons[@]}"; do
    if pid="$(alive_pid "$d")"; then echo "$d: running ($pid)"; else echo "$d: stopped"; rc=1; fi
  done
  return $rc
}

case "$cmd" in
  up) up ;;
  env) echo "export SLURM_CONF=$conf" ;;
  status) status ;;
  down) down ;;
  *) die "unknown command $cmd (up, env, status, down)" ;;
esac
