#!/usr/bin/env bash
# The figures of BENCHMARKS.md's section "Datasets", in one run:
# trajectories per second with --jobs 1 and --jobs 2, the bare simulation of
# the same trajectories (dataset/examples/bare.rs), the peak memory of
# 10,000 trajectories of datasets/paper_friction.toml, and, as a control of
# what the machine gives two threads at that moment, two bare simulations
# run at once as separate processes. Each timing is the median of RUNS runs
# (default 3). Needs a release build:
#
#     cargo build --release -p chassis && cargo build --release -p dataset --example bare
#     benches/dataset.sh
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
spec="$work/paper_friction_10k.toml"
sed -e 's/^trajectories = .*/trajectories = 10000/' \
    -e 's|^model = "../models/|model = "'"$PWD"'/models/|' datasets/paper_friction.toml > "$spec"

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

# Wall seconds of one `chassis dataset` run; its peak RSS in KiB to $work/rss.
dataset_run() {
    rm -rf "$work/out"
    /usr/bin/time -f '%e %M' -o "$work/time" target/release/chassis dataset "$spec" \
        --out "$work/out" --quiet "$@" > /dev/null
    read -r seconds rss < "$work/time"
    echo "$rss" >> "$work/rss"
    echo "$seconds"
}

for jobs in 1 2; do
    : > "$work/rss"
    t=$(for _ in $(seq "$runs"); do dataset_run --jobs "$jobs"; done | median)
    rss=$(median < "$work/rss")
    echo "jobs $jobs: $t s for 10000 trajectories ($(awk -v t="$t" 'BEGIN { printf "%.0f", 10000 / t }') trajectories/s), peak RSS $((rss / 1024)) MiB"
done
du -sh "$work/out" | awk '{ print "output: " $1 }'
bare() { target/release/examples/bare "$spec" | sed -e 's/.*simulation \([0-9.]*\) s.*/\1/'; }
for _ in $(seq "$runs"); do bare; done | median |
    awk '{ print "bare simulation on one thread: " $1 " s" }'
for _ in $(seq "$runs"); do
    start=$(date +%s.%N)
    bare > /dev/null & bare > /dev/null
    wait
    echo "$(date +%s.%N) - $start" | bc
done | median | awk '{ print "control: two bare simulations at once, as two processes: " $1 " s" }'
