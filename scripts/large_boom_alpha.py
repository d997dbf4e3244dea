#!/usr/bin/env python3
"""How far examples/large_boom.toml's alpha is from its converged motion (one-off check).

Usage:  python3 scripts/large_boom_alpha.py target/release/sam [examples/large_boom.toml]
Env:    REFS="1e-8 1e-9"   the reference tolerances, loosest first (atol = rtol/100)

A converged reference at rtol 1e-12, as scripts/example_tolerances.py uses for the small
examples, takes DOP853 or the implicit methods far too long on this 1000-coordinate boom.
So it runs `sam run` (the method "auto" picks) at the file's own tolerances and at each
tolerance of REFS, and prints max |alpha - alpha_ref| in degrees over the file's t_end
against the tightest reference, with the change between the two tightest references as the
reference's own error estimate. The figure goes into the example's `# alpha accuracy` line.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from example_tolerances import alpha, max_diff  # noqa: E402


def main():
    sam = sys.argv[1]
    path = sys.argv[2] if len(sys.argv) > 2 else "examples/large_boom.toml"
    refs = [float(x) for x in os.environ.get("REFS", "1e-8 1e-9").split()]
    runs = {}
    for r in [None] + refs:
        t0 = time.time()
        runs[r] = alpha(sam, path, "linear") if r is None else alpha(sam, path, "linear", r, r / 100)
        label = "file's own" if r is None else f"rtol {r:g}"
        print(f"{path}: {label} run in {time.time() - t0:.0f} s wall", flush=True)
    best = runs[refs[-1]]
    for r in [None] + refs[:-1]:
        label = "file's own" if r is None else f"rtol {r:g}"
        print(f"{path} {label}: max |alpha - alpha(rtol {refs[-1]:g})| = "
              f"{max_diff(runs[r], best):.2e} deg", flush=True)


if __name__ == "__main__":
    main()
