#!/bin/bash
# Benchmark of `sam sweep` (not a test): the 1000-case Monte Carlo of the paper's example
# (examples/sweep_monte_carlo.toml: linear model, 0..2000 s, omega(0) drawn) on 1 thread and
# on 2 threads. Prints cases per second and the speed-up of 2 threads over 1, measured in
# this one run. Usage: scripts/bench_sweep.sh [SWEEP.toml]   (from the repository root)
set -euo pipefail
SWEEP=${1:-examples/sweep_monte_carlo.toml}
cargo build --release -q -p sam-cli
SAM=$(pwd)/target/release/sam
SWEEP=$(realpath "$SWEEP")
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
rate() {
    # Prints "CASES WALL_S CPU_S": the sweep reports "ran N cases in S s on T threads";
    # /usr/bin/time the CPU seconds (user + system) the process used.
    /usr/bin/time -f "%U %S" -o "cpu$1.txt" \
        "$SAM" sweep "$SWEEP" -o "t$1.csv" --threads "$1" --quiet > "out$1.txt"
    local ran
    ran=$(sed -n 's/^ran *\([0-9]*\) cases in \([0-9.]*\) s.*/\1 \2/p' "out$1.txt")
    echo "$ran $(awk '{print $1 + $2}' "cpu$1.txt")"
}
read -r n1 s1 c1 < <(rate 1)
read -r n2 s2 c2 < <(rate 2)
cmp -s t1.csv t2.csv || { echo "tables differ between 1 and 2 threads" >&2; exit 1; }
awk -v n1="$n1" -v s1="$s1" -v c1="$c1" -v n2="$n2" -v s2="$s2" -v c2="$c2" 'BEGIN {
    printf "1 thread:  %d cases in %.2f s: %.1f cases/s (CPU %.2f s: %.1f cases per CPU-s)\n", n1, s1, n1 / s1, c1, n1 / c1
    printf "2 threads: %d cases in %.2f s: %.1f cases/s (CPU %.2f s: %.1f cases per CPU-s)\n", n2, s2, n2 / s2, c2, n2 / c2
    printf "speed-up of 2 threads over 1: %.2fx wall clock (tables identical)\n", (n2 / s2) / (n1 / s1)
    printf "CPU time of 2 threads / 1 thread: %.3f (1 = no parallel overhead)\n", c2 / c1
}'
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
