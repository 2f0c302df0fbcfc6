#!/usr/bin/env bash
# A throwaway one-node Slurm cluster on localhost for the tests (issue 21): its own munge key and
# socket, its own slurm.conf, ports and spool folders in DIR, so it never touches the machine's
# /etc/slurm or another cluster. Needs root (slurmd runs jobs as their user), no accounting DB.
#   slurm_cluster.sh start DIR   -> prints "export SLURM_CONF=DIR/slurm.conf"; exit 0 once the
#                                   node is idle; exit 77 (skip) with a reason when it cannot start
#   slurm_cluster.sh stop DIR    -> stops the daemons it started (by their pid files)
set -uo pipefail
cmd=${1:-}; dir=${2:-}
[[ -n "$cmd" && -n "$dir" ]] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
skip() { echo "slurm_cluster: cannot start a local Slurm: $*" >&2; exit 77; }

stop() {
    for name in slurmd slurmctld munged; do
        local pidfile="$dir/$name.pid"
        [[ -f "$pidfile" ]] || continue
        local pid; pid=$(cat "$pidfile" 2>/dev/null)
        [[ -n "$pid" ]] && kill "$pid" 2>/dev/null
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null
        rm -f "$pidfile"
    done
}

free_port() {
    /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

start() {
    [[ $(id -u) -eq 0 ]] || skip "not root (slurmd must run as root)"
    for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
        command -v "$tool" >/dev/null || [[ -x /usr/sbin/$tool ]] || skip "$tool not installed (Debian slurm-wlm, munge)"
    done
    export PATH="$PATH:/usr/sbin"
    mkdir -p "$dir"/{munge,state,spool,log}
    chmod 700 "$dir/munge"
    mungekey --create --keyfile="$dir/munge/munge.key" --force 2>"$dir/log/mungekey.err" ||
        skip "mungekey failed: $(tail -1 "$dir/log/mungekey.err")"
    chmod 400 "$dir/munge/munge.key"
    munged --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" \
        --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" \
        --seed-file="$dir/munge/seed" --force 2>"$dir/log/munged.err" ||
        skip "munged failed: $(tail -1 "$dir/log/munged.err")"
    local host cpus mem ctld_port slurmd_port
    host=$(hostname -s)
    cpus=$(nproc)
    # RealMemory a little under the machine's, in MiB, so slurmd does not drain the node.
    mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
    ctld_port=$(free_port); slurmd_port=$(free_port)
    cat >"$dir/slurm.conf" <<CONF
ClusterName=zopptest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/builtin
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
SlurmdTimeout=60
InactiveLimit=0
KillWait=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -i 2>"$dir/log/slurmctld.err" || skip "slurmctld failed: $(tail -1 "$dir/log/slurmctld.err")"
    slurmd -N localhost 2>"$dir/log/slurmd.err" || { stop; skip "slurmd failed: $(tail -1 "$dir/log/slurmd.err")"; }
    for _ in $(seq 150); do
        state=$(sinfo -h -N -n localhost -o %T 2>/dev/null)
        if [[ "$state" == idle* ]]; then echo "export SLURM_CONF=$dir/slurm.conf"; return 0; fi
        sleep 0.2
    done
    local why; why=$(tail -2 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" 2>/dev/null | tr '\n' ' ')
    stop
    skip "the node did not become idle in 30 s (state '${state:-none}'): $why"
}

case "$cmd" in
    start) start ;;
    stop) stop ;;
    *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
