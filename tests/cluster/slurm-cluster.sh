#!/usr/bin/env bash
# slurm-cluster.sh — a one-node Slurm cluster on this machine from Debian 12's packages, every
# file of it under one folder, for tests: no system service, key, socket or port of the
# machine is touched.
#
#   slurm-cluster.sh --dir DIR [--partition NAME] -- COMMAND [ARG...]
#
# Starts munged (its own key, socket, pid, log and seed files in DIR/munge), slurmctld and
# slurmd (a slurm.conf in DIR whose state, spool, log, pid files are in DIR and whose ports
# were free a moment before), waits until the node is idle, runs COMMAND with SLURM_CONF
# set, then shuts the daemons down whatever COMMAND did (a trap, also on a signal). The exit
# status is COMMAND's; 1 when the cluster did not come up (the daemons' logs are printed).
# HEXPLORER_SLURM_CONF_EXTRA holds more slurm.conf lines (e.g. SchedulerParameters=…, to
# measure what a cluster's scheduler settings change).
#
# The daemons run as the current user (SlurmUser and SlurmdUser are that user): as root, or
# as a normal user whose jobs then run as that same user. Missing packages are a failure
# naming the apt-get line, never a silent skip (scripts/install-deps.sh installs them);
# HEXPLORER_MUNGED names another munged (the test of that message names a missing one).
set -euo pipefail

dir="" partition=debug
while [ $# -gt 0 ]; do
  case "$1" in
    --dir) dir=$2; shift 2 ;;
    --partition) partition=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "slurm-cluster: unknown option '$1' (usage: slurm-cluster.sh --dir DIR [--partition NAME] -- COMMAND...)" >&2; exit 2 ;;
  esac
done
if [ -z "$dir" ] || [ $# -eq 0 ]; then
  echo "slurm-cluster: usage: slurm-cluster.sh --dir DIR [--partition NAME] -- COMMAND..." >&2
  exit 2
fi
fail() { echo "FAIL: slurm-cluster: $*" >&2; exit 1; }
install_hint="install them with: apt-get install slurmctld slurmd slurm-client munge (or scripts/install-deps.sh)"

sbin() {  # a daemon: on PATH, or in /usr/sbin (a normal user's PATH often lacks it)
  command -v "$1" 2>/dev/null || { [ -x "/usr/sbin/$1" ] && echo "/usr/sbin/$1"; } || true
}
munged=$(sbin "${HEXPLORER_MUNGED:-munged}")
slurmctld=$(sbin slurmctld) slurmd=$(sbin slurmd) slurmstepd=$(sbin slurmstepd)
[ -n "$munged" ] || fail "${HEXPLORER_MUNGED:-munged} not found; $install_hint"
for t in slurmctld slurmd slurmstepd; do [ -n "${!t}" ] || fail "$t not found; $install_hint"; done
for t in sbatch squeue sinfo scontrol; do command -v $t >/dev/null || fail "$t not found; $install_hint"; done

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
# A cluster an earlier, killed run left behind: end its daemons before reusing the folder.
for pidfile in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munge/munged.pid; do
  if [ -s "$pidfile" ]; then kill -9 "$(cat "$pidfile")" 2>/dev/null || true; fi
done
rm -rf "$dir/state" "$dir/spool" "$dir/munge" "$dir"/*.log "$dir"/*.pid
mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"

# ------------------------------------------------------------------ munge
key=$dir/munge/munge.key
socket=$dir/munge/munge.socket.2
# A Unix socket's path holds at most 107 bytes.
[ ${#socket} -le 107 ] || fail "$socket is longer than a Unix socket's path may be (107 bytes): give a shorter --dir"
dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 400 "$key"
# munged insists on owner-only key and socket folders; --force lets it start where a
# parent folder (a build tree under /tmp) is writable by others.
"$munged" --force --key-file="$key" --socket="$socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
  || { cat "$dir/munge/munged.log" >&2 2>/dev/null || true; fail "munged did not start"; }

stop_all() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -f "$dir/slurm.conf" ] && [ -s "$dir/slurmctld.pid" ]; then
    SLURM_CONF=$dir/slurm.conf timeout 20 scontrol shutdown >/dev/null 2>&1 || true
  fi
  local pidfile pid n
  for pidfile in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munge/munged.pid; do
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    for n in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; [ "$n" -eq 1 ] && kill "$pid" 2>/dev/null; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  exit "$rc"
}
trap stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# ------------------------------------------------------------------ slurm.conf
free_port() {  # a port in 20000–59999 nothing listens on (a connection to it is refused)
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
  done
}
ctld_port=$(free_port) slurmd_port=$(free_port)
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$(free_port)
user=$(id -un)
# What slurmd finds on this machine (CPUs, sockets, cores, memory), as the node's line.
node=$("$slurmd" -C | head -1 | sed -e 's/^NodeName=[^ ]*/NodeName=localhost NodeAddr=127.0.0.1/')
cat >"$dir/slurm.conf" <<EOF
# A one-node test cluster (tests/cluster/slurm-cluster.sh); every path under $dir.
ClusterName=hexplorer-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# A task that asks for no memory gets this much a CPU (without it: the whole node, one task at a time).
DefMemPerCPU=1000
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
# The test stops a task: SIGTERM, and SIGKILL 5 s later (Slurm's default waits 30 s).
KillWait=5
# Finished jobs stay in slurmctld's memory for 5 min (squeue/scontrol see them).
MinJobAge=300
${HEXPLORER_SLURM_CONF_EXTRA:-}
$node State=UNKNOWN
PartitionName=$partition Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
# Nothing here constrains a job with cgroups (proctrack/linuxproc, task/none), but slurmd
# loads a cgroup plugin anyway, and the default one (autodetect) refuses to start where no
# cgroup filesystem is mounted (a bare chroot); cgroup/v1 starts without one.
printf '%s\n' CgroupPlugin=cgroup/v1 CgroupAutomount=no >"$dir/cgroup.conf"
export SLURM_CONF=$dir/slurm.conf

"$slurmctld" -f "$SLURM_CONF" || fail "slurmctld did not start: $(tail -20 "$dir/slurmctld.log" 2>/dev/null)"
"$slurmd" -f "$SLURM_CONF" -N localhost -d "$slurmstepd" || fail "slurmd did not start: $(tail -20 "$dir/slurmd.log" 2>/dev/null)"
up=0
for _ in $(seq 300); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
  case "$state" in idle*|mixed*|allocated*) up=1; break ;; esac
  sleep 0.1
done
if [ "$up" -ne 1 ]; then
  echo "--- slurmctld.log" >&2; tail -30 "$dir/slurmctld.log" >&2 || true
  echo "--- slurmd.log" >&2; tail -30 "$dir/slurmd.log" >&2 || true
  fail "the node did not become idle within 30 s (sinfo says '${state:-nothing}')"
fi
echo "slurm-cluster: up in $dir (partition $partition, slurmctld port $ctld_port, $(sinfo -h -o '%c CPUs, %m MB'))" >&2

set +e
"$@"
rc=$?
set -e
exit "$rc"
