#!/usr/bin/env python3
"""How far examples/large_boom.toml's alpha is from its converged motion over its own t_end.

Usage:  python3 scripts/large_boom_alpha.py target/release/sam [examples/large_boom.toml]
Env:    REFS="1e-7:1e-9"   the references as rtol:atol, loosest first
        T_END=3.4          all runs to this t_end instead of the file's

It runs `sam run` (the method "auto" picks: Kvaerno5) at the file's own tolerances and at
each pair of REFS, and prints, for each run, its wall and CPU time and its steps, then
max |alpha - alpha_ref| in degrees over the file's t_end against the tightest reference, and
the change between the two tightest references as the reference's own error estimate. The
figure goes into the example's `# alpha accuracy` line.

Why these references, not rtol 1e-12 as scripts/example_tolerances.py uses for the small
examples: DOP853 is stable here only below 6.4e-6 s steps (1.6e7 steps over 100 s), and
Kvaerno5 cannot meet much tighter tolerances on the boom's deflections, because the
right-hand side itself is not that accurate. Its stiffness terms K q are about
lambda_max^2 = 3e11 s^-2 times q, summed to a q'' of order q, so q'' carries a rounding
error of about 3e-5 |q| in every evaluation. With rtol 1e-8 and atol 1e-10 (1e-10 and 1e-12
inside the solver, after Kvaerno5's factor 1e-2), the tolerance on the deflection rates
falls below that noise. The steps then shrink as the deflections grow: 4.6e-3 s at t = 1 s,
1.0e-3 s at t = 2.3 s, and falling (measured). That is why the rtol 1e-8 reference of the
last session never finished. At the shipped atol, tighter rtol alone changes nothing: rtol
1e-8 with atol 1e-8 takes the same 116 steps over 2 s as the file's own rtol 1e-6, because
the deflections (|q| < 0.1 m) are held by atol. So the references tighten atol, with rtol
1e-7, above that floor.

Measured on 2026-12-15 (load about 10, so wall times are long): the file's own run 76 s of
CPU; rtol 1e-7 atol 1e-9 312 s of CPU (13,633 steps), 1.38e-7 deg from the file's own run
over 100 s. The run at rtol 1e-7 atol 1e-10 crawls near t = 3.4 s, where the deflection
peaks (the rounding floor again); over 0..3.4 s it differs from the 1e-9 reference by
8.6e-11 deg, where the file's own run is 6.1e-9 deg off (REFS="1e-7:1e-9 1e-7:1e-10"
T_END=3.4). That check is stated as such in the example.

Temporary files go to a temporary directory, never into examples/ (the tests read every
file there).
"""
import csv
import os
import re
import resource
import subprocess
import sys
import tempfile
import time


def with_tol(text, rtol, atol):
    """`text` with its [integration] rtol and atol replaced."""
    s = re.sub(r"(?m)^rtol\s*=.*$", "", text)
    s = re.sub(r"(?m)^atol\s*=.*$", "", s)
    return s.replace("[integration]", f"[integration]\nrtol = {rtol}\natol = {atol}", 1)


def run(sam, path, tol, work):
    """alpha (deg) on the grid, wall s, CPU s and the steps line of one `sam run`."""
    text = open(path).read()
    if tol is not None:
        text = with_tol(text, *tol)
    if os.environ.get("T_END"):
        text = re.sub(r"(?m)^t_end\s*=.*$", f"t_end = {float(os.environ['T_END'])}", text)
    tag = "own" if tol is None else f"r{tol[0]:g}_a{tol[1]:g}"
    toml = os.path.join(work, f"{tag}.toml")
    with open(toml, "w") as f:
        f.write(text)
    out = os.path.join(work, f"{tag}.csv")
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    done = subprocess.run([sam, "run", toml, "-o", out], check=True, capture_output=True,
                          text=True)
    wall = time.time() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    # The summary's "steps" line and its continuation, up to the "table" line.
    tail = re.split(r"(?m)^steps\s+", done.stdout, maxsplit=1)[-1]
    steps = " ".join(re.split(r"(?m)^table\s", tail)[0].split())
    with open(out) as f:
        alpha = [float(r["alpha_deg"]) for r in csv.DictReader(f)]
    os.remove(out)
    return alpha, wall, cpu, steps


def max_diff(a, b):
    assert len(a) == len(b), (len(a), len(b))
    return max(abs(x - y) for x, y in zip(a, b))


def label(tol):
    return "file's own" if tol is None else f"rtol {tol[0]:g} atol {tol[1]:g}"


def main():
    sam = sys.argv[1]
    path = sys.argv[2] if len(sys.argv) > 2 else "examples/large_boom.toml"
    refs = [tuple(float(x) for x in p.split(":"))
            for p in os.environ.get("REFS", "1e-7:1e-9").split()]
    runs = {}
    with tempfile.TemporaryDirectory() as work:
        for tol in [None] + refs:
            runs[tol] = run(sam, path, tol, work)
            _, wall, cpu, steps = runs[tol]
            print(f"{path} {label(tol)}: {wall:.0f} s wall, {cpu:.0f} s CPU; steps {steps}",
                  flush=True)
            if tol is not None:
                print(f"  max |alpha - alpha(file's own)| = "
                      f"{max_diff(runs[tol][0], runs[None][0]):.2e} deg", flush=True)
    best = refs[-1]
    for tol in [None] + refs[:-1]:
        print(f"{path} {label(tol)}: max |alpha - alpha({label(best)})| = "
              f"{max_diff(runs[tol][0], runs[best][0]):.2e} deg", flush=True)


if __name__ == "__main__":
    main()
