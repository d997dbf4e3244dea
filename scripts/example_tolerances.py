#!/usr/bin/env python3
"""How far each shipped example's alpha is from its converged motion, per model.

Usage:  python3 scripts/example_tolerances.py target/release/sam examples/*.toml
Env:    RTOLS="1e-8 1e-9"   also try these rtol values (atol = rtol/100)
        MODELS="linear"     restrict the models (default: linear exact)

For each example and model it runs `sam run` at the file's own tolerances and at
rtol 1e-12 / atol 1e-14 ("converged", the reference crates/sam/tests/val_examples.rs uses)
and prints max |alpha - alpha_converged| in degrees over the example's own t_end, with the
change of the reference itself at 1e-13 / 1e-15 as a check. The figures go into each
example's `# alpha accuracy` line; val_examples.rs checks them and the 1e-6 deg contract.
"""
import csv
import os
import re
import subprocess
import sys
import tempfile


def with_tol(text, rtol, atol):
    s = re.sub(r"(?m)^rtol\s*=.*$", "", text)
    s = re.sub(r"(?m)^atol\s*=.*$", "", s)
    return s.replace("[integration]", f"[integration]\nrtol = {rtol}\natol = {atol}", 1)


def alpha(sam, path, model, rtol=None, atol=None):
    text = open(path).read()
    if rtol is not None:
        text = with_tol(text, rtol, atol)
    with tempfile.TemporaryDirectory() as d:
        # In the temporary directory, never beside the example: the tests read every file
        # in examples/ (a system file names no other file; a sweep's does, but a sweep is
        # not a `sam run` input).
        p = os.path.join(d, os.path.basename(path))
        with open(p, "w") as f:
            f.write(text)
        out = os.path.join(d, "o.csv")
        subprocess.run([sam, "run", p, "--model", model, "-o", out, "-q"],
                       check=True, capture_output=True)
        with open(out) as f:
            return [float(r["alpha_deg"]) for r in csv.DictReader(f)]


def max_diff(a, b):
    return max(abs(x - y) for x, y in zip(a, b))


def main():
    sam, examples = sys.argv[1], sys.argv[2:]
    cands = [float(x) for x in os.environ.get("RTOLS", "").split()]
    for path in examples:
        for model in os.environ.get("MODELS", "linear exact").split():
            try:
                ref = alpha(sam, path, model, 1e-12, 1e-14)
            except subprocess.CalledProcessError:
                print(f"{path} {model}: not available for this file")
                continue
            check = max_diff(alpha(sam, path, model, 1e-13, 1e-15), ref)
            for r in [None] + cands:
                a = alpha(sam, path, model) if r is None else alpha(sam, path, model, r, r / 100)
                label = "file's own" if r is None else f"{r:g}"
                print(f"{path} {model} rtol {label}: {max_diff(a, ref):.2e} deg "
                      f"(reference moves {check:.1e} deg at 1e-13)", flush=True)


if __name__ == "__main__":
    main()
