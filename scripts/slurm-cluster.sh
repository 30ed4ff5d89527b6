#!/usr/bin/env bash
# Starts, stops and probes a PRIVATE single-node Slurm 22.05 cluster for bulbfarm's tests.
#
#   scripts/slurm-cluster.sh start DIR [--owner PID]
#                                         # prints `export SLURM_CONF=...`; use: eval "$(... start DIR)";
#                                         # with --owner, the cluster stops itself once process PID has
#                                         # ended (a test killed by ctest's timeout leaves no daemon behind)
#   scripts/slurm-cluster.sh stop DIR     # stops everything started for DIR; idempotent
#   scripts/slurm-cluster.sh status DIR   # says whether munged, slurmctld and the node answer
#
# MUST RUN AS ROOT (CI runs as root): slurmd launches jobs as their submitting user and munged must run as
# the munge user, both of which need root. Needs Debian's slurm-wlm and munge packages (scripts/setup.sh).
#
# Everything lives under DIR (a temp dir the caller owns; at most 60 characters, for unix socket paths; made
# 0755 so the munge user can enter it): slurm.conf, munge key/socket/log, state, spool, pid and log files,
# and logs/ for the caller's job output. Nothing in /etc is read or changed, so it coexists with a system
# Slurm and with other private clusters: ports are picked free at start, under the lock
# /tmp/bulbfarm-slurm-cluster.lock so that two concurrent starts do not pick the same ones. Every daemon is
# started with BULBFARM_SLURM_CLUSTER=DIR in its environment, which is how `stop` finds them (and their job
# steps) even when pid files are missing.
#
# Overridable: SLURM_CLUSTER_START_TIMEOUT (seconds to wait for an idle node, default 60).
set -euo pipefail

readonly START_TIMEOUT=${SLURM_CLUSTER_START_TIMEOUT:-60}
readonly STOP_TIMEOUT=10 # seconds between SIGTERM and SIGKILL for a daemon
readonly ORPHAN_TIMEOUT=2 # the same for leftovers (slurmstepd ignores SIGTERM once its slurmd is gone)
readonly MARK=BULBFARM_SLURM_CLUSTER
readonly LOCK_FILE=/tmp/bulbfarm-slurm-cluster.lock

log() { echo "slurm-cluster: $*" >&2; }
die() { log "error: $*"; exit 1; }

usage() {
  echo "usage: $0 start DIR [--owner PID] | stop DIR | status DIR" >&2
  exit 2
}

# ---- paths -------------------------------------------------------------------------------------------------

# Sets the global path names for cluster directory $1 (made absolute, so `stop` matches what `start` wrote).
set_paths() {
  dir=$(realpath -m -- "$1")
  conf=$dir/slurm.conf
  mdir=$dir/munge # owned by munge: munged refuses sockets/keys in dirs it does not own
  msock=$mdir/munge.socket
  rundir=$dir/run
  logdir=$dir/log
}

# ---- liveness (a dead daemon can linger as a zombie here: this container's PID 1 reaps late) ----------

# True if pid $1 exists and is not a zombie (kill -0 succeeds on zombies, so it cannot be used alone).
alive() {
  local state
  state=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
  [ -n "$state" ] && [ "$state" != Z ] && [ "$state" != X ]
}

# Prints the start time of live process $1 (field 22 of its stat, in clock ticks since boot), which tells it
# from a later process that reuses its pid; fails if it has ended (zombies included).
start_time() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) } # fields from the third (state) on, after "(comm) ", which may contain spaces
  # shellcheck disable=SC2086 # split into the fields on purpose
  set -- $stat
  [ "$1" != Z ] && [ "$1" != X ] && echo "${20}"
}

