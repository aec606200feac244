#!/usr/bin/env bash
# A private single-node Slurm cluster (Debian 12's Slurm 22.05 + munge) for tests: its own munged,
# slurmctld and slurmd, its own key, socket, ports, config, state and logs, all in one folder,
# so it touches nothing under /etc or /run and can run beside a system cluster. The settings work
# on machines without systemd or cgroups (docs/farm.md, "The test cluster", says why each is
# there); two let a requeued task restart within seconds: cred_expire=5, sched_interval=1
# (KillWait=10, SIGTERM to SIGKILL, is never waited out: s3d ends by itself on SIGTERM).
#
# Sourced (functions; every client call has a timeout, every wait a deadline):
#   slurm_cluster_usable            0 if the cluster can run here (installs the packages when root
#                                   and SLURM_TEST_INSTALL is not 0), else prints why, returns 1:
#                                   only not root or Slurm not installed (nor installable)
#   slurm_cluster_start DIR         starts the daemons with everything under DIR (created), exports
#                                   SLURM_CONF, returns once the node is idle; 1 on failure (a
#                                   daemon exited or the node never became idle): then print
#                                   slurm_cluster_logs
#   slurm_cluster_stop              cancels the cluster's jobs, stops the daemons by pid; idempotent
#   slurm_wait_gone JOBID SECONDS   waits until squeue no longer lists the job (1 on timeout)
#   slurm_task_states JOBID         one line per array task: TASK_ID STATE EXIT_CODE
#   slurm_cluster_logs              prints the tail of each daemon's log (for failures)
# Run directly, `bash slurm_cluster.sh COMMAND [ARGS...]` starts a cluster in a temporary folder,
# runs COMMAND with SLURM_CONF pointing at it, stops the cluster and exits with COMMAND's code
# (77 where the cluster cannot run here, 1 if its daemons do not come up).

SLURM_CLUSTER_DIR=""
SLURM_CLUSTER_PIDS=()  # daemons this shell started, stopped in reverse order

# Client calls never hang a test: each one gets this many seconds.
SLURM_CLIENT_TIMEOUT=${SLURM_CLIENT_TIMEOUT:-15}

# The commands the cluster needs that are not on PATH, space-separated.
_slurm_missing_tools() {
  local t
  for t in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo scancel setpriv; do
    command -v "$t" >/dev/null || printf '%s ' "$t"
  done
}

slurm_cluster_usable() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "slurm_cluster: needs root (slurmd runs jobs as their owner; munged runs as user munge)"
    return 1
  fi
  local missing deps
  missing=$(_slurm_missing_tools)
  [ -n "$missing" ] || return 0
  if [ "${SLURM_TEST_INSTALL:-1}" = 0 ]; then
    echo "slurm_cluster: missing ${missing}and SLURM_TEST_INSTALL=0 forbids installing"
    return 1
  fi
  deps="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/slurm-deps.sh"
  if ! timeout 600 bash "$deps" >&2; then
    echo "slurm_cluster: missing ${missing}and $deps could not install them"
    return 1
  fi
  missing=$(_slurm_missing_tools)
  if [ -n "$missing" ]; then
    echo "slurm_cluster: still missing ${missing}after installing"
    return 1
  fi
}

# A TCP port on 127.0.0.1 that nothing listens on, different from $1 (if given).
_slurm_free_port() {
  local port i
  for i in $(seq 1 50); do
    port=$((20000 + RANDOM % 40000))
    [ "$port" = "${1:-}" ] && continue
    # A connection that succeeds means the port is taken.
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then
      echo "$port"
      return 0
    fi
  done
  echo "slurm_cluster: no free port found" >&2
  return 1
}

# Polls `$@` (a command) every 0.2 s until it succeeds or SECONDS pass: _slurm_poll SECONDS CMD...
_slurm_poll() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    [ "$SECONDS" -lt "$deadline" ] || return 1
    sleep 0.2
  done
}

_slurm_node_idle() {
  local state
  state=$(timeout "$SLURM_CLIENT_TIMEOUT" sinfo -h -N -o %T 2>/dev/null) || return 1
  [ "$state" = idle ]
}

_slurm_alive() { kill -0 "$1" 2>/dev/null; }

