#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine (Debian's slurm-wlm with
# munge), so that deploy/slurm/dataset.sbatch can be tried for real:
#
#     sudo deploy/slurm/single-node.sh        # install, configure, start
#     sbatch --array=0-2 deploy/slurm/dataset.sbatch datasets/paper_friction.toml /tmp/pf
#     squeue; sacct                           # watch it
#     sudo deploy/slurm/single-node.sh stop   # stop the daemons
#
# The node offers every core and all but 1 GiB of memory; processes are
# tracked without cgroups (proctrack/linuxproc), so it also runs in a
# container without systemd. Not for a real cluster.
set -euo pipefail
if [ "${1:-}" = stop ]; then
    for pidfile in /run/slurmd.pid /run/slurmctld.pid /run/munge/munged.pid; do
        if [ -s "$pidfile" ]; then
            kill "$(cat "$pidfile")" || true
        fi
    done
    exit 0
fi
if ! command -v slurmctld > /dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge > /dev/null
fi
host=$(hostname -s)
cpus=$(nproc)
memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=chassis
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
echo 'ConstrainCores=no' > /etc/slurm/cgroup.conf
if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --force
fi
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
running() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; }
running /run/munge/munged.pid || runuser -u munge -- /usr/sbin/munged
running /run/slurmctld.pid || slurmctld
running /run/slurmd.pid || slurmd
for _ in $(seq 30); do
    if sinfo --noheader --states=idle 2> /dev/null | grep -q .; then
        sinfo
        exit 0
    fi
    sleep 1
done
echo "error: the node did not come up; see /var/log/slurm/" >&2
exit 1