# Pids of live processes that belong to this cluster, so `stop` leaves nothing behind even without pid files:
#  - daemons started with $MARK=DIR in their environment, or with DIR's exact paths as arguments;
#  - slurmstepd/slurmscriptd, which Slurm starts with a cleaned environment that keeps only SLURM_CONF;
#  - every descendant of those (job scripts and what they started).
# Exact-string matching, so stopping /tmp/c1 never touches /tmp/c10.
cluster_pids() {
  local p pid cmd rest ppid
  local -A mine=() parent=()
  for p in /proc/[0-9]*; do
    pid=${p#/proc/}
    [ "$pid" = $$ ] && continue
    alive "$pid" || continue
    rest=$(cat "$p/stat" 2>/dev/null) || continue
    rest=${rest##*) } # fields after "(comm) ", which may contain spaces
    ppid=${rest#* }
    parent[$pid]=${ppid%% *}
    cmd=$(tr '\0' ' ' 2>/dev/null <"$p/cmdline") || continue
    # grep -z: environ and cmdline are NUL-separated lists.
    if grep -qzFx -e "$MARK=$dir" "$p/environ" 2>/dev/null ||
      grep -qzFx -e "$conf" -e "--socket=$msock" "$p/cmdline" 2>/dev/null ||
      { [[ $cmd == "slurmstepd: "* || $cmd == ": slurmscriptd"* ]] &&
        grep -qzFx -e "SLURM_CONF=$conf" "$p/environ" 2>/dev/null; }; then
      mine[$pid]=1
    fi
  done
  # Add descendants until nothing changes (process trees here are a few levels deep).
  local changed=1
  while ((changed)); do
    changed=0
    for pid in "${!parent[@]}"; do
      if [ -z "${mine[$pid]:-}" ] && [ -n "${mine[${parent[$pid]}]:-}" ]; then
        mine[$pid]=1
        changed=1
      fi
    done
  done
  ((${#mine[@]})) && printf '%s\n' "${!mine[@]}" | sort -n
  return 0
}

munge_answers() {
  [ -S "$msock" ] && munge -n --socket="$msock" 2>/dev/null | unmunge --socket="$msock" >/dev/null 2>&1
}
# (No `| grep -q` here: with pipefail, grep exiting first can fail the pipeline through SIGPIPE.)
ctld_answers() {
  [ -f "$conf" ] && [[ $(SLURM_CONF=$conf timeout 10 scontrol ping 2>/dev/null) == *"is UP"* ]]
}
node_state() { SLURM_CONF=$conf timeout 10 sinfo -h -o %t 2>/dev/null | head -n1; }

# ---- start -------------------------------------------------------------------------------------------------

# Prints a TCP port that nothing uses and that is not in "$@" (ports already picked). Drawn from 20000-31999,
# below Linux's ephemeral range (32768+), so an outgoing connection cannot grab it before the daemon binds.
free_port() {
  local port i
  for ((i = 0; i < 200; i++)); do
    port=$((20000 + RANDOM % 12000))
    [[ " $* " == *" $port "* ]] && continue
    [ -z "$(ss -Htan "( sport = :$port )" 2>/dev/null)" ] || continue
    echo "$port"
    return 0
  done
  die "no free TCP port found in 20000-31999"
}

make_layout() {
  mkdir -p "$dir" "$rundir" "$logdir" "$dir/state" "$dir/spool" "$dir/logs" "$mdir"
  # munged runs as munge and must traverse DIR (mktemp -d makes it 0700).
  chmod 0755 "$dir"
  # munged wants its socket dir owned by munge and executable by all (0711: others cannot list the key).
  chown munge:munge "$mdir"
  chmod 0711 "$mdir"
  # Unix socket paths are limited to 108 bytes; slurmd puts per-step sockets in its spool dir.
  ((${#dir} <= 60)) || die "DIR path too long for unix sockets (${#dir} > 60 chars): $dir"
  runuser -u munge -- test -x "$mdir" ||
    die "the munge user cannot reach $mdir: a parent of DIR is not world-executable"
  # Debian's munged still checks /run/munge even with every path overridden.
  install -d -o munge -g munge -m 0755 /run/munge
}

make_munge_key() {
  [ -s "$mdir/munge.key" ] && return 0
  dd if=/dev/urandom of="$mdir/munge.key" bs=1024 count=1 status=none
  chown munge:munge "$mdir/munge.key"
  chmod 0400 "$mdir/munge.key"
}

# Writes slurm.conf for controller port $1 and slurmd port $2.
write_conf() {
  local host cpus mem_mb
  host=$(hostname -s)
  cpus=$(nproc)
  # Leave 10% (at least 512 MB) of RAM to the OS: slurmd drains a node whose RealMemory exceeds what it sees.
  mem_mb=$(awk '/^MemTotal:/ { m = int($2 / 1024); h = int(m / 10); if (h < 512) h = 512; print m - h }' \
    /proc/meminfo)
  cat >"$conf" <<EOF
# Private single-node test cluster, written by scripts/slurm-cluster.sh. Do not edit: rewritten on start.
ClusterName=bulbfarm-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$1
SlurmdPort=$2
# Daemons and clients listen on every address (CommunicationParameters=NoInAddrAny would bind each to the
# address its host name resolves to: 127.0.1.1 on a Debian install, where slurmstepd's connection back to
# srun, made to the 127.0.0.1 it came from, is refused). The ports are unique and every message needs this
# cluster's munge key.
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# The private munged (the default socket would reach a system munged with another key).
AuthInfo=socket=$msock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$rundir/slurmctld.pid
SlurmdPidFile=$rundir/slurmd.pid
SlurmctldLogFile=$logdir/slurmctld.log
SlurmdLogFile=$logdir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No systemd or cgroups in this container.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
# Scheduling latency, measured on 2 CPUs (see tests/slurm/README.md):
$(sched_settings)
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

# The scheduler settings, kept apart because they are the tuned part. Slurm 22.05 does not schedule when a
# job ends here; the next array task waits for a periodic pass. Defaults (batch_sched_delay=3,
# sched_interval=60, bf_interval=30) gave 2-3 s per task slot: 10 tasks of 0.1 s on 2 CPUs took 8.7-13.2 s.
# batch_sched_delay=0 lets the 1 s background pass start jobs, sched_interval=1 and bf_interval=1 run both
# schedulers every second (the minimum): about 1 s per slot, 3.8-4.9 s for the same 10 tasks.
# PriorityType=priority/basic is already the default.
sched_settings() {
  cat <<'EOF'
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0,sched_interval=1,bf_interval=1
EOF
}

# Runs a daemon with the cluster mark, stdio and fd 3 (the real stdout) detached, since an inherited stdout
# would keep the caller's "$(... start DIR)" open forever, and the port lock fd 9 closed (else the daemon
# would hold the lock for its lifetime).
launch() {
  env "$MARK=$dir" SLURM_CONF="$conf" "$@" </dev/null >>"$logdir/daemons.out" 2>&1 3>&- 9>&-
}

start_munged() {
  launch runuser -u munge -- munged \
    --socket="$msock" --key-file="$mdir/munge.key" --pid-file="$mdir/munged.pid" \
    --log-file="$mdir/munged.log" --seed-file="$mdir/munged.seed" ||
    return 1
  wait_for 10 munge_answers
}

# Polls command "$2..." every 0.2 s for at most $1 seconds.
wait_for() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.2
  done
}

listening() { [ -n "$(ss -Htln "( sport = :$1 )")" ]; }
# Up and usable, busy or not ("idle*", "down" and "unk" are not).
node_up() { [[ $(node_state) =~ ^(idle|mix|alloc|comp)$ ]]; }
node_idle() { [ "$(node_state)" = idle ]; }

# Prints the last lines of every log, to explain a failed start.
dump_logs() {
  local f
  for f in "$mdir/munged.log" "$logdir/slurmctld.log" "$logdir/slurmd.log" "$logdir/daemons.out"; do
    [ -s "$f" ] || continue
    echo "----- tail of $f" >&2
    tail -n 20 "$f" >&2
  done
}

fail_start() {
  log "error: $*"
  dump_logs
  log "tearing down the half-started cluster in $dir"
  do_stop || true
  exit 1
}

print_env() {
  echo "export SLURM_CONF=$conf"
  # The munge CLI has no env var for its socket; slurm clients get it from AuthInfo in slurm.conf.
  echo "# munge socket (munge -n --socket=...): $msock"
}

do_start() {
  # Only the export lines may reach stdout (the caller evals it): everything else goes to stderr.
  exec 3>&1 1>&2
  if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    die "slurm-wlm and munge are not installed (run scripts/setup.sh)"
  fi
  # slurmd looks its own node name up; a name that does not resolve ends in a silent retry loop.
  getent hosts "$(hostname -s)" >/dev/null ||
    die "this machine's name '$(hostname -s)' does not resolve: add '127.0.1.1 $(hostname -s)' to /etc/hosts"
  if ctld_answers && node_up; then
    log "already running in $dir"
    [ -z "$owner" ] || watch_owner
    print_env >&3
    return 0
  fi
  [ -f "$conf" ] && do_stop # clear what a previous, half-started run left
  make_layout
  # Before any daemon starts: an owner killed while the cluster comes up must not leave daemons behind.
  [ -z "$owner" ] || watch_owner
  make_munge_key
  local t0=$SECONDS
  {
    # Ports are free until a daemon binds them: hold the lock until slurmctld and slurmd listen.
    flock -w 120 9 || die "could not take $LOCK_FILE"
    local ctld_port slurmd_port
    ctld_port=$(free_port)
    slurmd_port=$(free_port "$ctld_port")
    write_conf "$ctld_port" "$slurmd_port"
    log "starting in $dir (slurmctld :$ctld_port, slurmd :$slurmd_port)"
    start_munged || fail_start "munged did not answer on $msock"
    launch slurmctld -f "$conf" || fail_start "slurmctld exited at once"
    wait_for 20 ctld_answers || fail_start "slurmctld did not answer scontrol ping"
    launch slurmd -f "$conf" -N "$(hostname -s)" || fail_start "slurmd exited at once"
    wait_for 20 listening "$slurmd_port" || fail_start "slurmd did not listen on :$slurmd_port"
  } 9>>"$LOCK_FILE"
  wait_for "$START_TIMEOUT" node_idle ||
    fail_start "node not idle after ${START_TIMEOUT}s (state: $(node_state))"
  log "up after $((SECONDS - t0))s"
  print_env >&3
}

# A detached watcher that runs `stop DIR` once $owner has ended: a zombie counts as ended (kill -0 would
# wait for a late reaper forever), and so does a new process that took its pid. It carries no cluster mark
# (stop would kill it), keeps no caller's fd open, and is not a child of the caller's process group (a
# killed test's group must not take it along).
watch_owner() {
  # shellcheck disable=SC2016 # the watcher's own positional parameters, expanded by its bash
  setsid bash -c "$(declare -f start_time)"'
    while [ "$(start_time "$1")" = "$2" ]; do sleep 1; done
    exec "$3" stop "$4"' \
    slurm-cluster-owner "$owner" "$owner_start" "$(realpath -- "$0")" "$dir" \
    </dev/null >>"$logdir/daemons.out" 2>&1 3>&- 9>&- &
  log "stops itself when process $owner ends"
}

# ---- stop --------------------------------------------------------------------------------------------------

# Sends SIGTERM to pids "$2...", waits up to $1 seconds, then SIGKILLs what is left and waits again.
terminate() {
  local timeout=$1
  shift
  (($#)) || return 0
  kill -TERM "$@" 2>/dev/null || true
  local deadline=$((SECONDS + timeout)) p left
  while :; do
    left=()
    for p in "$@"; do alive "$p" && left+=("$p"); done
    ((${#left[@]})) || return 0
    ((SECONDS < deadline)) || break
    sleep 0.2
  done
  log "SIGKILL to ${left[*]} (did not stop within ${timeout}s)"
  kill -KILL "${left[@]}" 2>/dev/null || true
  sleep 0.5
}

# Pid from pid file $1, if that process is alive.
pid_from() {
  local p
  p=$(tr -dc 0-9 2>/dev/null <"$1") || return 0
  if [ -n "$p" ] && alive "$p"; then echo "$p"; fi
}

# shellcheck disable=SC2046 # unquoted $(...) below are pid lists: one pid per word, possibly none
do_stop() {
  [ -d "$dir" ] || { log "nothing in $dir"; return 0; }
  # Cancel jobs first so that slurmd ends their steps (a slurmstepd outlives a stopped slurmd).
  local jobs=""
  if ctld_answers; then jobs=$(SLURM_CONF=$conf timeout 10 squeue -h -o %A 2>/dev/null | sort -u) || true; fi
  if [ -n "$jobs" ]; then
    # shellcheck disable=SC2086 # one job id per word
    SLURM_CONF=$conf timeout 10 scancel --full $jobs 2>/dev/null || true
  fi
  # Order matters: slurmd (and its steps), then slurmctld, then munged, which the others use until they exit.
  terminate "$STOP_TIMEOUT" $(pid_from "$rundir/slurmd.pid")
  terminate "$STOP_TIMEOUT" $(pid_from "$rundir/slurmctld.pid")
  terminate "$STOP_TIMEOUT" $(pid_from "$mdir/munged.pid")
  # Whatever the pid files missed (half-started daemons, slurmstepd, a daemon restarted by hand).
  terminate "$ORPHAN_TIMEOUT" $(cluster_pids)
  local left
  left=$(cluster_pids)
  [ -z "$left" ] || die "still alive after SIGKILL: $left"
  rm -f "$msock" "$rundir"/*.pid "$mdir/munged.pid"
  log "stopped $dir"
}

# ---- status ------------------------------------------------------------------------------------------------

do_status() {
  local ok=0
  if munge_answers; then echo "munged: answers on $msock"; else echo "munged: not answering"; ok=1; fi
  if ctld_answers; then echo "slurmctld: answers"; else echo "slurmctld: not answering"; ok=1; fi
  local st
  st=$(node_state) || true
  echo "node: ${st:-unknown}"
  node_up || ok=1
  local pids
  pids=$(cluster_pids | tr '\n' ' ')
  echo "processes: ${pids:-none}"
  return $ok
}

# ---- main --------------------------------------------------------------------------------------------------

owner="" owner_start=""
if (($# == 4)) && [ "$1" = start ] && [ "$3" = --owner ]; then
  if ! [[ $4 =~ ^[0-9]+$ ]] || ! owner_start=$(start_time "$4"); then die "--owner $4 is not a running process"; fi
  owner=$4
else
  (($# == 2)) || usage
fi
[ "$(id -u)" -eq 0 ] || die "must run as root (slurmd and munged need it)"
set_paths "$2"
case $1 in
  start) do_start ;;
  stop) do_stop ;;
  status) do_status ;;
  *) usage ;;
esac
