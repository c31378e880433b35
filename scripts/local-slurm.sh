#!/usr/bin/env bash
# A single-node Slurm on this machine, for the tests and for trying `--executor slurm`
# without a cluster (../shared/notes/slurm.md): munged, slurmctld and slurmd started by
# hand (no systemd), their configuration, state and logs in one folder.
#
#   scripts/local-slurm.sh start [DIR]   # default build/slurm; prints `export SLURM_CONF=...`
#   scripts/local-slurm.sh stop  [DIR]   # stops the daemons it started (by their PID files)
#   scripts/local-slurm.sh status [DIR]
#
# Needs root (munged runs as user munge, the Slurm daemons as root) and Debian's
# slurmctld slurmd slurm-client munge packages (`make setup` installs them). With
# slurmdbd and mariadb-server installed too (`make setup` does), job accounting runs as on
# a cluster: a MariaDB of its own in DIR/mysql (port 3307, local only) behind slurmdbd, so
# that `sacct` answers.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cmd=${1:-status}
DIR=$(realpath -m "${2:-$ROOT/build/slurm}")
CONF="$DIR/slurm.conf"
HOST=$(hostname)
export SLURM_CONF="$CONF"

say() { echo "local-slurm: $*" >&2; }

write_conf() {
  mkdir -p "$DIR/state" "$DIR/spool" "$DIR/log"
  local cpus mem
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
  cat > "$CONF" <<CONF
ClusterName=local
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=5
AccountingStorageType=$ACCOUNTING
AccountingStorageHost=$HOST
AccountingStoragePort=6819
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/log/jobcomp.txt
MpiDefault=none
KillWait=10
MinJobAge=3600
NodeName=$HOST CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
}

running() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_all() {
  for d in slurmd slurmctld slurmdbd mysql; do
    if running "$DIR/$d.pid"; then kill "$(cat "$DIR/$d.pid")"; fi
  done
}

# a daemon that does not start: say which, show its log, and stop the others started
fail() {
  say "$1 did not start; logs in $DIR/log"
  for f in "$DIR/log/"*.log "$DIR/log/mysql.err"; do
    [ -f "$f" ] && { echo "== $f" >&2; tail -n 5 "$f" >&2; }
  done
  stop_all
  exit 1
}

have_accounting() { command -v slurmdbd >/dev/null && command -v mariadbd >/dev/null; }

start_accounting() {
  # a database of its own for slurmdbd (no grant tables: it listens on 127.0.0.1 only)
  mkdir -p "$DIR/mysql" "$DIR/log"
  if [ ! -d "$DIR/mysql/mysql" ]; then
    mariadb-install-db --no-defaults --datadir="$DIR/mysql" --user=root --skip-test-db \
      >"$DIR/log/mysql-install.log" 2>&1
  fi
  if ! running "$DIR/mysql.pid"; then
    mariadbd --no-defaults --datadir="$DIR/mysql" --socket="$DIR/mysql.sock" --port=3307 \
      --bind-address=127.0.0.1 --user=root --skip-grant-tables --pid-file="$DIR/mysql.pid" \
      --log-error="$DIR/log/mysql.err" >/dev/null 2>&1 &
    for _ in $(seq 1 60); do [ -S "$DIR/mysql.sock" ] && break; sleep 0.5; done
    [ -S "$DIR/mysql.sock" ] || fail mariadbd
  fi
  cat > "$DIR/slurmdbd.conf" <<DBD
AuthType=auth/munge
DbdHost=$HOST
DbdPort=6819
SlurmUser=root
LogFile=$DIR/log/slurmdbd.log
PidFile=$DIR/slurmdbd.pid
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=3307
StorageUser=root
StorageLoc=slurm_acct_db
DBD
  chmod 600 "$DIR/slurmdbd.conf"
  running "$DIR/slurmdbd.pid" || slurmdbd || fail slurmdbd
  for _ in $(seq 1 60); do
    sacctmgr -n list cluster >/dev/null 2>&1 && break; sleep 0.5
  done
  sacctmgr -i -Q add cluster local >/dev/null 2>&1 || true
}

start_munge() {
  # a munged that answers here: not merely one in the process table (a chroot sees the
  # host's processes, but not its socket)
  if munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown munge:munge /run/munge /var/lib/munge /var/log/munge
  su -s /bin/sh munge -c "munged --force" 2>/dev/null || runuser -u munge -- munged --force
}

case "$cmd" in
  start)
    [ "$(id -u)" = 0 ] || { say "needs root"; exit 1; }
    command -v slurmctld >/dev/null || { say "slurmctld missing: apt-get install slurmctld slurmd slurm-client munge"; exit 1; }
    getent hosts "$HOST" >/dev/null || echo "127.0.0.1 $HOST" >> /etc/hosts
    ACCOUNTING=accounting_storage/none
    have_accounting && ACCOUNTING=accounting_storage/slurmdbd
    write_conf
    start_munge
    [ "$ACCOUNTING" = accounting_storage/none ] || start_accounting
    running "$DIR/slurmctld.pid" || slurmctld || fail slurmctld
    running "$DIR/slurmd.pid" || slurmd || fail slurmd
    for _ in $(seq 1 60); do
      state=$(sinfo -h -o %T 2>/dev/null | head -1 || true)
      case "$state" in idle|mixed|allocated) say "node $HOST $state"; echo "export SLURM_CONF=$CONF"; exit 0;; esac
      sleep 0.5
    done
    fail "the node $HOST"
    ;;
  stop)
    stop_all
    say "stopped"
    ;;
  status)
    if running "$DIR/slurmctld.pid" && running "$DIR/slurmd.pid"; then
      sinfo; echo "export SLURM_CONF=$CONF"
    else
      say "not running"; exit 1
    fi
    ;;
  *) say "usage: $0 start|stop|status [DIR]"; exit 2 ;;
esac
