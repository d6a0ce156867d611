#!/usr/bin/env bash
# A private single-node Slurm cluster on localhost, for the study tests.
#
#   scripts/slurm-local.sh start  STATE_DIR   start munged + slurmctld + slurmd, wait until the
#                                             node is idle, print the lines to source
#   scripts/slurm-local.sh stop   STATE_DIR   cancel jobs, stop the daemons it started, wait
#   scripts/slurm-local.sh status STATE_DIR   exit 0 if all three daemons run (and show sinfo),
#                                             1 if only some run, 3 if none
#   scripts/slurm-local.sh restart STATE_DIR  stop (whatever is left, e.g. after an aborted
#                                             test run), then start
#
# Everything lives in STATE_DIR: its own munge key, socket, pid, log and seed files, the
# generated slurm.conf, state save and spool dirs, pid and log files, and env.sh (the same
# lines `start` prints). Ports are picked free on 127.0.0.1, so clusters in different
# STATE_DIRs can run at once and never touch a system munged or /etc/slurm.
# Usage from a shell or a test:   eval "$(scripts/slurm-local.sh start "$dir")"
# Needs root (SlurmUser=root) and the Debian packages slurm-wlm and munge
# (scripts/install-deps.sh). Progress and errors go to stderr, exports to stdout.
# On any failure it says why (with the daemon's log tail), stops what it started, exits 1.
# Env: SLURM_LOCAL_TIMEOUT (seconds to wait for each stage, default 60).
set -uo pipefail

PROG="slurm-local"
TIMEOUT="${SLURM_LOCAL_TIMEOUT:-60}"
CLUSTER_NAME="evgrid-local"
PARTITION="debug"

log() { echo "$PROG: $*" >&2; }
die() { echo "$PROG: ERROR: $*" >&2; exit 1; }

usage() {
  cat >&2 <<EOF
usage: $0 start|stop|status|restart STATE_DIR
  start   start a private single-node Slurm cluster in STATE_DIR and print 'export SLURM_CONF=...'
  stop    stop the daemons started in STATE_DIR (by their pid files) and wait for them
  status  exit 0 if munged, slurmctld and slurmd of STATE_DIR all run (1: some, 3: none)
  restart stop whatever runs in STATE_DIR, then start
EOF
  exit 2
}

