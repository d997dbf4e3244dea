"""Times whole `sam run` processes on the paper's example (issue: under 50 ms on 2 cores).

Usage: cargo build --release && python3 scripts/time_whole_run.py [RUNS]

Runs `target/release/sam run examples/nutation_damper.toml -q` RUNS times (default 30),
writing the table to a temporary folder, and prints the minimum and median wall times.
Whole processes are measured (start-up, parsing, checks, integration over 0..2000 s,
writing the CSV), so the figure compares with other tools' whole runs.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

runs = int(sys.argv[1]) if len(sys.argv) > 1 else 30
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
exe = os.path.join(root, "target", "release", "sam")
example = os.path.join(root, "examples", "nutation_damper.toml")
times = []
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "t.csv")
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run([exe, "run", example, "-q", "-o", out], check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
print(f"whole sam run, paper example 0..2000 s, {runs} runs: "
      f"min {1e3 * min(times):.1f} ms, median {1e3 * statistics.median(times):.1f} ms")