slurm_cluster_start() {
  local dir=$1
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  SLURM_CLUSTER_DIR=$dir
  # munged refuses a socket folder that others cannot traverse or that untrusted users can write.
  chmod 755 "$dir"
  if ! setpriv --reuid=munge --regid=munge --init-groups -- test -x "$dir"; then
    echo "slurm_cluster: user munge cannot enter $dir (make its parent folders 0755)" >&2
    return 1
  fi
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
  chown munge:munge "$dir/munge"
  chmod 711 "$dir/munge"
  local key=$dir/munge/munge.key sock=$dir/munge/munge.socket
  rm -f "$key"  # a key left by an earlier run in DIR: mungekey refuses to overwrite it
  mungekey --create --keyfile="$key" || return 1
  chown munge:munge "$key"
  chmod 600 "$key"

  # setpriv execs munged as user munge: $! is munged itself (-F: no fork).
  setpriv --reuid=munge --regid=munge --init-groups -- \
    munged -F --socket="$sock" --key-file="$key" --pid-file="$dir/munge/munged.pid" \
    --seed-file="$dir/munge/munged.seed" >"$dir/log/munged.log" 2>&1 &
  SLURM_CLUSTER_PIDS+=($!)
  if ! _slurm_poll 10 test -S "$sock"; then
    echo "slurm_cluster: munged did not create its socket within 10 s" >&2
    return 1
  fi

  local node host ctld_port slurmd_port
  # `slurmd -C` prints the node line (CPUs, sockets, cores, memory) and an UpTime line.
  node=$(timeout "$SLURM_CLIENT_TIMEOUT" slurmd -C | head -n 1) || return 1
  host=$(hostname -s)
  ctld_port=$(_slurm_free_port) || return 1
  slurmd_port=$(_slurm_free_port "$ctld_port") || return 1
  # cred_expire is also how long a requeued job waits before it may start again (default 120 s).
  cat >"$dir/slurm.conf" <<EOF
ClusterName=s3dtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock,cred_expire=5
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0,sched_interval=1
ReturnToService=2
MinJobAge=300
KillWait=10
MailProg=/bin/true
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$dir/slurm.conf

  # Foreground mode (-D) so that $! is the daemon, logging to stderr (no LogFile set: one log
  # per daemon); -i ignores state left by an earlier run.
  slurmctld -D -i >"$dir/log/slurmctld.log" 2>&1 &
  SLURM_CLUSTER_PIDS+=($!)
  slurmd -D >"$dir/log/slurmd.log" 2>&1 &
  SLURM_CLUSTER_PIDS+=($!)
  local deadline=$((SECONDS + 30)) i
  until _slurm_node_idle; do
    # A daemon that exited (bad config, port taken) never comes back: fail now, not in 30 s.
    for i in 0 1 2; do
      if ! _slurm_alive "${SLURM_CLUSTER_PIDS[i]}"; then
        echo "slurm_cluster: $(_slurm_daemon_name "$i") exited while the node came up" >&2
        return 1
      fi
    done
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "slurm_cluster: the node did not become idle within 30 s" >&2
      return 1
    fi
    sleep 0.2
  done
}

# The daemon at index $1 of SLURM_CLUSTER_PIDS (started in this order).
_slurm_daemon_name() {
  local names=(munged slurmctld slurmd)
  echo "${names[$1]}"
}

slurm_cluster_stop() {
  [ ${#SLURM_CLUSTER_PIDS[@]} -gt 0 ] || return 0
  # Jobs first, while the daemons can still end their steps cleanly: a slurmstepd outlives slurmd.
  if [ ${#SLURM_CLUSTER_PIDS[@]} -ge 2 ] && _slurm_alive "${SLURM_CLUSTER_PIDS[1]}"; then
    timeout "$SLURM_CLIENT_TIMEOUT" scancel --full --user="$(id -un)" 2>/dev/null || true
    _slurm_poll 15 _slurm_no_jobs_running || echo "slurm_cluster: jobs still running after 15 s" >&2
  fi
  local i pid
  for ((i = ${#SLURM_CLUSTER_PIDS[@]} - 1; i >= 0; i--)); do
    pid=${SLURM_CLUSTER_PIDS[i]}
    _slurm_alive "$pid" || continue
    kill -TERM "$pid" 2>/dev/null || true
    if ! _slurm_poll 5 _slurm_dead "$pid"; then
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
  done
  SLURM_CLUSTER_PIDS=()
}

_slurm_dead() { ! _slurm_alive "$1"; }

_slurm_no_jobs_running() {
  local jobs
  jobs=$(timeout "$SLURM_CLIENT_TIMEOUT" squeue -h -t RUNNING,COMPLETING -o %A 2>/dev/null) || return 1
  [ -z "$jobs" ]
}

_slurm_job_gone() {
  local jobs
  jobs=$(timeout "$SLURM_CLIENT_TIMEOUT" squeue -h -j "$1" -o %i 2>/dev/null) || return 1
  [ -z "$jobs" ]
}

slurm_wait_gone() { _slurm_poll "$2" _slurm_job_gone "$1"; }

slurm_task_states() {
  local out
  out=$(timeout "$SLURM_CLIENT_TIMEOUT" scontrol -o show job "$1") || return 1
  # One line per task: ... ArrayTaskId=3 ... JobState=COMPLETED ... ExitCode=0:0 ...
  awk '{
    id = ""; state = ""; code = ""
    for (i = 1; i <= NF; i++) {
      if ($i ~ /^ArrayTaskId=/) id = substr($i, 13)
      else if ($i ~ /^JobState=/) state = substr($i, 10)
      else if ($i ~ /^ExitCode=/) code = substr($i, 10)
    }
    print id, state, code
  }' <<<"$out" | sort -n
}

slurm_cluster_logs() {
  [ -n "$SLURM_CLUSTER_DIR" ] || return 0
  local f
  for f in "$SLURM_CLUSTER_DIR"/log/*; do
    [ -s "$f" ] || continue
    echo "--- $f (last 40 lines)"
    tail -n 40 "$f"
  done
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  if [ $# -eq 0 ]; then
    echo "usage: $0 COMMAND [ARGS...]  (runs COMMAND against a private single-node cluster)" >&2
    exit 2
  fi
  if ! why=$(slurm_cluster_usable); then
    echo "$why" >&2
    exit 77
  fi
  dir=$(mktemp -d "${TMPDIR:-/tmp}/slurm-cluster.$$.XXXXXX")
  trap 'slurm_cluster_stop; rm -rf "$dir"' EXIT
  trap 'exit 130' INT TERM
  if ! slurm_cluster_start "$dir"; then
    slurm_cluster_logs >&2
    exit 1
  fi
  rc=0
  "$@" || rc=$?
  exit "$rc"
fi