[ $# -eq 2 ] || usage
CMD="$1"
STATE_DIR="$2"
[ -n "$STATE_DIR" ] || usage
case "$STATE_DIR" in /*) ;; *) STATE_DIR="$PWD/$STATE_DIR" ;; esac
STATE_DIR="${STATE_DIR%/}"
case "$STATE_DIR" in
  *[[:space:]\#\"\']*) echo "$PROG: ERROR: STATE_DIR '$STATE_DIR' has a space, quote or '#': slurm.conf cannot hold such paths" >&2; exit 2 ;;
esac

MUNGE_DIR="$STATE_DIR/munge"
MUNGE_KEY="$MUNGE_DIR/munge.key"
MUNGE_SOCKET="$MUNGE_DIR/munge.socket"
MUNGE_PID="$MUNGE_DIR/munged.pid"
MUNGE_LOG="$MUNGE_DIR/munged.log"
MUNGE_SEED="$MUNGE_DIR/munged.seed"
SLURM_CONF_FILE="$STATE_DIR/slurm.conf"
CTLD_STATE="$STATE_DIR/slurmctld-state"
SPOOL="$STATE_DIR/slurmd-spool"
LOG_DIR="$STATE_DIR/log"
RUN_DIR="$STATE_DIR/run"
CTLD_PID="$RUN_DIR/slurmctld.pid"
SLURMD_PID="$RUN_DIR/slurmd.pid"
CTLD_LOG="$LOG_DIR/slurmctld.log"
SLURMD_LOG="$LOG_DIR/slurmd.log"
ENV_FILE="$STATE_DIR/env.sh"

# pid from a pid file if that process is alive and is the expected program, else empty
live_pid() {  # pidfile progname
  local pidfile="$1" prog="$2" pid="" comm="" line
  { read -r pid <"$pidfile"; } 2>/dev/null || return 0
  pid="${pid//[!0-9]/}"
  [ -n "$pid" ] || return 0
  { read -r comm <"/proc/$pid/comm"; } 2>/dev/null || return 0
  [ "$comm" = "$prog" ] || return 0   # the pid was reused by another program
  # a zombie (exited, not yet reaped) does not count
  while read -r line; do
    case "$line" in State:*Z*) return 0 ;; State:*) break ;; esac
  done 2>/dev/null <"/proc/$pid/status"
  echo "$pid"
}

show_log() {  # file label
  local f="$1" label="$2"
  if [ -s "$f" ]; then
    echo "---- last lines of $label ($f) ----" >&2
    tail -n 25 "$f" >&2
    echo "----" >&2
  else
    echo "---- $label ($f): empty or missing ----" >&2
  fi
}

show_all_logs() {
  show_log "$MUNGE_LOG" "munged log"
  show_log "$LOG_DIR/munged.stderr" "munged stderr"
  show_log "$CTLD_LOG" "slurmctld log"
  show_log "$LOG_DIR/slurmctld.stderr" "slurmctld stderr"
  show_log "$SLURMD_LOG" "slurmd log"
  show_log "$LOG_DIR/slurmd.stderr" "slurmd stderr"
}

# stop one daemon by pid file: TERM, wait, then KILL
stop_daemon() {  # pidfile progname
  local pidfile="$1" prog="$2" pid i
  pid="$(live_pid "$pidfile" "$prog")"
  if [ -z "$pid" ]; then
    rm -f "$pidfile"
    return 0
  fi
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 200; i++)); do          # 20 s
    [ -n "$(live_pid "$pidfile" "$prog")" ] || break
    sleep 0.1
  done
  if [ -n "$(live_pid "$pidfile" "$prog")" ]; then
    log "$prog (pid $pid) did not exit after SIGTERM in 20 s, sending SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
    for ((i = 0; i < 50; i++)); do
      [ -n "$(live_pid "$pidfile" "$prog")" ] || break
      sleep 0.1
    done
  fi
  if [ -n "$(live_pid "$pidfile" "$prog")" ]; then
    log "ERROR: $prog (pid $pid) is still running"
    return 1
  fi
  rm -f "$pidfile"
  return 0
}

# slurmstepd (and job processes) that slurmd of this STATE_DIR started: they carry our
# SLURM_CONF in their environment
cluster_job_pids() {
  local p comm
  for p in /proc/[0-9]*; do
    comm=""
    { read -r comm <"$p/comm"; } 2>/dev/null || continue   # a builtin: forks are slow here
    [ "$comm" = slurmstepd ] || continue
    if tr '\0' '\n' 2>/dev/null <"$p/environ" | grep -qxF "SLURM_CONF=$SLURM_CONF_FILE"; then
      echo "${p#/proc/}"
    fi
  done
}

stop_all() {
  local rc=0 pids i
  if [ -n "$(live_pid "$CTLD_PID" slurmctld)" ] && [ -f "$SLURM_CONF_FILE" ]; then
    # cancel whatever still runs so no job outlives the cluster
    SLURM_CONF="$SLURM_CONF_FILE" timeout 10 scancel --quiet --partition="$PARTITION" >/dev/null 2>&1 || true
  fi
  stop_daemon "$SLURMD_PID" slurmd || rc=1
  # job steps left behind (e.g. slurmd was already gone): end them too
  pids="$(cluster_job_pids)"
  if [ -n "$pids" ]; then
    # shellcheck disable=SC2086
    kill -TERM $pids 2>/dev/null || true
    for ((i = 0; i < 50; i++)); do
      [ -n "$(cluster_job_pids)" ] || break
      sleep 0.1
    done
    pids="$(cluster_job_pids)"
    # shellcheck disable=SC2086
    [ -z "$pids" ] || kill -KILL $pids 2>/dev/null || true
  fi
  stop_daemon "$CTLD_PID" slurmctld || rc=1
  stop_daemon "$MUNGE_PID" munged || rc=1
  rm -f "$MUNGE_SOCKET" "$MUNGE_SOCKET.lock"
  return $rc
}

fail_start() {
  echo "$PROG: ERROR: $*" >&2
  show_all_logs
  log "stopping what was started in $STATE_DIR"
  stop_all || true
  exit 1
}

# a TCP port nobody listens on, from a range away from the usual services
pick_port() {  # exclude...
  local used port try
  used="$(ss -Htanl 2>/dev/null | awk '{print $4}' | sed 's/.*://' | sort -u)"
  for ((try = 0; try < 200; try++)); do
    port=$((20000 + (RANDOM * 32768 + RANDOM) % 30000))
    if grep -qx "$port" <<<"$used"; then continue; fi
    local ex clash=0
    for ex in "$@"; do [ "$ex" = "$port" ] && clash=1; done
    [ $clash -eq 0 ] || continue
    # a connect that succeeds means something listens there after all
    if (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then continue; fi
    echo "$port"
    return 0
  done
  return 1
}

print_exports() {
  cat <<EOF
export SLURM_CONF=$SLURM_CONF_FILE
EOF
}

wait_for() {  # seconds description command...
  local secs="$1" deadline
  shift 2   # $2 only names what is awaited, for the reader
  deadline=$((SECONDS + secs))
  while ! "$@" >/dev/null 2>&1; do
    if [ $SECONDS -ge $deadline ]; then return 1; fi
    sleep 0.5
  done
  return 0
}

do_status() {
  local m c d
  m="$(live_pid "$MUNGE_PID" munged)"
  c="$(live_pid "$CTLD_PID" slurmctld)"
  d="$(live_pid "$SLURMD_PID" slurmd)"
  say() { if [ -n "$2" ]; then echo "$1 running (pid $2)"; else echo "$1 not running"; fi; }
  say "munged:   " "$m"
  say "slurmctld:" "$c"
  say "slurmd:   " "$d"
  if [ -n "$m" ] && [ -n "$c" ] && [ -n "$d" ]; then
    SLURM_CONF="$SLURM_CONF_FILE" timeout 10 sinfo -N -o '%N %P %t %c %m' 2>&1 || true
    exit 0
  fi
  [ -z "$m$c$d" ] && exit 3
  exit 1
}

do_stop() {
  if [ -z "$(live_pid "$MUNGE_PID" munged)$(live_pid "$CTLD_PID" slurmctld)$(live_pid "$SLURMD_PID" slurmd)" ]; then
    log "nothing running in $STATE_DIR"
    stop_all >/dev/null 2>&1 || true   # removes stale pid files and sockets
    exit 0
  fi
  if stop_all; then
    log "stopped the cluster in $STATE_DIR"
    exit 0
  fi
  die "could not stop every daemon of $STATE_DIR"
}

node_state() {
  SLURM_CONF="$SLURM_CONF_FILE" timeout 10 sinfo -h -N -n "$NODE" -o '%T' 2>/dev/null | head -n 1
}

do_start() {
  local b m c d
  [ "$(id -u)" -eq 0 ] || die "must run as root (the cluster runs with SlurmUser=root); uid is $(id -u)"
  for b in munged munge unmunge slurmctld slurmd sinfo scontrol scancel ss timeout setsid; do
    if ! command -v "$b" >/dev/null 2>&1 && [ ! -x "/usr/sbin/$b" ]; then
      die "'$b' not found: install the Debian packages slurm-wlm, munge and iproute2 (scripts/install-deps.sh)"
    fi
  done
  PATH="$PATH:/usr/sbin:/sbin"

  m="$(live_pid "$MUNGE_PID" munged)"
  c="$(live_pid "$CTLD_PID" slurmctld)"
  d="$(live_pid "$SLURMD_PID" slurmd)"
  if [ -n "$m$c$d" ]; then
    die "a cluster is already running in $STATE_DIR (munged:${m:-none} slurmctld:${c:-none} slurmd:${d:-none}); run '$0 stop $STATE_DIR' first"
  fi

  mkdir -p "$STATE_DIR" "$MUNGE_DIR" "$CTLD_STATE" "$SPOOL" "$LOG_DIR" "$RUN_DIR" ||
    die "cannot create directories under $STATE_DIR"
  chmod 0755 "$MUNGE_DIR"   # munged wants its socket dir searchable by all
  # stale files from an earlier run; job and node state of an earlier run is dropped
  rm -rf "${CTLD_STATE:?}"/* "${SPOOL:?}"/*
  rm -f "$MUNGE_SOCKET" "$MUNGE_SOCKET.lock" "$MUNGE_PID" "$CTLD_PID" "$SLURMD_PID" "$ENV_FILE"
  : >"$MUNGE_LOG"; : >"$CTLD_LOG"; : >"$SLURMD_LOG"
  : >"$LOG_DIR/munged.stderr"; : >"$LOG_DIR/slurmctld.stderr"; : >"$LOG_DIR/slurmd.stderr"

  # ---- munge: a private key and socket ----
  if [ ! -s "$MUNGE_KEY" ]; then
    if command -v mungekey >/dev/null 2>&1; then
      mungekey --create --keyfile="$MUNGE_KEY" >>"$LOG_DIR/munged.stderr" 2>&1 ||
        fail_start "mungekey could not create $MUNGE_KEY"
    else
      dd if=/dev/urandom of="$MUNGE_KEY" bs=1024 count=1 status=none ||
        fail_start "could not create $MUNGE_KEY"
    fi
  fi
  chmod 0600 "$MUNGE_KEY"
  log "starting munged (socket $MUNGE_SOCKET)"
  # --force: the state dir may sit below a world-writable sticky dir such as /tmp
  setsid munged --force --key-file="$MUNGE_KEY" --socket="$MUNGE_SOCKET" \
    --pid-file="$MUNGE_PID" --log-file="$MUNGE_LOG" --seed-file="$MUNGE_SEED" \
    </dev/null >>"$LOG_DIR/munged.stderr" 2>&1 ||
    fail_start "munged failed to start"
  wait_for "$TIMEOUT" "munge" bash -c \
    "munge -n -S '$MUNGE_SOCKET' | unmunge -S '$MUNGE_SOCKET'" ||
    fail_start "munged does not answer on $MUNGE_SOCKET after ${TIMEOUT}s"

  # ---- slurm.conf ----
  local host cpuline cpus boards sockets cores threads mem port_ctld port_d
  host="$(hostname -s 2>/dev/null || hostname)"
  [ -n "$host" ] || fail_start "cannot tell this machine's host name"
  NODE="$host"
  cpuline="$(slurmd -C 2>/dev/null | head -n 1)"
  field() { sed -n "s/.* $1=\([0-9]*\).*/\1/p" <<<" $cpuline"; }
  cpus="$(field CPUs)"; boards="$(field Boards)"; sockets="$(field SocketsPerBoard)"
  cores="$(field CoresPerSocket)"; threads="$(field ThreadsPerCore)"; mem="$(field RealMemory)"
  [ -n "$cpus" ] || cpus="$(nproc)"
  [ -n "$mem" ] || mem="$(free -m | awk '/^Mem:/{print $2}')"
  local topo="CPUs=$cpus"
  if [ -n "$boards" ] && [ -n "$sockets" ] && [ -n "$cores" ] && [ -n "$threads" ]; then
    topo="CPUs=$cpus Boards=$boards SocketsPerBoard=$sockets CoresPerSocket=$cores ThreadsPerCore=$threads"
  fi
  port_ctld="$(pick_port)" || fail_start "no free TCP port found for slurmctld"
  port_d="$(pick_port "$port_ctld")" || fail_start "no free TCP port found for slurmd"

  cat >"$SLURM_CONF_FILE" <<EOF
# Generated by scripts/slurm-local.sh for a private single-node cluster; do not edit.
ClusterName=$CLUSTER_NAME
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port_ctld
SlurmdPort=$port_d
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
# CPUs only: the default CR_Core_Memory would give each job the whole node's memory
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=60
MessageTimeout=10
KillWait=5
MailProg=/bin/true
MinJobAge=300
InactiveLimit=0
StateSaveLocation=$CTLD_STATE
SlurmdSpoolDir=$SPOOL
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$CTLD_LOG
SlurmdLogFile=$SLURMD_LOG
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$STATE_DIR/plugstack.conf
NodeName=$host NodeAddr=127.0.0.1 $topo RealMemory=$mem State=UNKNOWN
PartitionName=$PARTITION Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$STATE_DIR/plugstack.conf"   # no SPANK plugins: /etc/slurm's stays out of it
  export SLURM_CONF="$SLURM_CONF_FILE"

  # ---- slurmctld ----
  log "starting slurmctld (port $port_ctld)"
  # -c: a clean start, nothing recovered from an earlier run in this STATE_DIR
  setsid slurmctld -c -f "$SLURM_CONF_FILE" </dev/null >>"$LOG_DIR/slurmctld.stderr" 2>&1 ||
    fail_start "slurmctld failed to start"
  wait_for "$TIMEOUT" "slurmctld" bash -c "timeout 10 scontrol ping | grep -q 'is UP'" ||
    fail_start "slurmctld does not answer on 127.0.0.1:$port_ctld after ${TIMEOUT}s"

  # ---- slurmd ----
  log "starting slurmd (node $host, port $port_d, $topo RealMemory=$mem)"
  setsid slurmd -f "$SLURM_CONF_FILE" </dev/null >>"$LOG_DIR/slurmd.stderr" 2>&1 ||
    fail_start "slurmd failed to start"

  local t0=$SECONDS state=""
  while :; do
    state="$(node_state)"
    case "$state" in
      idle) break ;;
      *drain* | *inval* | *fail*)
        fail_start "node $host is '$state': $(scontrol show node "$host" 2>&1 | grep -i -E 'Reason|State' | tr -s ' ' | tr '\n' ' ')" ;;
    esac
    # slurmd writes its pid file once it has daemonized: give it a few seconds
    if [ $((SECONDS - t0)) -ge 5 ] && [ -z "$(live_pid "$SLURMD_PID" slurmd)" ]; then
      fail_start "slurmd exited"
    fi
    [ -n "$(live_pid "$CTLD_PID" slurmctld)" ] || fail_start "slurmctld exited"
    if [ $((SECONDS - t0)) -ge "$TIMEOUT" ]; then
      fail_start "node $host not idle after ${TIMEOUT}s (state: '${state:-unknown}')"
    fi
    sleep 0.5
  done

  print_exports >"$ENV_FILE"
  log "cluster $CLUSTER_NAME up in $STATE_DIR: node $host idle, partition $PARTITION ($cpus CPUs)"
  print_exports
}

case "$CMD" in
  start) do_start ;;
  stop) do_stop ;;
  restart) (do_stop) || exit 1; do_start ;;
  status) do_status ;;
  *) usage ;;
esac
