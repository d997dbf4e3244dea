"""Times whole `sam run` processes on the paper's example (issue: under 50 ms on 2 cores).

Usage:
    cargo build --release && python3 scripts/time_whole_run.py [RUNS]
    python3 scripts/time_whole_run.py RUNS OLD_SAM NEW_SAM     # side by side

Runs `sam run examples/nutation_damper.toml -q` RUNS times (default 30), writing the table
to a temporary folder, and prints the minimum and median wall times. Whole processes are
measured (start-up, parsing, checks, integration over 0..2000 s, writing the CSV), so the
figure compares with other tools' whole runs.

Given two binaries, the script alternates them run by run (old, new, old, new, ...), so
that both see the same machine load, and prints each one's figures and the ratio of the
medians (new / old) measured in this one run.

Env: MODEL=exact adds `--model exact` (default: the file's model, linear).
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
runs = int(sys.argv[1]) if len(sys.argv) > 1 else 30
exes = sys.argv[2:] or [os.path.join(root, "target", "release", "sam")]
example = os.path.join(root, "examples", "nutation_damper.toml")
model = ["--model", os.environ["MODEL"]] if os.environ.get("MODEL") else []
times = {exe: [] for exe in exes}
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "t.csv")
    for _ in range(runs):
        for exe in exes:
            t0 = time.perf_counter()
            subprocess.run([exe, "run", example, "-q", "-o", out] + model, check=True,
                           stdout=subprocess.DEVNULL)
            times[exe].append(time.perf_counter() - t0)
for exe in exes:
    t = times[exe]
    print(f"{exe}: whole sam run{' ' + ' '.join(model) if model else ''}, paper example 0..2000 s, {runs} runs: "
          f"min {1e3 * min(t):.1f} ms, median {1e3 * statistics.median(t):.1f} ms")
if len(exes) == 2:
    old, new = (statistics.median(times[e]) for e in exes)
    old_min, new_min = (min(times[e]) for e in exes)
    print(f"ratio new/old: median {new / old:.3f}, min {new_min / old_min:.3f}")
